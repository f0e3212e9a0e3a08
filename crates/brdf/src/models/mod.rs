//! The reflectance models: one model per file.

mod lambertian;
mod modified_phong;
mod phong;
pub mod table;

pub use lambertian::Lambertian;
pub use modified_phong::ModifiedPhong;
pub use phong::{Phong, PhongNormalization};
pub use table::Table;
