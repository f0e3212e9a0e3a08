//! Charts: the mapping from the sphere to the cells of a chi-square test.
//!
//! Every chart is a set of **rings** about an axis — bands between two values of cos α, α the
//! angle from the axis — each cut into the same number of **sectors** in the azimuth φ about
//! that axis, so that the cells form `rows × cols` rectangles in (cos α, φ) with
//! dω = d cos α dφ. The frame is the integration engine's `LobeFrame`: for the axis +z it is
//! the local shading frame (φ from +x); for any other axis φ is measured from the plane of the
//! axis and the normal, so the horizon cuts the rings in arcs symmetric about φ = 0.
//!
//! | chart | axis | rings | sectors |
//! |---|---|---|---|
//! | [`ChartKind::EqualArea`] | +z | equal steps in cos θ over [−1, 1] | equal, from φ = 0 |
//! | [`ChartKind::Lobe`] | the lobe's | half at equal mass of a lobe of the hinted width, half at equal area; one ring edge on the width itself | equal, from φ = −π |
//! | [`ChartKind::Grid`] | +z | the model's θ lines (and the horizon), each band split into equal-area parts | the model's φ lines, each sector split equally |
//! | [`ChartKind::EqualCount`] | the lobe's, or a peak found by a scan, or +z | equal mass of the claimed pdf | per ring, equal mass of the claimed pdf |
//!
//! The lobe chart's edges for a lobe of width w: the mass of a von Mises–Fisher lobe of
//! concentration κ = 1/w² (the cosⁿ lobe's, since cosⁿ α ≈ e^{n (cos α − 1)} near the axis)
//! outside cos α = t is G(t) = (1 − e^{κ (t − 1)}) / (1 − e^{−2κ}); the area fraction is
//! A(t) = (1 − t)/2; the ring edges solve ½ G(t) + ½ A(t) = k / rows. Half the rings resolve
//! the lobe at any width, the other half the rest of the sphere (a diffuse part, a sky).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use brdf::simd::atan::atan2;
use brdf::simd::exp_log::exp_m1;
use brdf::simd::{Real, f64x4};
use brdf::{IncidentGrid, LobeHint};
use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::integrate::{LobeFrame, Region};

/// How much finer, in each coordinate, the equal-count chart's preliminary pass is than the
/// chart.
const FINE: usize = 4;

/// Which chart a test uses (see [`crate::chi2`], whose documentation describes the charts).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChartKind {
    /// Equal-area cells in (cos θ, φ) of the local frame.
    EqualArea,
    /// Rings about the sampler's lobe axis, refined where the lobe is.
    Lobe,
    /// Cells aligned with the sampler's grid of θ and φ lines (tables, maps).
    Grid,
    /// Cells of equal expected count under the claimed pdf.
    EqualCount,
}

impl ChartKind {
    /// Every chart.
    pub const ALL: [ChartKind; 4] =
        [ChartKind::EqualArea, ChartKind::Lobe, ChartKind::Grid, ChartKind::EqualCount];

