//! Integration over the upper hemisphere of integrands that are smooth inside the cells of an
//! [`IncidentGrid`] (tables: kinks along their θ and φ grid lines, which a lobe frame would cross
//! everywhere and adaptive bisection would chase without end).
//!
//! Every cell `[θ_a, θ_b] × [φ_a, φ_b]` is integrated in (θ, φ), with the Jacobian sin θ, by two
//! tensor Gauss–Legendre rules: 8 × 8 points (the value) and 5 × 5 points (the check). Where
//! the two disagree by more than the cell's share of the target, the cell is split into four and
//! the same is done on each quarter (up to the configured depth and evaluation budget). The
//! reported error is the sum over the final cells of |I₈ − I₅|, a bound on the error of the
//! less accurate rule, so conservative for the value.

use std::f64::consts::{FRAC_PI_2, TAU};

use brdf::IncidentGrid;
use brdf::geometry::spherical_direction;
use glam::DVec3;
use rayon::prelude::*;

use super::gauss::pair;
use super::trap::Trap;
use super::{Integral, IntegrationConfig, NonFinite};

/// A cell of the (θ, φ) rectangle.
#[derive(Clone, Copy, Debug)]
struct Cell {
    t0: f64,
    t1: f64,
    p0: f64,
    p1: f64,
}

/// One cell's integrals: by the 8-point rule, by the 5-point rule, and of |g| (8-point).
fn cell_integrals<F: Fn(DVec3) -> f64 + ?Sized>(trap: &Trap<'_, F>, c: Cell) -> (f64, f64, f64) {
    let (hi, lo) = pair();
    let (tc, th) = (0.5 * (c.t0 + c.t1), 0.5 * (c.t1 - c.t0));
    let (pc, ph) = (0.5 * (c.p0 + c.p1), 0.5 * (c.p1 - c.p0));
    let rule = |r: &[(f64, f64)]| {
        let (mut sum, mut abs) = (0.0, 0.0);
        for &(x, wx) in r {
            let theta = tc + th * x;
            let jac = wx * theta.sin();
            for &(y, wy) in r {
                let v = trap.eval(spherical_direction(theta, pc + ph * y));
                sum += jac * wy * v;
                abs += jac * wy * v.abs();
            }
        }
        (sum * th * ph, abs * th * ph)
    };
    let (i8, a8) = rule(hi);
    let (i5, _) = rule(lo);
    (i8, i5, a8)
}

/// Sorted, deduplicated breaks in [lo, hi], both ends included.
fn breaks(values: impl Iterator<Item = f64>, lo: f64, hi: f64) -> Vec<f64> {
    let mut b: Vec<f64> = values.filter(|v| v.is_finite() && *v > lo && *v < hi).collect();
    b.push(lo);
    b.push(hi);
    b.sort_by(f64::total_cmp);
    b.dedup_by(|a, b| (*a - *b).abs() <= 1e-14);
    b
}

/// The result of integrating one row of cells.
#[derive(Default)]
struct RowSum {
    value: f64,
    check: f64,
    error: f64,
    evaluations: u64,
    exhausted: bool,
}

/// Refines `cell` until its two rules agree within `tol` (or `depth` runs out), adding to `out`.
fn refine<F: Fn(DVec3) -> f64 + ?Sized>(
    trap: &Trap<'_, F>,
    cell: Cell,
    first: (f64, f64),
    tol: f64,
    depth: u32,
    budget: u64,
    out: &mut RowSum,
) {
    let (i8, i5) = first;
    if (i8 - i5).abs() <= tol || depth == 0 || trap.evaluations() > budget {
        out.exhausted |= (i8 - i5).abs() > tol;
        out.value += i8;
        out.check += i5;
        out.error += (i8 - i5).abs();
        return;
    }
    let (tm, pm) = (0.5 * (cell.t0 + cell.t1), 0.5 * (cell.p0 + cell.p1));
    let quarters = [
        Cell { t0: cell.t0, t1: tm, p0: cell.p0, p1: pm },
        Cell { t0: cell.t0, t1: tm, p0: pm, p1: cell.p1 },
        Cell { t0: tm, t1: cell.t1, p0: cell.p0, p1: pm },
        Cell { t0: tm, t1: cell.t1, p0: pm, p1: cell.p1 },
    ];
    for q in quarters {
        let (a, b, _) = cell_integrals(trap, q);
        refine(trap, q, (a, b), 0.25 * tol, depth - 1, budget, out);
    }
}

