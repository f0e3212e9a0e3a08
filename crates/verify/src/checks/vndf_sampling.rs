//! `vndf_sampling`: the chi-square test of a model's visible-normal sampler against the
//! visible-normal density D_wo(h) = G1(wo) max(0, wo·h) D(h) / cos θo it claims, at each
//! outgoing direction of the configuration (the significance shared by the Šidák correction).
//!
//! **The chart.** A narrow distribution (α = 0.01) puts every normal into the few polar cells
//! of an equal-area chart, where a chi-square test sees nothing. The test therefore bins the
//! normals after the fixed bijection `T(h) = normalize(hx/αx, hy/αy, hz)` (the slopes divided
//! by the model's widths), against the density of `T(h)` implied by D_wo:
//! `p_T(w) = D_wo(h) αx αy h_z³ / w_z³` at `h = T⁻¹(w) = normalize(αx wx, αy wy, wz)` (the
//! solid angle of a direction of slopes (sx, sy) is `cos³θ dsx dsy`). A chi-square test on the
//! cells `T⁻¹(cell)` is a chi-square test of h against D_wo; in these coordinates GGX and
//! Beckmann normals spread over the hemisphere at any α. The density's values still come
//! only from the model's D and Λ.
//!
//! The test is a [`crate::chi2::Chi2Test`] of the [`DirectionSampler`]
//! [`StretchedVisibleNormals`] (its draws are the directions T(h), its pdf p_T), on the chart
//! its broad hint chooses (equal-area) unless the configuration names one.

use brdf::batch::{DirectionDraws, Uniforms};
use brdf::microfacet::{MicrofacetDistribution, VisibleNormals};
use brdf::sampler::DirectionSampler;
use brdf::{Brdf, LobeHint};
use glam::{DVec2, DVec3};
use serde::Serialize;

use super::CheckConfig;
use super::sampling::{DirectionTest, combine};
use super::{CheckName, CheckReport, Figures};
use crate::chi2::{Chi2Config, Chi2Error, Chi2Test};
use crate::furnace::integrate_normals;
use crate::integrate::{Integral, IntegrationConfig, NonFinite};

/// The visible normals of `wo` ([`VisibleNormals`]) seen through the chart
/// `T(h) = normalize(hx/αx, hy/αy, hz)`, as a [`DirectionSampler`]: `sample` draws `T(h)` for
/// h from the model's sampler, `pdf` is the density of `T(h)` implied by the claimed D_wo
/// (module documentation).
pub struct StretchedVisibleNormals<'a>(pub VisibleNormals<'a>);

impl StretchedVisibleNormals<'_> {
    fn widths(&self) -> (f64, f64) {
        self.0.microfacets.alpha()
    }
}

impl DirectionSampler for StretchedVisibleNormals<'_> {
    fn name(&self) -> String {
        format!(
            "visible normals of {} at wo {} (stretched)",
            self.0.microfacets.describe(),
            crate::report::Direction::from(self.0.wo)
        )
    }

    fn sample(&self, u: DVec2) -> Option<DVec3> {
        let (ax, ay) = self.widths();
        let h = self.0.sample(u)?;
        Some(stretched(h, ax, ay))
    }

    /// The model's batch of visible normals, each valid one stretched as [`Self::sample`] does
    /// (the same bits).
    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        let (ax, ay) = self.widths();
        self.0.sample_many(u, out);
        for i in 0..out.len() {
            if out.valid[i] {
                out.w.set(i, stretched(out.w.get(i), ax, ay));
            }
        }
    }

    fn pdf(&self, w: DVec3) -> f64 {
        if w.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = self.widths();
        let h = DVec3::new(ax * w.x, ay * w.y, w.z).normalize();
        let r = h.z / w.z;
        self.0.pdf(h) * ax * ay * r * r * r
    }

    fn lobe(&self) -> Option<LobeHint> {
        Some(LobeHint::round(DVec3::Z, std::f64::consts::FRAC_PI_4))
    }
}

/// T(h) = normalize(hx/αx, hy/αy, hz).
#[inline]
fn stretched(h: DVec3, ax: f64, ay: f64) -> DVec3 {
    DVec3::new(h.x / ax, h.y / ay, h.z).normalize()
}