    /// The name used on the command line and in JSON (`equal_area`, `lobe`, `grid`,
    /// `equal_count`).
    pub fn as_str(self) -> &'static str {
        match self {
            ChartKind::EqualArea => "equal_area",
            ChartKind::Lobe => "lobe",
            ChartKind::Grid => "grid",
            ChartKind::EqualCount => "equal_count",
        }
    }

    /// The chart of a name ([`ChartKind::as_str`], `-` accepted for `_`).
    pub fn parse(name: &str) -> Option<ChartKind> {
        let name = name.replace('-', "_");
        ChartKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

/// The cells of a chi-square test: `rows` rings in cos α about an axis, each cut into `cols`
/// sectors in φ (see [`crate::chi2`]).
///
/// ```
/// use verify::chi2::Chart;
/// use glam::DVec3;
/// let chart = Chart::equal_area(50, 100);
/// assert_eq!(chart.cells(), 5000);
/// assert_eq!(chart.cell_of(DVec3::Z), 0);
/// // Every cell has the same solid angle, 4π / 5000.
/// assert!((chart.solid_angle(1234) - 4.0 * std::f64::consts::PI / 5000.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug)]
pub struct Chart {
    kind: ChartKind,
    frame: LobeFrame,
    /// cos α at the ring edges, from 1 down to −1 (`rows + 1` values).
    rings: Vec<f64>,
    /// The sector edges in φ, from `phi0` to `phi0 + 2π` (`cols + 1` values): one list shared
    /// by every ring, or one per ring.
    sectors: Vec<Vec<f64>>,
    /// Where the sectors start: 0 for the local-frame charts, −π for the lobe-frame ones.
    phi0: f64,
    /// Equal rings in cos α and one list of equal sectors: cells are found by arithmetic.
    uniform: bool,
    /// The lobe chart's ring function ([`lobe_rings`]): the ring of a direction is guessed
    /// from it and then checked against the edges, instead of searched for.
    guide: Option<RingGuide>,
    /// One list of sectors at equal steps from `phi0`: the sector is guessed by arithmetic and
    /// checked against its edges.
    equal_sectors: bool,
}

/// h(t) = ½ G(t) + ¼ (1 − t) of a lobe chart's rings (see the module documentation), whose
/// k-th edge solves h = k/rows: `rows · h(t)` is the ring of t but for the rounding of the
/// edges' bisection and the edge moved onto the width, which the check against the edges
/// corrects.
#[derive(Clone, Copy, Debug)]
struct RingGuide {
    kappa: f64,
    /// 1 / (1 − e^{−2κ}).
    inv_norm: f64,
}

impl RingGuide {
    fn new(width: f64) -> RingGuide {
        let kappa = 1.0 / (width * width);
        RingGuide { kappa, inv_norm: 1.0 / -(-2.0 * kappa).exp_m1() }
    }

    /// `rows · h(t)` (eˣ − 1 by the lane kernel; its argument kept above −700, where
    /// e^{κ(t−1)} is 0 to double precision).
    #[inline(always)]
    fn position<R: Real>(&self, t: R, rows: f64) -> R {
        let x = R::splat(self.kappa) * (t - R::splat(1.0));
        let x = R::select(x.lt(R::splat(-700.0)), R::splat(-700.0), x);
        let g = -exp_m1(x) * R::splat(self.inv_norm);
        (R::splat(0.5) * g + R::splat(0.25) * (R::splat(1.0) - t)) * R::splat(rows)
    }
}

impl Chart {
    /// Equal-area cells: `rows` bands of equal height in cos θ over [−1, 1] (the horizon is a
    /// band edge when `rows` is even) times `cols` equal sectors in φ from +x.
    pub fn equal_area(rows: usize, cols: usize) -> Chart {
        let rings = (0..=rows).map(|k| 1.0 - 2.0 * k as f64 / rows as f64).collect();
        Chart::build(ChartKind::EqualArea, LobeFrame::new(DVec3::Z), rings, 0.0, cols, true)
    }

    /// Rings about the lobe's axis, half of them at equal mass of a lobe of the hint's width
    /// and half at equal area, with one ring edge exactly at the width (the edge of a disk,
    /// such as a sun or a cap), times `cols` equal sectors from φ = −π.
    pub fn lobe(hint: LobeHint, rows: usize, cols: usize) -> Chart {
        let width = hint.width.clamp(1e-6, PI);
        let rings = lobe_rings(width, rows);
        let mut c =
            Chart::build(ChartKind::Lobe, LobeFrame::new(hint.axis), rings, -PI, cols, false);
        c.guide = Some(RingGuide::new(width));
        c
    }

    /// Cells aligned with a grid of θ and φ lines in the local frame: the bands between its θ
    /// lines (and the horizon) and the sectors between its φ lines, each split into equal
    /// parts so that the chart has about `target_cells / 2` cells above the horizon. Below the
    /// horizon, where a grid usually has no lines, at least 4 bands of equal area.
    pub fn grid(grid: &IncidentGrid, target_cells: usize) -> Chart {
        let mut theta: Vec<f64> = grid
            .theta
            .iter()
            .copied()
            .chain([0.0, FRAC_PI_2, PI])
            .filter(|t| (0.0..=PI).contains(t))
            .collect();
        theta.sort_by(f64::total_cmp);
        theta.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        if theta.iter().filter(|t| **t > FRAC_PI_2 + 1e-12).count() < 4 {
            theta.retain(|t| *t <= FRAC_PI_2 + 1e-12);
            theta.extend((1..=4).map(|k| (-(k as f64) / 4.0).acos()));
        }
        let mut phi: Vec<f64> = grid
            .phi
            .iter()
            .copied()
            .chain([0.0, TAU])
            .filter(|p| (0.0..=TAU).contains(p))
            .collect();
        phi.sort_by(f64::total_cmp);
        phi.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let upper_bands = theta.iter().filter(|t| **t < FRAC_PI_2 - 1e-12).count().max(1);
        let base = upper_bands * (phi.len() - 1);
        let split = ((target_cells as f64 / 2.0 / base as f64).sqrt().floor() as usize).max(1);
        let mut rings = vec![1.0];
        for w in theta.windows(2) {
            let (z0, z1) = (w[0].cos(), w[1].cos());
            for k in 1..=split {
                rings.push(if k == split { z1 } else { z0 + (z1 - z0) * k as f64 / split as f64 });
            }
        }
        if let Some(last) = rings.last_mut() {
            *last = -1.0;
        }
        let mut sectors = vec![0.0];
        for w in phi.windows(2) {
            for k in 1..=split {
                sectors.push(if k == split {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * k as f64 / split as f64
                });
            }
        }
        if let Some(last) = sectors.last_mut() {
            *last = TAU;
        }
        Chart {
            kind: ChartKind::Grid,
            frame: LobeFrame::new(DVec3::Z),
            rings,
            sectors: vec![sectors],
            phi0: 0.0,
            uniform: false,
            guide: None,
            equal_sectors: false,
        }
    }

    /// Cells of equal expected count under `pdf`: rings about the hint's axis (or `axis` when
    /// there is no hint) at equal mass of `pdf`, then per ring sectors at equal mass. The
    /// masses come from a preliminary pass on a grid 4 times finer in each coordinate (3 × 2
    /// Gauss points per fine cell, the horizon arcs followed), so counts are equal to within
    /// that pass's resolution; the test's expected counts are then integrated accurately.
    pub fn equal_count(
        pdf: &(dyn Fn(DVec3) -> f64 + Sync),
        axis: DVec3,
        width: f64,
        rows: usize,
        cols: usize,
    ) -> Chart {
        let frame = LobeFrame::new(axis);
        let fine_rings = lobe_rings(width.clamp(1e-6, PI), FINE * rows);
        let fine_cols = FINE * cols;
        let dphi = TAU / fine_cols as f64;
        // Mass of each fine cell (ring i, sector j).
        let mass: Vec<Vec<f64>> = {
            use rayon::prelude::*;
            (0..FINE * rows)
                .into_par_iter()
                .map(|i| {
                    let (t0, t1) = (fine_rings[i], fine_rings[i + 1]);
                    (0..fine_cols)
                        .map(|j| {
                            let p0 = -PI + j as f64 * dphi;
                            coarse_cell_mass(pdf, &frame, t1, t0, p0, p0 + dphi)
                        })
                        .collect()
                })
                .collect()
        };
        let ring_mass: Vec<f64> = mass.iter().map(|r| r.iter().sum()).collect();
        let total: f64 = ring_mass.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            let mut c = Chart::equal_area(rows, cols);
            c.kind = ChartKind::EqualCount;
            return c;
        }
        // Ring edges at equal cumulative mass, linear inside a fine ring.
        let mut rings = equal_mass_edges(&ring_mass, &fine_rings, rows);
        rings[0] = 1.0;
        let last = rings.len() - 1;
        rings[last] = -1.0;
        // Per ring, the φ marginal from the fine cells it overlaps (by the fraction of each
        // fine ring's height inside it), and sectors at equal mass.
        let sectors: Vec<Vec<f64>> = (0..rows)
            .map(|r| {
                let (hi, lo) = (rings[r], rings[r + 1]);
                let mut marginal = vec![0.0; fine_cols];
                for (i, row) in mass.iter().enumerate() {
                    let (f0, f1) = (fine_rings[i], fine_rings[i + 1]);
                    let overlap = (hi.min(f0) - lo.max(f1)).max(0.0) / (f0 - f1);
                    if overlap > 0.0 {
                        marginal.iter_mut().zip(row).for_each(|(m, v)| *m += overlap * v);
                    }
                }
                let bins: Vec<f64> = (0..=fine_cols).map(|j| -PI + j as f64 * dphi).collect();
                equal_mass_edges(&marginal, &bins, cols)
            })
            .collect();
        Chart {
            kind: ChartKind::EqualCount,
            frame,
            rings,
            sectors,
            phi0: -PI,
            uniform: false,
            guide: None,
            equal_sectors: false,
        }
    }

    fn build(
        kind: ChartKind,
        frame: LobeFrame,
        rings: Vec<f64>,
        phi0: f64,
        cols: usize,
        uniform: bool,
    ) -> Chart {
        let sectors = (0..=cols)
            .map(|k| if k == cols { phi0 + TAU } else { phi0 + TAU * k as f64 / cols as f64 })
            .collect();
        Chart {
            kind,
            frame,
            rings,
            sectors: vec![sectors],
            phi0,
            uniform,
            guide: None,
            equal_sectors: true,
        }
    }

    /// Which chart this is.
    pub fn kind(&self) -> ChartKind {
        self.kind
    }

    /// The axis of the rings (+z for the local-frame charts).
    pub fn axis(&self) -> DVec3 {
        self.frame.axis
    }

    /// Rings (rows of the pictures).
    pub fn rows(&self) -> usize {
        self.rings.len() - 1
    }

    /// Sectors per ring (columns of the pictures).
    pub fn cols(&self) -> usize {
        self.sectors[0].len() - 1
    }

    /// Cells, `rows × cols`, numbered row-major from the ring at the axis.
    pub fn cells(&self) -> usize {
        self.rows() * self.cols()
    }

    /// cos α at the upper and lower edges of ring `r` (upper > lower).
    pub fn ring(&self, r: usize) -> (f64, f64) {
        (self.rings[r], self.rings[r + 1])
    }

    /// The φ range `[φ0, φ1)` of sector `k` of ring `r`.
    pub fn sector(&self, r: usize, k: usize) -> (f64, f64) {
        let s = self.sector_edges(r);
        (s[k], s[k + 1])
    }

    fn sector_edges(&self, r: usize) -> &[f64] {
        if self.sectors.len() == 1 { &self.sectors[0] } else { &self.sectors[r] }
    }

    /// The solid angle of cell `i` (sr).
    pub fn solid_angle(&self, i: usize) -> f64 {
        let (r, k) = (i / self.cols(), i % self.cols());
        let ((hi, lo), (p0, p1)) = (self.ring(r), self.sector(r, k));
        (hi - lo) * (p1 - p0)
    }

    /// The cell holding the unit direction `w`. A ring holds its upper edge, a sector its
    /// lower edge (so the horizon, an edge of the equal-area chart, belongs to the ring below).
    #[inline]
    pub fn cell_of(&self, w: DVec3) -> usize {
        let (rows, cols) = (self.rows(), self.cols());
        if self.uniform {
            // The local frame (axis +z, φ from +x), equal steps: arithmetic, on the kernel the
            // lanes of `cells_of_lanes` run.
            let (r, k) = uniform_coordinates(w.x, w.y, w.z, rows as f64, cols as f64);
            return uniform_flat(r, k, rows, cols);
        }
        let (t, phi) = frame_coordinates(self.frame.basis(), w.x, w.y, w.z);
        let guess = self.guide.map(|g| g.position(t, rows as f64));
        self.cell_at(t, phi, guess)
    }

    /// The cell holding the frame coordinates (cos α, φ): ring and sector by binary search, or
    /// from a guess of the ring's position (`rows · h(t)`, see [`RingGuide`]) and of the
    /// sector's (equal sectors), each checked against its edges — the same cell either way.
    #[inline]
    fn cell_at(&self, t: f64, phi: f64, ring_guess: Option<f64>) -> usize {
        let (rows, cols) = (self.rows(), self.cols());
        // Ring r holds (rings[r + 1], rings[r]]: r is the number of inner edges ≥ t.
        let r = match ring_guess {
            Some(x) if x.is_finite() => {
                let mut r = (x.max(0.0) as usize).min(rows - 1);
                while r > 0 && self.rings[r] < t {
                    r -= 1;
                }
                while r + 1 < rows && self.rings[r + 1] >= t {
                    r += 1;
                }
                r
            }
            _ => self.rings[1..rows].partition_point(|&e| e >= t),
        };
        let edges = self.sector_edges(r);
        let phi = self.in_range(phi);
        // Sector k holds [edges[k], edges[k + 1]): k is the number of inner edges ≤ φ.
        let k = if self.equal_sectors {
            let x = (phi - self.phi0) * (cols as f64 / TAU);
            let mut k = (x.max(0.0) as usize).min(cols - 1);
            while k > 0 && edges[k] > phi {
                k -= 1;
            }
            while k + 1 < cols && edges[k + 1] <= phi {
                k += 1;
            }
            k
        } else {
            edges[1..cols].partition_point(|&e| e <= phi)
        };
        r * cols + k
    }

    /// The cells of four finite unit directions given as lanes of their components: bit for
    /// bit [`Chart::cell_of`] of each, the coordinates (and the guesses of the lobe chart's
    /// rings) four lanes at a time, the checks against the edges one lane at a time.
    #[inline]
    pub fn cells_of_lanes(&self, x: f64x4, y: f64x4, z: f64x4) -> [usize; 4] {
        let (rows, cols) = (self.rows(), self.cols());
        if self.uniform {
            let (r, k) = uniform_coordinates(x, y, z, rows as f64, cols as f64);
            let (r, k) = (r.to_array(), k.to_array());
            return std::array::from_fn(|l| uniform_flat(r[l], k[l], rows, cols));
        }
        let (t, phi) = frame_coordinates(self.frame.basis(), x, y, z);
        let guess = self.guide.map(|g| g.position(t, rows as f64).to_array());
        let (t, phi) = (t.to_array(), phi.to_array());
        std::array::from_fn(|l| self.cell_at(t[l], phi[l], guess.map(|g| g[l])))
    }

    /// φ moved into `[phi0, phi0 + 2π)`.
    #[inline]
    fn in_range(&self, phi: f64) -> f64 {
        let p = self.phi0 + wrap_turn(phi - self.phi0);
        if p >= self.phi0 + TAU { self.phi0 } else { p }
    }

    /// The direction at (cos α, φ) of the chart's frame.
    #[inline]
    pub fn direction(&self, cos_a: f64, phi: f64) -> DVec3 {
        let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
        self.frame.direction(cos_a, sin_a, phi)
    }

    pub(crate) fn frame(&self) -> &LobeFrame {
        &self.frame
    }

    /// True when the cells are those of the local frame (axis +z, φ from +x), where a model's
    /// grid lines are lines of the chart's coordinates.
    pub(crate) fn is_local(&self) -> bool {
        self.frame.axis == DVec3::Z && self.phi0 == 0.0
    }
}