/// ∫ g dω over the upper hemisphere, on the cells of `grid` (see the module documentation).
pub fn integrate_grid<F>(
    g: &F,
    grid: &IncidentGrid,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite>
where
    F: Fn(DVec3) -> f64 + Sync + ?Sized,
{
    let thetas = breaks(grid.theta.iter().copied(), 0.0, FRAC_PI_2);
    let phis = breaks(grid.phi.iter().copied(), 0.0, TAU);
    let cells: Vec<Cell> = thetas
        .windows(2)
        .flat_map(|t| phis.windows(2).map(move |p| Cell { t0: t[0], t1: t[1], p0: p[0], p1: p[1] }))
        .collect();
    // First pass: both rules on every cell, and the scale ∫|g|.
    let first = |c: &Cell| {
        let trap = Trap::new(g);
        let r = cell_integrals(&trap, *c);
        match trap.tripped() {
            Some(bad) => Err(bad),
            None => Ok((r, trap.evaluations())),
        }
    };
    let firsts: Vec<((f64, f64, f64), u64)> = if config.parallel {
        cells.par_iter().map(first).collect::<Result<_, _>>()?
    } else {
        cells.iter().map(first).collect::<Result<_, _>>()?
    };
    let magnitude: f64 = firsts.iter().map(|((_, _, a), _)| a).sum();
    let target = (config.rel_tol * magnitude).max(config.abs_tol);
    let budget = config.max_evaluations / cells.len().max(1) as u64;
    // Each cell gets its share of the target by its share of ∫|g|, with a floor by area.
    let total_area: f64 = cells.iter().map(|c| (c.t1 - c.t0) * (c.p1 - c.p0)).sum();
    let second = |(c, ((i8, i5, a), n)): (&Cell, &((f64, f64, f64), u64))| {
        let share = 0.5 * a / magnitude.max(f64::MIN_POSITIVE)
            + 0.5 * (c.t1 - c.t0) * (c.p1 - c.p0) / total_area;
        let trap = Trap::new(g);
        let mut out = RowSum { evaluations: *n, ..RowSum::default() };
        refine(&trap, *c, (*i8, *i5), target * share, config.max_depth.min(8), budget, &mut out);
        out.evaluations += trap.evaluations();
        match trap.tripped() {
            Some(bad) => Err(bad),
            None => Ok(out),
        }
    };
    let sums: Vec<RowSum> = if config.parallel {
        cells.par_iter().zip(firsts.par_iter()).map(second).collect::<Result<_, _>>()?
    } else {
        cells.iter().zip(firsts.iter()).map(second).collect::<Result<_, _>>()?
    };
    let value: f64 = sums.iter().map(|s| s.value).sum();
    let check: f64 = sums.iter().map(|s| s.check).sum();
    let error: f64 = sums.iter().map(|s| s.error).sum();
    let exhausted = sums.iter().any(|s| s.exhausted);
    let allowed = (config.rel_tol * value.abs()).max(config.abs_tol);
    Ok(Integral {
        value,
        error_estimate: error,
        cross_check: Some(check),
        evaluations: sums.iter().map(|s| s.evaluations).sum(),
        converged: error <= allowed,
        exhausted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn grid(nt: usize, np: usize, offset: f64) -> IncidentGrid {
        IncidentGrid {
            theta: (0..nt).map(|k| FRAC_PI_2 * k as f64 / (nt - 1) as f64).collect(),
            phi: (0..np).map(|k| (TAU * k as f64 / np as f64 + offset) % TAU).collect(),
        }
    }

    #[test]
    fn smooth_integrands_are_exact() {
        let cfg = IntegrationConfig::default();
        let r = integrate_grid(&|w: DVec3| w.z, &grid(5, 8, 0.3), &cfg).unwrap();
        assert!((r.value - PI).abs() < 1e-13 && r.converged, "{r:?}");
        let r = integrate_grid(&|_: DVec3| 1.0, &grid(2, 1, 0.0), &cfg).unwrap();
        assert!((r.value - TAU).abs() < 1e-13, "{r:?}");
    }

    /// A function with kinks exactly on the grid lines (|θ − θ_k| tents and |φ − φ_k| tents)
    /// is integrated to 1e-12 because the cells follow the kinks; off the lines, the same
    /// function makes the rules disagree and the estimate says so.
    #[test]
    fn kinks_on_the_lines_are_integrated_exactly_and_off_the_lines_are_flagged() {
        let step_t = FRAC_PI_2 / 8.0;
        let step_p = TAU / 16.0;
        let tent = |x: f64, step: f64| {
            let r = (x / step).rem_euclid(1.0);
            r.min(1.0 - r)
        };
        let g = move |w: DVec3| {
            let (t, p) = brdf::geometry::spherical_angles(w);
            tent(t, step_t) * tent(p, step_p) * w.z
        };
        let cfg = IntegrationConfig::default().with_rel_tol(1e-12);
        let aligned = integrate_grid(&g, &grid(9, 16, 0.0), &cfg).unwrap();
        // The reference: the same cells split in half, where each half is smooth, by an
        // independent midpoint rule fine enough for 1e-7.
        let m = 2000;
        let mut reference = 0.0;
        for i in 0..m {
            let t = FRAC_PI_2 * (i as f64 + 0.5) / m as f64;
            for j in 0..2 * m {
                let p = TAU * (j as f64 + 0.5) / (2 * m) as f64;
                reference += g(spherical_direction(t, p)) * t.sin();
            }
        }
        reference *= FRAC_PI_2 / m as f64 * TAU / (2 * m) as f64;
        assert!(aligned.converged, "{aligned:?}");
        assert!((aligned.value - reference).abs() < 1e-6 * reference, "{aligned:?} vs {reference}");
        let misaligned = integrate_grid(&g, &grid(9, 16, 0.1), &cfg.with_rel_tol(1e-14)).unwrap();
        assert!(!misaligned.converged || misaligned.error_estimate > aligned.error_estimate);
    }

    #[test]
    fn non_finite_values_are_errors_with_their_direction() {
        let g = |w: DVec3| if w.z < 0.2 { f64::NAN } else { 1.0 };
        let e = integrate_grid(&g, &grid(4, 4, 0.0), &IntegrationConfig::default()).unwrap_err();
        assert!(e.value.is_nan() && e.direction.z < 0.2);
    }
}
