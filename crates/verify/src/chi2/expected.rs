//! The expected-counts phase: N·∫_cell pdf dω for every cell of a chart, and the failure bin
//! N·(1 − ∫_{S²} pdf dω).
//!
//! - **Adaptive cells** (any chart, any density), to an absolute error of 1 % of the
//!   statistical fluctuation √E of the cell's count, so the integration gets more accurate as
//!   N grows: a relative error δ per cell adds about δ²·E to the statistic, far below its
//!   spread √(2·dof). (Mitsuba 3's fixed 4×4 trapezoid points per cell reject correct
//!   Beckmann and GGX samplers at 10⁷ samples, as measured for this project.) In the chart's
//!   frame, dω = d cos α dφ:
//!   - first a tensor 9 × 9 Clenshaw–Curtis rule, accepted where the horizon does not cross
//!     the cell, the pdf is positive at all 81 nodes (edges and corners included) and the
//!     embedded 5 × 5 rule agrees to the target — most cells of a lobe chart (a test checks
//!     the accepted values against the adaptive rule run a hundred times tighter);
//!   - otherwise the inner integral over φ runs on the pieces of the sector on either side of
//!     the horizon (the arcs of `LobeFrame::phi_breaks`, in closed form, each direction kept on
//!     its arc's side: `LobeFrame::direction_in`), the outer one over cos α is broken where
//!     those arcs appear or vanish and where the horizon crosses the sector's edges, and each
//!     outer piece is mapped by the smoothstep t²(3 − 2t) (the √ behaviour at an arc's end
//!     becomes smooth); both adaptive Clenshaw–Curtis.
//! - **Grid cells** (a sampler with a grid of θ and φ lines between which its density is
//!   smooth: tables, MERL, environment maps): each cell, cut along the grid's lines unless the
//!   chart already follows them, is integrated in (θ, φ) with the Jacobian sin θ by a tensor
//!   6-point Gauss rule — accurate to rounding for these piecewise-smooth densities, where
//!   bisection would chase the jumps between pieces until its budget ran out.
//! - **∫ pdf over the sphere** comes from the integration engine (on the sampler's grid when
//!   it has one), or from the caller when it has it already ([`expected_counts_given`]). When its error is not below a tenth of the failure bin's √E (pdfs with jumps
//!   across its panels and no grid), the test is made *conditional* on the number of
//!   successful draws: the statistic phase scales the cells to it and leaves out the failure
//!   bin (`pdf_normalization` checks the failure probability).
//! - **Non-finite values** of the pdf are recorded (the first one, with its direction) and
//!   make the test fail; they are never integrated as numbers.

use std::cell::{Cell, RefCell};
use std::f64::consts::FRAC_PI_2;

use brdf::IncidentGrid;
use brdf::batch::Directions;
use brdf::sampler::DirectionSampler;
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use super::chart::arc_pieces;
use super::{Chart, ChartKind};
use crate::integrate::{
    Domain, Integral, IntegrationConfig, NonFinite, Rule, clenshaw_curtis_5, clenshaw_curtis_9,
    integrate_line_until, integrate_on_grid_or, integrate_robust, six_point,
};

/// The counts the claimed pdf predicts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExpectedCounts {
    /// N·∫_cell pdf dω per cell of the chart, row-major.
    pub cells: Vec<f64>,
    /// ∫_{S²} pdf dω (integration engine).
    pub pdf_integral: f64,
    /// Its error estimate.
    pub pdf_integral_error: f64,
    /// True when ∫ pdf is not known accurately enough for the failure bin (see the module
    /// documentation).
    pub conditional: bool,
    /// The first NaN or infinite pdf value met, with its direction.
    pub non_finite: Option<NonFinite>,
    /// The N the counts are for.
    pub samples: u64,
}

impl ExpectedCounts {
    /// The failure bin's expectation, N·(1 − ∫ pdf) (0 when ∫ pdf ≥ 1).
    pub fn failure(&self) -> f64 {
        self.samples as f64 * (1.0 - self.pdf_integral).max(0.0)
    }
}

