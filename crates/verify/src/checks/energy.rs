//! `energy_conservation`: the directional albedo ρ(wo) = ∫ f_r cos θi dωi ≤ 1 for every wo,
//! per channel, its maximum located by a search ([`crate::albedo::max_albedo`]).

use brdf::Brdf;
use serde::Serialize;

use super::CheckConfig;
use crate::albedo::{Albedo, max_albedo};
use crate::report::{CheckName, CheckReport, Figures, NonFiniteValue};

/// One point of the albedo scan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AlbedoPoint {
    /// θo in degrees.
    pub theta_o_deg: f64,
    /// φo in degrees.
    pub phi_o_deg: f64,
    /// ρ per channel.
    pub albedo: [f64; 3],
}

impl From<&Albedo> for AlbedoPoint {
    fn from(a: &Albedo) -> Self {
        AlbedoPoint {
            theta_o_deg: a.theta_o.to_degrees(),
            phi_o_deg: a.phi_o.to_degrees(),
            albedo: a.channels,
        }
    }
}

/// The figures of `energy_conservation`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnergyFigures {
    /// The largest albedo over outgoing directions and channels.
    pub max_albedo: f64,
    /// θo of the maximum, degrees.
    pub argmax_theta_o_deg: f64,
    /// φo of the maximum, degrees.
    pub argmax_phi_o_deg: f64,
    /// ρ per channel at the maximum.
    pub albedo_at_max: [f64; 3],
    /// The integration error estimate of the maximum (cross-checked).
    pub error_estimate: f64,
    /// Whether that integral met its target (false: it ran out of its evaluation budget, and
    /// `error_estimate` is the engine's estimate of how far it got).
    pub converged: bool,
    /// The check passes when `max_albedo + error_estimate ≤ 1 + tolerance`.
    pub tolerance: f64,
    /// The coarse scan the search started from.
    pub scan: Vec<AlbedoPoint>,
    /// Albedos computed.
    pub albedos_computed: usize,
    /// The first non-finite integrand met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let tol = config.energy_tolerance;
    match max_albedo(model, &config.integration) {
        Err(e) => {
            let nf = NonFiniteValue::new("f·cos θi", e.wi, e.wo, e.value);
            CheckReport {
                name: CheckName::EnergyConservation,
                passed: false,
                summary: format!("non-finite integrand: {nf}"),
                figures: Figures::Energy(EnergyFigures {
                    max_albedo: f64::NAN,
                    argmax_theta_o_deg: f64::NAN,
                    argmax_phi_o_deg: f64::NAN,
                    albedo_at_max: [f64::NAN; 3],
                    error_estimate: f64::NAN,
                    converged: false,
                    tolerance: tol,
                    scan: Vec::new(),
                    albedos_computed: 0,
                    non_finite: Some(nf),
                }),
            }
        }
        Ok(m) => {
            let max = m.at.max_channel();
            let passed = max + m.at.error_estimate <= 1.0 + tol;
            let (t, p) = (m.at.theta_o.to_degrees(), m.at.phi_o.to_degrees());
            let error = m.at.error_estimate;
            // A result that ran out of its evaluation budget says so: its ± is the engine's
            // estimate, not a target it met.
            let converged = if m.at.converged { "" } else { ", not converged" };
            let summary = if passed {
                format!(
                    "max albedo {max:.10} at θo = {t:.4}°, φo = {p:.2}° (± {error:.1e}{converged})"
                )
            } else if max > 1.0 + tol {
                format!(
                    "gains energy: max albedo {max:.10} > 1 at θo = {t:.4}°, φo = {p:.2}° (± {error:.1e}{converged})"
                )
            } else {
                format!(
                    "cannot show ρ ≤ 1: max albedo {max:.10} ± {error:.1e}{converged} at θo = {t:.4}°, φo = {p:.2}° reaches past 1 + {tol:.0e}"
                )
            };
            CheckReport {
                name: CheckName::EnergyConservation,
                passed,
                summary,
                figures: Figures::Energy(EnergyFigures {
                    max_albedo: max,
                    argmax_theta_o_deg: t,
                    argmax_phi_o_deg: p,
                    albedo_at_max: m.at.channels,
                    error_estimate: m.at.error_estimate,
                    converged: m.at.converged,
                    tolerance: tol,
                    scan: m.scan.iter().map(AlbedoPoint::from).collect(),
                    albedos_computed: m.albedos_computed,
                    non_finite: None,
                }),
            }
        }
    }
}
