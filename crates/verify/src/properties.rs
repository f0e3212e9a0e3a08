//! Property tests for new models: proptest strategies over directions, one function per
//! property, and [`brdf_property_tests!`](crate::brdf_property_tests) which gives any type
//! implementing [`Brdf`] the whole suite as `#[test]`s.
//!
//! Each property runs a deterministic proptest [`TestRunner`] (ChaCha, fixed seed: the same
//! cases on every run) and, on failure, shrinks the input to a minimal failing case: the
//! message names the property, what is wrong, and the shrunk directions.
//!
//! ```
//! use brdf::{Brdf, BrdfSample, Rgb};
//! use glam::{DVec2, DVec3};
//!
//! /// A Lambertian that forgot the 1/π.
//! struct TooBright;
//! impl Brdf for TooBright {
//!     fn name(&self) -> String { "too bright".into() }
//!     fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
//!         if wi.z > 0.0 && wo.z > 0.0 { Rgb::ONE } else { Rgb::ZERO }
//!     }
//!     fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
//!         let wi = brdf::warp::sample_cosine_hemisphere(u);
//!         BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
//!     }
//!     fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
//!         if wo.z > 0.0 { brdf::warp::cosine_hemisphere_pdf(wi) } else { 0.0 }
//!     }
//! }
//! let cfg = verify::properties::PropertyConfig::default();
//! assert!(verify::properties::reciprocity(&TooBright, &cfg).is_ok());
//! let err = verify::properties::energy(&TooBright, &cfg).unwrap_err();
//! assert!(err.contains("albedo"), "{err}");
//! ```
//!
//! # What a failure looks like
//!
//! The deliberately broken Blinn–Phong of `examples/new_model.rs` (`cos_in_f`: f multiplied by
//! cos θi a second time, which breaks reciprocity) fails like this (output of
//! `cargo test --example new_model`):
//!
//! ```text
//! property `reciprocity` failed: f(wi, wo) = Rgb([0.2577859307636969, 0.2577859307636969, 0.2577859307636969]) but f(wo, wi) = Rgb([0.21389421827429636, 0.21389421827429636, 0.21389421827429636]) (relative difference 1.703e-1) at wi = (θ 0.0000°, φ 0.0000°) [0.0, 0.0, 1.0], wo = (θ 33.9284°, φ 0.0000°) [0.5581563260242686, 0.0, 0.8297358107970816]
//!   minimal failing input (after shrinking): (DVec3(0.0, 0.0, 1.0), DVec3(0.5581563260242686, 0.0, 0.8297358107970816))
//! ```
//!
//! The shrinker moved wi to the normal (θ = 0, φ = 0) and wo to azimuth 0: the smallest pair
//! that still shows f(wi, wo) ≠ f(wo, wi) — here f carries cos θi, so the two differ by the
//! ratio of the cosines, cos 0 / cos 33.93° = 1.205.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use brdf::Brdf;
use brdf::geometry::spherical_direction;
use glam::{DVec2, DVec3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};

use crate::checks;
use crate::checks::grazing;
use crate::report::Direction;
use crate::tolerance::Tolerances;

/// A direction of the whole sphere, uniform in solid angle; shrinks towards the pole.
pub fn sphere_direction() -> impl Strategy<Value = DVec3> {
    (0.0..1.0f64, 0.0..TAU)
        .prop_map(|(u, phi)| brdf::geometry::direction_from_cos_theta(1.0 - 2.0 * u, phi))
}

/// A direction of the open upper hemisphere, uniform in solid angle.
pub fn hemisphere_direction() -> impl Strategy<Value = DVec3> {
    (0.0..1.0f64, 0.0..TAU)
        .prop_map(|(u, phi)| brdf::geometry::direction_from_cos_theta((1.0 - u).max(1e-12), phi))
}

/// A direction within 1e-3 rad above the horizon (θ ∈ [π/2 − 1e-3, π/2 − 1e-12]).
pub fn near_horizon() -> impl Strategy<Value = DVec3> {
    (1e-12..1e-3f64, 0.0..TAU).prop_map(|(d, phi)| spherical_direction(FRAC_PI_2 - d, phi))
}

