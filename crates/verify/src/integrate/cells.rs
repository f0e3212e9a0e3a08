//! Tensor Gauss–Legendre rules on cells of the upper hemisphere, for integrands with three
//! channels (an albedo's colours): the many cheap integrals of the max-albedo scan, and the
//! precise ones that locate its maximum, at a cost known in advance.
//!
//! The cells are those inside which an albedo integrand is smooth:
//!
//! - in a lobe's own frame ([`LobeFrame`]), each outer panel `[a₀, a₁]` of
//!   [`LobeFrame::alpha_breaks`] times each half of the horizon arc, in coordinates
//!   `(u, v) ∈ [0, 1] × [−1, 1]` with `α = a₀ + (a₁ − a₀)·s(u)`, `s(u) = u²(3 − 2u)` (the
//!   smoothstep of the engine's outer panels, which turns the `√(α − a₀)` behaviour where the
//!   horizon arc appears into a smooth function) and `φ = v·φ*(α)`, `φ*` the half-width of the
//!   arc: `dω = sin α · (a₁ − a₀) s′(u) · φ*(α) du dv`;
//! - the same for an elongated lobe ([`brdf::Elongation`]), with the azimuth warped so that
//!   the cells follow its ellipse ([`AzimuthWarp`]): `v` spans the arc in a parameter `t`
//!   with `φ = ψ + atan2(r sin t, cos t)` about the long axis' azimuth ψ, `r = short/long`
//!   (the eccentric anomaly of the ellipse: a lobe `exp(−(x²/long² + y²/short²)/2)` is
//!   `exp(−α²/(2 long² n(t)²))` at angle α, `n(t)² = cos² t + r² sin² t`, no longer peaked in
//!   the azimuth), `dφ/dt = r / n(t)²`;
//! - on a model's [`IncidentGrid`], its (θ, φ) cells with `dω = sin θ dθ dφ`.
//!
//! Where wo grazes (the horizon kink α_h = π/2 − θa inside the lobe's width), the lobe panel
//! that begins at α_h is cut into panels graded towards it, each an eighth of the next, down
//! to α_h · width² / 64: an integrand that does not vanish at the horizon has a layer there
//! that the rules on the whole panel both miss (`grade_above_horizon`).
//!
//! Every cell is integrated by an `n`-point tensor rule (the value) and an `m`-point one (the
//! check, `m < n`). Globally adaptive: while Σ|Iₙ − Iₘ| over the cells exceeds the target, the
//! cell where the two rules differ most is split in four (down to `depth` levels, until the
//! evaluation budget is spent). The error reported is that sum times [`SAFETY`]: the sum is
//! the error of the smaller rule where both converge, conservative for the value, but both
//! rules can be wrong together where a cell holds a feature neither resolves. A caller that only needs to show the value
//! below a level (the energy check's 1 + tolerance) says so, and the target loosens with the
//! distance to it.

use std::collections::BinaryHeap;

#[cfg(test)]
use brdf::Rgb;
use brdf::batch::{Directions, RgbBatch};
use brdf::simd::trig::sin_cos_turns;
use brdf::simd::{LANES, V3, f64x4, load, store};
use brdf::{Elongation, IncidentGrid};
use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;

use super::gauss::rule;
use super::sphere::{LobeFrame, Region};
use super::trap::NonFinite;

/// How finely the cells are integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CellAccuracy {
    /// The target error relative to ∫|g| (largest channel).
    pub rel_tol: f64,
    /// An absolute floor under the target.
    pub abs_tol: f64,
    /// Points per dimension of the value rule and of the check rule.
    pub orders: (usize, usize),
    /// How many times a cell may be split in four.
    pub depth: u32,
    /// Evaluations after which no cell is split any more (the result is then `exhausted`)…
    pub max_evaluations: u64,
    /// …unless the value is within its error of `ceiling` (neither shown below it nor above
    /// it): then up to this many (at least `max_evaluations`).
    pub undecided_evaluations: u64,
    /// A level the caller compares the largest channel with (∞ for none): away from it, the
    /// error need only be half the distance to it, and at most `coarse_tol` of ∫|g| — enough
    /// to show the value below or above the level, at a fraction of the cost.
    pub ceiling: f64,
    /// The loosest target relative to ∫|g| when the value is below the ceiling.
    pub coarse_tol: f64,
}

/// The cells of an integral over the upper hemisphere.
#[derive(Clone, Debug)]
pub(crate) enum Cells {
    /// Around a lobe axis, the outer panels at `breaks`, each cut into `sectors` cells in v,
    /// the azimuth warped for an elongated lobe.
    Lobe { frame: LobeFrame, breaks: Vec<f64>, sectors: usize, warp: Option<AzimuthWarp> },
    /// The (θ, φ) cells between the given lines (both ends included).
    Grid { thetas: Vec<f64>, phis: Vec<f64> },
}

impl Cells {
    /// The cells around `axis` for a lobe of the given width (the engine's outer panels), two
    /// sectors per panel.
    #[cfg(test)]
    pub(crate) fn lobe(axis: DVec3, width: Option<f64>) -> Cells {
        Cells::lobe_sectors(axis, width, None, 2)
    }