/// `x.rem_euclid(2π)` without its floating-point remainder for x in [−2π, 4π) (the azimuths
/// of atan2 less an offset in [0, 2π)), where `rem_euclid` computes x, x + 2π (the same
/// rounded sum) or x − 2π (exact, by Sterbenz's lemma): the same value, and outside that
/// range `rem_euclid` itself.
#[inline]
fn wrap_turn(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        x
    } else if (-TAU..0.0).contains(&x) {
        x + TAU
    } else if (TAU..2.0 * TAU).contains(&x) {
        x - TAU
    } else {
        x.rem_euclid(TAU)
    }
}

/// The equal-area chart's cell coordinates of a direction as reals, before truncation: the
/// row (1 − z)/2 · rows (z clamped to [−1, 1]) and the column φ · cols/2π, φ = atan2(y, x) moved
/// into [0, 2π) as [`brdf::geometry::wrap_angle`] does (a value rounding to 2π is 0). The
/// atan2 is `brdf::simd::atan::atan2` (≤ 2 ulp of `std`), the same for one direction and four.
#[inline(always)]
fn uniform_coordinates<R: Real>(x: R, y: R, z: R, rows: f64, cols: f64) -> (R, R) {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    let z = R::select(z.gt(one), one, R::select(z.lt(-one), -one, z));
    let row = (one - z) * R::splat(0.5) * R::splat(rows);
    let phi = atan2(y, x);
    let phi = R::select(phi.lt(zero), phi + R::splat(TAU), phi);
    let phi = R::select(phi.ge(R::splat(TAU)), zero, phi);
    (row, phi * R::splat(cols / TAU))
}