/// Evaluations one adaptive cell may spend before its bisection stops.
const CELL_BUDGET: u64 = 40_000;

/// The expected counts of `samples` draws of `sampler` over `chart`'s cells. With `observed`
/// (the histogram's cell counts), cells where a 3×3 probe finds the pdf 0 and no draw landed
/// are not integrated — unless the integrated cells then fall short of the engine's ∫ pdf by
/// more than a draw, in which case they are.
pub fn expected_counts(
    sampler: &dyn DirectionSampler,
    chart: &Chart,
    samples: u64,
    observed: Option<&[u64]>,
) -> ExpectedCounts {
    expected_counts_given(sampler, chart, samples, observed, None)
}

/// [`expected_counts`] with ∫ pdf over the sphere given (`Some`: already computed by the
/// engine, as `verify`'s `pdf_normalization` does) instead of integrated here.
pub fn expected_counts_given(
    sampler: &dyn DirectionSampler,
    chart: &Chart,
    samples: u64,
    observed: Option<&[u64]>,
    pdf_integral: Option<Result<Integral, NonFinite>>,
) -> ExpectedCounts {
    let n = samples as f64;
    let grid = sampler.grid();
    let first_bad: std::sync::Mutex<Option<NonFinite>> = std::sync::Mutex::new(None);
    let note = |bad: Option<NonFinite>| {
        if let Some(b) = bad
            && let Ok(mut g) = first_bad.lock()
            && g.is_none()
        {
            *g = Some(b);
        }
    };
    if grid.is_some() && chart.kind() == ChartKind::Grid {
        return on_grid_chart(sampler, chart, samples);
    }
    let cell = |i: usize, skip_empty: bool| -> Option<f64> {
        let (p, bad) = cell_probability(sampler, chart, grid.as_ref(), i, n, skip_empty);
        note(bad);
        p.map(|p| n * p)
    };
    let skip_empty = observed.is_some();
    let mut cells: Vec<Option<f64>> = (0..chart.cells())
        .into_par_iter()
        .map(|i| cell(i, skip_empty && observed.is_some_and(|o| o[i] == 0)))
        .collect();

    let total = pdf_integral.unwrap_or_else(|| {
        let engine = IntegrationConfig::default().with_rel_tol(1e-10);
        let pdf = |w: DVec3| sampler.pdf(w);
        integrate_on_grid_or(&pdf, Domain::Sphere, grid.as_ref(), &engine, || {
            integrate_robust(&pdf, Domain::Sphere, sampler.lobe(), &engine)
        })
    });
    let (pdf_integral, pdf_error) = match total {
        Ok(r) => (r.value, r.error_estimate),
        Err(bad) => {
            note(Some(bad));
            (f64::NAN, f64::NAN)
        }
    };
    let e_fail = n * (1.0 - pdf_integral).max(0.0);
    let conditional = pdf_error.is_nan() || n * pdf_error > 0.1 * e_fail.max(1.0).sqrt();
    let found: f64 = cells.iter().flatten().sum();
    if cells.iter().any(Option::is_none)
        && !conditional
        && n * pdf_integral - found > 1.0 + n * pdf_error
    {
        // The probes missed mass the engine found: integrate the skipped cells too.
        let redo: Vec<(usize, Option<f64>)> = (0..chart.cells())
            .into_par_iter()
            .filter(|&i| cells[i].is_none())
            .map(|i| (i, cell(i, false)))
            .collect();
        for (i, v) in redo {
            cells[i] = v;
        }
    }
    ExpectedCounts {
        cells: cells.into_iter().map(|c| c.unwrap_or(0.0)).collect(),
        pdf_integral,
        pdf_integral_error: pdf_error,
        conditional,
        non_finite: first_bad.into_inner().ok().flatten(),
        samples,
    }
}