/// ∫ D_wo(h) dωh of the claimed visible-normal density (the model's
/// [`MicrofacetDistribution::visible_normal_pdf`]), which is also ∫ p_T dω of
/// [`StretchedVisibleNormals`] (a change of variables): the failure bin of the test. Integrated
/// as the masking identity is ([`crate::furnace`]: stretched coordinates, in the frame where
/// the edge wo·h = 0 is the engine's horizon), so to 1e-11 in a few milliseconds; the engine
/// over the chart's sphere, with that kink across its panels, spends its whole budget
/// (0.23–0.33 s per direction for GGX α = 0.3) and stops near 1e-9.
pub fn visible_normal_total(
    m: &dyn MicrofacetDistribution,
    wo: DVec3,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    integrate_normals(m, Some(wo), |h| m.visible_normal_pdf(wo, h), config)
}

/// The figures of `vndf_sampling`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VndfSamplingFigures {
    /// The distribution and its sampler.
    pub distribution: String,
    /// The chart the normals are binned in (module documentation).
    pub chart: &'static str,
    /// One test per outgoing direction.
    pub tests: Vec<DirectionTest>,
    /// The smallest p-value.
    pub min_p_value: f64,
    /// The per-test level after the Šidák correction.
    pub threshold: f64,
    /// The overall level α.
    pub significance: f64,
    /// Samples per test.
    pub samples: u64,
    /// The largest over the tests of the total variation (in the stretched chart) each would
    /// have rejected with probability 0.99 (see [`crate::chi2::Power`]).
    pub power_total_variation: Option<f64>,
}

