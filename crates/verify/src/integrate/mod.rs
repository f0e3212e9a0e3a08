//! Deterministic integration of functions of direction over the sphere or the upper
//! hemisphere.
//!
//! Built on the `quadrature` crate's 1-D rules (0.1.2: at most 385 or 257 evaluations per
//! call, an absolute tolerance only, non-finite values replaced by 0), with their pitfalls
//! designed around:
//!
//! - **Kinks and peaks.** Nested (θ, φ) integration without splitting stalls at 1e-6, and a
//!   narrow peak inside a panel silently returns ~0. The engine integrates in the lobe's own
//!   frame ([`LobeHint`] from [`brdf::Brdf::lobe`], or found by a scan when the integrand gives
//!   none), ends its inner panels exactly at the horizon — and, for an elongated lobe
//!   ([`brdf::Elongation`]), on its long axis, where every circle about the axis crosses the
//!   lobe's ridge — and breaks its outer panels at the horizon kinks and at geometric
//!   multiples of the lobe width (see the `sphere` module).
//! - **Evaluation cap.** A panel whose rule misses its target is bisected.
//! - **Absolute tolerance only.** A coarse pre-pass estimates ∫|g|, and the targets are that
//!   times the relative tolerance; a second pass runs when the estimate was off.
//! - **Non-finite values become 0.** Every evaluation goes through a trap: a NaN or ±∞
//!   integrand is an [`Err`] naming the direction, never a number.
//! - **Advisory error estimates.** The integral is computed twice, with the double-exponential
//!   and the Clenshaw–Curtis rules on their own adaptive panels; the reported error is the
//!   larger of their difference and the primary rule's own estimate. By default
//!   ([`CrossCheck::Auto`]) the second pass runs only where it can change the answer: when the
//!   panels were not placed by the model's own lobe hint (peak discovery, or no hint), or when
//!   the primary's estimate is not at least ten times inside the target, or some panel spent
//!   its bisections. A model-hinted primary that is comfortably converged has nothing the
//!   second rule would add to the verdict (measured in `docs/performance.md`).
//! - **Inner errors.** Where some inner (φ) integral missed its target — a kink no panel
//!   follows, a spent budget — a pass's estimate is the outer rule's plus the inner rules' own
//!   estimates integrated over the outer variable: the outer rule alone sees only how smooth
//!   the inner values are, not how wrong. Without it, Ashikhmin–Shirley (100, 1000), whose
//!   kink at θi = θo crosses the inner panels, reported 0.43261954983 ± 9.8e-11 at θo = 60°
//!   where its error is 4.6e-10 (the finest cells and `scipy`'s nested `quad` agree on
//!   0.4326195502937), and ± 4e-13 without the cross-check, 766 times short.
//!
//! ```
//! use verify::integrate::{integrate, Domain, IntegrationConfig};
//! // ∫ over the hemisphere of cos θ = π (the Lambertian normalization 1/π).
//! let r = integrate(&|w: glam::DVec3| w.z, Domain::UpperHemisphere, None, &IntegrationConfig::default())?;
//! assert!((r.value - std::f64::consts::PI).abs() < 1e-12 && r.converged);
//! # Ok::<(), verify::integrate::NonFinite>(())
//! ```

mod cells;
mod gauss;
mod grid;
mod line;
mod peak;
mod sphere;
mod trap;

pub(crate) use cells::{CellAccuracy, Cells, integrate_cells};
pub(crate) use gauss::{
    clenshaw_curtis_5, clenshaw_curtis_9, gauss_legendre, pair as gauss_pair, six_point,
};
pub use grid::integrate_grid;
pub(crate) use line::integrate_line_until;
pub use line::{LineEstimate, Rule, integrate_line, integrate_panels, support_panels};
use line::{inside, integrate_panels_until};
pub(crate) use peak::discover as discover_peak;
pub(crate) use peak::{PeakSearch, find_lobe};
pub(crate) use sphere::{LobeFrame, Region};
pub use trap::NonFinite;
pub(crate) use trap::Trap;

use brdf::{IncidentGrid, LobeHint};
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

/// The set of directions integrated over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Domain {
    /// All directions (4π sr).
    Sphere,
    /// The directions with `w.z > 0` (2π sr).
    UpperHemisphere,
    /// The directions with `w.z < 0` (2π sr).
    LowerHemisphere,
}

impl Domain {
    /// The solid angle of the domain.
    pub fn solid_angle(self) -> f64 {
        match self {
            Domain::Sphere => 4.0 * std::f64::consts::PI,
            Domain::UpperHemisphere | Domain::LowerHemisphere => std::f64::consts::TAU,
        }
    }
}