/// The grid chart: every cell follows the sampler's grid lines, so its density is smooth
/// inside; each cell is integrated by the 6-point tensor Gauss rule and checked by the 5-point
/// one, and ∫ pdf over the sphere is the sum of the cells, with the sum of the two rules'
/// differences as its error estimate (the engine's grid path covers only the upper hemisphere,
/// and a map's lower hemisphere has jumps at every pixel edge).
fn on_grid_chart(sampler: &dyn DirectionSampler, chart: &Chart, samples: u64) -> ExpectedCounts {
    let n = samples as f64;
    let five = &crate::integrate::gauss_pair().1;
    let per_cell: Vec<(f64, f64, Option<NonFinite>)> = (0..chart.cells())
        .into_par_iter()
        .map(|i| {
            let bad: Cell<Option<NonFinite>> = Cell::new(None);
            let pdf = |w: DVec3| finite_or_note(sampler.pdf(w), w, &bad);
            let (r, k) = (i / chart.cols(), i % chart.cols());
            let ((t_hi, t_lo), (p0, p1)) = (chart.ring(r), chart.sector(r, k));
            let six = gauss_cell(&pdf, six_point(), None, t_lo, t_hi, p0, p1);
            let check = gauss_cell(&pdf, five, None, t_lo, t_hi, p0, p1);
            (six, (six - check).abs(), bad.get())
        })
        .collect();
    let pdf_integral: f64 = per_cell.iter().map(|c| c.0).sum();
    let pdf_error = per_cell.iter().map(|c| c.1).sum::<f64>() + 1e-15 * pdf_integral.abs();
    let e_fail = n * (1.0 - pdf_integral).max(0.0);
    ExpectedCounts {
        cells: per_cell.iter().map(|c| n * c.0).collect(),
        pdf_integral,
        pdf_integral_error: pdf_error,
        conditional: n * pdf_error > 0.1 * e_fail.max(1.0).sqrt(),
        non_finite: per_cell.iter().find_map(|c| c.2),
        samples,
    }
}

/// `v` when finite; otherwise 0, the first such value noted with its direction.
#[inline]
fn finite_or_note(v: f64, w: DVec3, bad: &Cell<Option<NonFinite>>) -> f64 {
    if v.is_finite() {
        v
    } else {
        if bad.get().is_none() {
            bad.set(Some(NonFinite { direction: w, value: v }));
        }
        0.0
    }
}

thread_local! {
    /// The nodes of a cell's probe or tensor rule and the pdf there, reused by the cells a
    /// thread integrates (a batch per cell: allocating them per cell cost Burley's `sampling`
    /// a fifth of its time).
    static SCRATCH: RefCell<(Directions, Vec<f64>)> = RefCell::new(Default::default());
}

/// `f` on this thread's scratch buffers, taken out of [`SCRATCH`] for the call and put back
/// after it: a sampler whose `pdf_many` runs parallel work, during which this thread takes up
/// another cell, gets fresh buffers instead of a second borrow.
fn with_scratch<T>(f: impl FnOnce(&mut Directions, &mut Vec<f64>) -> T) -> T {
    let (mut nodes, mut values) = SCRATCH.take();
    let out = f(&mut nodes, &mut values);
    SCRATCH.set((nodes, values));
    out
}

