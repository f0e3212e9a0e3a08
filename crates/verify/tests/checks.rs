//! Every check shown failing on a model with the defect it looks for, and passing on the
//! correct models; the figures compared with closed forms.

mod broken_models;
mod user_models;

use std::f64::consts::PI;

use brdf::sampler::BrdfAt;
use brdf::{Brdf, Lambertian, ModifiedPhong, PhongNormalization, Rgb};
use broken_models::*;
use glam::DVec3;
use verify::checks::Figures;
use verify::{CheckConfig, CheckName, CheckReport, run_check};

fn config() -> CheckConfig {
    CheckConfig::default()
}

fn run(model: &dyn Brdf, name: CheckName) -> CheckReport {
    run_check(model, name, &config())
}

fn assert_fails(model: &dyn Brdf, name: CheckName) -> CheckReport {
    let r = run(model, name);
    assert!(!r.passed, "{} should fail {}: {}", model.name(), name.as_str(), r.summary);
    r
}

fn assert_passes(model: &dyn Brdf, name: CheckName) -> CheckReport {
    let r = run(model, name);
    assert!(r.passed, "{} should pass {}: {}", model.name(), name.as_str(), r.summary);
    r
}

fn correct_models() -> Vec<Box<dyn Brdf>> {
    vec![
        Box::new(Lambertian::new(Rgb::new(0.9, 0.5, 0.2)).unwrap()),
        Box::new(phong(1.0, PhongNormalization::Lobe)),
        Box::new(phong(10.0, PhongNormalization::Energy)),
        Box::new(phong(100.0, PhongNormalization::Lobe)),
        Box::new(
            ModifiedPhong::new(
                Rgb::splat(0.4),
                Rgb::new(0.5, 0.5, 0.3),
                30.0,
                PhongNormalization::Energy,
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn positivity_fails_on_a_negative_lobe_and_passes_on_correct_models() {
    let r = assert_fails(&NegativeLobe, CheckName::Positivity);
    let Figures::Positivity(f) = &r.figures else { panic!() };
    // The minimum is at the mirror direction: 1/π − 0.5, found by the local search.
    assert!((f.min_value - (1.0 / PI - 0.5)).abs() < 1e-9, "{}", r.summary);
    let (wi, wo) = (DVec3::from_array(f.worst.wi.vector), DVec3::from_array(f.worst.wo.vector));
    assert!((wi - brdf::geometry::reflect_about_normal(wo)).length() < 1e-4);
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::Positivity);
    }
}

#[test]
fn the_notes_cosine_folded_lambertian_is_not_reciprocal() {
    let r = assert_fails(&CosineFolded, CheckName::Reciprocity);
    let Figures::Reciprocity(f) = &r.figures else { panic!() };
    // f(a,b) − f(b,a) = (a.z − b.z)/π: the largest relative difference is 1 (one of them at the
    // horizon).
    assert!(f.max_relative_difference > 0.99, "{}", r.summary);
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::Reciprocity);
    }
    // The same albedo, done right (f = 1/π), is reciprocal.
    assert_passes(&Lambertian::new(Rgb::ONE).unwrap(), CheckName::Reciprocity);
}

#[test]
fn phong_with_n_plus_3_gains_energy_at_normal_incidence() {
    for n in [1.0, 10.0, 100.0] {
        let c = (n + 3.0) / (2.0 * PI);
        let r =
            assert_fails(&phong(n, PhongNormalization::Constant(c)), CheckName::EnergyConservation);
        let Figures::Energy(f) = &r.figures else { panic!() };
        // Closed form: ρ(0) = C·2π/(n+2) = (n+3)/(n+2), the maximum, at θo = 0.
        let expected = (n + 3.0) / (n + 2.0);
        assert!((f.max_albedo - expected).abs() < 1e-9, "n={n}: {}", r.summary);
        assert!(f.argmax_theta_o_deg < 1e-3, "n={n}: {}", r.summary);
    }
}

