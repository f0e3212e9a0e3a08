//! Every albedo's error estimate bounds its true error — converged or not, by the engine or by
//! the max-albedo search's cell rules — on every test model, the true value coming from the
//! other method (or a closed form).

mod broken_models;
mod user_models;

use brdf::microfacet::{Alpha, Distribution, Masking};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
use brdf::{Brdf, Lambertian, ModifiedPhong, Phong, PhongNormalization, Rgb};
use verify::albedo::{Albedo, Effort, albedo, albedo_estimate};
use verify::integrate::{CrossCheck, IntegrationConfig};

/// A model and its albedo where a closed form gives it.
type Case = (Box<dyn Brdf>, Option<[f64; 3]>);

/// The models, with their albedo where a closed form gives it.
fn models() -> Vec<Case> {
    let table = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/models/phong10-table.ron");
    vec![
        (Box::new(Lambertian::new(Rgb::new(0.9, 0.5, 0.2)).unwrap()), Some([0.9, 0.5, 0.2])),
        (Box::new(Phong::new(100.0, Rgb::ONE, PhongNormalization::Energy).unwrap()), None),
        (
            Box::new(
                ModifiedPhong::new(
                    Rgb::splat(0.4),
                    Rgb::new(0.5, 0.5, 0.3),
                    30.0,
                    PhongNormalization::Energy,
                )
                .unwrap(),
            ),
            None,
        ),
        (Box::new(user_models::UserPhong { exponent: 1000.0 }), None),
        (Box::new(user_models::UserGgx::isotropic(0.05)), None),
        (Box::new(user_models::UserGgx { alpha_x: 0.1, alpha_y: 0.4, isotropic: false }), None),
        // The same with its lobe declared: the cells of a declared anisotropic lobe have four
        // sectors per panel (`verify::albedo::ANISOTROPIC_SECTORS`).
        (
            Box::new(
                Microfacet::new(
                    Distribution::Ggx,
                    Alpha::Anisotropic(0.1, 0.4),
                    Masking::HeightCorrelated,
                    Fresnel::One,
                    MicrofacetSampling::Vndf,
                )
                .unwrap(),
            ),
            None,
        ),
        // An elongated lobe (4:1), whose cells have their azimuth warped along its ellipse
        // (`brdf::Elongation`), and an anisotropic lobe that declares none (3:1).
        (
            brdf::spec::load_model("Microfacet(distribution: Beckmann, alpha: (0.05, 0.2))")
                .unwrap(),
            None,
        ),
        // f cos θi does not vanish at the horizon: where wo grazes, a layer about the point of
        // the horizon nearest the lobe axis far narrower than the lobe (see
        // `verify::integrate::cells`).
        (brdf::spec::load_model("Ward(alpha: (0.1, 0.3), variant: Duer)").unwrap(), None),
        // A lobe of exponents up to 1000 with a kink at θi = θo (its max(cos θi, cos θo)), which
        // no panel of the engine follows: its integrals do not converge.
        (
            brdf::spec::load_model("AshikhminShirley(nu: 100, nv: 1000, rs: 0.05, rd: 0.5)")
                .unwrap(),
            None,
        ),
        (brdf::spec::load_model(table).unwrap(), None),
        // A jump across every panel: the albedo is exactly 1 for every wo.
        (Box::new(broken_models::SteppedLambertian), Some([1.0; 3])),
        (Box::new(broken_models::NegativeLobe), None),
    ]
}

/// The cell rules at a fine target: the reference where no closed form exists.
const FINE: Effort = Effort {
    rel_tol: 1e-13,
    orders: (8, 5),
    grid_orders: (8, 5),
    depth: 16,
    max_evaluations: 20_000_000,
    undecided_evaluations: 20_000_000,
    thorough_peak: true,
    coarse_tol: 1e-13,
};

fn largest_error(a: &Albedo, truth: &[f64; 3]) -> f64 {
    (0..3).map(|c| (a.channels[c] - truth[c]).abs()).fold(0.0, f64::max)
}