/// ∫ pdf over cell `i` (probability units), or `None` when `skip_empty` and a 3×3 probe finds
/// the pdf 0 there; and the first non-finite pdf value met.
fn cell_probability(
    sampler: &dyn DirectionSampler,
    chart: &Chart,
    grid: Option<&IncidentGrid>,
    i: usize,
    n: f64,
    skip_empty: bool,
) -> (Option<f64>, Option<NonFinite>) {
    let bad: Cell<Option<NonFinite>> = Cell::new(None);
    let pdf = |w: DVec3| finite_or_note(sampler.pdf(w), w, &bad);
    // The sampler's batch (a model's vectorised `pdf_many`), each value as `pdf` takes it.
    let pdf_batch = |w: &Directions, out: &mut Vec<f64>| {
        sampler.pdf_many(w, out);
        for (k, v) in out.iter_mut().enumerate() {
            *v = finite_or_note(*v, w.get(k), &bad);
        }
    };
    let (r, k) = (i / chart.cols(), i % chart.cols());
    let ((t_hi, t_lo), (p0, p1)) = (chart.ring(r), chart.sector(r, k));
    // A 3×3 probe for the scale of the count.
    let probe = with_scratch(|nodes, values| {
        nodes.clear();
        for a in [0.1, 0.5, 0.9] {
            for b in [0.1, 0.5, 0.9] {
                nodes.push(chart.direction(t_lo + a * (t_hi - t_lo), p0 + b * (p1 - p0)));
            }
        }
        pdf_batch(nodes, values);
        values.iter().sum::<f64>() / 9.0
    });
    if probe == 0.0 && skip_empty {
        return (None, bad.get());
    }
    let p = match grid {
        Some(g) if chart.is_local() => gauss_cell(&pdf, six_point(), Some(g), t_lo, t_hi, p0, p1),
        _ => {
            let rough = n * probe * chart.solid_angle(i);
            let tol = 0.01 * rough.max(1.0).sqrt() / n;
            tensor_cell(&pdf_batch, chart, t_lo, t_hi, p0, p1, tol)
                .unwrap_or_else(|| adaptive_cell(&pdf, chart, t_lo, t_hi, p0, p1, tol))
        }
    };
    (Some(p), bad.get())
}

/// The cos α at which the horizon changes a sector [p0, p1]'s pieces: where its arcs appear or
/// vanish (`LobeFrame::horizon_kinks`) and where it crosses the sector's edges.
fn horizon_breaks(chart: &Chart, p0: f64, p1: f64) -> impl Iterator<Item = f64> + '_ {
    let frame = chart.frame();
    let crossings = [p0, p1].into_iter().filter_map(|p| frame.horizon_crossing(p));
    frame.horizon_kinks().chain(crossings).map(f64::cos)
}

/// ∫ pdf over a cell of the chart's frame, (cos α, φ) ∈ [t_lo, t_hi] × [p0, p1], by the
/// tensor Clenshaw–Curtis rule of 9 × 9 points in (cos α, φ), accepted when the horizon does not
/// cross the cell (where the pdf of a BRDF sampler kinks or jumps), the pdf is positive at
/// every node (a support edge inside the cell, e.g. where wo·h = 0 for visible normals, puts
/// some node — the rule's nodes include the cell's edges and corners — at 0), and the rule
/// agrees with its embedded 5 × 5 rule to `tol`; `None` otherwise, for [`adaptive_cell`]. The
/// lower rule's error bounds the difference on a smooth integrand, so accepting the higher
/// one is conservative; the adaptive rule starts from these same nodes. The pdf is evaluated
/// at the 81 nodes as one batch, then summed node by node in a fixed order.
fn tensor_cell(
    pdf: &dyn Fn(&Directions, &mut Vec<f64>),
    chart: &Chart,
    t_lo: f64,
    t_hi: f64,
    p0: f64,
    p1: f64,
    tol: f64,
) -> Option<f64> {
    let frame = chart.frame();
    if horizon_breaks(chart, p0, p1).any(|t| t > t_lo && t < t_hi) {
        return None;
    }
    let t_mid = 0.5 * (t_lo + t_hi);
    let s_mid = (1.0 - t_mid * t_mid).max(0.0).sqrt();
    let mut pieces = arc_pieces(frame, t_mid, s_mid, p0, p1);
    if pieces.next().map(|(a, b, _)| (a, b)) != Some((p0, p1)) || pieces.next().is_some() {
        return None;
    }
    let (th, pc, ph) = (0.5 * (t_hi - t_lo), 0.5 * (p0 + p1), 0.5 * (p1 - p0));
    let (nine, five) = (clenshaw_curtis_9(), clenshaw_curtis_5());
    // The cell's edges, a relative 1e-12 inside (see `line::inside`); every row has the same
    // azimuths, so their sines and cosines once.
    let azimuths: [(f64, f64); 9] = std::array::from_fn(|j| {
        (pc + ph * nine[j].0).clamp(p0 + 1e-12 * ph, p1 - 1e-12 * ph).sin_cos()
    });
    with_scratch(|nodes, values| {
        nodes.clear();
        for &(x, _) in nine {
            let t = (t_mid + th * x).clamp(t_lo + 1e-12 * th, t_hi - 1e-12 * th);
            let s = (1.0 - t * t).max(0.0).sqrt();
            for &(sp, cp) in &azimuths {
                nodes.push(frame.direction_at(t, s, sp, cp));
            }
        }
        pdf(nodes, values);
        tensor_sums(values, nine, five, (th, ph), tol)
    })
}