    /// The same cells, each panel cut into `sectors` equal parts in v (at least 2, even, so
    /// that v = 0 — the plane of the axis and the normal, or with an elongation the middle of
    /// the arc in t — stays an edge), the azimuth warped by `elongation` when given.
    pub(crate) fn lobe_sectors(
        axis: DVec3,
        width: Option<f64>,
        elongation: Option<Elongation>,
        sectors: usize,
    ) -> Cells {
        let frame = LobeFrame::new(axis);
        let mut breaks = frame.alpha_breaks(Region::Upper, width);
        if let Some(w) = width {
            grade_above_horizon(&frame, &mut breaks, w);
        }
        let sectors = sectors.max(2).next_multiple_of(2);
        let warp = elongation.and_then(|e| AzimuthWarp::new(&frame, e));
        Cells::Lobe { frame, breaks, sectors, warp }
    }

    /// The cells of a model's grid over the upper hemisphere.
    pub(crate) fn grid(grid: &IncidentGrid) -> Cells {
        let lines = |v: &[f64], lo: f64, hi: f64| {
            let mut b: Vec<f64> =
                v.iter().copied().filter(|x| x.is_finite() && *x > lo && *x < hi).collect();
            b.extend([lo, hi]);
            b.sort_by(f64::total_cmp);
            b.dedup_by(|a, b| (*a - *b).abs() <= 1e-14);
            b
        };
        Cells::Grid {
            thetas: lines(&grid.theta, 0.0, std::f64::consts::FRAC_PI_2),
            phis: lines(&grid.phi, 0.0, std::f64::consts::TAU),
        }
    }

    /// The cells to start from: (panel, u₀, u₁, v₀, v₁).
    fn initial(&self) -> Vec<Rect> {
        match self {
            Cells::Lobe { breaks, sectors, .. } => (0..breaks.len().saturating_sub(1))
                .flat_map(|p| {
                    let step = 2.0 / *sectors as f64;
                    (0..*sectors).map(move |k| {
                        let v0 = -1.0 + step * k as f64;
                        let v1 = if k + 1 == *sectors { 1.0 } else { v0 + step };
                        Rect { panel: p, u0: 0.0, u1: 1.0, v0, v1 }
                    })
                })
                .collect(),
            Cells::Grid { thetas, phis } => thetas
                .windows(2)
                .flat_map(|t| {
                    phis.windows(2).map(move |p| Rect {
                        panel: 0,
                        u0: t[0],
                        u1: t[1],
                        v0: p[0],
                        v1: p[1],
                    })
                })
                .collect(),
        }
    }

    /// What the points of a panel at this u share; `None` where the panel holds no
    /// upper-hemisphere direction at this u.
    #[inline]
    fn row(&self, panel: usize, u: f64) -> Option<Row> {
        match self {
            Cells::Lobe { frame, breaks, warp, .. } => {
                let (a0, a1) = (breaks[panel], breaks[panel + 1]);
                let len = a1 - a0;
                let (s, ds) = (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u));
                let (sa, ca) = (a0 + len * s).sin_cos();
                let [_, _, half] = frame.phi_breaks(Region::Upper, ca, sa)?;
                let (mid, span, ratio) = match warp {
                    Some(w) => {
                        let r = w.ratio(sa);
                        let (mid, span) = w.span(r, half);
                        (mid, span, r)
                    }
                    None => (0.0, half, 1.0),
                };
                Some(Row { sin: sa, cos: ca, half, mid, span, ratio, jacobian: sa * len * ds })
            }
            Cells::Grid { .. } => {
                let (st, ct) = u.sin_cos();
                Some(Row {
                    sin: st,
                    cos: ct,
                    half: 0.0,
                    mid: 0.0,
                    span: 0.0,
                    ratio: 1.0,
                    jacobian: st,
                })
            }
        }
    }

    /// The angle of the point at v of a row — φ in the lobe frame, the warp's parameter t, or
    /// the grid's φ — and its Jacobian dω/(du dv), without the warp's dφ/dt, which
    /// [`Cells::directions`] multiplies in.
    ///
    /// On an arc cut by the horizon, φ = φ*·ψ(v) with ψ(v) = (3v − v³)/2, whose derivative
    /// vanishes at the arc's ends: where wo grazes, f·cos θi of a microfacet model changes
    /// over a distance ~cos θo from the horizon (masking, Λ(wi) against Λ(wo)), and ψ moves
    /// that scale to its square root in v, where the rules resolve it.
    #[inline]
    fn angle(&self, row: &Row, v: f64) -> (f64, f64) {
        match self {
            Cells::Lobe { .. } => {
                let (p, d) = if row.half < PI {
                    (0.5 * v * (3.0 - v * v), 1.5 * (1.0 - v * v))
                } else {
                    (v, 1.0)
                };
                (row.mid + row.span * p, row.jacobian * row.span * d)
            }
            Cells::Grid { .. } => (v, row.jacobian),
        }
    }

    /// The directions of the points in `rows` into `points`, the warp's dφ/dt multiplied into
    /// `weights`: four lanes at a time, the sine and cosine by
    /// [`brdf::simd::trig::sin_cos_turns`] (within 2 ulp of sin 2πu and cos 2πu, the angle
    /// rounded once to turns).
    fn directions(&self, rows: &RowPoints, points: &mut Directions, weights: &mut [f64]) {
        let n = rows.angle.len();
        points.resize(n);
        let to_turns = f64x4::splat(0.5 * std::f64::consts::FRAC_1_PI);
        for i in (0..n).step_by(LANES) {
            let (ca, sa) = (load(&rows.cos, i, 1.0), load(&rows.sin, i, 0.0));
            let (sp, cp) = sin_cos_turns(load(&rows.angle, i, 0.0) * to_turns);
            let w = match self {
                Cells::Lobe { frame, warp, .. } => {
                    let (cos_phi, sin_phi) = match warp {
                        None => (cp, sp),
                        Some(w) => {
                            // φ = ψ + atan2(r sin t, cos t), dφ/dt = r / (cos² t + r² sin² t).
                            let r = load(&rows.ratio, i, 1.0);
                            let y = r * sp;
                            let inv = f64x4::splat(1.0) / (cp * cp + y * y).sqrt();
                            let (cx, sx) = (cp * inv, y * inv);
                            let (cps, sps) = (f64x4::splat(w.cos_psi), f64x4::splat(w.sin_psi));
                            let jac = load(weights, i, 0.0) * (r * inv * inv);
                            store(weights, i, jac);
                            (cx * cps - sx * sps, sx * cps + cx * sps)
                        }
                    };
                    let (s, t, axis) = frame.basis();
                    let (s, t, axis) = (V3::splat(s), V3::splat(t), V3::splat(axis));
                    let dir =
                        |a: f64x4, b: f64x4, c: f64x4| ca * a + sa * (cos_phi * b + sin_phi * c);
                    V3::new(dir(axis.x, s.x, t.x), dir(axis.y, s.y, t.y), dir(axis.z, s.z, t.z))
                }
                Cells::Grid { .. } => V3::new(sa * cp, sa * sp, ca),
            };
            store(&mut points.x, i, w.x);
            store(&mut points.y, i, w.y);
            store(&mut points.z, i, w.z);
        }
    }
}