/// When the integration engine runs its cross-check pass (the integral again with the other
/// rule, the difference folded into the error estimate).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossCheck {
    /// Only where it can change the answer: the lobe frame was not given by the model's hint
    /// (peak discovery or none), or the primary pass exhausted a panel, or its own error
    /// estimate is above a tenth of the target ([`CROSS_CHECK_MARGIN`]).
    #[default]
    Auto,
    /// Always (twice the work or more).
    Always,
    /// Never: the error estimate is the primary rule's own.
    Never,
}

impl std::str::FromStr for CrossCheck {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(CrossCheck::Auto),
            "always" => Ok(CrossCheck::Always),
            "never" => Ok(CrossCheck::Never),
            other => Err(format!("unknown cross-check policy `{other}` (auto, always, never)")),
        }
    }
}

/// Under [`CrossCheck::Auto`] the cross-check is skipped only when the primary's own error
/// estimate is at most this fraction of the allowed error.
pub const CROSS_CHECK_MARGIN: f64 = 0.1;

/// How accurately and how an integral is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegrationConfig {
    /// The target error relative to ∫|g|.
    pub rel_tol: f64,
    /// An absolute floor under the target (for integrals that are 0).
    pub abs_tol: f64,
    /// The primary rule.
    pub rule: Rule,
    /// When to compute the integral a second time with the other rule and report the
    /// difference.
    pub cross_check: CrossCheck,
    /// How many times a 1-D panel may be bisected.
    pub max_depth: u32,
    /// Without a hint, scan the integrand for a peak and split around it.
    pub discover_peak: bool,
    /// Integrate the outer panels in parallel (rayon).
    pub parallel: bool,
    /// The most integrand evaluations one pass may spend before it stops bisecting (the
    /// result is then marked `exhausted` and its error estimate says how good it is): kinks
    /// that no panel follows, as in interpolated tables, would otherwise cost without bound.
    /// Panels already begun are finished, so a pass that never converges (nearest-bin
    /// measured data) spends several times this: 5× at the default budget and 100–150× at a
    /// hundredth of it on MERL data (each outer point of a begun panel gets its inner integral).
    pub max_evaluations: u64,
}

impl Default for IntegrationConfig {
    fn default() -> Self {
        IntegrationConfig {
            rel_tol: 1e-11,
            abs_tol: 1e-15,
            rule: Rule::ClenshawCurtis,
            cross_check: CrossCheck::Auto,
            max_depth: 12,
            discover_peak: true,
            parallel: true,
            max_evaluations: 2_000_000,
        }
    }
}

impl IntegrationConfig {
    /// The same configuration without the cross-check pass (half the work; for searches whose
    /// final value is cross-checked separately).
    pub fn without_cross_check(self) -> Self {
        IntegrationConfig { cross_check: CrossCheck::Never, ..self }
    }

    /// The same configuration with another relative tolerance.
    pub fn with_rel_tol(self, rel_tol: f64) -> Self {
        IntegrationConfig { rel_tol, ..self }
    }
}

/// An integral with its error estimate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Integral {
    /// The value (from the primary rule).
    pub value: f64,
    /// The larger of the primary rule's own estimate (with its inner integrals' estimates
    /// where one of them missed its target) and the difference from the cross-check.
    pub error_estimate: f64,
    /// The value given by the cross-check rule, when it ran.
    pub cross_check: Option<f64>,
    /// Integrand evaluations, both passes and the peak scan included.
    pub evaluations: u64,
    /// True when `error_estimate` is within the requested tolerance (and, without a
    /// cross-check, every panel met its target).
    pub converged: bool,
    /// True when some panel of the primary pass still missed its target at the maximum
    /// bisection depth (an unaligned kink or discontinuity); the cross-check then says how
    /// much that matters.
    pub exhausted: bool,
}

impl Integral {
    /// The error estimate relative to |value| (∞ for a zero value with a non-zero error).
    pub fn relative_error(&self) -> f64 {
        if self.error_estimate == 0.0 { 0.0 } else { self.error_estimate / self.value.abs() }
    }
}

