//! Reflectance models with exact sampling and densities.
//!
//! `brdf` defines the [`Brdf`] trait and the models of the toolkit — [`Lambertian`],
//! [`Phong`] (with the course notes' lobe constant `(n+1)/(2π)`, the energy-normalizing
//! `(n+2)/(2π)` or a constant of one's own), [`ModifiedPhong`], [`Table`] (tabulated f_r on a
//! regular grid, [`models::table`]), [`Formula`] (f_r written as a formula string,
//! [`models::formula`]) — the sampling [`warp`]s they are built on, and [`spec`]: models
//! described in RON, inline or in files.
//!
//! # Conventions (the same in every crate of brdfkit)
//!
//! - **Frame.** Everything happens in the local shading frame: the normal is +z, θ is measured
//!   from +z and φ from +x towards +y ([`geometry`]).
//! - **Directions** are unit [`glam::DVec3`]s and both point away from the surface: `wi`
//!   towards the light, `wo` towards the viewer.
//! - **`eval(wi, wo)`** is the BRDF f_r in sr⁻¹ per colour channel, *without* the cosine
//!   factor, and 0 when either direction is at or below the horizon (reflection only).
//! - **`sample(wo, u)`** draws `wi` from explicit uniform numbers `u ∈ [0,1)²` — no random
//!   generator inside, so tests are deterministic and quasi-Monte Carlo works — and returns the
//!   direction, its solid-angle density and the weight `f_r · cos θi / pdf`, or `None` when the
//!   draw falls below the horizon.
//! - **`pdf(wi, wo)`** is the solid-angle density of `sample(wo, ·)` at `wi`; it integrates to
//!   `1 − P(sample returns None)`.
//! - **Energy conservation** means the directional albedo
//!   `ρ(wo) = ∫_{H²} f_r(wi, wo) cos θi dωi ≤ 1`.
//! - `f64` everywhere.
//!
//! ## The course notes' convention, mapped
//!
//! The notes fold the cosine into "f_r" for the diffuse case: their `f_r = max(n·ω, 0)/π` is
//! this crate's `f_r · cos θi` for `Lambertian { albedo: 1 }`, and their energy integral
//! `∫ f_r dω ≤ 1` is this crate's albedo. Their Phong lobe `(n+1)/(2π) max(R·ω, 0)ⁿ` has no
//! cosine: it is [`Phong`] with [`PhongNormalization::Lobe`], whose albedo (with the cosine) is
//! below 1; [`PhongNormalization::Energy`] is the constant that makes it 1 at normal incidence.
//! The toolkit never mixes the two: models are always evaluated without the cosine.
//!
//! # Example
//!
//! ```
//! use brdf::{Brdf, spec::ModelSpec};
//! use glam::{DVec2, DVec3};
//!
//! let model = ModelSpec::parse("Phong(exponent: 100, normalization: Energy)")?.build()?;
//! let wo = brdf::geometry::spherical_direction(0.5, 0.0);
//! if let Some(s) = model.sample(wo, DVec2::new(0.25, 0.75)) {
//!     let f_cos = model.eval(s.wi, wo) * s.wi.z;
//!     assert!(((f_cos / s.pdf) - s.weight).max_channel().abs() < 1e-12);
//! }
//! # Ok::<(), brdf::BrdfError>(())
//! ```

pub mod batch;
pub mod catalog;
pub mod error;
pub mod geometry;
pub mod io;
pub mod measured;
pub mod microfacet;
mod model;
pub mod models;
mod rgb;
pub mod ron_reader;
pub mod sampler;
pub mod simd;
pub mod spec;
pub mod text;
pub mod warp;

pub use error::BrdfError;
pub use model::{Brdf, BrdfSample, Elongation, IncidentGrid, LobeHint};
pub use models::Formula;
pub use models::{
    AshikhminShirley, BlinnPhong, BlinnPhongNormalization, Burley, Eon, EonAlbedo, OrenNayar,
    OrenNayarVariant, Ward, WardVariant,
};
pub use models::{Lambertian, ModifiedPhong, Phong, PhongNormalization, Table};
pub use rgb::Rgb;