/// How many times narrower each graded panel above the horizon kink is than the one above
/// it (see [`grade_above_horizon`]): 8 rather than 4 halves the panels added (5 rather than 8
/// at θo = 89.9° on Ward (0.1, 0.3)) for the same errors on the grid of
/// `tests/albedo_errors.rs`.
const GRADING: f64 = 8.0;

/// The grading stops at panels of length α_h · width² times this.
const GRADED_FLOOR: f64 = 1.0 / 64.0;

/// Cuts the panel that begins at the horizon kink α_h = |π/2 − θa| (where the horizon first
/// touches the circles about the axis) into panels [α_h + x/8, α_h + x], x from the panel's
/// length down by eighths to α_h · width² / 64 (the narrowest panel, [α_h, α_h + x], at most
/// eight times that), when α_h is inside the lobe (less than `width`): wo grazes.
///
/// An integrand that does not vanish at the horizon (Ward Dür: f cos θi = ρs e^(−E) /
/// (4π αx αy cos θo), E = (Hx²/αx² + Hy²/αy²) / Hz² with Hz = cos θi + cos θo) is, along the
/// horizon, a spike about the point nearest the axis of width δ ≈ α cos θo (E ≈ δ² / (α²
/// cos² θo) there), which the circle at α_h + ε meets where δ² ≈ 2 α_h ε: the arc ends of
/// the panel above α_h cross it for ε below ≈ α_h α² / 2, a layer 10⁻⁵ deep at θo = 89.9°
/// against a panel 0.42 long. Neither order of the rules put a point in it: on Ward Dür (0.1,
/// 0.3) at θo = 89.9°, φo = 1.3 the finest cells (1e-13, 20M evaluations) came out 2.3e-6 low
/// with an error bound of 4e-12 and the settling's 30 times its bound off (at φo = 0.8 the
/// settling's 820 and the local search's 14 times). With the graded panels the layer is about
/// as deep as the narrowest panel or inside it, whose smoothstep crowds its points at α_h:
/// α_h α² / 2 is within a factor 4 of that panel's length for α ≥ width / 4 (Ward's width is
/// √2 times its larger α; on Ward (0.1, 0.3) at θo = 89.9°, φo = 1.3 the layer is 0.7 times
/// the narrowest panel). Measured, not proven, on the models and directions of
/// `tests/albedo_errors.rs`.
fn grade_above_horizon(frame: &LobeFrame, breaks: &mut Vec<f64>, width: f64) {
    // The first of the frame's horizon kinks, |π/2 − θa|, one of the breaks.
    let Some(kink) = frame.horizon_kinks().next().filter(|&k| k <= FRAC_PI_2 && k < width) else {
        return;
    };
    let Some(i) = breaks.iter().position(|&b| b > kink) else { return };
    if i == 0 || (breaks[i - 1] - kink).abs() > 1e-15 {
        return;
    }
    let (from, to) = (breaks[i - 1], breaks[i]);
    let floor = kink * width * width * GRADED_FLOOR;
    let mut graded = Vec::new();
    let mut x = (to - from) / GRADING;
    while x > floor {
        graded.push(from + x);
        x /= GRADING;
    }
    graded.reverse();
    breaks.splice(i..i, graded);
}