#[test]
fn phong_with_n_plus_1_and_n_plus_2_conserves_energy() {
    for n in [1.0, 10.0, 100.0, 1000.0] {
        let r = assert_passes(&phong(n, PhongNormalization::Lobe), CheckName::EnergyConservation);
        let Figures::Energy(f) = &r.figures else { panic!() };
        assert!((f.max_albedo - (n + 1.0) / (n + 2.0)).abs() < 1e-9, "n={n}: {}", r.summary);
        let r = assert_passes(&phong(n, PhongNormalization::Energy), CheckName::EnergyConservation);
        let Figures::Energy(f) = &r.figures else { panic!() };
        assert!((f.max_albedo - 1.0).abs() < 1e-9, "n={n}: {}", r.summary);
        assert!(f.argmax_theta_o_deg < 1e-3);
    }
}

#[test]
fn energy_conservation_fails_on_an_over_unit_albedo_per_channel() {
    let m = Lambertian::new(Rgb::new(0.5, 1.05, 0.5)).unwrap();
    let r = assert_fails(&m, CheckName::EnergyConservation);
    let Figures::Energy(f) = &r.figures else { panic!() };
    assert!((f.max_albedo - 1.05).abs() < 1e-10, "{}", r.summary);
    assert!((f.albedo_at_max[0] - 0.5).abs() < 1e-10);
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::EnergyConservation);
    }
}

/// An albedo of exactly 1 whose integral cannot reach the tolerance (a jump across the panels
/// and a small evaluation budget) is not passed: the check says it cannot show ρ ≤ 1, and that
/// the integral did not converge.
#[test]
fn energy_conservation_does_not_pass_what_it_cannot_resolve() {
    let m = SteppedLambertian;
    let mut cfg = config();
    cfg.integration.max_evaluations = 20_000;
    let r = run_check(&m, CheckName::EnergyConservation, &cfg);
    let Figures::Energy(f) = &r.figures else { panic!() };
    assert!(!r.passed && !f.converged, "{}", r.summary);
    assert!(
        r.summary.starts_with("cannot show ρ ≤ 1") && r.summary.contains("not converged"),
        "{}",
        r.summary
    );
    assert!((f.max_albedo - 1.0).abs() <= f.error_estimate, "{}", r.summary);
}

#[test]
fn nan_values_fail_every_pointwise_check_and_the_energy_check() {
    let m = NanCone { axis: brdf::geometry::spherical_direction(0.7, 0.2) };
    for name in [CheckName::Positivity, CheckName::Reciprocity, CheckName::EnergyConservation] {
        let r = assert_fails(&m, name);
        assert!(r.summary.contains("NaN"), "{}: {}", name.as_str(), r.summary);
    }
    let r = assert_fails(&m, CheckName::SampleWeight);
    assert!(r.summary.contains("non-finite"), "{}", r.summary);
}

/// A NaN confined to pairs that graze the horizon down to subnormal z (a textbook GGX's
/// normalize(wi + wo)) fails `positivity` and `pdf_support` at such a pair, and the property
/// `no_nan_at_grazing`; the built-in GGX, the same model elsewhere, passes all three.
#[test]
fn a_nan_where_directions_graze_fails_positivity_and_pdf_support() {
    use brdf::microfacet::{Alpha, Distribution, Masking};
    use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
    let ggx = || {
        Microfacet::new(
            Distribution::Ggx,
            Alpha::Isotropic(0.3),
            Masking::HeightCorrelated,
            Fresnel::One,
            MicrofacetSampling::Vndf,
        )
        .unwrap()
    };
    let textbook = TextbookGgx(ggx());
    for name in [CheckName::Positivity, CheckName::PdfSupport] {
        let r = assert_fails(&textbook, name);
        assert!(r.summary.contains("NaN"), "{}", r.summary);
        let non_finite = match &r.figures {
            Figures::Positivity(f) => f.non_finite.clone(),
            Figures::PdfSupport(f) => f.non_finite.clone(),
            _ => None,
        };
        let at = non_finite.expect("the NaN is reported with its pair").at;
        assert!(at.wi.vector[2] < 1e-12 && at.wo.vector[2] < 1e-12, "{at:?}");
        assert_passes(&ggx(), name);
    }
    let c = verify::properties::PropertyConfig::default();
    let err = verify::properties::no_nan_at_grazing(&textbook, &c).unwrap_err();
    assert!(err.contains("no_nan_at_grazing") && err.contains("NaN"), "{err}");
    assert!(verify::properties::no_nan_at_grazing(&ggx(), &c).is_ok());
}