/// Runs the check (fails when the model shows no microfacet distribution).
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let Some(m) = model.microfacet() else {
        return super::not_microfacet(CheckName::VndfSampling, model);
    };
    let directions = config.outgoing_directions(model);
    let c = Chi2Config {
        rows: config.chi2_rows,
        cols: config.chi2_cols,
        samples: config.vndf_samples,
        seed: config.seed ^ 0x5644_4e46,
        significance: config.significance,
        tests: directions.len(),
        chart: config.chi2_chart,
    };
    let figures = |tests, min_p_value, threshold, power_total_variation| {
        Figures::VndfSampling(VndfSamplingFigures {
            distribution: m.describe(),
            chart: "cells of the chi-square chart over normalize(hx/αx, hy/αy, hz)",
            tests,
            min_p_value,
            threshold,
            significance: c.significance,
            samples: c.samples,
            power_total_variation,
        })
    };
    let run: Result<Vec<DirectionTest>, _> = directions
        .iter()
        .enumerate()
        .map(|(i, &wo)| {
            let sampler = StretchedVisibleNormals(VisibleNormals { microfacets: m, wo });
            let c = Chi2Config { seed: c.seed.wrapping_add(i as u64), ..c };
            let total = visible_normal_total(m, wo, &config.microfacet_integration());
            let test = Chi2Test::new(&sampler, &c)?.with_pdf_integral(total).run();
            Ok::<_, Chi2Error>(DirectionTest { wo: wo.into(), test })
        })
        .collect();
    let tests = match run {
        Ok(t) => t,
        Err(e) => {
            return CheckReport {
                name: CheckName::VndfSampling,
                passed: false,
                summary: e.to_string(),
                figures: figures(Vec::new(), 0.0, c.significance, None),
            };
        }
    };
    let passing = format!(
        "visible normals follow D_wo: χ² passed at {} directions, {} samples each",
        tests.len(),
        c.samples
    );
    let v = combine(&tests, c.significance, "visible normals do not follow D_wo", &passing);
    CheckReport {
        name: CheckName::VndfSampling,
        passed: v.passed,
        summary: v.summary,
        figures: figures(tests, v.min_p_value, v.threshold, v.power_total_variation),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use brdf::BrdfError;
    use brdf::microfacet::{Alpha, Distribution, Masking};
    use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};

    fn microfacet(distribution: Distribution, alpha: Alpha) -> Microfacet {
        Microfacet::new(
            distribution,
            alpha,
            Masking::HeightCorrelated,
            Fresnel::One,
            MicrofacetSampling::Vndf,
        )
        .unwrap()
    }

    /// A correct distribution whose claimed visible-normal density is `scale` times D_wo.
    struct ScaledVndf(Microfacet, f64);

    impl MicrofacetDistribution for ScaledVndf {
        fn describe(&self) -> String {
            format!("{} with D_wo × {}", self.0.describe(), self.1)
        }
        fn alpha(&self) -> (f64, f64) {
            MicrofacetDistribution::alpha(&self.0)
        }
        fn d(&self, h: DVec3) -> f64 {
            self.0.d(h)
        }
        fn lambda(&self, w: DVec3) -> f64 {
            self.0.lambda(w)
        }
        fn g2(&self, wi: DVec3, wo: DVec3, h: DVec3) -> f64 {
            self.0.g2(wi, wo, h)
        }
        fn visible_normal_pdf(&self, wo: DVec3, h: DVec3) -> f64 {
            self.1 * self.0.visible_normal_pdf(wo, h)
        }
        fn sample_visible_normal(&self, wo: DVec3, u: DVec2) -> Option<DVec3> {
            self.0.sample_visible_normal(wo, u)
        }
        fn with_alpha(&self, _: f64, _: f64) -> Result<Box<dyn MicrofacetDistribution>, BrdfError> {
            Err(BrdfError::Distribution("not needed".into()))
        }
    }

    /// The failure bin's ∫ D_wo against its closed form: 1 for Smith masking, by the
    /// projected-area identity (Heitz 2014, eq. 22), for GGX and Beckmann up to θo = 89°,
    /// isotropic and anisotropic down to α = 0.02, within its error estimate (near rounding);
    /// and the integral of the density the model claims, not of the textbook one: a claimed
    /// D_wo 2 % low integrates to 0.98.
    #[test]
    fn the_visible_normal_total_is_the_claimed_densitys_integral() {
        let config = CheckConfig::default().microfacet_integration();
        let alphas = [Alpha::Isotropic(0.3), Alpha::Isotropic(0.02), Alpha::Anisotropic(0.1, 0.5)];
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            for alpha in alphas {
                let m = microfacet(distribution, alpha);
                for (t, p) in [(0.0, 0.0), (30.0, 0.0), (60.0, 1.1), (89.0, 0.3)] {
                    let wo = brdf::geometry::spherical_direction(f64::to_radians(t), p);
                    let total = visible_normal_total(&m, wo, &config).unwrap();
                    let context = format!("{distribution:?} {alpha:?} θo {t}: {total:?}");
                    assert!((total.value - 1.0).abs() <= total.error_estimate, "{context}");
                    assert!(total.error_estimate <= 1e-12, "{context}");
                }
            }
        }
        let low = ScaledVndf(microfacet(Distribution::Ggx, Alpha::Isotropic(0.3)), 0.98);
        let wo = brdf::geometry::spherical_direction(1.0, 0.0);
        let total = visible_normal_total(&low, wo, &config).unwrap();
        assert!((total.value - 0.98).abs() <= total.error_estimate, "{total:?}");
    }

    /// The stretched sampler's batch is its scalar draws bit for bit (the batch of the model's
    /// visible normals, stretched one by one), for GGX and Beckmann, above and below the
    /// horizon.
    #[test]
    fn the_stretched_batch_is_the_scalar_draws() {
        let u: brdf::batch::Uniforms = (0..1001)
            .map(|i| DVec2::new((i as f64 * 0.754_877_67).fract(), (i as f64 * 0.569_84).fract()))
            .collect();
        let mut out = DirectionDraws::default();
        for distribution in [Distribution::Ggx, Distribution::Beckmann] {
            let m = microfacet(distribution, Alpha::Anisotropic(0.05, 0.2));
            for wo in [brdf::geometry::spherical_direction(1.2, 0.4), -DVec3::Z] {
                let s = StretchedVisibleNormals(VisibleNormals { microfacets: &m, wo });
                s.sample_many(&u, &mut out);
                assert_eq!(out.len(), u.len());
                for i in 0..u.len() {
                    let bits = |w: DVec3| w.to_array().map(f64::to_bits);
                    assert_eq!(out.get(i).map(bits), s.sample(u.get(i)).map(bits), "{wo}");
                }
            }
        }
    }
}
