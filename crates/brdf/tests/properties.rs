//! Property tests of every analytic model: positivity, reciprocity, finite values near the
//! horizon and the pole, and the consistency of `sample` with `pdf` and `eval`.

use std::f64::consts::TAU;

use brdf::geometry::direction_from_cos_theta;
use brdf::{Brdf, Formula, Lambertian, ModifiedPhong, Phong, PhongNormalization, Rgb};
use glam::{DVec2, DVec3};
use proptest::prelude::*;

/// Directions of the upper hemisphere, with extra weight near the horizon and the pole.
fn hemisphere() -> impl Strategy<Value = DVec3> {
    let cos_theta = prop_oneof![
        4 => 1e-12f64..=1.0,
        1 => 1e-15f64..1e-6,       // grazing
        1 => (1.0 - 1e-9)..=1.0f64, // near the pole
        1 => Just(1.0),
    ];
    (cos_theta, 0.0..TAU).prop_map(|(c, phi)| direction_from_cos_theta(c, phi))
}

/// Directions anywhere on the sphere (below the horizon included).
fn sphere() -> impl Strategy<Value = DVec3> {
    (-1.0f64..=1.0, 0.0..TAU).prop_map(|(c, phi)| direction_from_cos_theta(c, phi))
}

fn unit_square() -> impl Strategy<Value = DVec2> {
    let coord =
        prop_oneof![8 => 0.0f64..1.0, 1 => Just(0.0), 1 => Just(brdf::warp::ONE_MINUS_EPSILON)];
    (coord.clone(), coord).prop_map(|(a, b)| DVec2::new(a, b))
}

fn colour() -> impl Strategy<Value = Rgb> {
    (0.0f64..=1.0, 0.0f64..=1.0, 0.0f64..=1.0).prop_map(|(r, g, b)| Rgb::new(r, g, b))
}

fn exponent() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0f64..5.0, 5.0f64..200.0, 200.0f64..1e4, Just(1e4)]
}

fn normalization() -> impl Strategy<Value = PhongNormalization> {
    prop_oneof![
        Just(PhongNormalization::Lobe),
        Just(PhongNormalization::Energy),
        (0.0f64..10.0).prop_map(PhongNormalization::Constant),
    ]
}

/// Every analytic model, with random parameters (formulas: reciprocal ones only).
fn model() -> impl Strategy<Value = Box<dyn Brdf>> {
    prop_oneof![
        (0.0f64..500.0).prop_map(|n| {
            let f = "(n+2)/(2*pi) * max(cos_alpha, 0)^n + 0.1*cos_theta_h^2";
            Box::new(Formula::new(f, &[("n", n)]).unwrap()) as Box<dyn Brdf>
        }),
        colour().prop_map(|c| Box::new(Lambertian::new(c).unwrap()) as Box<dyn Brdf>),
        (exponent(), colour(), normalization())
            .prop_map(|(n, ks, norm)| Box::new(Phong::new(n, ks, norm).unwrap()) as Box<dyn Brdf>),
        (colour(), colour(), exponent(), normalization()).prop_map(|(kd, ks, n, norm)| {
            Box::new(ModifiedPhong::new(kd, ks, n, norm).unwrap()) as Box<dyn Brdf>
        }),
    ]
}

fn rel_diff(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale == 0.0 { 0.0 } else { (a - b).abs() / scale }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn eval_is_finite_non_negative_and_zero_below_the_horizon(m in model(), wi in sphere(), wo in sphere()) {
        let f = m.eval(wi, wo);
        prop_assert!(f.is_finite(), "{}: f({wi}, {wo}) = {f}", m.name());
        prop_assert!(f.min_channel() >= 0.0, "{}: f({wi}, {wo}) = {f}", m.name());
        if wi.z <= 0.0 || wo.z <= 0.0 {
            prop_assert!(f.is_black(), "{}: f({wi}, {wo}) = {f} below the horizon", m.name());
        }
        let p = m.pdf(wi, wo);
        prop_assert!(p.is_finite() && p >= 0.0, "{}: pdf = {p}", m.name());
    }

    #[test]
    fn eval_is_reciprocal(m in model(), a in hemisphere(), b in hemisphere()) {
        let (f, g) = (m.eval(a, b), m.eval(b, a));
        for c in 0..3 {
            prop_assert!(rel_diff(f[c], g[c]) < 1e-12, "{}: f(a,b) = {f}, f(b,a) = {g}", m.name());
        }
    }

    #[test]
    fn samples_agree_with_pdf_and_eval(m in model(), wo in hemisphere(), u in unit_square()) {
        if let Some(s) = m.sample(wo, u) {
            prop_assert!((s.wi.length() - 1.0).abs() < 1e-12);
            prop_assert!(s.wi.z > 0.0, "{}: sample below the horizon {}", m.name(), s.wi);
            prop_assert!(s.pdf > 0.0 && s.pdf.is_finite(), "{}: pdf {}", m.name(), s.pdf);
            let pdf = m.pdf(s.wi, wo);
            prop_assert!(rel_diff(pdf, s.pdf) < 1e-9, "{}: pdf(wi) = {pdf}, sample.pdf = {}", m.name(), s.pdf);
            let expected = m.eval(s.wi, wo) * s.wi.z / s.pdf;
            prop_assert!(s.weight.is_finite());
            for c in 0..3 {
                prop_assert!(
                    (s.weight[c] - expected[c]).abs() <= 1e-9 * expected[c].abs().max(1e-300) + 1e-300,
                    "{}: weight {} vs f cos / pdf {}", m.name(), s.weight, expected
                );
            }
        }
    }

    #[test]
    fn pdf_is_positive_wherever_f_cos_is(m in model(), wi in hemisphere(), wo in hemisphere()) {
        let f_cos = m.eval_cos(wi, wo);
        if f_cos.max_channel() > 0.0 {
            prop_assert!(m.pdf(wi, wo) > 0.0, "{}: f cos = {f_cos} but pdf = 0 at wi = {wi}, wo = {wo}", m.name());
        }
    }

    #[test]
    fn nothing_is_sampled_for_an_outgoing_direction_below_the_horizon(m in model(), wo in sphere(), u in unit_square()) {
        if wo.z <= 0.0 {
            prop_assert!(m.sample(wo, u).is_none());
        }
    }
}

/// The properties above are able to fail: a model with a negative lobe and a non-reciprocal
/// one are caught by the same assertions.
#[test]
fn the_properties_catch_broken_models() {
    struct Broken;
    impl Brdf for Broken {
        fn name(&self) -> String {
            "broken".into()
        }
        fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
            // Cosine-folded "Lambertian" (not reciprocal) minus a constant (negative at grazing wi).
            Rgb::splat(wi.z / std::f64::consts::PI - 0.01 * wo.z)
        }
        fn sample(&self, _: DVec3, _: DVec2) -> Option<brdf::BrdfSample> {
            None
        }
        fn pdf(&self, _: DVec3, _: DVec3) -> f64 {
            0.0
        }
    }
    let (a, b) = (direction_from_cos_theta(0.9, 0.0), direction_from_cos_theta(0.2, 1.0));
    let m = Broken;
    assert!(rel_diff(m.eval(a, b)[0], m.eval(b, a)[0]) > 1e-3);
    assert!(m.eval(direction_from_cos_theta(0.001, 0.0), a).min_channel() < 0.0);
}