/// A NaN weight only where wo grazes the horizon below cos θo ≈ 1e-162 fails `sample_weight`
/// at a grazing wo; the Lambertian it wraps passes.
#[test]
fn a_nan_weight_at_a_grazing_wo_fails_sample_weight() {
    let lambert = Lambertian::new(Rgb::splat(0.8)).unwrap();
    let r = assert_fails(&GrazingNanWeight(lambert), CheckName::SampleWeight);
    let Figures::SampleWeight(f) = &r.figures else { panic!("{r:?}") };
    let nf = f.non_finite.clone().expect("the NaN draw is reported");
    assert!(nf.at.wo.vector[2] < 1e-150, "{nf:?}");
    assert!(r.summary.contains("grazing"), "{}", r.summary);
    assert_passes(&lambert, CheckName::SampleWeight);
}

#[test]
fn pdf_normalization_fails_on_a_scaled_pdf_and_passes_on_correct_models() {
    let m = ScaledPdf { inner: phong(10.0, PhongNormalization::Lobe), scale: 1.02 };
    let r = assert_fails(&m, CheckName::PdfNormalization);
    let Figures::PdfNormalization(f) = &r.figures else { panic!() };
    assert!((f.max_pdf_integral - 1.02).abs() < 1e-6, "{}", r.summary);
    for m in correct_models() {
        let r = assert_passes(m.as_ref(), CheckName::PdfNormalization);
        let Figures::PdfNormalization(f) = &r.figures else { panic!() };
        // Phong at θo = 85°: a large share of the lobe falls below the horizon, and the count
        // of failed draws agrees with 1 − ∫ pdf.
        assert!(f.directions.iter().all(|d| d.pdf_integral <= 1.0 + 1e-9));
    }
    let r = assert_passes(&phong(1.0, PhongNormalization::Lobe), CheckName::PdfNormalization);
    let Figures::PdfNormalization(f) = &r.figures else { panic!() };
    let grazing = f.directions.last().unwrap();
    assert!(grazing.implied_failure > 0.3, "{grazing:?}");
}

/// Where draws fail, ∫ pdf is computed only as accurately as the failure count can use (an
/// error at most a quarter of its standard error), its error bound still bounds, and a
/// failure probability off by 1.5× the shift the report says it detects is rejected. The
/// reference: the share of a clamped-cosine lobe about the mirror direction that lies above
/// the horizon, (1 + cos θo)/2 (the sky view factor of a plane tilted by θo).
#[test]
fn pdf_normalization_detects_the_shift_it_states_on_the_integral_it_needs() {
    use verify::checks::pdf_integral::{SE_FRACTION, failure_standard_error};
    let model = phong(1.0, PhongNormalization::Lobe);
    let r = assert_passes(&model, CheckName::PdfNormalization);
    let Figures::PdfNormalization(f) = &r.figures else { panic!() };
    assert!(r.summary.contains("rejects with probability 0.99"), "{}", r.summary);
    let mut failing_directions = 0;
    for d in &f.directions {
        let exact = 0.5 * (1.0 + d.wo.vector[2]);
        assert!((d.pdf_integral - exact).abs() <= d.error_estimate, "{d:?}: {exact}");
        if d.implied_failure > 0.01 {
            failing_directions += 1;
            let se = failure_standard_error(d.implied_failure, f.draws);
            assert!(d.error_estimate <= SE_FRACTION * se * 1.01, "{d:?}, se {se:e}");
        }
        assert!(d.detectable_shift > 0.0 && d.detectable_shift <= f.detectable_shift);
    }
    assert!(failing_directions >= 2, "{:?}", f.directions);
    let grazing = f.directions.last().unwrap();
    let scale = 1.0 - 1.5 * grazing.detectable_shift / grazing.pdf_integral;
    assert!(scale < 1.0 && scale > 0.95, "{scale}");
    let broken = ScaledPdf { inner: phong(1.0, PhongNormalization::Lobe), scale };
    let r = assert_fails(&broken, CheckName::PdfNormalization);
    assert!(r.summary.contains("of the draws failed"), "{}", r.summary);
}