/// The 9 × 9 rule's value and its embedded 5 × 5 rule's from the pdf at the nodes (row-major
/// in cos α), scaled by the cell's half-widths (`th`, `ph`): the value when they agree to
/// `tol` and every value is positive, else `None` (see [`tensor_cell`]).
fn tensor_sums(
    values: &[f64],
    nine: &[(f64, f64)],
    five: &[(f64, f64)],
    (th, ph): (f64, f64),
    tol: f64,
) -> Option<f64> {
    let (mut value, mut check) = (0.0, 0.0);
    for (i, &(_, wx)) in nine.iter().enumerate() {
        for (j, &(_, wy)) in nine.iter().enumerate() {
            let v = values[i * nine.len() + j];
            if v.is_nan() || v <= 0.0 {
                return None;
            }
            value += wx * wy * v;
            if i % 2 == 0 && j % 2 == 0 {
                check += five[i / 2].1 * five[j / 2].1 * v;
            }
        }
    }
    let (value, check) = (value * th * ph, check * th * ph);
    ((value - check).abs() <= tol).then_some(value)
}

/// ∫ pdf over a cell of the chart's frame, (cos α, φ) ∈ [t_lo, t_hi] × [p0, p1], to the
/// absolute target `tol` (see the module documentation).
fn adaptive_cell(
    pdf: &dyn Fn(DVec3) -> f64,
    chart: &Chart,
    t_lo: f64,
    t_hi: f64,
    p0: f64,
    p1: f64,
    tol: f64,
) -> f64 {
    let frame = chart.frame();
    let mut breaks = vec![t_lo, t_hi];
    breaks.extend(horizon_breaks(chart, p0, p1));
    breaks.retain(|t| *t >= t_lo && *t <= t_hi);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let spent = Cell::new(0u64);
    let stop = || spent.get() > CELL_BUDGET;
    let (height, width) = (t_hi - t_lo, p1 - p0);
    let inner_tol = 0.1 * tol / height;
    let inner = |t: f64| {
        let s = (1.0 - t * t).max(0.0).sqrt();
        arc_pieces(frame, t, s, p0, p1)
            .map(|(a, b, region)| {
                let f = |phi: f64| {
                    spent.set(spent.get() + 1);
                    pdf(frame.direction_in(region, t, s, phi))
                };
                let share = inner_tol * (b - a) / width;
                integrate_line_until(&f, a, b, share, Rule::ClenshawCurtis, 10, &stop).value
            })
            .sum::<f64>()
    };
    breaks
        .windows(2)
        .map(|w| {
            let (a, len) = (w[0], w[1] - w[0]);
            // t = a + len·s(u), s the smoothstep: the √ behaviour where an arc ends at a
            // piece's end becomes smooth in u.
            let mapped = |u: f64| {
                let (s, ds) = (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u));
                inner(a + len * s) * len * ds
            };
            let share = 0.5 * tol * len / height;
            integrate_line_until(&mapped, 0.0, 1.0, share, Rule::ClenshawCurtis, 10, &stop).value
        })
        .sum()
}