/// What [`Cells::directions`] needs of each point: its row's cos and sin of α (or θ) and warp
/// ratio, and its angle (see [`Cells::angle`]).
#[derive(Default)]
struct RowPoints {
    cos: Vec<f64>,
    sin: Vec<f64>,
    ratio: Vec<f64>,
    angle: Vec<f64>,
}

impl RowPoints {
    fn clear(&mut self) {
        self.cos.clear();
        self.sin.clear();
        self.ratio.clear();
        self.angle.clear();
    }

    #[inline]
    fn push(&mut self, row: &Row, angle: f64) {
        self.cos.push(row.cos);
        self.sin.push(row.sin);
        self.ratio.push(row.ratio);
        self.angle.push(angle);
    }
}

/// What the points of a panel at one u share: sin and cos of α (or θ), the half-width of the
/// horizon arc (π for the whole circle), the middle and half-width of the arc in the warp's
/// parameter t and the warp's ratio r there (when the azimuth is warped), the Jacobian's
/// factor in u.
#[derive(Clone, Copy, Debug)]
struct Row {
    sin: f64,
    cos: f64,
    half: f64,
    mid: f64,
    span: f64,
    ratio: f64,
    jacobian: f64,
}

/// The azimuth warp of an elongated lobe's cells (see the module documentation): on the
/// circle at angle α from the axis, `φ(t) = ψ + atan2(r sin t, cos t)`, ψ the azimuth of the
/// long axis in the lobe frame.
///
/// The lobe `exp(−(x²/long² + y²/short²)/2)` is, at angle α, `∝ exp(−κ sin²(φ − ψ)/2)` with
/// `κ = α² (1/short² − 1/long²)`: peaked about the long axis, more sharply the further from
/// the axis. In t, with `X = sin²(φ − ψ)`, the integrand times dφ/dt is
/// `∝ e^{−κX/2} (1 − X + X/r²)`, flat to first order at the long axis when
/// `r = (1 + κ/2)^{−1/2}`: no warp at the axis (r = 1), `r ≈ √2 short/α` further out. But the
/// integrand may hold more than the lobe (a diffuse term), which a strong warp crowds across
/// the long axis (dφ/dt = 1/r there): r is taken as `√((1 + ε² κ/2)/(1 + κ/2))`, ε =
/// short/long, which is the same near the axis and tends to ε (the ellipse's own eccentric
/// anomaly, ε at least [`FLATTEST`]) far from it, smoothly in α (a kink in r would be one in
/// the integrand).
#[derive(Clone, Copy, Debug)]
pub(crate) struct AzimuthWarp {
    /// ψ and its cosine and sine.
    psi: f64,
    cos_psi: f64,
    sin_psi: f64,
    /// (1/short² − 1/long²)/2: κ/(2α²).
    curvature: f64,
    /// short/long (at least [`FLATTEST`]), the smallest r.
    flattest: f64,
}

/// The smallest ratio r of the warp: dφ/dt is at most 1/r, and a stronger warp would make
/// what is not the lobe (a diffuse term) as hard to integrate as a lobe that narrow.
const FLATTEST: f64 = 0.125;

/// Below this ratio of the long width to the short one, a lobe is treated as round.
const ROUND_ENOUGH: f64 = 1.05;

impl AzimuthWarp {
    /// The warp of `elongation` in `frame`; `None` when the lobe is round enough, or the
    /// elongation is not usable (its direction along the axis, widths not positive).
    fn new(frame: &LobeFrame, e: Elongation) -> Option<AzimuthWarp> {
        let (s, t, _) = frame.basis();
        let (x, y) = (e.direction.dot(s), e.direction.dot(t));
        let usable = x.hypot(y) > 1e-6 && e.short > 0.0 && e.long.is_finite();
        if !usable || e.short * ROUND_ENOUGH >= e.long {
            return None;
        }
        let psi = y.atan2(x);
        let (sin_psi, cos_psi) = psi.sin_cos();
        let curvature = 0.5 * (e.short.powi(-2) - e.long.powi(-2));
        Some(AzimuthWarp {
            psi,
            cos_psi,
            sin_psi,
            curvature,
            flattest: (e.short / e.long).max(FLATTEST),
        })
    }

    /// r on the circle at angle α from the axis.
    #[inline]
    fn ratio(&self, sin_a: f64) -> f64 {
        // sin α for α: the same near the axis, bounded where the lobe has long fallen off.
        let half_kappa = 0.5 * self.curvature * sin_a * sin_a;
        ((1.0 + self.flattest * self.flattest * half_kappa) / (1.0 + half_kappa)).sqrt()
    }