/// A maximum albedo far below the ceiling is integrated only to a thousandth of its distance
/// from it, and its error bound still bounds: Phong n = 100 with C = (n+1)/(2π) has its
/// largest albedo at θo = 0, (n+1)/(n+2) in closed form (the lobe about the normal), 0.0098
/// below 1.
#[test]
fn a_maximum_far_below_the_ceiling_is_as_accurate_as_its_bound_says() {
    let r = assert_passes(&phong(100.0, PhongNormalization::Lobe), CheckName::EnergyConservation);
    let Figures::Energy(f) = &r.figures else { panic!() };
    let exact = 101.0 / 102.0;
    assert!((f.max_albedo - exact).abs() <= f.error_estimate, "{}: {exact}", r.summary);
    assert!(f.error_estimate <= 1e-3 * (1.0 - exact), "{}", r.summary);
    assert!(f.argmax_theta_o_deg < 1.0, "{}", r.summary);
}

#[test]
fn sampling_fails_on_a_two_percent_pdf_and_a_mismatched_sampler() {
    let r = assert_fails(&PdfShapeOff, CheckName::Sampling);
    assert!(r.summary.contains("p ="), "{}", r.summary);
    let r = assert_fails(
        &ScaledPdf { inner: phong(10.0, PhongNormalization::Lobe), scale: 1.02 },
        CheckName::Sampling,
    );
    assert!(r.summary.contains("integrates to"), "{}", r.summary);
    assert_fails(
        &SamplerMismatch { inner: phong(20.0, PhongNormalization::Lobe) },
        CheckName::Sampling,
    );
    // The shape error is invisible to the other sampling checks: only χ² sees it.
    assert_passes(&PdfShapeOff, CheckName::SampleWeight);
    assert_passes(&PdfShapeOff, CheckName::PdfNormalization);
    assert_passes(
        &SamplerMismatch { inner: phong(20.0, PhongNormalization::Lobe) },
        CheckName::SampleWeight,
    );
}

#[test]
fn sampling_passes_on_correct_models() {
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::Sampling);
    }
}

#[test]
fn sample_weight_fails_on_a_weight_without_cosine_and_a_pdf_mismatch() {
    let r = assert_fails(
        &WeightWithoutCosine { inner: phong(10.0, PhongNormalization::Lobe) },
        CheckName::SampleWeight,
    );
    assert!(r.summary.contains("weight"), "{}", r.summary);
    let r = assert_fails(
        &ScaledPdf { inner: phong(10.0, PhongNormalization::Lobe), scale: 1.02 },
        CheckName::SampleWeight,
    );
    assert!(r.summary.contains("pdf"), "{}", r.summary);
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::SampleWeight);
    }
}

#[test]
fn pdf_support_fails_where_the_sampler_cannot_go() {
    let r = assert_fails(
        &LobeOnlySampling { lobe: phong(10.0, PhongNormalization::Lobe) },
        CheckName::PdfSupport,
    );
    let Figures::PdfSupport(f) = &r.figures else { panic!() };
    assert!(f.zero_pdf_pairs > 0 && f.worst_pdf == Some(0.0), "{}", r.summary);
    for m in correct_models() {
        assert_passes(m.as_ref(), CheckName::PdfSupport);
    }
}

