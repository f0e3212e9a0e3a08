//! `positivity`: f_r(wi, wo) ≥ 0 in every channel for every pair of directions.
//!
//! The minimum of f over a dense deterministic set of pairs (Fibonacci directions, near-pole
//! and near-horizon directions, rings around the lobe) plus random pairs, refined by a local
//! search around the worst pair. Any NaN or infinite value fails the check; and a NaN at the
//! pairs of [`super::grazing`], whose directions graze the horizon down to subnormal z.

use brdf::{Brdf, Rgb};
use glam::DVec3;
use serde::Serialize;

use super::scan::{refine_pair, scan_pairs};
use super::{CheckConfig, model_scale};
use super::{CheckName, CheckReport, Figures};
use crate::report::{NonFiniteValue, Pair};
use crate::tolerance::{Scale, Tolerances};

/// The property, for the scan of this check and for the property tests alike: every channel
/// of f finite and at least −`positivity` × the model's largest |f|. `Some` says what is wrong.
pub fn violation(f: Rgb, scale: &Scale, tol: &Tolerances) -> Option<String> {
    if !f.is_finite() {
        return Some(format!("f = {f:?} is not finite"));
    }
    let limit = -tol.positivity * scale.f_max;
    (f.min_channel() < limit).then(|| format!("f = {f:?} < 0 (below {limit:e})"))
}

/// The figures of `positivity`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PositivityFigures {
    /// The smallest value of any channel found.
    pub min_value: f64,
    /// Its channel (0 = red, 1 = green, 2 = blue).
    pub min_channel: usize,
    /// Where.
    pub worst: Pair,
    /// The largest |f| over the deterministic scan (the scale of the tolerance,
    /// [`super::model_scale`]).
    pub max_abs_value: f64,
    /// The check passes when `min_value ≥ −tolerance · max_abs_value`.
    pub tolerance: f64,
    /// Pairs evaluated in the scan (the local search comes on top).
    pub pairs_evaluated: usize,
    /// The first non-finite value met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    #[derive(Clone, Copy)]
    struct Seen {
        min: f64,
        wi: DVec3,
        wo: DVec3,
        nan: Option<f64>,
    }
    let (seen, evaluated) = scan_pairs(model, config.random_pairs, config.seed, |wi, wo| {
        let f = model.eval(wi, wo);
        let min = f.min_channel();
        let nan = f.0.iter().copied().find(|v| !v.is_finite());
        Some(Seen { min, wi, wo, nan })
    });
    let name = CheckName::Positivity;
    let (grazing_nan, grazing) = super::grazing::first_violating_pair(|wi, wo| {
        super::grazing::f_violation(model.eval(wi, wo)).is_some()
    });
    let evaluated = evaluated + grazing;
    let first_bad = seen
        .iter()
        .find(|s| s.nan.is_some())
        .map(|s| (s.wi, s.wo, s.nan.unwrap_or(f64::NAN)))
        .or_else(|| grazing_nan.map(|(wi, wo)| (wi, wo, f64::NAN)));
    if let Some(bad) = first_bad {
        let nf = NonFiniteValue::new("eval", bad.0, bad.1, bad.2);
        return CheckReport {
            name,
            passed: false,
            summary: format!("non-finite value: {nf}"),
            figures: Figures::Positivity(PositivityFigures {
                min_value: f64::NAN,
                min_channel: 0,
                worst: nf.at,
                max_abs_value: f64::NAN,
                tolerance: config.tolerances.positivity,
                pairs_evaluated: evaluated,
                non_finite: Some(nf),
            }),
        };
    }
    let scale = model_scale(model);
    let max_abs = scale.f_max;
    let worst = seen.iter().copied().min_by(|a, b| a.min.total_cmp(&b.min));
    let (min, channel, wi, wo, f) = match worst {
        Some(w) => {
            // Refine around the worst pair: maximize −min_channel f.
            let ((wi, wo), neg) =
                refine_pair((w.wi, w.wo), -w.min, 0.02, |a, b| -model.eval(a, b).min_channel());
            let f = model.eval(wi, wo);
            let channel = (0..3).min_by(|&i, &j| f[i].total_cmp(&f[j])).unwrap_or(0);
            (-neg, channel, wi, wo, f)
        }
        None => (0.0, 0, DVec3::Z, DVec3::Z, Rgb::ZERO),
    };
    let passed = violation(f, &scale, &config.tolerances).is_none();
    let at = Pair::new(wi, wo);
    let summary = if passed {
        format!("min f = {min:.3e} over {evaluated} pairs (at {at})")
    } else {
        format!("f < 0: min f = {min:.6e} (channel {channel}) at {at}")
    };
    CheckReport {
        name,
        passed,
        summary,
        figures: Figures::Positivity(PositivityFigures {
            min_value: min,
            min_channel: channel,
            worst: at,
            max_abs_value: max_abs,
            tolerance: config.tolerances.positivity,
            pairs_evaluated: evaluated,
            non_finite: None,
        }),
    }
}
