//! `energy_conservation`: the directional albedo ρ(wo) = ∫ f_r cos θi dωi ≤ 1 for every wo,
//! per channel, its maximum located by a search ([`crate::albedo::max_albedo`]): a dense scan
//! of outgoing directions (a gain covering a cone of 1.6° cannot hide between its points),
//! every scan point within its error of 1 + tolerance settled by more accurate integrals, the
//! maximum refined from the scan's best local maxima and computed by the engine. A symmetry
//! the model declares narrows the scan to its domain once it is checked on pairs of
//! directions ([`super::symmetry`]); a claim that does not hold fails the check, and the whole
//! hemisphere is scanned.

use brdf::Brdf;
use serde::Serialize;

use super::CheckConfig;
use super::symmetry::{self, SymmetryFigures};
use super::{CheckName, CheckReport, Figures};
use crate::albedo::{Albedo, ScanSet, max_albedo_on};
use crate::report::NonFiniteValue;
use crate::tolerance::Tolerances;

/// The property, for this check's maximum and for the property tests' albedos alike: ρ plus
/// its error estimate at most 1 + `energy` in every channel. `Some` says what is wrong.
pub fn violation(a: &Albedo, tol: &Tolerances) -> Option<String> {
    let (max, error) = (a.max_channel(), a.error_estimate);
    if !max.is_finite() || !error.is_finite() {
        return Some(format!("albedo {:?} ± {error:e} is not finite", a.channels));
    }
    (max + error > 1.0 + tol.energy).then(|| {
        let why = if max > 1.0 + tol.energy { "> 1" } else { "cannot be shown ≤ 1" };
        format!("albedo {:?} ± {error:.1e} {why} (tolerance {:.0e})", a.channels, tol.energy)
    })
}

/// One point of the albedo scan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AlbedoPoint {
    /// θo in degrees.
    pub theta_o_deg: f64,
    /// φo in degrees.
    pub phi_o_deg: f64,
    /// ρ per channel.
    pub albedo: [f64; 3],
    /// The bound on the error of the largest channel.
    pub error_estimate: f64,
}

impl From<&Albedo> for AlbedoPoint {
    fn from(a: &Albedo) -> Self {
        AlbedoPoint {
            theta_o_deg: a.theta_o.to_degrees(),
            phi_o_deg: a.phi_o.to_degrees(),
            albedo: a.channels,
            error_estimate: a.error_estimate,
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
    /// The check passes when `max_albedo + error_estimate ≤ 1 + tolerance` and every scan
    /// point is shown below 1 + tolerance.
    pub tolerance: f64,
    /// The scan the search started from, every point as settled.
    pub scan: Vec<AlbedoPoint>,
    /// Every direction of the hemisphere (of θo for isotropic models) lies within this angle
    /// of a scan point, in degrees: a gain covering a cone of this half-angle is seen.
    pub scan_covering_deg: f64,
    /// Scan points shown above 1 + tolerance.
    pub scan_gains: usize,
    /// Scan points that could be shown neither below nor above 1 + tolerance.
    pub scan_undecided: Vec<AlbedoPoint>,
    /// Albedos computed.
    pub albedos_computed: usize,
    /// The symmetry the model declares, and its check: the scan covers the claim's domain
    /// only when it holds.
    pub symmetry: Box<SymmetryFigures>,
    /// The first non-finite integrand met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let tol = config.tolerances.energy;
    let symmetry = symmetry::check(model, &config.tolerances);
    let set = ScanSet::for_symmetry(if symmetry.holds {
        symmetry.declared
    } else {
        crate::albedo::Symmetry::None
    });
    // A claim that is false is reported first: the albedos are then the whole hemisphere's.
    let claim = (!symmetry.holds).then(|| {
        let values = symmetry
            .values
            .map_or(String::new(), |(a, b)| format!(": f = {:?} but {:?} at the image", a, b));
        let at = symmetry.worst.map_or(String::new(), |(p, q)| format!(" ({p} against {q})"));
        format!(
            "the declared {} symmetry does not hold{values}{at}; the whole hemisphere scanned: ",
            symmetry.declared.as_str()
        )
    });
    let claim_text = claim.unwrap_or_default();
    match max_albedo_on(model, set, &config.integration, 1.0 + tol) {
        Err(e) => {
            let nf = NonFiniteValue::new("f·cos θi", e.wi, e.wo, e.value);
            CheckReport {
                name: CheckName::EnergyConservation,
                passed: false,
                summary: format!("{claim_text}non-finite integrand: {nf}"),
                figures: Figures::Energy(EnergyFigures {
                    max_albedo: f64::NAN,
                    argmax_theta_o_deg: f64::NAN,
                    argmax_phi_o_deg: f64::NAN,
                    albedo_at_max: [f64::NAN; 3],
                    error_estimate: f64::NAN,
                    converged: false,
                    tolerance: tol,
                    scan: Vec::new(),
                    scan_covering_deg: f64::NAN,
                    scan_gains: 0,
                    scan_undecided: Vec::new(),
                    albedos_computed: 0,
                    symmetry: Box::new(symmetry),
                    non_finite: Some(nf),
                }),
            }
        }
        Ok(m) => {
            let max = m.at.max_channel();
            let (t, p) = (m.at.theta_o.to_degrees(), m.at.phi_o.to_degrees());
            let error = m.at.error_estimate;
            // A result that ran out of its evaluation budget says so: its ± is the engine's
            // estimate, not a target it met.
            let converged = if m.at.converged { "" } else { ", not converged" };
            let conserves = violation(&m.at, &config.tolerances).is_none()
                && m.gains == 0
                && m.undecided.is_empty();
            let passed = conserves && symmetry.holds;
            let summary = claim_text
                + &if conserves {
                    format!(
                        "max albedo {max:.10} at θo = {t:.4}°, φo = {p:.2}° (± {error:.1e}{converged})"
                    )
                } else if max > 1.0 + tol || m.gains > 0 {
                    format!(
                        "gains energy: max albedo {max:.10} > 1 at θo = {t:.4}°, φo = {p:.2}° (± {error:.1e}{converged})"
                    )
                } else if let Some(u) = m.undecided.first() {
                    format!(
                        "cannot show ρ ≤ 1: {} scan directions within their error of 1 + {tol:.0e}, e.g. ρ = {:.10} ± {:.1e} at θo = {:.4}°, φo = {:.2}° (max albedo {max:.10} ± {error:.1e}{converged} at θo = {t:.4}°, φo = {p:.2}°)",
                        m.undecided.len(),
                        u.max_channel(),
                        u.error_estimate,
                        u.theta_o.to_degrees(),
                        u.phi_o.to_degrees()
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
                    scan_covering_deg: m.scan_covering.to_degrees(),
                    scan_gains: m.gains,
                    scan_undecided: m.undecided.iter().map(AlbedoPoint::from).collect(),
                    albedos_computed: m.albedos_computed,
                    symmetry: Box::new(symmetry),
                    non_finite: None,
                }),
            }
        }
    }
}