/// A direction within 1e-3 rad of the normal.
pub fn near_pole() -> impl Strategy<Value = DVec3> {
    (0.0..1e-3f64, 0.0..TAU).prop_map(|(t, phi)| spherical_direction(t, phi))
}

/// An upper-hemisphere direction: uniform most of the time, near the horizon or the pole
/// otherwise (where models divide by cos θ or lose precision).
pub fn upper_direction() -> impl Strategy<Value = DVec3> {
    prop_oneof![6 => hemisphere_direction(), 2 => near_horizon(), 2 => near_pole()]
}

/// A direction of the upper hemisphere whose z is log-uniform between the smallest subnormal
/// (5e-324) and 1e-12: closer to the horizon than [`near_horizon`] goes, down to where z², z⁴
/// and products of cosines underflow.
pub fn grazing() -> impl Strategy<Value = DVec3> {
    (-323.3..-12.0f64, 0.0..TAU)
        .prop_map(|(e, phi)| grazing::direction(10f64.powf(e).max(f64::from_bits(1)), phi))
}

/// A pair (wi, wo) of upper-hemisphere directions.
pub fn direction_pair() -> impl Strategy<Value = (DVec3, DVec3)> {
    (upper_direction(), upper_direction())
}

/// Uniform numbers u ∈ [0, 1)², the corners included now and then.
pub fn unit_square() -> impl Strategy<Value = DVec2> {
    let one =
        prop_oneof![8 => 0.0..1.0f64, 1 => Just(0.0), 1 => Just(brdf::warp::ONE_MINUS_EPSILON)];
    (one.clone(), one).prop_map(|(a, b)| DVec2::new(a, b))
}

/// Number of cases and tolerances of the properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PropertyConfig {
    /// Cases per pointwise property.
    pub cases: u32,
    /// Cases of the energy property (each one an albedo integral).
    pub energy_cases: u32,
    /// The tolerances: `verify`'s own, and its predicates decide each case (one definition of
    /// a violation for both).
    pub tolerances: Tolerances,
}

impl Default for PropertyConfig {
    fn default() -> Self {
        PropertyConfig { cases: 512, energy_cases: 16, tolerances: Tolerances::default() }
    }
}