/// (cos α, φ) of a unit direction in a chart's frame `(s, t, a)` ([`LobeFrame::basis`]): the
/// dot products, cos α clamped to [−1, 1], and φ = atan2(w·t, w·s) ∈ (−π, π] by
/// `brdf::simd::atan::atan2` (≤ 2 ulp of `std`), the same for one direction and four.
#[inline(always)]
fn frame_coordinates<R: Real>(basis: (DVec3, DVec3, DVec3), x: R, y: R, z: R) -> (R, R) {
    let (s, t, a) = basis;
    let dot = |v: DVec3| x * R::splat(v.x) + y * R::splat(v.y) + z * R::splat(v.z);
    let one = R::splat(1.0);
    let c = dot(a);
    let c = R::select(c.gt(one), one, R::select(c.lt(-one), -one, c));
    (c, atan2(dot(t), dot(s)))
}

/// The row-major cell of the coordinates of [`uniform_coordinates`], truncated and kept inside
/// the chart.
#[inline(always)]
fn uniform_flat(row: f64, col: f64, rows: usize, cols: usize) -> usize {
    (row as usize).min(rows - 1) * cols + (col as usize).min(cols - 1)
}

/// Ring edges (cos α, from 1 to −1) solving ½ G(t) + ½ A(t) = k / rows for a lobe of the given
/// width (see the module documentation), with the edge nearest cos(width) moved onto it.
fn lobe_rings(width: f64, rows: usize) -> Vec<f64> {
    let kappa = 1.0 / (width * width);
    // G(t) = (1 − e^{κ(t−1)}) / (1 − e^{−2κ}), written with exp_m1 for small κ.
    let g = |t: f64| (-(kappa * (t - 1.0)).exp_m1()) / (-(-2.0 * kappa).exp_m1());
    let h = |t: f64| 0.5 * g(t) + 0.25 * (1.0 - t);
    let mut rings = vec![1.0];
    for k in 1..rows {
        let target = k as f64 / rows as f64;
        let (mut lo, mut hi) = (-1.0f64, 1.0f64); // h(hi) ≤ target ≤ h(lo)
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if h(mid) < target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        rings.push(0.5 * (lo + hi));
    }
    rings.push(-1.0);
    if width < PI {
        let edge = width.cos();
        let nearest =
            (1..rows).min_by(|&a, &b| (rings[a] - edge).abs().total_cmp(&(rings[b] - edge).abs()));
        if let Some(i) = nearest
            && edge < rings[i - 1]
            && edge > rings[i + 1]
        {
            rings[i] = edge;
        }
    }
    rings
}

