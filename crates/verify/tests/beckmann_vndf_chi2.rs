//! Beckmann's visible-normal sampler (Heitz & d'Eon 2014, inverted in closed form for ỹ and by
//! Householder steps for x̃: `brdf::microfacet::Beckmann`) by chi-square at 10⁷ draws on the
//! lobe chart, against its density D_wo(h) evaluated in closed form independently of the
//! sampler: an inversion of the slope CDF that were only approximate would show at this count,
//! and a 2 % distortion of the slope's uniform does (the 0.5 % one was not seen).

use brdf::LobeHint;
use brdf::geometry::spherical_direction;
use brdf::microfacet::{Alpha, Distribution, Masking, VisibleNormals};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
use brdf::sampler::DirectionSampler;
use glam::{DVec2, DVec3};
use verify::chi2::{ChartKind, Chi2Config, chi2_test};

/// The tests of this file sharing α = 0.01 (Šidák): one correct sampler, one broken.
const TESTS: usize = 2;

fn beckmann(alpha: Alpha) -> Microfacet {
    Microfacet::new(
        Distribution::Beckmann,
        alpha,
        Masking::HeightCorrelated,
        Fresnel::One,
        MicrofacetSampling::Vndf,
    )
    .unwrap()
}

fn config() -> Chi2Config {
    Chi2Config {
        samples: 10_000_000,
        tests: TESTS,
        chart: Some(ChartKind::Lobe),
        ..Chi2Config::default()
    }
}

/// The visible normals with u₀ (the slope x̃ in the incidence plane) replaced by
/// u₀ (1 + 0.02 (1 − u₀)): a CDF off by at most 0.5 %, while `pdf` is still D_wo.
struct Distorted<'a>(VisibleNormals<'a>);

impl DirectionSampler for Distorted<'_> {
    fn name(&self) -> String {
        format!("{} with u₀ distorted by 2 %", self.0.name())
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.0.sample(DVec2::new(u.x * (1.0 + 0.02 * (1.0 - u.x)), u.y))
    }
    fn pdf(&self, h: DVec3) -> f64 {
        self.0.pdf(h)
    }
    fn lobe(&self) -> Option<LobeHint> {
        self.0.lobe()
    }
}

/// The narrow anisotropic lobe at grazing incidence (θo = 83°), where x̃'s CDF is furthest
/// from a Gaussian; normal incidence and α = 0.3 are in `vndf_sampling`'s tests at 10⁶.
#[test]
fn beckmann_visible_normals_pass_chi_square_at_ten_million_draws() {
    let m = beckmann(Alpha::Anisotropic(0.05, 0.2));
    let s = VisibleNormals { microfacets: &m, wo: spherical_direction(1.45, 2.0) };
    let r = chi2_test(&s, &config()).unwrap();
    eprintln!("{}: p = {:.3}, χ² = {:.1}, dof = {}", r.sampler, r.p_value, r.statistic, r.dof);
    assert!(r.passed, "{}: p = {:e} ({:?})", r.sampler, r.p_value, r.reason);
}

#[test]
fn a_slightly_distorted_slope_fails_chi_square_at_ten_million_draws() {
    let m = beckmann(Alpha::Isotropic(0.3));
    let s = Distorted(VisibleNormals { microfacets: &m, wo: spherical_direction(1.2, 0.7) });
    let r = chi2_test(&s, &config()).unwrap();
    eprintln!("{}: p = {:.3e}, χ² = {:.1}, dof = {}", r.sampler, r.p_value, r.statistic, r.dof);
    assert!(!r.passed, "{}: p = {:e}", r.sampler, r.p_value);
}