/// ∫ pdf over a cell of the local frame, (cos θ, φ) ∈ [z0, z1] × [p0, p1], in (θ, φ) with the
/// Jacobian sin θ by a tensor Gauss rule on each piece of the cell cut along `cuts`' lines and
/// the horizon (see the module documentation).
fn gauss_cell(
    pdf: &dyn Fn(DVec3) -> f64,
    rule: &[(f64, f64)],
    cuts: Option<&IncidentGrid>,
    z0: f64,
    z1: f64,
    p0: f64,
    p1: f64,
) -> f64 {
    let split = |lines: &mut dyn Iterator<Item = f64>, a: f64, b: f64| {
        let mut v: Vec<f64> = lines.filter(|x| *x > a && *x < b).collect();
        v.push(a);
        v.push(b);
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (t0, t1) = (z1.clamp(-1.0, 1.0).acos(), z0.clamp(-1.0, 1.0).acos());
    let no_lines: &[f64] = &[];
    let (theta_lines, phi_lines) = cuts.map_or((no_lines, no_lines), |g| (&g.theta, &g.phi));
    let thetas = split(&mut theta_lines.iter().copied().chain([FRAC_PI_2]), t0, t1);
    let phis = split(&mut phi_lines.iter().copied(), p0, p1);
    let mut sum = 0.0;
    for t in thetas.windows(2) {
        let (tc, th) = (0.5 * (t[0] + t[1]), 0.5 * (t[1] - t[0]));
        for p in phis.windows(2) {
            let (pc, ph) = (0.5 * (p[0] + p[1]), 0.5 * (p[1] - p[0]));
            for &(x, wx) in rule {
                let (sin, cos) = (tc + th * x).sin_cos();
                for &(y, wy) in rule {
                    let w = brdf::geometry::direction_from_cos_theta(cos, pc + ph * y);
                    sum += wx * wy * th * ph * sin * pdf(w);
                }
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use brdf::geometry::spherical_direction;
    use brdf::microfacet::{Alpha, Distribution, Masking};
    use brdf::models::{AshikhminShirley, Fresnel, Microfacet, MicrofacetSampling};
    use brdf::sampler::BrdfAt;
    use brdf::{Brdf, LobeHint, Phong, PhongNormalization, Rgb};

    use super::*;

    const N: f64 = 1e6;

    /// The cells' sizes and the chart of `sampler`'s lobe, with each cell's bounds.
    fn cells(chart: &Chart) -> impl Iterator<Item = (f64, f64, f64, f64)> + '_ {
        (0..chart.cells()).map(|i| {
            let (r, k) = (i / chart.cols(), i % chart.cols());
            let ((t_hi, t_lo), (p0, p1)) = (chart.ring(r), chart.sector(r, k));
            (t_lo, t_hi, p0, p1)
        })
    }

    /// A pointwise pdf as the batch [`tensor_cell`] takes.
    fn pointwise(f: impl Fn(DVec3) -> f64) -> impl Fn(&Directions, &mut Vec<f64>) {
        move |w: &Directions, out: &mut Vec<f64>| {
            out.clear();
            out.extend((0..w.len()).map(|i| f(w.get(i))));
        }
    }

    /// Where the tensor rule accepts a cell, it is within the cell's target of the adaptive
    /// rule run a hundred times tighter (a second method): on lobes sharp, anisotropic and cut
    /// by the horizon at grazing `wo`; and it accepts most cells, so the path is exercised.
    #[test]
    fn tensor_cells_agree_with_the_adaptive_rule() {
        let beckmann = Microfacet::new(
            Distribution::Beckmann,
            Alpha::Anisotropic(0.05, 0.2),
            Masking::HeightCorrelated,
            Fresnel::One,
            MicrofacetSampling::Vndf,
        )
        .unwrap();
        let phong = Phong::new(1000.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
        let shirley = AshikhminShirley::new(100.0, 1000.0, Rgb::splat(0.05), Rgb::splat(0.5));
        let shirley = shirley.unwrap();
        let cases: [(&dyn Brdf, f64, f64); 4] = [
            (&beckmann, 85f64.to_radians(), 1.1),
            (&beckmann, 30f64.to_radians(), 0.0),
            (&phong, 60f64.to_radians(), 0.4),
            (&shirley, 80f64.to_radians(), 0.0),
        ];
        for (model, theta, phi) in cases {
            let at = BrdfAt::new(model, spherical_direction(theta, phi));
            let chart = Chart::lobe(at.lobe().unwrap(), 50, 100);
            let pdf = |w: DVec3| at.pdf(w);
            let batch = |w: &Directions, out: &mut Vec<f64>| at.pdf_many(w, out);
            let (mut accepted, mut with_mass) = (0, 0);
            for (t_lo, t_hi, p0, p1) in cells(&chart) {
                let reference = adaptive_cell(&pdf, &chart, t_lo, t_hi, p0, p1, 1e-9 / N);
                let tol = 0.01 * (N * reference).max(1.0).sqrt() / N;
                let reference = adaptive_cell(&pdf, &chart, t_lo, t_hi, p0, p1, 0.01 * tol);
                if N * reference < 1.0 {
                    continue;
                }
                with_mass += 1;
                if let Some(v) = tensor_cell(&batch, &chart, t_lo, t_hi, p0, p1, tol) {
                    accepted += 1;
                    assert!(
                        (v - reference).abs() <= tol,
                        "{} at θo {theta}: cell {t_lo}..{t_hi} × {p0}..{p1}: {v} against {reference} ± {tol}",
                        model.name()
                    );
                }
            }
            assert!(
                accepted * 10 >= with_mass * 8,
                "{}: {accepted} of {with_mass} cells",
                model.name()
            );
        }
    }

    /// A jump inside a cell, away from the horizon, makes the two rules disagree: the cell is
    /// left to the adaptive rule. So is a cell the horizon crosses, even with a smooth pdf.
    #[test]
    fn cells_with_a_jump_or_the_horizon_are_left_to_the_adaptive_rule() {
        let chart = Chart::equal_area(50, 100);
        // Row 10 (cos θ from 0.6 to 0.56), sector 20: a jump at 0.3 of its azimuths (one at
        // the middle, by symmetry, both rules integrate exactly).
        let (r, k) = (10, 20);
        let ((t_hi, t_lo), (p0, p1)) = (chart.ring(r), chart.sector(r, k));
        let normal = DVec3::Z.cross(chart.direction(0.5 * (t_lo + t_hi), p0 + 0.3 * (p1 - p0)));
        let jump = |w: DVec3| if w.dot(normal) < 0.0 { 1.0 } else { 0.25 };
        let tol = 0.01 * (N * 0.001).sqrt() / N;
        assert_eq!(tensor_cell(&pointwise(jump), &chart, t_lo, t_hi, p0, p1, tol), None);
        let smooth = pointwise(|w: DVec3| 1.0 + w.x);
        assert!(tensor_cell(&smooth, &chart, t_lo, t_hi, p0, p1, tol).is_some());
        // A lobe chart about an oblique axis: the horizon crosses some of its cells.
        let tilted = LobeHint { axis: spherical_direction(1.2, 0.0), width: 0.3, elongation: None };
        let chart = Chart::lobe(tilted, 50, 100);
        let crossed = cells(&chart).filter(|&(t_lo, t_hi, p0, p1)| {
            let z = |t: f64, p: f64| chart.direction(t, p).z;
            let zs = [z(t_lo, p0), z(t_lo, p1), z(t_hi, p0), z(t_hi, p1)];
            zs.iter().any(|z| *z > 0.0) && zs.iter().any(|z| *z < 0.0)
        });
        let mut n = 0;
        for (t_lo, t_hi, p0, p1) in crossed {
            n += 1;
            assert_eq!(tensor_cell(&smooth, &chart, t_lo, t_hi, p0, p1, 1.0), None);
        }
        assert!(n > 10, "{n} crossed cells");
    }
}