    /// The inverse of the warp about ψ: t with `atan2(r sin t, cos t) = x` (x = φ − ψ, given
    /// with its sine and cosine), the branch within π/2 of x (t and x agree at multiples of
    /// π/2), increasing in x.
    #[inline]
    fn parameter(r: f64, x: f64, sin_x: f64, cos_x: f64) -> f64 {
        let t = sin_x.atan2(r * cos_x);
        t + std::f64::consts::TAU * ((x - t) / std::f64::consts::TAU).round()
    }

    /// The middle and half-width in t of the arc |φ| < `half` (the whole circle when
    /// `half ≥ π`: t over (−π, π], a period).
    #[inline]
    fn span(&self, r: f64, half: f64) -> (f64, f64) {
        if half >= PI {
            return (0.0, PI);
        }
        // sin and cos of ±half − ψ by the angle-difference formulas: one sin_cos per row.
        let (sh, ch) = half.sin_cos();
        let (sp, cp) = (self.sin_psi, self.cos_psi);
        let lo = Self::parameter(r, -half - self.psi, -sh * cp - ch * sp, ch * cp - sh * sp);
        let hi = Self::parameter(r, half - self.psi, sh * cp - ch * sp, ch * cp + sh * sp);
        (0.5 * (lo + hi), 0.5 * (hi - lo))
    }
}

/// A cell in the coordinates of its panel.
#[derive(Clone, Copy, Debug)]
struct Rect {
    panel: usize,
    u0: f64,
    u1: f64,
    v0: f64,
    v1: f64,
}

/// The result of [`integrate_cells`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CellEstimate {
    /// ∫ g per channel (the value rule).
    pub value: [f64; 3],
    /// [`SAFETY`] × Σ over the final cells of |Iₙ − Iₘ|, the largest over channels.
    pub error: f64,
    /// ∫ |g| of the largest channel, from the first pass (the scale of the target).
    pub magnitude: f64,
    /// Evaluations of g.
    pub evaluations: u64,
    /// True when some cell still missed its target (depth or budget spent).
    pub exhausted: bool,
}

/// One cell by both rules: Iₙ, Iₘ, and ∫|g| by the value rule.
struct CellSums {
    value: [f64; 3],
    check: [f64; 3],
    magnitude: f64,
}

struct Integrator<'a, F: ?Sized> {
    g: &'a F,
    cells: &'a Cells,
    value_rule: &'static [(f64, f64)],
    check_rule: &'static [(f64, f64)],
    evaluations: u64,
    bad: Option<NonFinite>,
    /// The points of the cell being integrated (both rules), what their rows share, their
    /// weights, and the values of g there: one batch per cell, so that models with a
    /// vectorised kernel ([`brdf::Brdf::eval_cos_many`]) evaluate it four lanes at a time.
    points: Directions,
    rows: RowPoints,
    weights: Vec<f64>,
    values: RgbBatch,
}

impl<F: Fn(&Directions, &mut RgbBatch) + ?Sized> Integrator<'_, F> {
    fn sums(&mut self, r: Rect) -> CellSums {
        let (uc, uh) = (0.5 * (r.u0 + r.u1), 0.5 * (r.u1 - r.u0));
        let (vc, vh) = (0.5 * (r.v0 + r.v1), 0.5 * (r.v1 - r.v0));
        let mut out = CellSums { value: [0.0; 3], check: [0.0; 3], magnitude: 0.0 };
        if self.bad.is_some() {
            return out;
        }
        // The points of both rules, in the order the sums take them: first what each row
        // shares and each point's angle, then the directions four lanes at a time.
        self.rows.clear();
        self.weights.clear();
        let mut ends = [0; 2];
        for (k, nodes) in [self.value_rule, self.check_rule].into_iter().enumerate() {
            for &(x, wx) in nodes {
                let Some(row) = self.cells.row(r.panel, uc + uh * x) else { continue };
                for &(y, wy) in nodes {
                    let (angle, jac) = self.cells.angle(&row, vc + vh * y);
                    self.rows.push(&row, angle);
                    self.weights.push(wx * wy * uh * vh * jac);
                }
            }
            ends[k] = self.weights.len();
        }
        self.cells.directions(&self.rows, &mut self.points, &mut self.weights);
        (self.g)(&self.points, &mut self.values);
        self.evaluations += self.weights.len() as u64;
        let n = self.weights.len();
        let [r_, g_, b_] = [&self.values.r, &self.values.g, &self.values.b];
        let finite = |i: usize| r_[i].is_finite() && g_[i].is_finite() && b_[i].is_finite();
        if let Some(i) = (0..n).find(|&i| !finite(i)) {
            let v = [r_[i], g_[i], b_[i]].into_iter().find(|v| !v.is_finite());
            self.bad =
                Some(NonFinite { direction: self.points.get(i), value: v.unwrap_or(f64::NAN) });
            return out;
        }
        let w = &self.weights;
        for i in 0..ends[0] {
            let (r, g, b) = (r_[i], g_[i], b_[i]);
            out.value[0] += w[i] * r;
            out.value[1] += w[i] * g;
            out.value[2] += w[i] * b;
            out.magnitude += w[i] * r.abs().max(g.abs()).max(b.abs());
        }
        for i in ends[0]..n {
            out.check[0] += w[i] * r_[i];
            out.check[1] += w[i] * g_[i];
            out.check[2] += w[i] * b_[i];
        }
        out
    }
}

