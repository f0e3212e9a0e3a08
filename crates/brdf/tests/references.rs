//! The models against closed forms and the independent reference values of
//! ../shared/references/values.json (scipy nquad at 1e-12 and a composite Gauss–Legendre rule,
//! computed outside the project).

mod common;

use std::f64::consts::PI;

use brdf::warp::phong_lobe_pdf;
use brdf::{Brdf, Lambertian, ModifiedPhong, Phong, PhongNormalization, Rgb};
use common::{gauss_legendre, integrate_panels, phong_albedo, reference_values};

/// ∫_{S²} max(R·ω, 0)ⁿ dω = 2π ∫₀¹ cⁿ dc, from the lobe density of the warp.
#[test]
fn phong_lobe_integrals_match_values_json() {
    let Some(values) = reference_values() else { return };
    let rule = gauss_legendre(32);
    for entry in values["phong_lobe_integral"].as_array().unwrap() {
        let n = entry["n"].as_f64().unwrap();
        let expected = entry["integral_of_max(R.w,0)^n_over_sphere"].as_f64().unwrap();
        // Panels graded towards c = 1 where cⁿ concentrates.
        let mut breaks = vec![0.0, 1.0];
        let mut h = 1.0;
        while h > 1e-8 {
            h /= 2.0;
            breaks.push(1.0 - h);
        }
        breaks.sort_by(f64::total_cmp);
        let lobe_integral = integrate_panels(&breaks, &rule, |c| {
            2.0 * PI * phong_lobe_pdf(n, c) / ((n + 1.0) / (2.0 * PI))
        });
        let rel = (lobe_integral - expected).abs() / expected;
        assert!(rel < 1e-12, "n = {n}: {lobe_integral} vs {expected} (rel {rel:e})");
        assert!((expected - 2.0 * PI / (n + 1.0)).abs() / expected < 1e-12);
    }
}

/// The albedo table of values.json for both normalizations, integrating `Phong::eval`.
#[test]
fn phong_albedos_match_values_json() {
    let Some(values) = reference_values() else { return };
    let entries = values["phong_albedo"].as_array().unwrap();
    assert!(entries.len() >= 15);
    for entry in entries {
        let n = entry["n"].as_f64().unwrap();
        let theta_o = entry["theta_o_deg"].as_f64().unwrap().to_radians();
        for (key, norm) in [
            ("albedo_K=(n+1)/(2pi)", PhongNormalization::Lobe),
            ("albedo_K=(n+2)/(2pi)", PhongNormalization::Energy),
        ] {
            let expected = entry[key].as_f64().unwrap();
            let model = Phong::new(n, Rgb::ONE, norm).unwrap();
            let got = phong_albedo(&model, theta_o, n);
            let rel = (got - expected).abs() / expected;
            assert!(rel < 1e-10, "n = {n}, θo = {theta_o}, {key}: {got} vs {expected} ({rel:e})");
        }
    }
}

/// At normal incidence the albedos are closed forms: (n+1)/(n+2) for the lobe constant and 1 for
/// the energy constant (Lafortune & Willems 1994); a sharp lobe far beyond values.json included.
#[test]
fn phong_albedo_at_normal_incidence_is_the_closed_form() {
    for n in [0.0, 1.0, 3.5, 10.0, 100.0, 1000.0, 1e4] {
        let lobe = Phong::new(n, Rgb::ONE, PhongNormalization::Lobe).unwrap();
        let energy = Phong::new(n, Rgb::ONE, PhongNormalization::Energy).unwrap();
        let a = phong_albedo(&lobe, 0.0, n);
        let e = phong_albedo(&energy, 0.0, n);
        assert!((a - (n + 1.0) / (n + 2.0)).abs() < 1e-11, "n = {n}: {a}");
        assert!((e - 1.0).abs() < 1e-11, "n = {n}: {e}");
    }
}

/// A Lambertian's albedo is its albedo at every θo; the modified Phong's is kd plus ks times the
/// Phong albedo.
#[test]
fn lambertian_and_modified_phong_albedos() {
    let kd = Rgb::new(0.2, 0.5, 0.8);
    let lambert = Lambertian::new(kd).unwrap();
    for theta_o in [0.0, 0.5, 1.2, 1.55] {
        let wo = brdf::geometry::spherical_direction(theta_o, 0.7);
        let got = common::albedo_in_lobe_frame(&lambert, wo, glam::DVec3::Z, 1.0);
        for c in 0..3 {
            assert!((got[c] - kd.0[c]).abs() < 1e-13, "θo = {theta_o}: {got:?}");
        }
    }
    let m = ModifiedPhong::new(Rgb::splat(0.3), Rgb::splat(0.6), 20.0, PhongNormalization::Energy)
        .unwrap();
    let p = Phong::new(20.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    for theta_o in [0.0, 0.8, 1.4] {
        let expected = 0.3 + 0.6 * phong_albedo(&p, theta_o, 20.0);
        let got = phong_albedo(&m, theta_o, 20.0);
        assert!((got - expected).abs() < 1e-11, "θo = {theta_o}: {got} vs {expected}");
    }
}

/// The test quadrature itself is checked against closed forms it was not built for, so that a
/// passing model test cannot come from a broken integrator.
#[test]
fn the_test_quadrature_is_exact_on_known_integrals() {
    let rule = gauss_legendre(24);
    let got = integrate_panels(&[0.0, 1.0, 2.0], &rule, |x| x.powi(40));
    assert!((got - 2f64.powi(41) / 41.0).abs() / (2f64.powi(41) / 41.0) < 1e-14);
    let got = integrate_panels(&[0.0, PI], &rule, f64::sin);
    assert!((got - 2.0).abs() < 1e-15);
    // A cosine-folded "BRDF" f = 1 would have albedo π: the integrator measures it.
    struct Constant;
    impl Brdf for Constant {
        fn name(&self) -> String {
            "constant 1".into()
        }
        fn eval(&self, wi: glam::DVec3, wo: glam::DVec3) -> Rgb {
            if wi.z > 0.0 && wo.z > 0.0 { Rgb::ONE } else { Rgb::ZERO }
        }
        fn sample(&self, _: glam::DVec3, _: glam::DVec2) -> Option<brdf::BrdfSample> {
            None
        }
        fn pdf(&self, _: glam::DVec3, _: glam::DVec3) -> f64 {
            0.0
        }
    }
    let wo = brdf::geometry::spherical_direction(1.0, 0.0);
    let a =
        common::albedo_in_lobe_frame(&Constant, wo, brdf::geometry::reflect_about_normal(wo), 0.3);
    assert!((a[0] - PI).abs() < 1e-12, "{a:?}");
}
