//! `energy_conservation` finds a gain confined to a small cone of outgoing directions — near
//! the pole, mid-hemisphere and near grazing, on isotropic and anisotropic models, with and
//! without a lobe hint — and passes the same models without the gain.

mod broken_models;
mod user_models;

use std::f64::consts::PI;

use brdf::geometry::spherical_direction;
use brdf::{Brdf, Lambertian, Rgb};
use broken_models::{AnisotropicLambertian, ConeGain, DeclaresSymmetry, GainRegion};
use glam::DVec3;
use user_models::{UserGgx, UserPhong};
use verify::checks::Figures;
use verify::checks::energy::EnergyFigures;
use verify::{CheckConfig, CheckName, run_check};

fn energy(model: &dyn Brdf) -> (bool, String, EnergyFigures) {
    let r = run_check(model, CheckName::EnergyConservation, &CheckConfig::default());
    let Figures::Energy(f) = r.figures else { panic!("energy figures") };
    (r.passed, r.summary, f)
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// The model fails, and the maximum it reports lies in the region of the gain with the value
/// the gain gives there (`expected`, within the engine's error).
fn assert_caught(model: &ConeGain, expected: f64) {
    let (passed, summary, f) = energy(model);
    assert!(!passed, "{}: {summary}", model.name());
    assert!(summary.starts_with("gains energy"), "{}: {summary}", model.name());
    let at = spherical_direction(deg(f.argmax_theta_o_deg), deg(f.argmax_phi_o_deg));
    assert!(model.region.contains(at), "{}: maximum outside the region: {summary}", model.name());
    assert!(
        (f.max_albedo - expected).abs() <= 1e-9 + f.error_estimate,
        "{}: {} vs {expected}: {summary}",
        model.name(),
        f.max_albedo
    );
}

fn lambertian(albedo: f64) -> Box<dyn Brdf> {
    Box::new(Lambertian::new(Rgb::splat(albedo)).unwrap())
}

/// Isotropic models: a cap of 2° around the pole, and bands of θo 4° wide mid-hemisphere and
/// near grazing, 5 % above a Lambertian of albedo 0.98 (ρ = 1.029 there, 0.98 elsewhere).
#[test]
fn isotropic_gains_in_a_pole_cap_and_in_narrow_bands_are_caught() {
    for theta in [0.0, 45.0, 87.0] {
        let m = ConeGain {
            inner: lambertian(0.98),
            region: GainRegion::Band { theta: deg(theta), half_width: deg(2.0) },
            gain: 0.05,
        };
        assert!(m.is_isotropic());
        assert_caught(&m, 0.98 * 1.05);
    }
}

/// Anisotropic models (the scan covers the whole hemisphere): cones of half-angle 2° near the
/// pole, mid-hemisphere, and at grazing (the cone crosses the horizon), 5 % above an albedo of
/// 0.98; and 20 % above the anisotropic GGX written by a user (no lobe hint), whose albedo there
/// is 0.87.
#[test]
fn anisotropic_gains_in_two_degree_cones_are_caught() {
    for (theta, phi) in [(1.5, 40.0), (45.0, 200.0), (88.5, 300.0)] {
        let centre = spherical_direction(deg(theta), deg(phi));
        let m = ConeGain {
            inner: Box::new(AnisotropicLambertian(0.98)),
            region: GainRegion::Cone { centre, half_angle: deg(2.0) },
            gain: 0.05,
        };
        assert!(!m.is_isotropic());
        assert_caught(&m, 0.98 * 1.05);
    }
    let ggx = UserGgx { alpha_x: 0.1, alpha_y: 0.4, isotropic: false };
    let (t, p) = (deg(40.0), deg(130.0));
    let base = verify::albedo::albedo(&ggx, t, p, &Default::default()).unwrap().channels[0];
    assert!((0.85..0.9).contains(&base), "{base}");
    let m = ConeGain {
        inner: Box::new(ggx),
        region: GainRegion::Cone { centre: spherical_direction(t, p), half_angle: deg(2.0) },
        gain: 0.2,
    };
    let (passed, summary, f) = energy(&m);
    assert!(!passed && summary.starts_with("gains energy"), "{summary}");
    let at = spherical_direction(deg(f.argmax_theta_o_deg), deg(f.argmax_phi_o_deg));
    assert!(m.region.contains(at) && f.max_albedo > 1.0, "{summary}");
}

/// Smooth bumps 2° wide whose albedo exceeds 1 only within ~1.1° of their centres, narrower
/// than the scan's spacing: the scan sees the flank of the bump, a point that stands out from
/// its neighbours, and the local search climbs to the top. On the Lambertian the bump is the
/// scan's highest point; on the anisotropic GGX (albedo 0.87 there, 0.9997 at grazing) it is
/// found only because it stands out.
#[test]
fn bumps_narrower_than_the_scan_spacing_are_found_where_they_stand_out() {
    let centre = spherical_direction(deg(52.0), deg(77.0));
    let region = GainRegion::Bump { centre, half_angle: deg(2.0) };
    let m = ConeGain { inner: Box::new(AnisotropicLambertian(0.98)), region, gain: 0.05 };
    let (passed, summary, f) = energy(&m);
    assert!(!passed, "{summary}");
    assert!((f.max_albedo - 0.98 * 1.05).abs() < 1e-6, "{summary}");
    let ggx = UserGgx { alpha_x: 0.1, alpha_y: 0.4, isotropic: false };
    let base = verify::albedo::albedo(&ggx, deg(52.0), deg(77.0), &Default::default()).unwrap();
    let m = ConeGain { inner: Box::new(ggx), region, gain: 0.3 };
    let (passed, summary, f) = energy(&m);
    assert!(!passed, "{summary}");
    assert!((f.max_albedo - 1.3 * base.channels[0]).abs() < 1e-5, "{summary}");
}

/// The hint-less Phong n = 1000 of a user, 20 % brighter for θo within 2° of 30°
/// (ρ = 1.2·cos 30° = 1.039 there: its albedo is cos θo, Lafortune & Willems' energy constant).
#[test]
fn a_gain_on_a_hintless_sharp_lobe_is_caught() {
    let m = ConeGain {
        inner: Box::new(UserPhong { exponent: 1000.0 }),
        region: GainRegion::Band { theta: deg(30.0), half_width: deg(2.0) },
        gain: 0.2,
    };
    let (passed, summary, f) = energy(&m);
    assert!(!passed && summary.starts_with("gains energy"), "{summary}");
    // The maximum is at the band's upper edge in cos θo, θo → 28°.
    let expected = 1.2 * deg(28.0).cos();
    assert!((f.max_albedo - expected).abs() < 1e-6, "{} vs {expected}: {summary}", f.max_albedo);
    assert!((f.argmax_theta_o_deg - 28.0).abs() < 1e-3, "{summary}");
}

/// Without their gains the same models pass, with the maximum and the scan's covering angle
/// reported.
#[test]
fn the_same_models_without_their_gains_pass() {
    let models: Vec<(Box<dyn Brdf>, f64)> = vec![
        (lambertian(0.98), 0.98),
        (Box::new(AnisotropicLambertian(0.98)), 0.98),
        (Box::new(UserPhong { exponent: 1000.0 }), 1.0),
    ];
    for (m, max) in models {
        let (passed, summary, f) = energy(m.as_ref());
        assert!(passed, "{}: {summary}", m.name());
        assert!((f.max_albedo - max).abs() < 1e-9, "{}: {summary}", m.name());
        assert!(f.scan_covering_deg <= 1.6 && f.scan_undecided.is_empty(), "{summary}");
    }
    let (passed, summary, f) = energy(&UserGgx::isotropic(0.3));
    assert!(passed, "{summary}");
    // F = 1: the single-scattering albedo stays below 1, approaching it at grazing.
    assert!(f.max_albedo < 1.0 && f.argmax_theta_o_deg > 89.0, "{summary}");
    let _ = (PI, DVec3::Z);
}

/// A model that declares a symmetry its gain breaks — mirror symmetry, with a 2° cone outside
/// the quarter 0 ≤ φo ≤ π/2 the scan would then cover (mid-hemisphere, grazing); isotropy,
/// with the same cones off φo = 0 — fails: the check of the claim sees the asymmetry, reports
/// it, and the whole hemisphere is scanned, so the gain is found where it is.
#[test]
fn a_false_symmetry_claim_is_caught_and_the_gain_found() {
    for (theta, phi) in [(45.0, 200.0), (88.5, 300.0)] {
        for (isotropic, mirror, claim) in [(false, true, "mirror"), (true, false, "isotropic")] {
            let centre = spherical_direction(deg(theta), deg(phi));
            let gain = ConeGain {
                inner: lambertian(0.98),
                region: GainRegion::Cone { centre, half_angle: deg(2.0) },
                gain: 0.05,
            };
            let m = DeclaresSymmetry { inner: Box::new(gain), isotropic, mirror };
            let (passed, summary, f) = energy(&m);
            assert!(!passed, "{}: {summary}", m.name());
            let why = format!("the declared {claim} symmetry does not hold");
            assert!(summary.starts_with(&why), "{}: {summary}", m.name());
            assert!(!f.symmetry.holds && f.symmetry.max_relative_difference > 0.01, "{summary}");
            assert!(summary.contains("gains energy"), "{summary}");
            let at = spherical_direction(deg(f.argmax_theta_o_deg), deg(f.argmax_phi_o_deg));
            assert!(at.dot(centre) > deg(2.0).cos(), "maximum outside the cone: {summary}");
            assert!((f.max_albedo - 0.98 * 1.05).abs() <= 1e-9 + f.error_estimate, "{summary}");
        }
    }
}

/// A mirror-symmetric model is scanned over the quarter only (1133 directions, every direction
/// of the hemisphere within 1.6° of one of them or of a mirror image), and its claim checked:
/// a correct anisotropic GGX passes with its claim shown; 2° cones of gain at a direction and its
/// three mirror images (the gain keeps the symmetry) are found, outside the quarter as inside.
#[test]
fn mirror_symmetric_models_are_scanned_over_a_quarter() {
    let ggx = brdf::spec::load_model("Microfacet(distribution: GGX, alpha: (0.1, 0.4))").unwrap();
    assert!(ggx.is_mirror_symmetric() && !ggx.is_isotropic());
    let (passed, summary, f) = energy(ggx.as_ref());
    assert!(passed, "{summary}");
    // Every direction of the hemisphere's scan set compared with its image in the quarter.
    let pairs =
        verify::albedo::ScanSet::hemisphere().directions.len() * verify::checks::symmetry::INCIDENT;
    assert!(f.symmetry.holds && f.symmetry.pairs_evaluated >= pairs, "{:?}", f.symmetry);
    assert!(f.symmetry.max_relative_difference <= 1e-12, "{:?}", f.symmetry);
    assert_eq!(f.scan.len(), verify::albedo::ScanSet::quarter().directions.len());
    assert!(f.scan.iter().all(|a| (-1e-9..=90.0 + 1e-9).contains(&a.phi_o_deg)));
    for (theta, phi) in [(1.5, 40.0), (45.0, 200.0), (88.5, 300.0)] {
        let centre = spherical_direction(deg(theta), deg(phi));
        let m = ConeGain {
            inner: lambertian(0.98),
            region: GainRegion::MirroredCones { centre, half_angle: deg(2.0) },
            gain: 0.05,
        };
        assert!(m.is_mirror_symmetric() && !m.is_isotropic());
        let (passed, summary, f) = energy(&m);
        assert!(!passed && summary.starts_with("gains energy"), "{}: {summary}", m.name());
        assert!(f.symmetry.holds, "{summary}");
        let at = spherical_direction(deg(f.argmax_theta_o_deg), deg(f.argmax_phi_o_deg));
        assert!(m.region.contains(at), "maximum outside the cones: {summary}");
        assert!((f.max_albedo - 0.98 * 1.05).abs() <= 1e-9 + f.error_estimate, "{summary}");
    }
}

/// The user models the benchmarks time (`benches/verify.rs`) pass every check, the grazing
/// pairs of `positivity` and `pdf_support` included: a benchmark of a failing verdict would time
/// other work than a user's passing one. (Their textbook form, NaN where Λ overflows at the
/// horizon, fails: `broken_models::TextbookGgx` in `tests/checks.rs`.)
#[test]
fn the_benchmarked_user_models_pass_every_check() {
    let models: [Box<dyn Brdf>; 3] = [
        Box::new(UserPhong { exponent: 1000.0 }),
        Box::new(UserGgx::isotropic(0.3)),
        Box::new(UserGgx { alpha_x: 0.1, alpha_y: 0.4, isotropic: false }),
    ];
    for m in &models {
        let r = verify::verify_model(m.as_ref(), &CheckName::ALL, &CheckConfig::default());
        let failed: Vec<String> = r
            .checks
            .iter()
            .filter(|c| !c.passed)
            .map(|c| format!("{:?}: {}", c.name, c.summary))
            .collect();
        assert!(r.passed, "{}: {failed:?}", m.name());
    }
}