/// A correct exponent-1000 lobe whose pdf underflows to 0 far out, where its f·cos θi is still
/// a subnormal number (~1e-322): below the zero floor, so pdf_support passes — and fails with
/// the floor set to 0, on exactly those pairs. The property test agrees (one predicate).
#[test]
fn pdf_support_ignores_underflow_below_the_zero_floor() {
    let m = user_models::LogFormPhong { exponent: 1000.0 };
    let r = assert_passes(&m, CheckName::PdfSupport);
    let Figures::PdfSupport(f) = &r.figures else { panic!() };
    assert!(f.zero_floor > 1e-300 && f.zero_floor < 1e-12, "{}", r.summary);
    let mut no_floor = config();
    no_floor.tolerances.zero_absolute = 0.0;
    no_floor.tolerances.zero_relative = 0.0;
    let r = run_check(&m, CheckName::PdfSupport, &no_floor);
    let Figures::PdfSupport(f) = &r.figures else { panic!() };
    assert!(!r.passed && f.zero_pdf_pairs > 0, "{}", r.summary);
    assert!(f.worst_f_cos.is_some_and(|v| v > 0.0 && v < 1e-300), "{}", r.summary);
    let property = verify::properties::PropertyConfig::default();
    verify::properties::assert_property(verify::properties::pdf_support(&m, &property));
    // A real hole in the support is still one.
    assert_fails(
        &LobeOnlySampling { lobe: phong(1000.0, PhongNormalization::Lobe) },
        CheckName::PdfSupport,
    );
}

/// One predicate per property: each check and the property test of the same property give the
/// same verdict, on models with the defect and without it, with the same tolerances (a dip of
/// f to −1e-14 passes both; to −1e-6, fails both).
#[test]
fn each_check_and_its_property_test_agree() {
    use verify::properties::{self, PropertyConfig};
    type Property = fn(&dyn Brdf, &PropertyConfig) -> Result<(), String>;
    let c = PropertyConfig::default();
    let cases: Vec<(Box<dyn Brdf>, CheckName, Property, bool)> = vec![
        (Box::new(Dip { depth: 1e-14 }), CheckName::Positivity, properties::positivity, true),
        (Box::new(Dip { depth: 1e-6 }), CheckName::Positivity, properties::positivity, false),
        (Box::new(NegativeLobe), CheckName::Positivity, properties::positivity, false),
        (Box::new(CosineFolded), CheckName::Reciprocity, properties::reciprocity, false),
        (Box::new(Dip { depth: 1e-6 }), CheckName::Reciprocity, properties::reciprocity, true),
        (
            Box::new(LobeOnlySampling { lobe: phong(10.0, PhongNormalization::Lobe) }),
            CheckName::PdfSupport,
            properties::pdf_support,
            false,
        ),
        (
            Box::new(WeightWithoutCosine { inner: phong(10.0, PhongNormalization::Lobe) }),
            CheckName::SampleWeight,
            properties::sample_consistency,
            false,
        ),
        (
            Box::new(ScaledPdf { inner: phong(10.0, PhongNormalization::Lobe), scale: 1.02 }),
            CheckName::SampleWeight,
            properties::sample_consistency,
            false,
        ),
        (
            Box::new(phong(10.0, PhongNormalization::Constant(13.0 / (2.0 * PI)))),
            CheckName::EnergyConservation,
            properties::energy,
            false,
        ),
    ];
    for (m, name, property, good) in &cases {
        let check = run(m.as_ref(), *name);
        let prop = property(m.as_ref(), &c);
        assert_eq!(check.passed, *good, "{} {}: {}", m.name(), name.as_str(), check.summary);
        assert_eq!(prop.is_ok(), *good, "{} property: {prop:?}", m.name());
    }
    for m in correct_models() {
        for (name, property) in [
            (CheckName::Positivity, properties::positivity as Property),
            (CheckName::Reciprocity, properties::reciprocity),
            (CheckName::PdfSupport, properties::pdf_support),
            (CheckName::SampleWeight, properties::sample_consistency),
        ] {
            assert!(
                run(m.as_ref(), name).passed && property(m.as_ref(), &c).is_ok(),
                "{}",
                m.name()
            );
        }
    }
}

