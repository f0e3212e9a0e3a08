//! ∫_{S²} pdf(wi, wo) dωi at the outgoing directions of the per-direction tests, computed once
//! per verification: `pdf_normalization` compares it with the count of failed draws, and
//! `sampling` takes the failure bin of its chi-square test from it.
//!
//! **As accurate as the verdict can use.** `pdf_normalization` compares 1 − ∫ pdf with the
//! fraction of `failure_draws` = n draws that failed, whose standard error is
//! se = √(p(1 − p)/n) at a failure probability p, and divides the difference by se plus the
//! integral's error estimate. So the integral is first computed coarsely
//! ([`COARSE_TOLERANCE`]); where that shows failures (p ≥ p_lo = 1 − value − error > 0), the
//! target is the larger of the configured tolerance and [`SE_FRACTION`] of se at p_lo — an
//! error that shrinks |z| by at most a fifth —, and the coarse integral is kept when it is
//! already within it. Where the coarse integral shows no failures (p_lo = 0: the samplers that
//! never fail, and every ∫ pdf near or above 1), the configured tolerance stands.
//!
//! Why: a measured model's pdf has kinks across every panel. At the configured 1e-11 the engine
//! spends its whole budget on them (8–15 M evaluations per direction on the RGL files, for
//! errors of 4e-7 to 7e-6), while their failure probabilities of 0.5–3 % make se 1.5e-4 to
//! 3.4e-4; the coarse pass costs about 0.8 M evaluations for errors of 4e-5 to 6e-5. The
//! chi-square test of `sampling` uses the integral for its failure bin only when its error is
//! below a tenth of that bin's √E at the test's own sample count, and is otherwise made
//! conditional on the successful draws (`chi2::expected`): the failure probability is then
//! judged by `pdf_normalization` alone, at the power its figures state.

use brdf::Brdf;
use glam::DVec3;
use rayon::prelude::*;

use super::CheckConfig;
use crate::integrate::{
    Domain, Integral, IntegrationConfig, NonFinite, integrate_on_grid_or, integrate_robust,
};

/// The relative tolerance of the first, coarse integral.
pub const COARSE_TOLERANCE: f64 = 1e-3;

/// The integration error allowed, as a fraction of the standard error of the failure fraction.
pub const SE_FRACTION: f64 = 0.25;

/// The standard error √(p(1 − p)/n) of a failure fraction over `n` draws at probability `p`.
pub fn failure_standard_error(p: f64, n: usize) -> f64 {
    let p = p.clamp(0.0, 1.0);
    (p * (1.0 - p) / n.max(1) as f64).sqrt()
}

/// ∫_{S²} pdf(wi, wo) dωi by the engine, to the target of the module's rule: on the model's
/// pdf grid at `wo` when it has one, else about its lobe, retried without the lobe when that
/// does not converge. The whole sphere: a density below the horizon, where `sample` never
/// goes, is a defect the checks must see. The evaluations reported are both passes'.
pub fn pdf_integral(
    model: &dyn Brdf,
    wo: DVec3,
    config: &CheckConfig,
) -> Result<Integral, NonFinite> {
    let engine = &config.integration;
    let coarse_config = engine.with_rel_tol(engine.rel_tol.max(COARSE_TOLERANCE));
    let coarse = integral_to(model, wo, &coarse_config)?;
    let p_lo = (1.0 - coarse.value - coarse.error_estimate).max(0.0);
    let target =
        engine.rel_tol.max(SE_FRACTION * failure_standard_error(p_lo, config.failure_draws));
    if coarse.converged && coarse.error_estimate <= target {
        return Ok(coarse);
    }
    let fine = integral_to(model, wo, &engine.with_rel_tol(target))?;
    Ok(Integral { evaluations: fine.evaluations + coarse.evaluations, ..fine })
}

/// The engine's integral of the pdf at `wo` under `config`.
fn integral_to(
    model: &dyn Brdf,
    wo: DVec3,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    let g = |wi: DVec3| model.pdf(wi, wo);
    let grid = model.pdf_grid(wo);
    integrate_on_grid_or(&g, Domain::Sphere, grid.as_ref(), config, || {
        integrate_robust(&g, Domain::Sphere, model.lobe(wo), config)
    })
}

/// [`pdf_integral`] at each of [`CheckConfig::outgoing_directions`], in that order.
#[derive(Clone, Debug, PartialEq)]
pub struct PdfIntegrals {
    /// (wo, ∫ pdf at wo).
    pub at: Vec<(DVec3, Result<Integral, NonFinite>)>,
}

impl PdfIntegrals {
    /// The integrals of `model` under `config`, the directions in parallel.
    pub fn compute(model: &dyn Brdf, config: &CheckConfig) -> PdfIntegrals {
        let at = config
            .outgoing_directions(model)
            .into_par_iter()
            .map(|wo| (wo, pdf_integral(model, wo, config)))
            .collect();
        PdfIntegrals { at }
    }

    /// The integral at `wo`, if it is one of the directions.
    pub fn get(&self, wo: DVec3) -> Option<Result<Integral, NonFinite>> {
        self.at.iter().find(|(w, _)| *w == wo).map(|(_, r)| *r)
    }
}