/// A pointwise integrand as the batch one [`integrate_cells`] takes.
#[cfg(test)]
pub(crate) fn pointwise(g: impl Fn(DVec3) -> Rgb) -> impl Fn(&Directions, &mut RgbBatch) {
    move |w: &Directions, out: &mut RgbBatch| {
        out.resize(w.len());
        for i in 0..w.len() {
            out.set(i, g(w.get(i)));
        }
    }
}

/// ∫ g dω over the upper hemisphere on `cells` (see the module documentation); a non-finite
/// value of g is an error carrying its direction. `g` evaluates a batch of directions into
/// `out` (resized to their number), each as the pointwise integrand would: the sums are
/// taken point by point in a fixed order, so the result does not depend on how `g` computes
/// its batch. Single-threaded: callers run many at once.
pub(crate) fn integrate_cells<F>(
    g: &F,
    cells: &Cells,
    accuracy: &CellAccuracy,
) -> Result<CellEstimate, NonFinite>
where
    F: Fn(&Directions, &mut RgbBatch) + ?Sized,
{
    let (value_rule, check_rule) = (rule(accuracy.orders.0), rule(accuracy.orders.1));
    let n = value_rule.len().pow(2) + check_rule.len().pow(2);
    let mut it = Integrator {
        g,
        cells,
        value_rule,
        check_rule,
        evaluations: 0,
        bad: None,
        points: Directions::with_capacity(n),
        rows: RowPoints::default(),
        weights: Vec::with_capacity(n),
        values: RgbBatch::default(),
    };
    let rects = cells.initial();
    let firsts: Vec<CellSums> = rects.iter().map(|&r| it.sums(r)).collect();
    if let Some(bad) = it.bad {
        return Err(bad);
    }
    let magnitude: f64 = firsts.iter().map(|s| s.magnitude).sum();
    let target = (accuracy.rel_tol * magnitude).max(accuracy.abs_tol);
    // Near the ceiling the target is `target`; away from it, the error may be half the
    // distance to it, up to `coarse_tol` of the magnitude.
    let allowed = |sums: &Sums| {
        if !accuracy.ceiling.is_finite() {
            return target;
        }
        let margin = (accuracy.ceiling - sums.largest_value()).abs();
        target.max((0.5 * margin).min(accuracy.coarse_tol * magnitude))
    };
    // Globally adaptive: the cell with the largest disagreement is split first, until the sum
    // of the disagreements meets the target or the budget is spent.
    let mut heap: BinaryHeap<Pending> = rects
        .into_iter()
        .zip(firsts)
        .map(|(rect, sums)| Pending::new(rect, sums, accuracy.depth))
        .collect();
    let mut sums = Sums::of(&heap);
    let mut steps = 0u32;
    // The budget: `max_evaluations`, extended to `undecided_evaluations` while the value stands
    // within its error of the ceiling.
    let undecided = |sums: &Sums| {
        accuracy.ceiling.is_finite()
            && (accuracy.ceiling - sums.largest_value()).abs() < sums.largest_error()
    };
    let within_budget = |evaluations: u64, sums: &Sums| {
        evaluations <= accuracy.max_evaluations
            || (evaluations <= accuracy.undecided_evaluations && undecided(sums))
    };
    while sums.largest_error() > allowed(&sums) && within_budget(it.evaluations, &sums) {
        let Some(worst) = heap.peek() else { break };
        if worst.depth_left == 0 {
            break;
        }
        let Some(p) = heap.pop() else { break };
        sums.remove(&p);
        let r = p.rect;
        let (um, vm) = (0.5 * (r.u0 + r.u1), 0.5 * (r.v0 + r.v1));
        for (u0, u1, v0, v1) in
            [(r.u0, um, r.v0, vm), (r.u0, um, vm, r.v1), (um, r.u1, r.v0, vm), (um, r.u1, vm, r.v1)]
        {
            let q = Rect { u0, u1, v0, v1, ..r };
            let quarter = Pending::new(q, it.sums(q), p.depth_left - 1);
            sums.add(&quarter);
            heap.push(quarter);
        }
        if let Some(bad) = it.bad {
            return Err(bad);
        }
        // The running sums drift by rounding: recompute them now and then.
        steps += 1;
        if steps.is_multiple_of(64) {
            sums = Sums::of(&heap);
        }
    }
    let sums = Sums::of(&heap);
    Ok(CellEstimate {
        value: sums.value,
        error: sums.largest_error(),
        magnitude,
        evaluations: it.evaluations,
        exhausted: sums.largest_error() > allowed(&sums),
    })
}

/// The running sums of the cells' values and disagreements, per channel.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    value: [f64; 3],
    error: [f64; 3],
}