#[test]
fn error_estimates_bound_the_true_errors() {
    let mut checked = (0, 0);
    for (m, exact) in models() {
        // Two azimuths: on Ward Dür at θo = 89.9° the horizon layer is narrowest across
        // φo = 1.3 (αx = 0.1 across the plane of incidence), where the cells missed it.
        for (theta, p) in [0f64, 60.0, 89.9].into_iter().flat_map(|t| [(t, 0.4), (t, 1.3)]) {
            let t = theta.to_radians();
            // The true value and how well it is known: the closed form, or the fine cell rules
            // confirmed by the engine (two methods agreeing within their error estimates).
            let (truth, slack) = match exact {
                Some(v) => (v, 0.0),
                None => {
                    let fine = albedo_estimate(m.as_ref(), t, p, &FINE, f64::INFINITY).unwrap();
                    let engine = albedo(m.as_ref(), t, p, &IntegrationConfig::default()).unwrap();
                    let d = largest_error(&engine, &fine.channels);
                    assert!(
                        d <= fine.error_estimate + engine.error_estimate,
                        "{} θo = {theta}, φo = {p}: the two references disagree: {fine:?} vs {engine:?}",
                        m.name()
                    );
                    (fine.channels, fine.error_estimate)
                }
            };
            // The engine with budgets small enough to stop it, with and without its
            // cross-check (always, never, where it can change the answer), and at its default.
            let default = IntegrationConfig::default().with_rel_tol(1e-10);
            let mut configs = vec![default];
            for budget in [3_000, 20_000] {
                for cross_check in [CrossCheck::Always, CrossCheck::Never, CrossCheck::Auto] {
                    configs.push(IntegrationConfig {
                        max_evaluations: budget,
                        cross_check,
                        ..default
                    });
                }
            }
            for cfg in configs {
                let a = albedo(m.as_ref(), t, p, &cfg).unwrap();
                let e = largest_error(&a, &truth);
                assert!(
                    e <= a.error_estimate + slack,
                    "{} θo = {theta}, φo = {p}, engine {cfg:?}: error {e:e} > estimate {:e} ({a:?})",
                    m.name(),
                    a.error_estimate
                );
                checked.0 += usize::from(!a.converged);
            }
            // The search's cell rules, as the scan, the settling and the local search use them,
            // and the scan's at a tenth and at twice its budget.
            let small =
                Effort { max_evaluations: 2_000, undecided_evaluations: 2_000, ..Effort::SCAN };
            let large =
                Effort { max_evaluations: 40_000, undecided_evaluations: 40_000, ..Effort::SCAN };
            for (effort, ceiling) in [
                (Effort::SCAN, f64::INFINITY),
                (Effort::SCAN, 1.0 + 1e-6),
                (small, f64::INFINITY),
                (large, f64::INFINITY),
                (Effort::SETTLE, 1.0 + 1e-6),
                (Effort::SETTLE, f64::INFINITY),
                (Effort::LOCATE, f64::INFINITY),
            ] {
                let a = albedo_estimate(m.as_ref(), t, p, &effort, ceiling).unwrap();
                let e = largest_error(&a, &truth);
                assert!(
                    e <= a.error_estimate + slack,
                    "{} θo = {theta}, φo = {p}, cells {effort:?} below {ceiling}: error {e:e} > estimate {:e}",
                    m.name(),
                    a.error_estimate
                );
                checked.1 += usize::from(!a.converged);
            }
        }
    }
    // The budgets did stop integrals short of their targets, so the non-converged case is
    // exercised.
    assert!(checked.0 >= 15 && checked.1 >= 10, "non-converged: {checked:?}");
}

/// Ashikhmin–Shirley (100, 1000), a lobe of exponents up to 1000 with a kink at θi = θo: its
/// albedo by the engine and by the scan's cells agrees with a third method, the mean of
/// f cos θi / pdf over its own draws (2·10⁵, seeded; the sampler itself is the `sampling`
/// check's), within five standard errors and the integral's own error estimate, at oblique
/// and grazing θo. While the model gave its kink as an `incident_grid`, both integrated two
/// (θ, φ) cells whose rules missed the lobe: 0.2495 ± 1.6e-2 against 0.3912 at θo = 85°.
#[test]
fn ashikhmin_shirley_albedos_agree_with_the_mean_sample_weight() {
    use rand::{RngExt, SeedableRng};
    let spec = "AshikhminShirley(nu: 100, nv: 1000, rs: 0.05, rd: 0.5)";
    let m = brdf::spec::load_model(spec).unwrap();
    for theta in [70f64, 85.0, 89.0] {
        let (t, p) = (theta.to_radians(), 0.4);
        let wo = brdf::geometry::spherical_direction(t, p);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let u = glam::DVec2::new(rng.random(), rng.random());
            let w = m.sample(wo, u).map_or(0.0, |s| s.weight.0[0]);
            sum += w;
            sum2 += w * w;
        }
        let mean = sum / n as f64;
        let sigma = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
        // The comparison resolves an error of 5 % (the grid's was 36 %).
        assert!(5.0 * sigma < 0.05 * mean, "θo = {theta}: the mean weight {mean} ± {sigma}");
        let engine = albedo(m.as_ref(), t, p, &IntegrationConfig::default()).unwrap();
        let scan = albedo_estimate(m.as_ref(), t, p, &Effort::SCAN, f64::INFINITY).unwrap();
        for (what, a) in [("engine", engine), ("scan", scan)] {
            let d = (a.channels[0] - mean).abs();
            assert!(
                d <= 5.0 * sigma + a.error_estimate,
                "{what}, θo = {theta}: {a:?} against the mean weight {mean} ± {sigma}"
            );
        }
    }
}

/// Lobes ten times longer than wide (Ward Dür and Beckmann, α = (0.02, 0.2)): on every circle
/// about the lobe's axis the integrand peaks where the circle crosses the long axis, and the
/// engine's inner panels end there (from the lobe's `Elongation`). Before, both of its rules
/// missed those peaks together: Ward came out 0.9619619013743 ± 5.4e-13, converged, 84 times
/// its estimate from the finest cells (which scipy's nested `quad` confirmed), and at the
/// verifier's 1e-10 both models were 5e-6–4e-5 off, not converged.
#[test]
fn elongated_lobes_are_integrated_to_their_estimates() {
    for spec in [
        "Ward(alpha: (0.02, 0.2), variant: Duer)",
        "Microfacet(distribution: Beckmann, alpha: (0.02, 0.2))",
    ] {
        let m = brdf::spec::load_model(spec).unwrap();
        for (theta, phi) in [(60f64, 2.5), (30.0, 1.0)] {
            let t = theta.to_radians();
            let fine = albedo_estimate(m.as_ref(), t, phi, &FINE, f64::INFINITY).unwrap();
            for tol in [1e-10, 1e-11] {
                let cfg = IntegrationConfig::default().with_rel_tol(tol);
                let a = albedo(m.as_ref(), t, phi, &cfg).unwrap();
                let e = largest_error(&a, &fine.channels);
                assert!(
                    a.converged && e <= a.error_estimate + fine.error_estimate,
                    "{spec} θo = {theta}, φo = {phi}, tolerance {tol:e}: error {e:e} against {a:?}"
                );
            }
        }
    }
}