/// A coarse ∫ pdf over one cell of `frame` ((cos α, φ) ∈ [t_lo, t_hi] × [p0, p1]): 3 Gauss
/// points in cos α, and 2 in φ on each piece of the horizon arcs inside the sector.
fn coarse_cell_mass(
    pdf: &(dyn Fn(DVec3) -> f64 + Sync),
    frame: &LobeFrame,
    t_lo: f64,
    t_hi: f64,
    p0: f64,
    p1: f64,
) -> f64 {
    const G3: [(f64, f64); 3] = [
        (-0.774_596_669_241_483_4, 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        (0.774_596_669_241_483_4, 5.0 / 9.0),
    ];
    const G2: [(f64, f64); 2] = [(-0.577_350_269_189_625_8, 1.0), (0.577_350_269_189_625_8, 1.0)];
    let (tc, th) = (0.5 * (t_lo + t_hi), 0.5 * (t_hi - t_lo));
    let mut sum = 0.0;
    for (x, wx) in G3 {
        let t = tc + th * x;
        let s = (1.0 - t * t).max(0.0).sqrt();
        for (a, b, region) in arc_pieces(frame, t, s, p0, p1) {
            let (pc, ph) = (0.5 * (a + b), 0.5 * (b - a));
            for (y, wy) in G2 {
                let v = pdf(frame.direction_in(region, t, s, pc + ph * y));
                if v.is_finite() {
                    sum += wx * th * wy * ph * v;
                }
            }
        }
    }
    sum.max(0.0)
}

/// The pieces of the sector `[p0, p1]` on which the direction at cos α = `t` stays on one side
/// of the horizon, with that side: the sector intersected with the upper and the lower arc of
/// `LobeFrame::phi_breaks`, taken modulo 2π.
pub(crate) fn arc_pieces(
    frame: &LobeFrame,
    t: f64,
    s: f64,
    p0: f64,
    p1: f64,
) -> impl Iterator<Item = (f64, f64, Region)> {
    let arcs = [Region::Upper, Region::Lower].map(|r| frame.phi_breaks(r, t, s).map(|b| (b, r)));
    arcs.into_iter().flatten().flat_map(move |([a, _, b], r)| {
        [-1.0, 0.0, 1.0].into_iter().filter_map(move |m: f64| {
            let (lo, hi) = (a.max(p0 + m * TAU), b.min(p1 + m * TAU));
            (hi > lo).then_some((lo - m * TAU, hi - m * TAU, r))
        })
    })
}

/// `parts + 1` edges from `bins[0]` to `bins[last]` (increasing or decreasing) at equal
/// cumulative mass of `marginal` (the mass between `bins[j]` and `bins[j + 1]`), linear inside a
/// bin; equal steps when the marginal is 0. Consecutive edges differ by at least 10⁻¹² (a run
/// of empty bins would otherwise give a cell of zero size).
fn equal_mass_edges(marginal: &[f64], bins: &[f64], parts: usize) -> Vec<f64> {
    let (start, end) = (bins[0], bins[bins.len() - 1]);
    let total: f64 = marginal.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return (0..=parts)
            .map(|k| if k == parts { end } else { start + (end - start) * k as f64 / parts as f64 })
            .collect();
    }
    let direction = (end - start).signum();
    let mut edges = vec![start];
    let (mut acc, mut j) = (0.0, 0);
    for k in 1..parts {
        let target = total * k as f64 / parts as f64;
        while j < marginal.len() && acc + marginal[j] < target {
            acc += marginal[j];
            j += 1;
        }
        let jc = j.min(marginal.len() - 1);
        let f = if marginal[jc] > 0.0 { (target - acc) / marginal[jc] } else { 0.0 };
        let e = bins[jc] + (bins[jc + 1] - bins[jc]) * f.clamp(0.0, 1.0);
        let prev = *edges.last().unwrap_or(&start);
        edges.push(if direction > 0.0 { e.max(prev + 1e-12) } else { e.min(prev - 1e-12) });
    }
    edges.push(end);
    edges
}

