//! `sample_weight`: every draw of `sample(wo, u)` is consistent with `eval` and `pdf`:
//! `weight = f_r(wi, wo)·cos θi / pdf`, `pdf(wi, wo) = sample.pdf`, `wi` a unit vector of the
//! upper hemisphere, pdf > 0 and finite (Mitsuba users asked for this check: its chi-square
//! test never looks at `eval`); and no NaN in the draws at the grazing outgoing directions of
//! [`super::grazing`] (z down to 5e-324), where an infinite weight is allowed.

use brdf::batch::{Directions, RgbBatch, SampleBatch, Uniforms};
use brdf::{Brdf, BrdfSample, Rgb};
use glam::{DVec2, DVec3};
use rand::RngExt;
use rayon::prelude::*;
use serde::Serialize;

use super::CheckConfig;
use super::{CheckName, CheckReport, Figures};
use crate::report::{Direction, NonFiniteValue};
use crate::shared::relative_difference;
use crate::tolerance::Tolerances;

/// The worst draw of `sample_weight`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorstDraw {
    /// The outgoing direction.
    pub wo: Direction,
    /// The uniform numbers.
    pub u: [f64; 2],
    /// The drawn direction.
    pub wi: Direction,
    /// What is wrong with it.
    pub problem: String,
}

/// The figures of `sample_weight`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SampleWeightFigures {
    /// Largest |weight − f·cos θi/pdf| / max(·) over draws and channels.
    pub max_weight_relative_error: f64,
    /// Largest |sample.pdf − pdf(wi, wo)| / max(·).
    pub max_pdf_relative_error: f64,
    /// Draws that returned a direction that is not a unit vector of the upper hemisphere, or a
    /// density that is not positive and finite.
    pub invalid_draws: usize,
    /// The check passes when both errors are ≤ tolerance and no draw is invalid.
    pub tolerance: f64,
    /// Draws made (over all outgoing directions).
    pub draws: usize,
    /// Draws that returned `None`.
    pub failed_draws: usize,
    /// The worst draw, if any was inconsistent.
    pub worst: Option<WorstDraw>,
    /// The first non-finite value met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// One draw of `sample(wo, u)` examined.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    /// The outgoing direction.
    pub wo: DVec3,
    /// The uniform numbers.
    pub u: DVec2,
    /// The drawn direction.
    pub wi: DVec3,
    /// Largest |weight − f·cos θi/pdf| / max(·) over channels (values under the zero floor of
    /// the weight counting as equal).
    pub weight_err: f64,
    /// |sample.pdf − pdf(wi, wo)| / max(·).
    pub pdf_err: f64,
    /// What makes the draw invalid, if anything: a direction that is not a unit vector above
    /// the horizon, a density that is not positive and finite, a non-finite value.
    pub invalid: Option<String>,
    /// The first non-finite value met, if any.
    pub non_finite: Option<NonFiniteValue>,
}

/// The property, for this check's draws and for the property tests alike: a valid draw whose
/// weight and pdf agree with f·cos θi/pdf and pdf(wi, wo) to `consistency`. `Some` says what
/// is wrong.
pub fn violation(d: &Draw, tol: &Tolerances) -> Option<String> {
    if let Some(why) = &d.invalid {
        return Some(why.clone());
    }
    if d.weight_err > tol.consistency || d.weight_err.is_nan() {
        return Some(format!(
            "weight differs from f·cos θi/pdf by {:.3e} (relative)",
            d.weight_err
        ));
    }
    (d.pdf_err > tol.consistency || d.pdf_err.is_nan())
        .then(|| format!("sample.pdf differs from pdf(wi, wo) by {:.3e} (relative)", d.pdf_err))
}

/// Draws `sample(wo, u)` and compares it with `eval` and `pdf`; `None` when the draw fails.
pub fn examine(model: &dyn Brdf, wo: DVec3, u: DVec2, tol: &Tolerances) -> Option<Draw> {
    let s = model.sample(wo, u)?;
    examine_drawn(wo, u, s, model.pdf(s.wi, wo), model.eval_cos(s.wi, wo), tol)
}