impl Sums {
    fn of(heap: &BinaryHeap<Pending>) -> Sums {
        let mut s = Sums::default();
        heap.iter().for_each(|p| s.add(p));
        s
    }
    fn add(&mut self, p: &Pending) {
        for c in 0..3 {
            self.value[c] += p.value[c];
            self.error[c] += p.error[c];
        }
    }
    fn remove(&mut self, p: &Pending) {
        for c in 0..3 {
            self.value[c] -= p.value[c];
            self.error[c] -= p.error[c];
        }
    }
    fn largest_error(&self) -> f64 {
        self.error.iter().fold(0.0f64, |m, e| m.max(*e))
    }
    fn largest_value(&self) -> f64 {
        self.value.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
    }
}

/// A cell waiting in the adaptive queue, ordered by its largest disagreement.
struct Pending {
    rect: Rect,
    value: [f64; 3],
    error: [f64; 3],
    key: f64,
    depth_left: u32,
}

/// The factor between a cell's |Iₙ − Iₘ| and the error it reports. The difference of the two
/// rules is the error of the smaller one where both converge, but where a cell holds a jump
/// or a feature neither resolves, both can be wrong together: measured against a second
/// method on the test models (`tests/albedo_errors.rs`), the true error reached 5.4 times the
/// difference (a step across a cell), hence 10. On that test's grid as it now stands (θo = 0°,
/// 60°, 89.9° at φo = 0.4 and 1.3; the scan's effort at 2k, 20k and 40k evaluations, the
/// settling's and the local search's) it reaches 0.72 times (GGX (0.1, 0.4) at θo = 89.9°,
/// φo = 1.3, the settling), the step 0.005 times. A feature no point of either rule falls in
/// is not covered by any factor: before the panels graded above the horizon
/// (`grade_above_horizon`), Ward Dür at θo = 89.9°, φo = 0.8 was off by 8,200 times the
/// difference.
pub(crate) const SAFETY: f64 = 10.0;

impl Pending {
    fn new(rect: Rect, s: CellSums, depth_left: u32) -> Pending {
        let error = [0, 1, 2].map(|c| SAFETY * (s.value[c] - s.check[c]).abs());
        let key = error.iter().fold(0.0f64, |m, e| m.max(*e));
        Pending { rect, value: s.value, error, key, depth_left }
    }
}

impl PartialEq for Pending {
    fn eq(&self, other: &Self) -> bool {
        self.key.total_cmp(&other.key).is_eq()
    }
}
impl Eq for Pending {}
impl PartialOrd for Pending {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Pending {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key.total_cmp(&other.key)
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{PI, TAU};

    use brdf::geometry::{reflect_about_normal, spherical_direction};

    use super::*;

    const FINE: CellAccuracy = CellAccuracy {
        rel_tol: 1e-13,
        abs_tol: 1e-300,
        orders: (8, 5),
        depth: 6,
        max_evaluations: 10_000_000,
        undecided_evaluations: 10_000_000,
        ceiling: f64::INFINITY,
        coarse_tol: 1e-13,
    };

    /// ∫ cos θ = π over the hemisphere, whatever the axis of the frame (the horizon arc
    /// follows), and the cosⁿ lobe ∫ max(R·w, 0)ⁿ cos θ = closed forms at θr = 0.
    #[test]
    fn closed_forms_in_any_frame() {
        let cosine = |w: DVec3| Rgb::new(w.z, 2.0 * w.z, 0.0);
        for axis in [DVec3::Z, spherical_direction(0.7, 0.2), spherical_direction(1.5, 3.0)] {
            for width in [None, Some(0.05)] {
                let r =
                    integrate_cells(&pointwise(cosine), &Cells::lobe(axis, width), &FINE).unwrap();
                assert!((r.value[0] - PI).abs() < 1e-12, "{axis} {width:?}: {r:?}");
                assert!((r.value[1] - TAU).abs() < 2e-12 && r.value[2] == 0.0, "{r:?}");
                assert!(r.error < 1e-10 && !r.exhausted, "{r:?}");
            }
        }
        // The same with the azimuth warped for an elongated lobe, whatever its direction
        // (a tangent at the axis, or with a component along it) and elongation, on a whole
        // circle and on arcs cut by the horizon.
        for axis in [DVec3::Z, spherical_direction(0.7, 0.2), spherical_direction(1.5, 3.0)] {
            let frame = LobeFrame::new(axis);
            let (s, t, _) = frame.basis();
            for (direction, long) in [(s, 0.2), (t, 0.8), ((s + 2.0 * t + axis).normalize(), 3.0)] {
                let e = Elongation { direction, long, short: 0.05 };
                let cells = Cells::lobe_sectors(axis, Some(0.05), Some(e), 4);
                assert!(matches!(cells, Cells::Lobe { warp: Some(_), .. }));
                // (The warp concentrates dφ/dt across the long axis, where the cosine does
                // not fall: 1e-11 rather than 1e-13.)
                let accuracy = CellAccuracy { rel_tol: 1e-11, ..FINE };
                let r = integrate_cells(&pointwise(cosine), &cells, &accuracy).unwrap();
                assert!((r.value[0] - PI).abs() <= r.error && r.error < 1e-10, "{e:?}: {r:?}");
                assert!((r.value[1] - TAU).abs() < 2e-10 && r.value[2] == 0.0, "{r:?}");
                assert!(!r.exhausted, "{axis} {e:?}: {r:?}");
            }
        }
        // Phong n at normal incidence: ∫ cosⁿ⁺¹ θ dω = 2π/(n+2).
        for n in [1.0, 100.0, 1000.0] {
            let g = |w: DVec3| Rgb::splat(w.z.max(0.0).powf(n) * w.z);
            let r =
                integrate_cells(&pointwise(g), &Cells::lobe(DVec3::Z, Some(n.powf(-0.5))), &FINE)
                    .unwrap();
            let exact = TAU / (n + 2.0);
            assert!((r.value[0] / exact - 1.0).abs() < 1e-12, "n = {n}: {r:?}");
            // The error estimate covers the true error, above the rounding of a sum of ~10⁵
            // terms.
            assert!((r.value[0] - exact).abs() <= r.error.max(1e-13 * exact), "{r:?}");
        }
    }

