//! ∫_{S²} pdf(wi, wo) dωi at the outgoing directions of the per-direction tests, computed once
//! per verification: `pdf_normalization` compares it with the count of failed draws, and
//! `sampling` takes the failure bin of its chi-square test from it (for a measured model whose
//! pdf has kinks across every panel, each integral spends the engine's whole budget: about a
//! second on `paper_white_rgb.bsdf`, which the two checks used to spend twice).

use brdf::Brdf;
use glam::DVec3;
use rayon::prelude::*;

use super::CheckConfig;
use crate::integrate::{
    Domain, Integral, IntegrationConfig, NonFinite, integrate_on_grid_or, integrate_robust,
};

/// ∫_{S²} pdf(wi, wo) dωi by the engine: on the model's pdf grid at `wo` when it has one, else
/// about its lobe, retried without the lobe when that does not converge. The whole sphere: a
/// density below the horizon, where `sample` never goes, is a defect the checks must see.
pub fn pdf_integral(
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
    /// The integrals of `model` under `config.integration`, the directions in parallel.
    pub fn compute(model: &dyn Brdf, config: &CheckConfig) -> PdfIntegrals {
        let at = config
            .outgoing_directions(model)
            .into_par_iter()
            .map(|wo| (wo, pdf_integral(model, wo, &config.integration)))
            .collect();
        PdfIntegrals { at }
    }

    /// The integral at `wo`, if it is one of the directions.
    pub fn get(&self, wo: DVec3) -> Option<Result<Integral, NonFinite>> {
        self.at.iter().find(|(w, _)| *w == wo).map(|(_, r)| *r)
    }
}
