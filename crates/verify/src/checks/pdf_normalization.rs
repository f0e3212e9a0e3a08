//! `pdf_normalization`: ∫_{S²} pdf(wi, wo) dωi = 1 − P(sample(wo, ·) returns None), and ≤ 1.
//!
//! The integral is computed by the engine over the whole sphere ([`super::pdf_integral()`]: a
//! density below the horizon, where `sample` never goes, is a defect this check must see);
//! P(None) is estimated by counting the failed draws of `failure_draws` random `u`. The two
//! must agree within the binomial standard error: |z| ≤ z* with z* the two-sided normal
//! quantile at the Šidák-corrected level, z = (fraction − (1 − ∫ pdf)) / (se + the integral's
//! error estimate). The integral is only as accurate as this comparison can use (see
//! [`super::pdf_integral()`]), and the figures state the power that leaves: at each direction
//! the smallest shift of the failure probability that the test rejects with probability 0.99,
//! (z* + z₀.₉₉)·(se + error), and its largest over the directions.

use brdf::Brdf;
use rayon::prelude::*;
use serde::Serialize;
use statrs::distribution::{ContinuousCDF, Normal};

use super::CheckConfig;
use super::pdf_integral::{PdfIntegrals, pdf_integral};
use super::{CheckName, CheckReport, Figures};
use crate::report::{Direction, NonFiniteValue};

/// One outgoing direction of `pdf_normalization`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PdfNormalizationPoint {
    /// The outgoing direction.
    pub wo: Direction,
    /// ∫ pdf over the sphere.
    pub pdf_integral: f64,
    /// Its integration error estimate.
    pub error_estimate: f64,
    /// The fraction of draws that returned None.
    pub failure_fraction: f64,
    /// 1 − ∫ pdf: the failure probability the pdf implies.
    pub implied_failure: f64,
    /// (failure_fraction − implied_failure) / (standard error + error estimate).
    pub z: f64,
    /// The smallest |failure probability − implied_failure| rejected with probability 0.99.
    pub detectable_shift: f64,
}

/// The figures of `pdf_normalization`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PdfNormalizationFigures {
    /// One entry per outgoing direction tested.
    pub directions: Vec<PdfNormalizationPoint>,
    /// The largest |z|.
    pub max_abs_z: f64,
    /// The critical |z| (two-sided, Šidák-corrected over the directions).
    pub critical_z: f64,
    /// The largest ∫ pdf; must not exceed 1 (+ its error and 1e-9).
    pub max_pdf_integral: f64,
    /// The largest [`PdfNormalizationPoint::detectable_shift`]: a failure probability off by
    /// at least this much at any one direction is rejected with probability 0.99.
    pub detectable_shift: f64,
    /// Draws per direction.
    pub draws: usize,
    /// The first non-finite pdf met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    check_with(model, config, None)
}

/// Runs the check on integrals already computed (by [`PdfIntegrals::compute`] for the same
/// model and configuration); those missing, or all with `None`, are computed here.
pub fn check_with(
    model: &dyn Brdf,
    config: &CheckConfig,
    integrals: Option<&PdfIntegrals>,
) -> CheckReport {
    let wos = config.outgoing_directions(model);
    let alpha1 = crate::shared::sidak(config.significance, wos.len());
    let critical = Normal::standard().inverse_cdf(1.0 - 0.5 * alpha1);
    let z_power = Normal::standard().inverse_cdf(0.99);
    let draws = config.failure_draws;
    let mut points = Vec::new();
    let mut non_finite = None;
    for (i, &wo) in wos.iter().enumerate() {
        let integral =
            integrals.and_then(|i| i.get(wo)).unwrap_or_else(|| pdf_integral(model, wo, config));
        let r = match integral {
            Ok(r) => r,
            Err(e) => {
                non_finite = Some(NonFiniteValue::new("pdf", e.direction, wo, e.value));
                break;
            }
        };
        let failures: usize = (0..16u64)
            .into_par_iter()
            .map(|chunk| {
                let mut rng = crate::shared::chunk_rng(config.seed, i as u64, chunk);
                crate::draws::failures(model, wo, &mut rng, (draws / 16) as u64)
            })
            .sum();
        let n = (draws / 16 * 16) as f64;
        let frac = failures as f64 / n;
        let implied = 1.0 - r.value;
        let p = implied.clamp(0.0, 1.0);
        let se = (p * (1.0 - p)).max(1.0 / n).sqrt() / n.sqrt();
        let z = (frac - implied) / (se + r.error_estimate);
        let detectable_shift = (critical + z_power) * (se + r.error_estimate);
        points.push(PdfNormalizationPoint {
            wo: wo.into(),
            pdf_integral: r.value,
            error_estimate: r.error_estimate,
            failure_fraction: frac,
            implied_failure: implied,
            z,
            detectable_shift,
        });
    }
    let max_abs_z = points.iter().map(|p| p.z.abs()).fold(0.0, f64::max);
    let max_int = points.iter().map(|p| p.pdf_integral).fold(f64::NEG_INFINITY, f64::max);
    let detectable = points.iter().map(|p| p.detectable_shift).fold(0.0, f64::max);
    let over = points.iter().find(|p| p.pdf_integral > 1.0 + p.error_estimate + 1e-9);
    let worst = points.iter().max_by(|a, b| a.z.abs().total_cmp(&b.z.abs()));
    let passed = non_finite.is_none() && over.is_none() && max_abs_z <= critical;
    let summary = if let Some(nf) = &non_finite {
        format!("non-finite pdf: {nf}")
    } else if let Some(p) = over {
        format!("∫ pdf = {:.9} > 1 at wo {}", p.pdf_integral, p.wo)
    } else if let Some(w) = worst.filter(|_| !passed) {
        format!(
            "∫ pdf = {:.9} but {:.6} of the draws failed (1 − ∫ pdf = {:.6}, z = {:.1}) at wo {}",
            w.pdf_integral, w.failure_fraction, w.implied_failure, w.z, w.wo
        )
    } else {
        format!(
            "∫ pdf = 1 − P(fail) at {} directions (max |z| = {max_abs_z:.2} ≤ {critical:.2}); \
             rejects with probability 0.99 a failure probability off by ≥ {detectable:.2e}",
            points.len()
        )
    };
    CheckReport {
        name: CheckName::PdfNormalization,
        passed,
        summary,
        figures: Figures::PdfNormalization(PdfNormalizationFigures {
            directions: points,
            max_abs_z,
            critical_z: critical,
            max_pdf_integral: max_int,
            detectable_shift: detectable,
            draws: draws / 16 * 16,
            non_finite,
        }),
    }
}