/// The project's example table (data/models/phong10-table.ron, Phong n = 10 tabulated at
/// 16×16×32): every check passes — the integrals (albedo, ∫ pdf, the chi-square cells) on the
/// cells of the table's grid, which its kinks and its sampling density's jumps follow.
#[test]
fn the_example_table_passes_every_check() {
    let table = example_table();
    let c = verify::chi2::Chi2Config { samples: 1_000_000, tests: 2, ..Default::default() };
    for theta in [20f64, 70.0] {
        let wo = brdf::geometry::spherical_direction(theta.to_radians(), 0.3);
        let r = verify::chi2::chi2_test(&BrdfAt::new(table.as_ref(), wo), &c).unwrap();
        assert!(r.passed, "θo = {theta}: {r:?}");
        // ∫ pdf is known to ~1e-15 on the grid: the test is not made conditional.
        assert!(!r.conditional && (r.pdf_integral - 1.0).abs() < 1e-12, "{r:?}");
    }
    for name in CheckName::ALL {
        assert_passes(table.as_ref(), name);
    }
}

fn example_table() -> Box<dyn Brdf> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/models/phong10-table.ron");
    brdf::spec::load_model(path).unwrap()
}

/// A second method for the table's albedo: the adaptive engine in the local frame, which knows
/// nothing of the grid, agrees with the grid integration within its own error estimate, and a
/// constant table (a tabulated Lambertian) integrates to its albedo to rounding.
#[test]
fn the_table_albedo_on_its_grid_agrees_with_the_adaptive_engine() {
    use verify::integrate::{Domain, IntegrationConfig, integrate};
    let table = example_table();
    let cfg = IntegrationConfig::default();
    for theta in [35f64, 80.0] {
        let wo = brdf::geometry::spherical_direction(theta.to_radians(), 0.0);
        let grid = verify::albedo::albedo(table.as_ref(), theta.to_radians(), 0.0, &cfg).unwrap();
        let g = |wi: DVec3| table.eval_cos(wi, wo)[0];
        let local = IntegrationConfig { discover_peak: false, ..cfg };
        let adaptive = integrate(&g, Domain::UpperHemisphere, None, &local).unwrap();
        assert!(grid.converged && grid.error_estimate < 1e-12, "θo = {theta}: {grid:?}");
        let diff = (grid.channels[0] - adaptive.value).abs();
        assert!(
            diff <= adaptive.error_estimate.max(1e-9),
            "θo = {theta}: {grid:?} vs {adaptive:?}"
        );
    }
    // Phong n = 10, (n+2)/(2π), on 16 θ nodes: at θo = 0 the table is the linear interpolant
    // of C·cos¹⁰θi between the nodes, whose albedo 2π∫ f cos θ sin θ dθ = 1.0072392700341 was
    // computed independently (midpoint rule on 2·10⁵ panels, in Python): interpolation gains
    // 0.72 % of energy.
    let phong = brdf::Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    let layout = brdf::models::table::Layout::Isotropic { theta_i: 16, theta_o: 16, delta_phi: 32 };
    let table = brdf::Table::tabulate(&phong, layout).unwrap();
    let a = verify::albedo::albedo(&table, 0.0, 0.0, &cfg).unwrap();
    assert!((a.channels[0] - 1.007_239_270_034_1).abs() < 1e-9, "{a:?}");
    let albedo = Rgb::new(0.9, 0.5, 0.2);
    let layout = brdf::models::table::Layout::Isotropic { theta_i: 7, theta_o: 5, delta_phi: 9 };
    let lambert = brdf::Table::tabulate(&Lambertian::new(albedo).unwrap(), layout).unwrap();
    for theta in [0f64, 50.0, 89.0] {
        let a = verify::albedo::albedo(&lambert, theta.to_radians(), 1.0, &cfg).unwrap();
        for c in 0..3 {
            assert!((a.channels[c] - albedo[c]).abs() < 1e-14, "θo = {theta}: {a:?}");
        }
    }
}

