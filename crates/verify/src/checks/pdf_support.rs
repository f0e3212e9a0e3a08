//! `pdf_support`: pdf(wi, wo) > 0 wherever f_r(wi, wo)·cos θi > 0, and pdf ≥ 0 and finite
//! everywhere; and not NaN at the pairs of [`super::grazing`], whose directions graze the
//! horizon down to subnormal z.
//!
//! Where f·cos θi > 0 but the sampler can never go, importance sampling is biased: the
//! estimator misses that part of the integral whatever the number of samples. "f·cos θi > 0"
//! means above the zero floor ([`crate::tolerance`]: 1e-300, and 1e-15 of the model's largest
//! f·cos θi): far out in a sharp lobe, f·cos θi is subnormal where the pdf has underflowed to
//! 0, and that is rounding, not a hole in the support.

use brdf::{Brdf, Rgb};
use serde::Serialize;

use super::scan::scan_pairs;
use super::{CheckConfig, model_scale};
use super::{CheckName, CheckReport, Figures};
use crate::report::{NonFiniteValue, Pair};
use crate::tolerance::{Scale, Tolerances};

/// The property, for the scan of this check and for the property tests alike: the pdf finite
/// and ≥ 0, and > 0 where f·cos θi (largest channel) is above the zero floor. `Some` says
/// what is wrong.
pub fn violation(f_cos: Rgb, pdf: f64, scale: &Scale, tol: &Tolerances) -> Option<String> {
    if !pdf.is_finite() {
        return Some(format!("pdf = {pdf}"));
    }
    if pdf < 0.0 {
        return Some(format!("pdf = {pdf:e} < 0"));
    }
    let floor = tol.zero_floor(scale.f_cos_max);
    (pdf == 0.0 && f_cos.max_channel() > floor)
        .then(|| format!("f·cos θi = {f_cos:?} > {floor:e} but pdf = 0"))
}

/// The figures of `pdf_support`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PdfSupportFigures {
    /// Pairs where f·cos θi > 0 and pdf = 0.
    pub zero_pdf_pairs: usize,
    /// Pairs where pdf < 0.
    pub negative_pdf_pairs: usize,
    /// The violation with the largest f·cos θi (or the most negative pdf), if any.
    pub worst: Option<Pair>,
    /// f·cos θi (largest channel) there.
    pub worst_f_cos: Option<f64>,
    /// pdf there.
    pub worst_pdf: Option<f64>,
    /// Values of f·cos θi at or below this count as 0 (see the module documentation).
    pub zero_floor: f64,
    /// Pairs evaluated.
    pub pairs_evaluated: usize,
    /// The first non-finite pdf met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let scale = model_scale(model);
    let tol = &config.tolerances;
    let (bad, evaluated) =
        scan_pairs(model, config.random_pairs, config.seed ^ 0x50e7, |wi, wo| {
            let f_cos = model.eval_cos(wi, wo);
            let pdf = model.pdf(wi, wo);
            violation(f_cos, pdf, &scale, tol).map(|_| (wi, wo, f_cos.max_channel(), pdf))
        });
    let (grazing_nan, grazing) = super::grazing::first_violating_pair(|wi, wo| {
        super::grazing::pdf_violation(model.pdf(wi, wo)).is_some()
    });
    let evaluated = evaluated + grazing;
    let non_finite = bad
        .iter()
        .find(|b| !b.3.is_finite())
        .map(|b| NonFiniteValue::new("pdf", b.0, b.1, b.3))
        .or_else(|| grazing_nan.map(|(wi, wo)| NonFiniteValue::new("pdf", wi, wo, f64::NAN)));
    let zero = bad.iter().filter(|b| b.3 == 0.0).count();
    let negative = bad.iter().filter(|b| b.3 < 0.0).count();
    let worst = bad.iter().max_by(|a, b| {
        let key = |x: &(glam::DVec3, glam::DVec3, f64, f64)| if x.3 < 0.0 { -x.3 } else { x.2 };
        key(a).total_cmp(&key(b))
    });
    let passed = bad.is_empty() && non_finite.is_none();
    let summary = match (&non_finite, worst) {
        (Some(nf), _) => format!("non-finite pdf: {nf}"),
        (None, Some(w)) if negative > 0 && w.3 < 0.0 => {
            format!(
                "pdf < 0 at {negative} pairs, e.g. pdf = {:.4e} at {}",
                w.3,
                Pair::new(w.0, w.1)
            )
        }
        (None, Some(w)) => format!(
            "pdf = 0 where f·cos θi > 0 at {zero} of {evaluated} pairs, e.g. f·cos θi = {:.4e} at {}",
            w.2,
            Pair::new(w.0, w.1)
        ),
        (None, None) => format!(
            "pdf > 0 wherever f·cos θi > {:.0e} ({evaluated} pairs)",
            tol.zero_floor(scale.f_cos_max)
        ),
    };
    CheckReport {
        name: CheckName::PdfSupport,
        passed,
        summary,
        figures: Figures::PdfSupport(PdfSupportFigures {
            zero_pdf_pairs: zero,
            negative_pdf_pairs: negative,
            worst: worst.map(|w| Pair::new(w.0, w.1)),
            worst_f_cos: worst.map(|w| w.2),
            worst_pdf: worst.map(|w| w.3),
            zero_floor: tol.zero_floor(scale.f_cos_max),
            pairs_evaluated: evaluated,
            non_finite,
        }),
    }
}
