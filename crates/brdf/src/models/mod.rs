//! The reflectance models: one model per file (or per directory for the larger ones).

pub mod formula;
mod lambertian;
mod modified_phong;
mod phong;
pub mod table;

pub use formula::Formula;
pub use lambertian::Lambertian;
pub use modified_phong::ModifiedPhong;
pub use phong::{Phong, PhongNormalization};
pub use table::Table;