#[cfg(test)]
mod tests {

    /// The wrap without the remainder is `rem_euclid(2π)` over its range, at its ends and
    /// beyond (the value; −0 and +0 alike, as the sum with the chart's start makes them).
    #[test]
    fn wrap_turn_is_rem_euclid() {
        let mut xs: Vec<f64> =
            (0..20_000).map(|i| -2.0 * TAU + i as f64 * 6.0 * TAU / 20_000.0).collect();
        for e in [-TAU, 0.0, TAU, 2.0 * TAU, -2.0 * TAU, 3.0 * TAU] {
            for k in -3..=3i64 {
                xs.push(f64::from_bits(e.to_bits().wrapping_add(k as u64)));
            }
        }
        xs.extend([-0.0, 1e300, -1e300, f64::NAN]);
        for x in xs {
            let (a, b) = (wrap_turn(x), x.rem_euclid(TAU));
            assert!(a == b || (a.is_nan() && b.is_nan()), "{x}: {a} vs {b}");
        }
    }
    use super::*;
    use brdf::geometry::spherical_direction;

    #[test]
    fn equal_area_cells_match_the_arithmetic_and_the_search() {
        let c = Chart::equal_area(50, 100);
        let slow = Chart { uniform: false, equal_sectors: false, ..c.clone() };
        for i in 0..2000 {
            let w = crate::directions::fibonacci(i, 2000, false);
            assert_eq!(c.cell_of(w), slow.cell_of(w), "{w}");
        }
        // The horizon is a row edge: just above is row 24, just below row 25.
        assert_eq!(c.cell_of(DVec3::new(1.0, 0.0, 1e-12)) / 100, 24);
        assert_eq!(c.cell_of(DVec3::new(1.0, 0.0, -1e-12)) / 100, 25);
        assert_eq!(c.cell_of(-DVec3::Z) / 100, 49);
    }

