//! `white_furnace`: the albedo E(θo) of the model's single-scattering BRDF with F = 1 (its D
//! and G2, [`crate::furnace::furnace_curve`]) and its hemispherical average E_avg. Energy lost
//! to multiple scattering (E < 1, growing with α) is what the theory predicts, not a failure;
//! a gain (E > 1 anywhere) is a failure.

use brdf::Brdf;
use serde::Serialize;

use super::CheckConfig;
use super::{CheckName, CheckReport, Figures};
use crate::furnace::{FurnaceCurve, furnace_curve_below};

/// The relative tolerance of each E: the figures to 1e-8, a hundred times below the gain the
/// check looks for (`Tolerances::energy`, 1e-6). The grazing nodes, whose weight in E_avg is
/// small, are integrated less finely unless they come near 1 + tolerance or hold the largest
/// E ([`furnace_curve_below`]).
pub const FURNACE_REL_TOL: f64 = 1e-8;

/// The figures of `white_furnace`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WhiteFurnaceFigures {
    /// The distribution and masking.
    pub distribution: String,
    /// E(θo) and E_avg at φo = 0 (and 90° for an anisotropic model).
    pub curves: Vec<FurnaceCurve>,
    /// The largest E over the curves.
    pub max_albedo: f64,
    /// The smallest E_avg over the curves.
    pub min_average: f64,
    /// The check passes when every E + error estimate ≤ 1 + tolerance.
    pub tolerance: f64,
    /// The first non-finite integrand, if any.
    pub non_finite: Option<String>,
}

/// Runs the check (fails when the model shows no microfacet distribution).
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let Some(m) = model.microfacet() else {
        return super::not_microfacet(CheckName::WhiteFurnace, model);
    };
    let tol = config.tolerances.energy;
    let phis: &[f64] =
        if model.is_isotropic() { &[0.0] } else { &[0.0, std::f64::consts::FRAC_PI_2] };
    let mut curves = Vec::new();
    let mut non_finite = None;
    for &p in phis {
        match furnace_curve_below(
            m,
            p,
            &config.integration.with_rel_tol(FURNACE_REL_TOL),
            1.0 + tol,
        ) {
            Ok(c) => curves.push(c),
            Err(e) => {
                non_finite = Some(e.to_string());
                break;
            }
        }
    }
    let gain = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| !super::at_most(p.albedo + p.error_estimate, 1.0 + tol))
        .max_by(|a, b| a.albedo.total_cmp(&b.albedo))
        .copied();
    let max_albedo = curves.iter().map(|c| c.max_albedo).fold(f64::NEG_INFINITY, f64::max);
    let min_average = curves.iter().map(|c| c.average).fold(f64::INFINITY, f64::min);
    let passed = non_finite.is_none() && gain.is_none() && !curves.is_empty();
    let summary = match (&non_finite, gain) {
        (Some(e), _) => format!("non-finite integrand: {e}"),
        (None, Some(g)) => format!(
            "gains energy with F = 1: E = {:.10} ± {:.1e} > 1 at θo = {:.4}°, φo = {:.1}°",
            g.albedo, g.error_estimate, g.theta_o_deg, g.phi_o_deg
        ),
        (None, None) => {
            let c = &curves[0];
            let e0 = c.points.first().map_or(f64::NAN, |p| p.albedo);
            format!(
                "E(θo) ≤ 1 with F = 1: E_avg = {min_average:.6}, E = {e0:.6} at θo = {:.2}°, max {max_albedo:.6} at θo = {:.2}° (single-scattering loss 1 − E_avg = {:.2} %)",
                c.points.first().map_or(f64::NAN, |p| p.theta_o_deg),
                c.argmax_theta_o_deg,
                100.0 * (1.0 - min_average)
            )
        }
    };
    CheckReport {
        name: CheckName::WhiteFurnace,
        passed,
        summary,
        figures: Figures::WhiteFurnace(WhiteFurnaceFigures {
            distribution: m.describe(),
            curves,
            max_albedo,
            min_average,
            tolerance: tol,
            non_finite,
        }),
    }
}
