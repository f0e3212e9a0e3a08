//! The checks of microfacet theory — `ndf_normalization`, `masking`, `vndf_sampling`,
//! `white_furnace` — failing on a model with the broken component each looks for and passing
//! on the correct models; the white furnace against a closed form and a second integration
//! method; the seven general checks on the built-in microfacet models and a plastic `Sum`, and
//! the property suite of `brdf_property_tests!` on them.

mod broken_models;

use std::f64::consts::{LN_2, PI, TAU};

use brdf::geometry::spherical_direction;
use brdf::microfacet::{Alpha, Distribution, Masking, MicrofacetDistribution};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
use brdf::{Brdf, Lambertian, Rgb};
use broken_models::{BrokenMicrofacet, Defect, ggx};
use glam::DVec3;
use verify::albedo::{Effort, albedo_estimate};
use verify::checks::Figures;
use verify::furnace::{
    MAX_NODE_REL_TOL, furnace_albedo, furnace_albedo_over_normals, furnace_curve,
    furnace_curve_below,
};
use verify::integrate::IntegrationConfig;
use verify::{CheckConfig, CheckName, CheckReport, checks_for, run_check};

fn run(model: &dyn Brdf, name: CheckName) -> CheckReport {
    run_check(model, name, &CheckConfig::default())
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

fn microfacet(
    d: Distribution,
    alpha: Alpha,
    masking: Masking,
    sampling: MicrofacetSampling,
) -> Microfacet {
    Microfacet::new(d, alpha, masking, Fresnel::One, sampling).unwrap()
}

/// The correct models the checks must pass: both families, both maskings, every visible-normal
/// sampler, isotropic and anisotropic, α from 1 down to 0.01.
fn correct_models() -> Vec<Microfacet> {
    use Distribution::{Beckmann, Ggx};
    use MicrofacetSampling::{Ndf, Vndf, VndfSphericalCap};
    let hc = Masking::HeightCorrelated;
    vec![
        microfacet(Ggx, Alpha::Isotropic(0.5), hc, Vndf),
        microfacet(Ggx, Alpha::Isotropic(0.01), hc, Vndf),
        microfacet(Ggx, Alpha::Anisotropic(0.3, 0.6), Masking::Separable, VndfSphericalCap),
        microfacet(Ggx, Alpha::Isotropic(1.0), hc, Ndf),
        microfacet(Beckmann, Alpha::Isotropic(0.3), hc, Vndf),
        microfacet(Beckmann, Alpha::Anisotropic(0.05, 0.2), Masking::Separable, Vndf),
    ]
}

#[test]
fn ndf_normalization_fails_without_the_one_over_pi_and_passes_on_correct_models() {
    let broken = BrokenMicrofacet::new(Alpha::Isotropic(0.5), Defect::NdfWithoutPi);
    let r = assert_fails(&broken, CheckName::NdfNormalization);
    let Figures::NdfNormalization(f) = &r.figures else { panic!() };
    // The defect multiplies the integral by π at every width.
    assert!(f.cases.iter().all(|c| (c.integral - PI).abs() < 1e-9), "{}", r.summary);
    for m in correct_models() {
        let r = assert_passes(&m, CheckName::NdfNormalization);
        let Figures::NdfNormalization(f) = &r.figures else { panic!() };
        assert!(f.cases.len() >= 9, "{}", r.summary);
        assert!(f.cases.iter().any(|c| c.alpha_x == 0.01 && c.alpha_y == 0.1));
        assert!(f.max_deviation < 1e-10, "{}", r.summary);
    }
}

#[test]
fn masking_fails_with_a_lambda_of_the_wrong_distribution_and_passes_on_correct_models() {
    for alpha in [Alpha::Isotropic(0.5), Alpha::Anisotropic(0.1, 0.4)] {
        let broken = BrokenMicrofacet::new(alpha, Defect::BeckmannLambda);
        let r = assert_fails(&broken, CheckName::Masking);
        assert!(r.summary.contains("G1 does not match D"), "{}", r.summary);
        // The broken model's other checks that do not look at Λ still pass.
        assert_passes(&broken, CheckName::NdfNormalization);
    }
    for m in correct_models() {
        let r = assert_passes(&m, CheckName::Masking);
        let Figures::Masking(f) = &r.figures else { panic!() };
        assert!(f.cases.iter().any(|c| (c.wo.theta_deg - 89.9).abs() < 1e-9));
        assert!(f.max_deviation < 1e-10, "{}", r.summary);
    }
}

#[test]
fn vndf_sampling_fails_on_a_sampler_that_ignores_wo_and_passes_on_correct_ones() {
    for alpha in [Alpha::Isotropic(0.5), Alpha::Isotropic(0.02)] {
        let broken = BrokenMicrofacet::new(alpha, Defect::VndfIgnoresWo);
        let r = assert_fails(&broken, CheckName::VndfSampling);
        // Normals facing +z but not wo: some land where D_wo is zero, the rest are off shape.
        assert!(
            r.summary.contains("do not follow D_wo")
                || r.summary.contains("pdf integrates to zero"),
            "{}",
            r.summary
        );
        // At θo = 0 the defect is invisible: that direction's test passes.
        let Figures::VndfSampling(f) = &r.figures else { panic!() };
        assert!(f.tests[0].test.passed && !f.tests[2].test.passed, "{}", r.summary);
    }
    // A Λ of the wrong distribution makes D_wo a wrong density too.
    let broken = BrokenMicrofacet::new(Alpha::Isotropic(0.5), Defect::BeckmannLambda);
    assert_fails(&broken, CheckName::VndfSampling);
    for m in correct_models() {
        assert_passes(&m, CheckName::VndfSampling);
    }
}

#[test]
fn white_furnace_fails_without_masking_and_passes_on_correct_models() {
    let broken = BrokenMicrofacet::new(Alpha::Isotropic(0.5), Defect::NoMasking);
    let r = assert_fails(&broken, CheckName::WhiteFurnace);
    assert!(r.summary.starts_with("gains energy"), "{}", r.summary);
    for m in correct_models() {
        let r = assert_passes(&m, CheckName::WhiteFurnace);
        let Figures::WhiteFurnace(f) = &r.figures else { panic!() };
        assert!(f.max_albedo <= 1.0 && f.min_average > 0.0, "{}", r.summary);
    }
    // A Lambertian has no microfacets: the microfacet checks say so and fail.
    let lambert = Lambertian::new(Rgb::ONE).unwrap();
    for name in CheckName::MICROFACET {
        let r = assert_fails(&lambert, name);
        assert!(r.summary.contains("shows no microfacet distribution"), "{}", r.summary);
    }
    assert_eq!(checks_for(&lambert), CheckName::ALL.to_vec());
    assert_eq!(checks_for(&ggx(Alpha::Isotropic(0.5))).len(), 11);
}

/// E at normal incidence for GGX with α = 1 in closed form: D = 1/π on the hemisphere, h = the
/// half vector of z and wi, Λ(z) = 0 and Λ(wi) = (1/cos θi − 1)/2, so with either masking
/// G2 = G1(wi) = 2 cos θi / (1 + cos θi) and
/// E = ∫ D G2 / 4 dωi = (1/2) ∫₀¹ 2μ/(1 + μ) dμ = 1 − ln 2.
#[test]
fn white_furnace_at_normal_incidence_is_one_minus_ln_2_for_ggx_at_alpha_1() {
    for masking in [Masking::HeightCorrelated, Masking::Separable] {
        let m =
            microfacet(Distribution::Ggx, Alpha::Isotropic(1.0), masking, MicrofacetSampling::Vndf);
        let e = furnace_albedo(&m, DVec3::Z, &Default::default()).unwrap();
        assert!((e.value - (1.0 - LN_2)).abs() < 1e-10, "{masking:?}: {e:?}");
        let e = furnace_albedo_over_normals(&m, DVec3::Z, &Default::default()).unwrap();
        assert!((e.value - (1.0 - LN_2)).abs() < 1e-10, "{masking:?}: {e:?}");
    }
}

/// E(θo) by three methods: the check's integral over the normals in stretched coordinates, the
/// integral over the incident directions around the mirror direction (both by the engine), and
/// E = ∫ D(h) G2 (wo·h) / cos θo dωh over {h : wo·h > 0, wi_z > 0} by the midpoint rule in
/// (θh, φh) graded towards the pole, written here without the engine.
#[test]
fn white_furnace_agrees_with_an_integral_over_half_vectors() {
    let cases = [
        microfacet(
            Distribution::Ggx,
            Alpha::Isotropic(0.5),
            Masking::HeightCorrelated,
            MicrofacetSampling::Vndf,
        ),
        microfacet(
            Distribution::Beckmann,
            Alpha::Anisotropic(0.3, 0.7),
            Masking::Separable,
            MicrofacetSampling::Vndf,
        ),
    ];
    for m in &cases {
        for (t, p) in [(0.0, 0.0), (0.8, 0.4), (1.4, 2.0)] {
            let wo = spherical_direction(t, p);
            let engine = furnace_albedo(m, wo, &Default::default()).unwrap();
            let over_wi = furnace_albedo_over_normals(m, wo, &Default::default()).unwrap();
            // The normals' integral converges slowly (its edge wi_z = 0 follows no panel): the
            // two agree within its error estimate.
            let bound = over_wi.error_estimate.max(1e-9);
            assert!(
                (engine.value - over_wi.value).abs() <= bound,
                "θo = {t}: {engine:?} {over_wi:?}"
            );
            let (n, k) = (700, 1400);
            let mut sum = 0.0;
            for i in 0..n {
                let s = (i as f64 + 0.5) / n as f64;
                let theta = 0.5 * PI * s * s;
                let jac = PI * s / n as f64 * theta.sin() * TAU / k as f64;
                for j in 0..k {
                    let h = spherical_direction(theta, TAU * (j as f64 + 0.5) / k as f64);
                    let c = wo.dot(h);
                    let wi = 2.0 * c * h - wo;
                    if c > 0.0 && wi.z > 0.0 {
                        sum += m.d(h) * m.g2(wi, wo, h) * c / wo.z * jac;
                    }
                }
            }
            assert!((sum - engine.value).abs() < 2e-5, "θo = {t}: {sum} vs {engine:?}");
        }
    }
}

/// The check's curve (`furnace_curve_below`: the grazing nodes' E to as little as
/// `MAX_NODE_REL_TOL`) keeps error estimates that bound, over α from 0.01 to 1, isotropic
/// and anisotropic (at the azimuth across the narrow width): at every eighth node from θo = 88.7°
/// (θo ≥ 88.7°, up to 89.994°) against the engine at 1e-10, and at three nodes per model
/// against a second method (the cells' tensor Gauss–Legendre rules of the energy check on the
/// model's f·cos θi, F = 1), each within the two error estimates summed; E_avg against the
/// curve at the full tolerance (GGX α = 0.3: the others' full curves cost seconds); the
/// closed form 1 − ln 2 at α = 1, θo = 0.
#[test]
fn white_furnace_error_estimates_bound_with_loosened_grazing_nodes() {
    const SECOND: Effort = Effort {
        rel_tol: 1e-10,
        orders: (8, 5),
        grid_orders: (8, 5),
        depth: 16,
        max_evaluations: 1_000_000,
        undecided_evaluations: 1_000_000,
        thorough_peak: true,
        coarse_tol: 1e-10,
    };
    let config = IntegrationConfig::default().with_rel_tol(1e-8);
    let fine = IntegrationConfig::default().with_rel_tol(1e-10);
    let hc = Masking::HeightCorrelated;
    let vndf = MicrofacetSampling::Vndf;
    let cases = [
        (microfacet(Distribution::Ggx, Alpha::Isotropic(0.01), hc, vndf), 0.0),
        (microfacet(Distribution::Ggx, Alpha::Isotropic(0.3), hc, vndf), 0.0),
        (microfacet(Distribution::Ggx, Alpha::Isotropic(1.0), hc, vndf), 0.0),
        (
            microfacet(
                Distribution::Beckmann,
                Alpha::Anisotropic(0.05, 0.2),
                Masking::Separable,
                vndf,
            ),
            0.5 * PI,
        ),
        (microfacet(Distribution::Ggx, Alpha::Anisotropic(1.0, 0.2), hc, vndf), 0.0),
    ];
    let mut loosened = 0;
    let agree =
        |m: &Microfacet, p: &verify::furnace::FurnacePoint, r: &verify::integrate::Integral| {
            assert!(
                (p.albedo - r.value).abs() <= p.error_estimate + r.error_estimate,
                "{} θo = {}°: {p:?} vs {r:?}",
                m.name(),
                p.theta_o_deg
            );
        };
    for (m, phi) in &cases {
        let c = furnace_curve_below(m, *phi, &config, 1.0 + 1e-6).unwrap();
        assert_eq!(c.points.len(), 49);
        if m.alpha() == (1.0, 1.0) {
            let normal = c.points.first().unwrap();
            assert!(normal.theta_o_deg == 0.0);
            let closed = 1.0 - LN_2;
            assert!((normal.albedo - closed).abs() <= normal.error_estimate, "{normal:?}");
        }
        if m.alpha().0 == 0.3 {
            let full = furnace_curve(m, *phi, &config).unwrap();
            assert!(
                (c.average - full.average).abs() <= c.average_error,
                "{}: {} ± {:.1e} vs {}",
                m.name(),
                c.average,
                c.average_error,
                full.average
            );
        }
        for (k, p) in c.points.iter().enumerate() {
            let wo = spherical_direction(p.theta_o_deg.to_radians(), p.phi_o_deg.to_radians());
            if p.theta_o_deg >= 88.7 && k % 8 == 0 {
                loosened += 1;
                agree(m, p, &furnace_albedo(m, wo, &fine).unwrap());
                assert!(p.error_estimate <= 10.0 * MAX_NODE_REL_TOL, "{p:?}");
            }
            if k % 16 == 1 {
                let (t, f) = (p.theta_o_deg.to_radians(), p.phi_o_deg.to_radians());
                let a = albedo_estimate(m, t, f, &SECOND, f64::INFINITY).unwrap();
                let r = verify::integrate::Integral {
                    value: a.channels[0],
                    error_estimate: a.error_estimate,
                    cross_check: None,
                    evaluations: a.evaluations,
                    converged: a.converged,
                    exhausted: !a.converged,
                };
                agree(m, p, &r);
            }
        }
    }
    assert!(loosened >= 5 * 3, "{loosened}");
}

#[test]
fn white_furnace_curve_loses_more_energy_as_alpha_grows() {
    let mut last = 1.0;
    for a in [0.05, 0.2, 0.5, 1.0] {
        let m = ggx(Alpha::Isotropic(a));
        let c = furnace_curve(&m, 0.0, &Default::default()).unwrap();
        let (avg, err, n) = (c.average, c.average_error, c.points.len());
        assert!(avg < last && c.max_albedo <= 1.0, "α = {a}: {avg} ± {err}, max {}", c.max_albedo);
        // The error estimate is the 8- against the 4-point rule, pessimistic for the 8-point
        // value; E_avg is wanted to a fraction of a per cent (the energy lost).
        assert!(n == 49 && err < 1e-5, "α = {a}: {n} points, {avg} ± {err}");
        last = c.average;
    }
}

/// The seven checks every model gets, on the built-in microfacet models and a plastic.
#[test]
fn the_general_checks_pass_on_microfacet_models_and_a_plastic() {
    // The correct models, but the anisotropic Beckmann one at (0.2, 0.4) instead of
    // (0.05, 0.2): the energy scan over 4289 directions of that narrow anisotropic lobe takes
    // ~40 s (`brdfkit verify` passes it); the microfacet checks above keep the narrow one.
    let mut models: Vec<Box<dyn Brdf>> = correct_models()
        .into_iter()
        .filter(|m| !m.name().contains("Beckmann(αx = 0.05"))
        .map(|m| Box::new(m) as Box<dyn Brdf>)
        .collect();
    models.push(Box::new(microfacet(
        Distribution::Beckmann,
        Alpha::Anisotropic(0.2, 0.4),
        Masking::Separable,
        MicrofacetSampling::Vndf,
    )));
    let conductor = Microfacet::new(
        Distribution::Ggx,
        Alpha::Isotropic(0.3),
        Masking::HeightCorrelated,
        Fresnel::Conductor { eta: Rgb::new(0.2, 0.9, 1.1), k: Rgb::new(3.9, 2.4, 2.2) },
        MicrofacetSampling::Vndf,
    )
    .unwrap();
    models.push(Box::new(conductor));
    models.push(
        brdf::spec::load_model(
            "Sum([Lambertian(albedo: 0.5), Microfacet(distribution: GGX, alpha: 0.2, \
             fresnel: Dielectric(eta: 1.5))])",
        )
        .unwrap(),
    );
    assert_eq!(models.len(), 8);
    for m in &models {
        for name in CheckName::ALL {
            assert_passes(m.as_ref(), name);
        }
    }
}

/// ∫ pdf = 1 − P(sample fails), deterministically: the measure of the u that fail, by a scan
/// of u that resolves the failing region (it lies at the top of u.x, the rim of the
/// visible-normal disk, or the tail of the slope CDF), against the engine's ∫ pdf.
#[test]
fn failed_draws_have_the_measure_the_pdf_leaves_out() {
    use verify::integrate::{Domain, IntegrationConfig, integrate};
    let cases = [
        (ggx(Alpha::Isotropic(0.01)), spherical_direction(std::f64::consts::FRAC_PI_3, 0.0)),
        (
            microfacet(
                Distribution::Beckmann,
                Alpha::Anisotropic(0.05, 0.2),
                Masking::Separable,
                MicrofacetSampling::Vndf,
            ),
            spherical_direction(std::f64::consts::FRAC_PI_3, 1.1),
        ),
    ];
    for (m, wo) in &cases {
        let g = |w: DVec3| m.pdf(w, *wo);
        let integral =
            integrate(&g, Domain::UpperHemisphere, m.lobe(*wo), &IntegrationConfig::default())
                .unwrap();
        // Rows in u.y; in each row the failing u.x, scanned finely over [1 − 10⁻², 1) and
        // checked absent below.
        let (rows, fine) = (1000, 20_000);
        let mut measure = 0.0;
        for j in 0..rows {
            let uy = (j as f64 + 0.5) / rows as f64;
            let fails = |ux: f64| m.sample(*wo, glam::DVec2::new(ux, uy)).is_none();
            let n =
                (0..fine).filter(|&i| fails(1.0 - 1e-2 * (i as f64 + 0.5) / fine as f64)).count();
            measure += n as f64 * 1e-2 / fine as f64 / rows as f64;
            assert!((0..200).all(|i| !fails(0.99 * (i as f64 + 0.5) / 200.0)), "{}", m.name());
        }
        let implied = 1.0 - integral.value;
        assert!(implied > 1e-4, "{}: {implied}", m.name());
        assert!((measure - implied).abs() < 1e-3 * implied, "{}: {measure} vs {implied}", m.name());
    }
}

// The property suite of `brdf_property_tests!` on the built-in microfacet models: GGX with a
// conductor, anisotropic Beckmann, GGX's spherical caps, and the plastic `Sum`.
verify::brdf_property_tests!(
    ggx_conductor_property_suite,
    Microfacet::new(
        Distribution::Ggx,
        Alpha::Isotropic(0.3),
        Masking::HeightCorrelated,
        Fresnel::Conductor { eta: Rgb::new(0.2, 0.9, 1.1), k: Rgb::new(3.9, 2.4, 2.2) },
        MicrofacetSampling::Vndf,
    )
    .unwrap()
);
verify::brdf_property_tests!(
    beckmann_anisotropic_property_suite,
    Microfacet::new(
        Distribution::Beckmann,
        Alpha::Anisotropic(0.1, 0.4),
        Masking::HeightCorrelated,
        Fresnel::One,
        MicrofacetSampling::Vndf,
    )
    .unwrap()
);
verify::brdf_property_tests!(
    ggx_caps_separable_property_suite,
    Microfacet::new(
        Distribution::Ggx,
        Alpha::Anisotropic(0.2, 0.5),
        Masking::Separable,
        Fresnel::Dielectric { eta: 1.5 },
        MicrofacetSampling::VndfSphericalCap,
    )
    .unwrap()
);
verify::brdf_property_tests!(
    plastic_sum_property_suite,
    brdf::models::Sum::new(vec![
        Box::new(Lambertian::new(Rgb::splat(0.5)).unwrap()),
        Box::new(
            Microfacet::new(
                Distribution::Ggx,
                Alpha::Isotropic(0.2),
                Masking::HeightCorrelated,
                Fresnel::Dielectric { eta: 1.5 },
                MicrofacetSampling::Vndf,
            )
            .unwrap()
        ),
    ])
    .unwrap()
);