    /// The lobe chart's cells found from the guesses of ring and sector are those of the
    /// binary searches, for sharp and broad lobes, on the edges themselves (the width's edge
    /// among them) and on either side of them, and at the poles.
    #[test]
    fn guessed_cells_are_those_of_the_search() {
        for (exponent, rows, cols) in [(1e6, 52, 50), (1000.0, 52, 50), (20.0, 20, 30), (0.5, 8, 6)]
        {
            let axis = spherical_direction(0.7, 0.3);
            let c = Chart::lobe(LobeHint::cosine_power(axis, exponent), rows, cols);
            let slow = Chart { guide: None, equal_sectors: false, ..c.clone() };
            let mut ts: Vec<f64> = c.rings.clone();
            ts.extend(c.rings.iter().flat_map(|&t| [t.next_up(), t.next_down()]));
            ts.extend((0..400).map(|i| 1.0 - 2.0 * (i as f64 / 399.0).powi(3)));
            let mut phis: Vec<f64> = c.sectors[0].clone();
            phis.extend(c.sectors[0].iter().flat_map(|&p| [p.next_up(), p.next_down()]));
            for &t in ts.iter().filter(|t| (-1.0..=1.0).contains(*t)) {
                for &p in &phis {
                    let guess = c.guide.map(|g| g.position(t, rows as f64));
                    assert_eq!(
                        c.cell_at(t, p, guess),
                        slow.cell_at(t, p, None),
                        "n = {exponent}, t = {t}, φ = {p}"
                    );
                }
            }
        }
    }

