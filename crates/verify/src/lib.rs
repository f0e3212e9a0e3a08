//! Numerical verdicts on BRDFs.
//!
//! `verify` takes any [`brdf::Brdf`] — analytic, tabulated, written as a formula or a type of
//! your own — and says whether it is positive, reciprocal and energy conserving, whether its
//! sampler follows its density and its weights equal `f·cos θi/pdf`, with the numbers and the
//! worst-case directions behind each verdict. Everything is deterministic: integrals are
//! computed by quadrature ([`integrate`]), random draws come from a seeded generator.
//!
//! - [`integrate`] — the integration engine over the sphere and the hemisphere;
//! - [`albedo`] — directional albedo per channel and the search for its maximum;
//! - [`checks`] — the seven checks, the four of microfacet models, [`verify_model`] and the
//!   reports ([`CheckReport`], [`VerifyReport`]: the JSON contract of `brdfkit verify`);
//! - [`claims`] — the published claims about the field's models, judged;
//! - [`furnace`] — the integrals of microfacet theory: D's normalization, the projected-area
//!   identity, the white furnace E(θo) and its average;
//! - [`chi2`] — the chi-square goodness-of-fit test of a sampler;
//! - [`normalize`] — normalization constants of lobes;
//! - [`properties`] — proptest strategies and a property-test suite for new models;
//! - [`report`] — the leaf types of the reports: directions, pairs, non-finite values;
//! - [`tolerance`] — the tolerances every verdict shares, and the zero floor;
//! - [`shared`] — the relative difference, the Šidák level, per-chunk random streams.
//!
//! ```
//! use verify::{verify_model, CheckConfig, CheckName};
//! use brdf::{Phong, PhongNormalization, Rgb};
//! // C = (n+3)/(2π) is one too many: the albedo at normal incidence is (n+3)/(n+2) > 1.
//! let n = 10.0;
//! let c = (n + 3.0) / (2.0 * std::f64::consts::PI);
//! let m = Phong::new(n, Rgb::ONE, PhongNormalization::Constant(c)).unwrap();
//! let r = verify_model(&m, &[CheckName::EnergyConservation], &CheckConfig::default());
//! assert!(!r.passed);
//! ```

pub mod albedo;
pub mod checks;
pub mod chi2;
pub mod claims;
pub mod directions;
mod draws;
pub mod furnace;
pub mod integrate;
pub mod normalize;
pub mod properties;
pub mod report;
pub mod shared;
pub mod tolerance;

pub use checks::{
    CheckConfig, CheckName, CheckReport, VerifyReport, checks_for, run_check, verify_model,
    verify_model_with,
};