/// The grid path fails what the adaptive path fails: a table whose pdf is tilted by ±2 % between
/// the two halves φi < π and φi > π fails the chi-square test at 10⁶ samples (∫ pdf stays 1
/// for wo in the plane φo = 0 of the tested directions, so the normalization check passes), and
/// untilted it passes.
#[test]
fn a_table_with_a_wrong_pdf_fails_on_its_grid() {
    let tilted = TiltedPdf { inner: example_table(), tilt: 0.02 };
    let r = assert_fails(&tilted, CheckName::Sampling);
    assert!(r.summary.contains("p ="), "{}", r.summary);
    assert_passes(&tilted, CheckName::PdfNormalization);
    let untilted = TiltedPdf { inner: example_table(), tilt: 0.0 };
    assert_passes(&untilted, CheckName::Sampling);
}

/// `verify_model` runs the checks concurrently and computes ∫ pdf once for
/// `pdf_normalization` and `sampling`: its reports are those of each check run alone, in the
/// order asked, on a model both checks fail (a pdf 2 % too large), a correct one, and an
/// anisotropic one.
#[test]
fn verify_model_reports_are_those_of_each_check_alone() {
    let config = CheckConfig { samples: 100_000, random_pairs: 2_000, ..config() };
    let models: Vec<Box<dyn Brdf>> = vec![
        Box::new(ScaledPdf { inner: phong(10.0, PhongNormalization::Lobe), scale: 1.02 }),
        Box::new(phong(30.0, PhongNormalization::Energy)),
        Box::new(AnisotropicLambertian(0.5)),
    ];
    let mut checks = CheckName::ALL.to_vec();
    checks.reverse();
    for m in &models {
        let together = verify::verify_model(m.as_ref(), &checks, &config);
        let alone: Vec<CheckReport> =
            checks.iter().map(|&c| run_check(m.as_ref(), c, &config)).collect();
        // Compared as text: a failed test's statistic is NaN, which `==` never equals.
        for (t, a) in together.checks.iter().zip(&alone) {
            assert!(format!("{t:?}") == format!("{a:?}"), "{} {}", m.name(), a.name.as_str());
        }
        assert_eq!(together.checks.len(), alone.len());
        assert_eq!(together.passed, alone.iter().all(|r| r.passed));
    }
    // The scaled pdf fails the checks that look at the pdf's scale, and only those.
    let scaled = verify::verify_model(models[0].as_ref(), &CheckName::ALL, &config);
    let failed: Vec<CheckName> =
        scaled.checks.iter().filter(|r| !r.passed).map(|r| r.name).collect();
    let expected = [CheckName::PdfNormalization, CheckName::Sampling, CheckName::SampleWeight];
    assert_eq!(failed, expected.to_vec());
}

/// The pole is one outgoing direction whatever its azimuth: an anisotropic model is tested at
/// 7 directions for the 4 polar angles, not 8 (two identical tests at θo = 0).
#[test]
fn the_pole_is_tested_once_for_an_anisotropic_model() {
    let m = AnisotropicLambertian(0.5);
    let wos = config().outgoing_directions(&m);
    assert_eq!(wos.len(), 2 * config().theta_o_deg.len() - 1, "{wos:?}");
    assert_eq!(wos.iter().filter(|w| **w == DVec3::Z).count(), 1);
    let iso = Lambertian::new(Rgb::ONE).unwrap();
    assert_eq!(config().outgoing_directions(&iso).len(), config().theta_o_deg.len());
}

// The property suite of `brdf_property_tests!` on a table: the course's Phong n = 10,
// multilinear between its nodes.
verify::brdf_property_tests!(
    table_property_suite,
    brdf::spec::load_model_file(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tables/phong10.ron"
    )))
    .unwrap()
);