    /// Four lanes give the cells of each direction alone, on the arithmetic and the search
    /// paths, at the poles, the horizon and the seam φ = 0 (y = ±0, x > 0).
    #[test]
    fn lanes_give_the_cells_of_one_direction() {
        let mut ws: Vec<DVec3> =
            (0..64).map(|i| spherical_direction(0.05 * i as f64, 0.1 * i as f64 - 3.0)).collect();
        ws.extend([DVec3::Z, -DVec3::Z, DVec3::X, DVec3::new(1.0, -0.0, 0.0)]);
        ws.extend([DVec3::new(1.0, -1e-300, 0.0), DVec3::new(-1.0, 1e-300, 0.0), -DVec3::X]);
        ws.push(DVec3::new(0.6, -1e-17, 0.8));
        let axis = spherical_direction(0.7, 0.3);
        let charts =
            [Chart::equal_area(50, 100), Chart::lobe(LobeHint::cosine_power(axis, 50.0), 20, 30)];
        for c in &charts {
            for q in ws.chunks(4) {
                let v = |f: fn(&DVec3) -> f64| {
                    f64x4::new(std::array::from_fn(|l| q.get(l).map_or(0.0, f)))
                };
                let cells = c.cells_of_lanes(v(|w| w.x), v(|w| w.y), v(|w| w.z));
                for (l, w) in q.iter().enumerate() {
                    assert_eq!(cells[l], c.cell_of(*w), "{w} {:?}", c.kind());
                }
            }
        }
        // The seam: just below φ = 2π rounds to 2π, which is sector 0.
        assert_eq!(charts[0].cell_of(DVec3::new(0.6, -1e-17, 0.8)) % 100, 0);
        assert_eq!(charts[0].cell_of(DVec3::new(0.6, -1e-3, 0.8)) % 100, 99);
    }

    #[test]
    fn lobe_rings_are_refined_at_the_lobe_and_cover_the_sphere() {
        let axis = spherical_direction(0.7, 0.3);
        let c = Chart::lobe(LobeHint::cosine_power(axis, 1000.0), 50, 20);
        assert_eq!(c.rings[0], 1.0);
        assert_eq!(*c.rings.last().unwrap(), -1.0);
        assert!(c.rings.windows(2).all(|w| w[0] > w[1]), "{:?}", c.rings);
        // Half the rings lie within ~3 widths of the axis (cos α > cos 0.1).
        let inside = c.rings.iter().filter(|&&t| t > 0.1f64.cos()).count();
        assert!((24..=28).contains(&inside), "{inside}");
        // One edge on the width 1/√1000.
        assert!(c.rings.iter().any(|&t| t == (1000f64).sqrt().recip().cos()));
        // Directions land in the ring and sector whose ranges hold them.
        for i in 0..500 {
            let w = crate::directions::fibonacci(i, 500, false);
            let cell = c.cell_of(w);
            let (r, k) = (cell / c.cols(), cell % c.cols());
            let (t, phi) = frame_coordinates(c.frame.basis(), w.x, w.y, w.z);
            let (hi, lo) = c.ring(r);
            let (p0, p1) = c.sector(r, k);
            assert!(t <= hi && t >= lo && (p0..p1).contains(&c.in_range(phi)), "{w}");
        }
        let total: f64 = (0..c.cells()).map(|i| c.solid_angle(i)).sum();
        assert!((total - 4.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn grid_cells_follow_the_grid_lines() {
        let grid = IncidentGrid { theta: vec![0.3, 0.9], phi: vec![1.0, 4.0] };
        let c = Chart::grid(&grid, 200);
        // 3 bands above the horizon × 3 sectors = 9 base cells, split 3 × 3 for ~100.
        assert_eq!(c.cols(), 9);
        for t in [0.3f64, 0.9, FRAC_PI_2] {
            assert!(c.rings.iter().any(|&z| (z - t.cos()).abs() < 1e-15), "{t}");
        }
        for p in [1.0, 4.0] {
            assert!(c.sectors[0].contains(&p));
        }
        assert!(c.is_local());
    }

    #[test]
    fn equal_count_cells_hold_equal_shares_of_the_density() {
        // A cosine lobe about +z (Lambertian): rings at equal mass have 1 − t² = k/rows.
        let pdf = |w: DVec3| w.z.max(0.0) / PI;
        let c = Chart::equal_count(&pdf, DVec3::Z, FRAC_PI_2, 10, 8);
        for k in 1..10 {
            let expect = (1.0 - k as f64 / 10.0).sqrt();
            assert!((c.rings[k] - expect).abs() < 2e-3, "{k}: {} vs {expect}", c.rings[k]);
        }
        // Sectors: the density is isotropic, so equal sectors.
        let (p0, p1) = c.sector(3, 2);
        assert!((p1 - p0 - TAU / 8.0).abs() < 1e-3);
    }
}