/// ∫ g(w) dω over `domain`.
///
/// `hint` is the lobe of `g` (for a BRDF, [`brdf::Brdf::lobe`]); without one the integrand is
/// scanned for a peak (when `config.discover_peak`). A non-finite value of `g` anywhere the
/// engine looks is an error carrying the direction.
pub fn integrate<F>(
    g: &F,
    domain: Domain,
    hint: Option<LobeHint>,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite>
where
    F: Fn(DVec3) -> f64 + Sync + ?Sized,
{
    let mut evaluations = 0;
    let hinted = hint.is_some();
    // A model's own hint aligns the panels with its kinks; without one, the inner panels are
    // also cut at the edges of the integrand's support.
    let split_support = hint.is_none();
    let hint = match hint {
        Some(h) => Some(h),
        None if config.discover_peak => {
            let trap = Trap::new(g);
            let found = peak::discover(&trap, domain);
            evaluations += trap.evaluations();
            if let Some(bad) = trap.tripped() {
                return Err(bad);
            }
            found
        }
        None => None,
    };
    let frame = LobeFrame::new(hint.map_or(DVec3::Z, |h| h.axis));
    let width = hint.map(|h| h.width);
    // An elongated lobe peaks along its long axis on every circle about its axis: the inner
    // panels end there, both ways.
    let peaks: Vec<f64> = hint
        .and_then(|h| h.elongation)
        .map(|e| {
            let (s, t, _) = frame.basis();
            let psi = e.direction.dot(t).atan2(e.direction.dot(s));
            vec![psi, psi + std::f64::consts::PI]
        })
        .unwrap_or_default();
    let regions: &[Region] = match domain {
        Domain::Sphere => &[Region::Upper, Region::Lower],
        Domain::UpperHemisphere => &[Region::Upper],
        Domain::LowerHemisphere => &[Region::Lower],
    };
    let plan: Vec<(Region, Vec<f64>)> =
        regions.iter().map(|&r| (r, frame.alpha_breaks(r, width))).collect();

    let (panels, n) = coarse_panels(g, &frame, &peaks, &plan)?;
    evaluations += n;
    let magnitude: f64 = panels.iter().map(|p| p.magnitude).sum();
    let mut target = (config.rel_tol * magnitude).max(config.abs_tol);
    let mut primary =
        nested(g, &frame, &peaks, &panels, target, config.rule, split_support, config)?;
    evaluations += primary.evaluations;
    let wanted = (config.rel_tol * primary.value.abs()).max(config.abs_tol);
    if target > 2.0 * wanted {
        // The coarse pass overestimated the integral: redo with the right target.
        target = wanted;
        primary = nested(g, &frame, &peaks, &panels, target, config.rule, split_support, config)?;
        evaluations += primary.evaluations;
    }
    let mut error = primary.error;
    let allowed = (config.rel_tol * primary.value.abs()).max(config.abs_tol);
    let run_cross_check = match config.cross_check {
        CrossCheck::Always => true,
        CrossCheck::Never => false,
        CrossCheck::Auto => {
            let comfortable = primary.error <= CROSS_CHECK_MARGIN * allowed; // false for NaN
            !hinted || primary.exhausted || !comfortable
        }
    };
    let cross_check = if run_cross_check {
        let other =
            nested(g, &frame, &peaks, &panels, target, config.rule.other(), split_support, config)?;
        evaluations += other.evaluations;
        error = error.max((other.value - primary.value).abs());
        Some(other.value)
    } else {
        None
    };
    Ok(Integral {
        value: primary.value,
        error_estimate: error,
        cross_check,
        evaluations,
        converged: error <= allowed && (run_cross_check || !primary.exhausted),
        exhausted: primary.exhausted,
    })
}

/// [`integrate`], and when that did not converge, again in the local frame without a hint or
/// a peak scan (axis = normal); the result with the smaller error estimate is returned (the
/// evaluations of both are counted).
///
/// Tables and other piecewise models have their kinks and jumps along lines of constant θ and
/// φ of the local frame, which a lobe frame crosses everywhere.
pub fn integrate_robust<F>(
    g: &F,
    domain: Domain,
    hint: Option<LobeHint>,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite>
where
    F: Fn(DVec3) -> f64 + Sync + ?Sized,
{
    let first = integrate(g, domain, hint, config)?;
    if first.converged {
        return Ok(first);
    }
    let local = IntegrationConfig { discover_peak: false, ..*config };
    let second = integrate(g, domain, None, &local)?;
    let evaluations = first.evaluations + second.evaluations;
    let best = if second.error_estimate < first.error_estimate { second } else { first };
    Ok(Integral { evaluations, ..best })
}

/// ∫ g dω over `domain` on the cells of the model's [`IncidentGrid`] when it has one (the upper
/// hemisphere by [`integrate_grid`], the lower one, where models are 0, by [`integrate`] in the
/// local frame), and by `otherwise` when it has none.
pub fn integrate_on_grid_or<F>(
    g: &F,
    domain: Domain,
    grid: Option<&IncidentGrid>,
    config: &IntegrationConfig,
    otherwise: impl FnOnce() -> Result<Integral, NonFinite>,
) -> Result<Integral, NonFinite>
where
    F: Fn(DVec3) -> f64 + Sync + ?Sized,
{
    let Some(grid) = grid else { return otherwise() };
    let lower = || {
        let local = IntegrationConfig { discover_peak: false, ..*config };
        integrate(g, Domain::LowerHemisphere, None, &local)
    };
    match domain {
        Domain::UpperHemisphere => integrate_grid(g, grid, config),
        Domain::LowerHemisphere => lower(),
        Domain::Sphere => {
            let (u, l) = (integrate_grid(g, grid, config)?, lower()?);
            Ok(Integral {
                value: u.value + l.value,
                error_estimate: u.error_estimate + l.error_estimate,
                cross_check: Some(
                    u.cross_check.unwrap_or(u.value) + l.cross_check.unwrap_or(l.value),
                ),
                evaluations: u.evaluations + l.evaluations,
                converged: u.converged && l.converged,
                exhausted: u.exhausted || l.exhausted,
            })
        }
    }
}

/// 3-point Gauss–Legendre nodes and weights on [−1, 1].
const GAUSS3: [(f64, f64); 3] =
    [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];

/// A coarse estimate of ∫|g| over the φ panels `pb` at one α (3 Gauss points per panel).
#[inline]
fn inner_magnitude(eval: impl Fn(f64) -> f64, pb: &[f64]) -> f64 {
    let mut sum = 0.0;
    for p in pb.windows(2) {
        let (pc, ph) = (0.5 * (p[0] + p[1]), 0.5 * (p[1] - p[0]));
        for (y, wy) in GAUSS3 {
            sum += wy * ph * eval(pc + ph * y).abs();
        }
    }
    sum
}

/// Probes per inner panel when looking for the edges of the support.
const SUPPORT_PROBES: usize = 12;

/// One outer panel: its region, its α range and a coarse estimate of ∫|g| over it.
#[derive(Clone, Copy, Debug)]
struct OuterPanel {
    region: Region,
    a0: f64,
    a1: f64,
    magnitude: f64,
}

/// The outer panels of the plan with coarse estimates of ∫|g| on each (3×3 Gauss points per
/// panel pair), and the evaluations spent.
fn coarse_panels<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &F,
    frame: &LobeFrame,
    peaks: &[f64],
    plan: &[(Region, Vec<f64>)],
) -> Result<(Vec<OuterPanel>, u64), NonFinite> {
    let trap = Trap::new(g);
    let mut panels = Vec::new();
    for (region, breaks) in plan {
        for w in breaks.windows(2) {
            let (c, h) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            let mut sum = 0.0;
            for (x, wx) in GAUSS3 {
                let (sa, ca) = (c + h * x).sin_cos();
                if let Some(pb) = frame.phi_breaks_at(*region, ca, sa, peaks) {
                    let m = inner_magnitude(
                        |phi| trap.eval(frame.direction_in(*region, ca, sa, phi)),
                        pb.as_slice(),
                    );
                    sum += wx * h * sa * m;
                }
            }
            panels.push(OuterPanel { region: *region, a0: w[0], a1: w[1], magnitude: sum });
        }
    }
    match trap.tripped() {
        Some(bad) => Err(bad),
        None => Ok((panels, trap.evaluations())),
    }
}

/// The result of one nested pass.
#[derive(Clone, Copy, Debug, Default)]
struct Pass {
    value: f64,
    /// The outer rule's estimate, plus ∫ of the inner ones where an inner integral missed its
    /// target.
    error: f64,
    evaluations: u64,
    exhausted: bool,
}

/// One pass with one rule over every outer panel (in parallel when configured).
///
/// Targets: the total `target` = rel_tol·∫|g| (or the absolute floor). Each outer panel gets
/// half its own share, rel_tol·∫_panel|g|/2, but at least its share of an absolute floor;
/// each inner integral gets rel_tol/20 times a coarse estimate of its own ∫|g|, with a floor
/// of the same kind. Errors relative to each piece's own magnitude keep the targets reachable in
/// floating point where the lobe is tall, and loose where it is negligible.
#[allow(clippy::too_many_arguments)]
fn nested<F: Fn(DVec3) -> f64 + Sync + ?Sized>(
    g: &F,
    frame: &LobeFrame,
    peaks: &[f64],
    panels: &[OuterPanel],
    target: f64,
    rule: Rule,
    split_support: bool,
    config: &IntegrationConfig,
) -> Result<Pass, NonFinite> {
    let total_alpha: f64 = panels.iter().map(|p| p.a1 - p.a0).sum();
    if total_alpha <= 0.0 {
        return Ok(Pass::default());
    }
    let rel = config.rel_tol;
    // The inner integrals are ten times tighter than the outer targets: their errors vary from
    // one α to the next, and the outer rule must not chase that noise.
    let inner_floor = 0.05 * target / total_alpha;
    let panel_budget = (config.max_evaluations / panels.len().max(1) as u64).max(1000);
    let one = |p: &OuterPanel| -> Result<Pass, NonFinite> {
        let trap = Trap::new(g);
        let stop = || trap.evaluations() > panel_budget;
        let inner_exhausted = std::cell::Cell::new(false);
        // The inner integrals' own error estimates at each outer point (the outer variable t
        // and the estimate times the outer integrand's factors), for the error of a pass in
        // which some inner integral missed its target.
        let inner_errors = std::cell::RefCell::new(Vec::new());
        let outer = |alpha: f64| {
            let (sa, ca) = inside(alpha, p.a0, p.a1).sin_cos();
            let Some(pb) = frame.phi_breaks_at(p.region, ca, sa, peaks) else {
                return (0.0, 0.0);
            };
            let pb = pb.as_slice();
            let at = |phi: f64| trap.eval(frame.direction_in(p.region, ca, sa, phi));
            let tol = (0.05 * rel * inner_magnitude(at, pb)).max(inner_floor);
            let inner = if split_support {
                let arc = pb[pb.len() - 1] - pb[0];
                let mut sum = LineEstimate::default();
                for w in pb.windows(2) {
                    for (a, b) in support_panels(&at, w[0], w[1], SUPPORT_PROBES) {
                        let r = integrate_line_until(
                            &at,
                            a,
                            b,
                            tol * (b - a) / arc,
                            rule,
                            config.max_depth,
                            &stop,
                        );
                        sum = sum.add(r);
                    }
                }
                sum
            } else {
                integrate_panels_until(&at, pb, tol, rule, config.max_depth, &stop)
            };
            if inner.exhausted {
                inner_exhausted.set(true);
            }
            (sa * inner.value, sa * inner.error)
        };
        let tol = (0.5 * rel * p.magnitude).max(0.5 * target * (p.a1 - p.a0) / total_alpha);
        // α = a0 + (a1 − a0)·s(t) with the smoothstep s(t) = t²(3 − 2t): where the horizon arc
        // appears or vanishes at a panel end, F(α) behaves like √(α − a0), which s turns into
        // a smooth function of t (s(t) − s(0) ∝ t², and s′ vanishes at both ends).
        let len = p.a1 - p.a0;
        let mapped = |t: f64| {
            let (s, ds) = (t * t * (3.0 - 2.0 * t), 6.0 * t * (1.0 - t));
            let (value, error) = outer(p.a0 + len * s);
            inner_errors.borrow_mut().push((inside(t, 0.0, 1.0), error * len * ds));
            value * len * ds
        };
        let r = integrate_line_until(&mapped, 0.0, 1.0, tol, rule, config.max_depth, &stop);
        if let Some(bad) = trap.tripped() {
            return Err(bad);
        }
        // Where an inner integral missed its target, the outer rule's estimate does not see
        // that error: it is added, as ∫ of the inner estimates over t (each interval between
        // the points the outer rule took weighted by the larger of its ends).
        let inner_error =
            if inner_exhausted.get() { upper_sum(&mut inner_errors.borrow_mut()) } else { 0.0 };
        Ok(Pass {
            value: r.value,
            error: r.error + inner_error,
            evaluations: trap.evaluations(),
            exhausted: r.exhausted || inner_exhausted.get(),
        })
    };
    let results: Vec<Result<Pass, NonFinite>> = if config.parallel {
        panels.par_iter().map(one).collect()
    } else {
        panels.iter().map(one).collect()
    };
    let mut pass = Pass::default();
    for r in results {
        let r = r?;
        pass.value += r.value;
        pass.error += r.error;
        pass.evaluations += r.evaluations;
        pass.exhausted |= r.exhausted;
    }
    Ok(pass)
}

/// ∫₀¹ e(t) dt from samples (t, e) of a non-negative e, each interval between neighbouring
/// samples (and the ends 0 and 1) weighted by the larger of the values at its ends.
fn upper_sum(samples: &mut [(f64, f64)]) -> f64 {
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut sum = 0.0;
    let mut prev = (0.0, samples.first().map_or(0.0, |s| s.1.abs()));
    for &(t, e) in samples.iter() {
        sum += (t - prev.0) * e.abs().max(prev.1);
        prev = (t, e.abs());
    }
    sum + (1.0 - prev.0) * prev.1
}

#[cfg(test)]
mod tests;