/// Every draw of `model` at `wo` from the pairs `us`, examined; the failed draws are left out.
/// The draws, densities and values come from the batch methods (bit for bit the scalar calls):
/// `sample_many`, then `pdf_many` and `eval_cos_many` at the drawn directions.
fn examine_all(model: &dyn Brdf, wo: DVec3, us: &[DVec2], tol: &Tolerances) -> Vec<Draw> {
    let u: Uniforms = us.iter().copied().collect();
    let mut drawn = SampleBatch::default();
    model.sample_many(wo, &u, &mut drawn);
    let kept: Vec<usize> = (0..us.len()).filter(|&i| drawn.valid[i]).collect();
    let wi: Directions = kept.iter().map(|&i| drawn.wi.get(i)).collect();
    let (mut pdf, mut f_cos) = (Vec::new(), RgbBatch::default());
    model.pdf_many(wo, &wi, &mut pdf);
    model.eval_cos_many(wo, &wi, &mut f_cos);
    kept.iter()
        .enumerate()
        .filter_map(|(j, &i)| {
            let s = drawn.get(i)?;
            examine_drawn(wo, us[i], s, pdf[j], f_cos.get(j), tol)
        })
        .collect()
}

/// One drawn sample compared with the density and value at its direction.
fn examine_drawn(
    wo: DVec3,
    u: DVec2,
    s: BrdfSample,
    pdf: f64,
    f_cos: Rgb,
    tol: &Tolerances,
) -> Option<Draw> {
    let mut d =
        Draw { wo, u, wi: s.wi, weight_err: 0.0, pdf_err: 0.0, invalid: None, non_finite: None };
    if !s.wi.is_finite() || !s.pdf.is_finite() || !s.weight.is_finite() {
        let v = if !s.pdf.is_finite() { s.pdf } else { f64::NAN };
        d.non_finite = Some(NonFiniteValue::new("sample", s.wi, wo, v));
        d.invalid = Some("non-finite direction, pdf or weight".into());
        return Some(d);
    }
    if (s.wi.length() - 1.0).abs() > 1e-9 {
        d.invalid = Some(format!("|wi| = {}", s.wi.length()));
    } else if s.wi.z <= 0.0 {
        d.invalid = Some(format!("wi below the horizon (z = {:e})", s.wi.z));
    } else if s.pdf <= 0.0 {
        d.invalid = Some(format!("sample.pdf = {:e}", s.pdf));
    }
    if !pdf.is_finite() || !f_cos.is_finite() {
        d.non_finite = Some(NonFiniteValue::new(
            if pdf.is_finite() { "eval" } else { "pdf" },
            s.wi,
            wo,
            if pdf.is_finite() { f64::NAN } else { pdf },
        ));
        d.invalid = Some("non-finite eval or pdf at the drawn direction".into());
        return Some(d);
    }
    d.pdf_err = relative_difference(s.pdf, pdf, tol.zero_absolute);
    let floor = tol.zero_floor(s.weight.max_channel().abs());
    for c in 0..3 {
        let expected = f_cos[c] / s.pdf;
        d.weight_err = d.weight_err.max(relative_difference(s.weight[c], expected, floor));
    }
    Some(d)
}

/// Random draws at each grazing outgoing direction, besides the 25 edge pairs of u.
const GRAZING_RANDOM_DRAWS: usize = 39;

/// How bad a draw is, for choosing the worst: ∞ when invalid, else its larger error.
fn badness(d: &Draw) -> f64 {
    if d.invalid.is_some() { f64::INFINITY } else { d.weight_err.max(d.pdf_err) }
}

/// The draws at one outgoing direction, reduced.
struct DirectionSummary {
    made: usize,
    failed: usize,
    max_weight_err: f64,
    max_pdf_err: f64,
    invalid: usize,
    non_finite: Option<NonFiniteValue>,
    worst: Option<Draw>,
}