fn runner(cases: u32) -> TestRunner {
    let config = Config { cases, failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

fn pair_text(wi: DVec3, wo: DVec3) -> String {
    format!(
        "wi = {} {:?}, wo = {} {:?}",
        Direction::from(wi),
        wi.to_array(),
        Direction::from(wo),
        wo.to_array()
    )
}

fn report<T: std::fmt::Debug>(property: &str, r: Result<(), TestError<T>>) -> Result<(), String> {
    match r {
        Ok(()) => Ok(()),
        Err(TestError::Fail(reason, minimal)) => Err(format!(
            "property `{property}` failed: {}\n  minimal failing input (after shrinking): {minimal:?}",
            reason.message()
        )),
        Err(TestError::Abort(reason)) => {
            Err(format!("property `{property}` aborted: {}", reason.message()))
        }
    }
}

fn fail(msg: String) -> TestCaseError {
    TestCaseError::fail(msg)
}

/// f ≥ −tolerance · max|f| in every channel, finite ([`checks::positivity::violation`]).
pub fn positivity(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let scale = checks::model_scale(model);
    report(
        "positivity",
        runner(c.cases).run(&direction_pair(), |(wi, wo)| {
            match checks::positivity::violation(model.eval(wi, wo), &scale, &c.tolerances) {
                Some(why) => Err(fail(format!("{why} at {}", pair_text(wi, wo)))),
                None => Ok(()),
            }
        }),
    )
}

/// f(wi, wo) = f(wo, wi) to the relative tolerance ([`checks::reciprocity::violation`]).
pub fn reciprocity(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let scale = checks::model_scale(model);
    report(
        "reciprocity",
        runner(c.cases).run(&direction_pair(), |(wi, wo)| {
            let (a, b) = (model.eval(wi, wo), model.eval(wo, wi));
            match checks::reciprocity::violation(a, b, &scale, &c.tolerances) {
                Some(why) => Err(fail(format!("{why} at {}", pair_text(wi, wo)))),
                None => Ok(()),
            }
        }),
    )
}

/// eval, pdf and the sample are finite; eval and pdf are 0 (below the zero floor) when wi is
/// below the horizon.
pub fn finite_values(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let scale = checks::model_scale(model);
    let floor = c.tolerances.zero_floor(scale.f_max);
    let s = (sphere_direction(), upper_direction(), unit_square());
    report(
        "finite_values",
        runner(c.cases).run(&s, |(wi, wo, u)| {
            let f = model.eval(wi, wo);
            let pdf = model.pdf(wi, wo);
            if !f.is_finite() || !pdf.is_finite() {
                return Err(fail(format!("f = {f:?}, pdf = {pdf} at {}", pair_text(wi, wo))));
            }
            let largest = f.0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if wi.z < 0.0 && (largest > floor || pdf.abs() > c.tolerances.zero_absolute) {
                return Err(fail(format!(
                    "below the horizon f = {f:?}, pdf = {pdf} at {}",
                    pair_text(wi, wo)
                )));
            }
            if let Some(s) = model.sample(wo, u)
                && (!s.wi.is_finite() || !s.pdf.is_finite() || !s.weight.is_finite())
            {
                return Err(fail(format!(
                    "sample(wo, u = {u:?}) = {s:?} at wo = {:?}",
                    wo.to_array()
                )));
            }
            Ok(())
        }),
    )
}

/// No NaN where a direction grazes the horizon ([`grazing()`]: wi, wo or both, and the pair
/// that graze on opposite sides, whose half vector is as short as their z): eval, pdf and a
/// sample at a grazing wo, by the predicates of [`checks::grazing`] (which `positivity` and
/// `pdf_support` apply to their deterministic grazing pairs). An infinity is allowed here — it
/// can be the correctly rounded value of a BRDF that grows like 1/(cos θi cos θo) beyond the
/// largest `f64` — NaN never is.
pub fn no_nan_at_grazing(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let s = (grazing(), grazing(), upper_direction(), 0..5u8, unit_square());
    report(
        "no_nan_at_grazing",
        runner(c.cases).run(&s, |(a, b, other, case, u)| {
            let (wi, wo) = match case {
                0 => (a, other),
                1 => (other, a),
                2 => (a, b),
                // Grazing on opposite sides, the azimuth turned by π as a computed direction
                // would be (its x and y cancel with a's only to rounding), and exactly.
                3 => (a, grazing::direction(b.z, a.y.atan2(a.x) + PI)),
                _ => (a, DVec3::new(-a.x, -a.y, b.z)),
            };
            let (f, pdf) = (model.eval(wi, wo), model.pdf(wi, wo));
            let pointwise = grazing::f_violation(f).or_else(|| grazing::pdf_violation(pdf));
            if let Some(problem) = pointwise {
                return Err(fail(format!("{problem} (NaN) at {}", pair_text(wi, wo))));
            }
            if let Some(problem) = model.sample(wo, u).and_then(|s| grazing::sample_violation(&s)) {
                return Err(fail(format!("{problem} (NaN), u = {u:?}, wo = {:?}", wo.to_array())));
            }
            Ok(())
        }),
    )
}

/// Every draw: wi a unit vector above the horizon, pdf(wi) = sample.pdf > 0, and
/// weight = f·cos θi/pdf ([`checks::sample_weight::violation`]).
pub fn sample_consistency(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let s = (upper_direction(), unit_square());
    report(
        "sample_consistency",
        runner(c.cases).run(&s, |(wo, u)| {
            let Some(d) = checks::sample_weight::examine(model, wo, u, &c.tolerances) else {
                return Ok(());
            };
            match checks::sample_weight::violation(&d, &c.tolerances) {
                Some(why) => Err(fail(format!(
                    "{why}: wo = {} {:?}, u = {:?} → wi = {:?}",
                    Direction::from(wo),
                    wo.to_array(),
                    u,
                    d.wi.to_array()
                ))),
                None => Ok(()),
            }
        }),
    )
}

/// pdf > 0 wherever f·cos θi is above the zero floor ([`checks::pdf_support::violation`]).
pub fn pdf_support(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let scale = checks::model_scale(model);
    report(
        "pdf_support",
        runner(c.cases).run(&direction_pair(), |(wi, wo)| {
            let (f_cos, pdf) = (model.eval_cos(wi, wo), model.pdf(wi, wo));
            match checks::pdf_support::violation(f_cos, pdf, &scale, &c.tolerances) {
                Some(why) => Err(fail(format!("{why} at {}", pair_text(wi, wo)))),
                None => Ok(()),
            }
        }),
    )
}

/// The symmetry the model declares holds at random pairs: f(T wi, T wo) = f(wi, wo) for a
/// rotation about the normal by a random angle (a model that says it is isotropic) or for each
/// of the mirrors x → −x, y → −y and both (one that says it is mirror symmetric);
/// [`checks::symmetry::violation`], the predicate of the energy check's own test of the claim.
pub fn declared_symmetry(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    use glam::DMat3;
    let scale = checks::model_scale(model);
    let mut ts: Vec<DMat3> = Vec::new();
    let isotropic = model.is_isotropic();
    if model.is_mirror_symmetric() {
        ts.extend(
            [(-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)]
                .map(|(x, y)| DMat3::from_diagonal(DVec3::new(x, y, 1.0))),
        );
    }
    let s = (direction_pair(), 0.0..std::f64::consts::TAU);
    report(
        "declared_symmetry",
        runner(c.cases).run(&s, |((wi, wo), angle)| {
            let rotation = isotropic.then(|| DMat3::from_rotation_z(angle));
            for m in ts.iter().copied().chain(rotation) {
                let (a, b) = (model.eval(wi, wo), model.eval(m * wi, m * wo));
                if let Some(why) = checks::symmetry::violation(a, b, &scale, &c.tolerances) {
                    return Err(fail(format!(
                        "{why} at {} against its image {}",
                        pair_text(wi, wo),
                        pair_text(m * wi, m * wo)
                    )));
                }
            }
            Ok(())
        }),
    )
}

/// The albedo at random outgoing directions, plus its error estimate, is at most
/// 1 + tolerance (integration engine; [`checks::energy::violation`]).
pub fn energy(model: &dyn Brdf, c: &PropertyConfig) -> Result<(), String> {
    let cfg = crate::integrate::IntegrationConfig::default().with_rel_tol(1e-9);
    report(
        "energy",
        runner(c.energy_cases).run(&upper_direction(), |wo| {
            let (t, p) = brdf::geometry::spherical_angles(wo);
            match crate::albedo::albedo(model, t, p, &cfg) {
                Err(e) => Err(fail(format!("non-finite integrand: {e}"))),
                Ok(a) => match checks::energy::violation(&a, &c.tolerances) {
                    Some(why) => Err(fail(format!(
                        "{why} at wo = {} {:?}",
                        Direction::from(wo),
                        wo.to_array()
                    ))),
                    None => Ok(()),
                },
            }
        }),
    )
}

/// Panics with the property's message (for use in `#[test]`s).
#[track_caller]
pub fn assert_property(result: Result<(), String>) {
    if let Err(message) = result {
        panic!("{message}");
    }
}

/// Gives a model the whole property suite: a module `$name` of `#[test]`s — `positivity`,
/// `reciprocity`, `finite_values`, `sample_consistency`, `pdf_support`, `energy`,
/// `declared_symmetry`.
///
/// ```
/// // In a test file or a `#[cfg(test)]` module; the generated module is itself
/// // `#[cfg(test)]`, so outside tests (as in this doc example) it expands to nothing.
/// verify::brdf_property_tests!(lambertian, brdf::Lambertian::new(brdf::Rgb::splat(0.8)).unwrap());
/// ```
///
/// An optional third argument is a [`PropertyConfig`].
#[macro_export]
macro_rules! brdf_property_tests {
    ($name:ident, $model:expr) => {
        $crate::brdf_property_tests!($name, $model, $crate::properties::PropertyConfig::default());
    };
    ($name:ident, $model:expr, $config:expr) => {
        #[cfg(test)]
        mod $name {
            #[allow(unused_imports)]
            use super::*;
            $crate::brdf_property_tests!(@one $model, $config, positivity);
            $crate::brdf_property_tests!(@one $model, $config, reciprocity);
            $crate::brdf_property_tests!(@one $model, $config, finite_values);
            $crate::brdf_property_tests!(@one $model, $config, no_nan_at_grazing);
            $crate::brdf_property_tests!(@one $model, $config, sample_consistency);
            $crate::brdf_property_tests!(@one $model, $config, pdf_support);
            $crate::brdf_property_tests!(@one $model, $config, energy);
            $crate::brdf_property_tests!(@one $model, $config, declared_symmetry);
        }
    };
    (@one $model:expr, $config:expr, $property:ident) => {
        #[test]
        fn $property() {
            let model = $model;
            $crate::properties::assert_property($crate::properties::$property(&model, &$config));
        }
    };
}

#[cfg(test)]
mod tests {
    use brdf::{Lambertian, Phong, PhongNormalization, Rgb};

    crate::brdf_property_tests!(lambertian, Lambertian::new(Rgb::new(0.8, 0.5, 0.2)).unwrap());
    crate::brdf_property_tests!(
        phong_energy,
        Phong::new(50.0, Rgb::ONE, PhongNormalization::Energy).unwrap()
    );
    crate::brdf_property_tests!(
        modified_phong,
        brdf::ModifiedPhong::new(
            Rgb::splat(0.5),
            Rgb::splat(0.5),
            20.0,
            PhongNormalization::Energy
        )
        .unwrap()
    );

    /// A Lambertian that says it is mirror symmetric and isotropic while it is brighter for
    /// wo with x < 0: the claim fails, shrunk to a pair.
    #[test]
    fn a_false_symmetry_claim_fails_the_property() {
        use brdf::{Brdf, BrdfSample};
        use glam::{DVec2, DVec3};
        struct Lopsided(bool, bool);
        impl Brdf for Lopsided {
            fn name(&self) -> String {
                "lopsided".into()
            }
            fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
                let k = if wo.x < 0.0 { 0.9 } else { 0.5 };
                if wi.z > 0.0 && wo.z > 0.0 {
                    Rgb::splat(k / std::f64::consts::PI)
                } else {
                    Rgb::ZERO
                }
            }
            fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
                let wi = brdf::warp::sample_cosine_hemisphere(u);
                BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
            }
            fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
                if wo.z > 0.0 { brdf::warp::cosine_hemisphere_pdf(wi) } else { 0.0 }
            }
            fn is_isotropic(&self) -> bool {
                self.0
            }
            fn is_mirror_symmetric(&self) -> bool {
                self.1
            }
        }
        let c = super::PropertyConfig::default();
        for (iso, mirror) in [(true, false), (false, true)] {
            let err = super::declared_symmetry(&Lopsided(iso, mirror), &c).unwrap_err();
            assert!(err.contains("declared_symmetry") && err.contains("image"), "{err}");
        }
        assert!(super::declared_symmetry(&Lopsided(false, false), &c).is_ok());
    }

    #[test]
    fn failures_shrink_to_a_minimal_pair() {
        let c = (12.0 + 1.0) / std::f64::consts::TAU;
        let m = Phong::new(10.0, Rgb::ONE, PhongNormalization::Constant(c)).unwrap();
        let err = super::energy(&m, &super::PropertyConfig::default()).unwrap_err();
        assert!(err.contains("albedo") && err.contains("minimal failing input"), "{err}");
    }
}