    /// A lobe clipped by the horizon (θo = 80°, n = 100): against the values.json-independent
    /// engine result the cells agree to 1e-11, with an error estimate that covers the
    /// difference.
    #[test]
    fn a_clipped_lobe_agrees_with_the_engine() {
        let wo = spherical_direction(80f64.to_radians(), 0.4);
        let r_axis = reflect_about_normal(wo);
        let g = |w: DVec3| Rgb::splat(r_axis.dot(w).max(0.0).powi(100) * w.z.max(0.0));
        let cells = integrate_cells(&pointwise(g), &Cells::lobe(r_axis, Some(0.1)), &FINE).unwrap();
        let engine = super::super::integrate(
            &|w: DVec3| g(w)[0],
            super::super::Domain::UpperHemisphere,
            Some(brdf::LobeHint::cosine_power(r_axis, 100.0)),
            &super::super::IntegrationConfig::default(),
        )
        .unwrap();
        let d = (cells.value[0] - engine.value).abs();
        assert!(d < 1e-11 * engine.value, "{cells:?} vs {engine:?}");
        assert!(d <= cells.error + engine.error_estimate, "{cells:?} vs {engine:?}");
    }

    /// An elongated Gaussian lobe `exp(−(x²/long² + y²/short²)/2)` in the tangent plane at
    /// its axis (x, y the components of w along the long axis and across it), at normal
    /// incidence and clipped by the horizon: the warped cells agree with the unwarped ones
    /// within their error estimates, at a fraction of the evaluations.
    #[test]
    fn an_elongated_lobe_agrees_with_the_round_cells_at_fewer_evaluations() {
        for (theta, phi_long) in [(0.0, 0.3), (1.2, 1.0), (1.5, 0.0)] {
            let axis = spherical_direction(theta, 2.0);
            let frame = LobeFrame::new(axis);
            let (s, t, _) = frame.basis();
            let (sp, cp) = f64::sin_cos(phi_long);
            let long = cp * s + sp * t;
            let across = axis.cross(long);
            let g = |w: DVec3| {
                let (x, y) = (w.dot(long) / 0.2, w.dot(across) / 0.05);
                Rgb::splat((-(x * x + y * y) / 2.0).exp() * w.z.max(0.0) * w.dot(axis).max(0.0))
            };
            let accuracy = CellAccuracy { rel_tol: 1e-10, depth: 12, ..FINE };
            let e = Elongation { direction: long, long: 0.2, short: 0.05 };
            let warped = Cells::lobe_sectors(axis, Some(0.05), Some(e), 4);
            let round = Cells::lobe_sectors(axis, Some(0.05), None, 4);
            let (w, r) = (
                integrate_cells(&pointwise(g), &warped, &accuracy).unwrap(),
                integrate_cells(&pointwise(g), &round, &accuracy).unwrap(),
            );
            let d = (w.value[0] - r.value[0]).abs();
            assert!(d <= w.error + r.error, "θ = {theta}: {w:?} vs {r:?}");
            assert!(!w.exhausted && w.evaluations < r.evaluations, "θ = {theta}: {w:?} vs {r:?}");
        }
    }

    #[test]
    fn grid_cells_integrate_the_cosine_and_non_finite_values_are_errors() {
        let grid = IncidentGrid { theta: vec![0.3, 1.0], phi: vec![0.0, 2.0, 4.0] };
        let r = integrate_cells(&pointwise(|w: DVec3| Rgb::splat(w.z)), &Cells::grid(&grid), &FINE)
            .unwrap();
        assert!((r.value[0] - PI).abs() < 1e-13, "{r:?}");
        let nan = |w: DVec3| if w.z < 0.2 { Rgb::new(0.0, f64::NAN, 0.0) } else { Rgb::ONE };
        let e = integrate_cells(&pointwise(nan), &Cells::lobe(DVec3::Z, None), &FINE).unwrap_err();
        assert!(e.value.is_nan() && e.direction.z < 0.2);
    }
}