impl DirectionSummary {
    fn of(draws: Vec<Draw>, made: usize) -> DirectionSummary {
        let failed = made - draws.len();
        let max_weight_err = draws.iter().map(|d| d.weight_err).fold(0.0, f64::max);
        let max_pdf_err = draws.iter().map(|d| d.pdf_err).fold(0.0, f64::max);
        let invalid = draws.iter().filter(|d| d.invalid.is_some()).count();
        let non_finite = draws.iter().find_map(|d| d.non_finite.clone());
        let worst = draws.into_iter().max_by(|a, b| badness(a).total_cmp(&badness(b)));
        DirectionSummary { made, failed, max_weight_err, max_pdf_err, invalid, non_finite, worst }
    }
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let mut wos = crate::directions::hemisphere_set(24);
    wos.extend(crate::directions::edge_set());
    wos.extend(config.outgoing_directions(model));
    let n = config.weight_draws;
    let edges = [0.0, 1e-12, 0.5, 1.0 - 1e-12, brdf::warp::ONE_MINUS_EPSILON];
    // The 25 pairs of these u, drawn at every outgoing direction before the random ones.
    let edge_us: Vec<DVec2> =
        edges.iter().flat_map(|&a| edges.iter().map(move |&b| DVec2::new(a, b))).collect();
    // Each direction's draws are reduced where they are made (the largest errors, the
    // invalid count, the first non-finite value, the worst draw): 330 000 draws kept whole
    // took 50 MB, and their allocation a third of the check's time.
    let results: Vec<DirectionSummary> = wos
        .par_iter()
        .enumerate()
        .map(|(k, &wo)| {
            let mut rng = crate::shared::chunk_rng(config.seed, k as u64, 0);
            let mut us = edge_us.clone();
            us.extend((0..n).map(|_| DVec2::new(rng.random(), rng.random())));
            let draws = examine_all(model, wo, &us, &config.tolerances);
            DirectionSummary::of(draws, us.len())
        })
        .collect();
    let draws_made = results.iter().map(|r| r.made).sum::<usize>();
    let failed = results.iter().map(|r| r.failed).sum::<usize>();
    let tol = config.tolerances.consistency;
    let max_w = results.iter().map(|r| r.max_weight_err).fold(0.0, f64::max);
    let max_p = results.iter().map(|r| r.max_pdf_err).fold(0.0, f64::max);
    let invalid = results.iter().map(|r| r.invalid).sum::<usize>();
    let non_finite = results.iter().find_map(|r| r.non_finite.clone());
    // The last of the equally worst draws in the order they were made, as one pass over all
    // draws would pick it (`max_by` keeps the last maximum).
    let worst = results
        .iter()
        .filter_map(|r| r.worst.as_ref())
        .max_by(|a, b| badness(a).total_cmp(&badness(b)))
        .and_then(|d| {
            violation(d, &config.tolerances).map(|problem| WorstDraw {
                wo: d.wo.into(),
                u: [d.u.x, d.u.y],
                wi: d.wi.into(),
                problem,
            })
        });
    // Draws at the grazing outgoing directions (z down to 5e-324), for a NaN alone (an
    // infinite weight can be the rounded value there): the 25 edge pairs of u and 39 more.
    let mut rng = crate::shared::chunk_rng(config.seed, u64::MAX, 1);
    let mut grazing_us = edge_us.clone();
    grazing_us.extend((0..GRAZING_RANDOM_DRAWS).map(|_| DVec2::new(rng.random(), rng.random())));
    let grazing_wos = super::grazing::directions();
    let grazing_nan = grazing_wos.par_iter().find_map_first(|&wo| {
        grazing_us.iter().find_map(|&u| {
            let s = model.sample(wo, u)?;
            super::grazing::sample_violation(&s).map(|p| (wo, u, s, p))
        })
    });
    let draws_made = draws_made + grazing_wos.len() * grazing_us.len();
    let non_finite = non_finite.or_else(|| {
        grazing_nan.as_ref().map(|(wo, _, s, _)| NonFiniteValue::new("sample", s.wi, *wo, f64::NAN))
    });
    let worst = worst.or_else(|| {
        grazing_nan.map(|(wo, u, s, problem)| WorstDraw {
            wo: wo.into(),
            u: [u.x, u.y],
            wi: s.wi.into(),
            problem,
        })
    });
    let passed = worst.is_none() && non_finite.is_none();
    let summary = match &worst {
        None => format!(
            "{draws_made} draws: weight error ≤ {max_w:.2e}, pdf error ≤ {max_p:.2e} ({failed} failed draws)"
        ),
        Some(w) => {
            format!("{}: wo {}, u = ({:.6}, {:.6}) → wi {}", w.problem, w.wo, w.u[0], w.u[1], w.wi)
        }
    };
    CheckReport {
        name: CheckName::SampleWeight,
        passed,
        summary,
        figures: Figures::SampleWeight(SampleWeightFigures {
            max_weight_relative_error: max_w,
            max_pdf_relative_error: max_p,
            invalid_draws: invalid,
            tolerance: tol,
            draws: draws_made,
            failed_draws: failed,
            worst,
            non_finite,
        }),
    }
}
