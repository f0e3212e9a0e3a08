//! ρ(wo) by a fixed tensor rule on the cells of the integrand's lobe (or of the model's grid):
//! the albedos of the max-albedo search, many of them cheap and a few precise, each at a cost
//! known in advance (the engine's adaptive passes, built for 1e-10, spend 10⁴–10⁶
//! evaluations on any albedo).

use brdf::Brdf;
use brdf::batch::{Directions, RgbBatch};
use brdf::geometry::spherical_direction;
use glam::DVec3;

use super::{Albedo, AlbedoNonFinite};
use crate::integrate::{CellAccuracy, Cells, Domain, PeakSearch, find_lobe, integrate_cells};

/// Cells per lobe panel in the azimuth of the lobe frame for an anisotropic model whose lobe
/// is declared ([`Brdf::lobe`]) or found; 2 otherwise, the halves on either side of the plane
/// of the axis and the normal.
pub const ANISOTROPIC_SECTORS: usize = 4;

/// How an estimate is computed: the cells' accuracy and, for a model without a lobe hint,
/// how hard its lobe is looked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effort {
    /// Target error relative to ∫ f cos θi (largest channel).
    pub rel_tol: f64,
    /// Points per dimension of the value rule and of the check rule, on a lobe's cells.
    pub orders: (usize, usize),
    /// The same on the cells of a model's grid, where the integrand is smooth (tables: a
    /// multilinear interpolant times cos θi sin θ), and there are hundreds of cells.
    pub grid_orders: (usize, usize),
    /// How many times a cell may be split in four.
    pub depth: u32,
    /// Evaluations after which no cell is split any more…
    pub max_evaluations: u64,
    /// …unless the albedo is within its error of the ceiling: then up to this many (at least
    /// `max_evaluations`).
    pub undecided_evaluations: u64,
    /// The peak discovery of models without a hint is the engine's (else the cheap one).
    pub thorough_peak: bool,
    /// The loosest target relative to ∫ f cos θi while the albedo stays below `ceiling`.
    pub coarse_tol: f64,
}

impl Effort {
    /// The scan's: thousands of directions, each a few thousand evaluations; up to 80 k where
    /// the albedo stands within its error of the ceiling. Beckmann (0.05, 0.2) near normal
    /// incidence is 1 − 3e-9, to be shown below 1 + 1e-6: with 20 k for every point, 278 of
    /// its 1133 scan points were left to the settling, 20.9 M evaluations in all against
    /// 15.3 M now (GGX α = 0.01: 5.6 → 3.4 M); the albedos far below the ceiling that never
    /// converge (a MERL table's nearest-bin values) still stop at 20 k.
    pub const SCAN: Effort = Effort {
        rel_tol: 1e-7,
        orders: (6, 4),
        grid_orders: (3, 2),
        depth: 6,
        max_evaluations: 20_000,
        undecided_evaluations: 80_000,
        thorough_peak: false,
        coarse_tol: 1e-4,
    };
    /// The second look at a scan point the scan left undecided: to 1e-10, or until shown
    /// below the ceiling.
    pub const SETTLE: Effort = Effort {
        rel_tol: 1e-10,
        orders: (8, 5),
        grid_orders: (5, 3),
        depth: 10,
        max_evaluations: 200_000,
        undecided_evaluations: 200_000,
        thorough_peak: true,
        coarse_tol: 1e-3,
    };
    /// The local search's: a maximum located to 1e-10 where the budget allows.
    pub const LOCATE: Effort = Effort {
        rel_tol: 1e-10,
        orders: (8, 5),
        grid_orders: (6, 4),
        depth: 12,
        max_evaluations: 100_000,
        undecided_evaluations: 100_000,
        thorough_peak: true,
        coarse_tol: 1e-11,
    };
}

/// ρ(θo, φo) per channel on the cells of the integrand (see the module documentation): to
/// `effort.rel_tol` where the largest channel reaches `ceiling`, and below it only as
/// accurately as showing it below `ceiling` needs (at most `effort.coarse_tol`); pass
/// `f64::INFINITY` for the same accuracy everywhere.
pub fn albedo_estimate(
    model: &dyn Brdf,
    theta_o: f64,
    phi_o: f64,
    effort: &Effort,
    ceiling: f64,
) -> Result<Albedo, AlbedoNonFinite> {
    let wo = spherical_direction(theta_o, phi_o);
    let g = |wi: DVec3| model.eval_cos(wi, wo);
    let mut evaluations = 0;
    let mut orders = effort.orders;
    let declared = model.lobe(wo);
    // A grid only for a model without a lobe (see `Brdf::incident_grid`).
    let cells = match model.incident_grid(wo).filter(|_| declared.is_none()) {
        Some(grid) => {
            orders = effort.grid_orders;
            Cells::grid(&grid)
        }
        None => {
            let hint = match declared {
                Some(h) => Some(h),
                None => {
                    let search =
                        if effort.thorough_peak { PeakSearch::THOROUGH } else { PeakSearch::CHEAP };
                    let largest = |wi: DVec3| g(wi).0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let (found, n) = find_lobe(&largest, Domain::UpperHemisphere, &search)
                        .map_err(|e| AlbedoNonFinite { wi: e.direction, wo, value: e.value })?;
                    evaluations += n;
                    found
                }
            };
            // An anisotropic lobe is elongated in some azimuth of the lobe frame, not
            // symmetric about the plane of the axis and the normal: four sectors per panel
            // from the start save the splits in u that reaching it by four-way splits costs
            // (the max-albedo search of Beckmann (0.05, 0.2): 28.7 → 18.3 CPU s; eight:
            // 18.1; the scan of a hint-less GGX (0.1, 0.4): 7830 → 5632 evaluations per
            // direction). Only for a lobe declared or found: the error bound's safety factor
            // was measured on the two-sector cells, and on a step across them (the stepped
            // Lambertian of tests/albedo_errors.rs, where no lobe is found) four sectors let
            // both rules agree while 85 times their difference off.
            let sectors =
                if hint.is_some() && !model.is_isotropic() { ANISOTROPIC_SECTORS } else { 2 };
            Cells::lobe_sectors(
                hint.map_or(DVec3::Z, |h| h.axis),
                hint.map(|h| h.width),
                hint.and_then(|h| h.elongation),
                sectors,
            )
        }
    };
    let accuracy = CellAccuracy {
        rel_tol: effort.rel_tol,
        abs_tol: 1e-300,
        orders,
        depth: effort.depth,
        max_evaluations: effort.max_evaluations,
        undecided_evaluations: effort.undecided_evaluations.max(effort.max_evaluations),
        ceiling,
        coarse_tol: effort.coarse_tol,
    };
    // The cells' points in batches, through the model's vectorised kernel where it has one
    // (bit for bit its `eval_cos`).
    let batch = |wi: &Directions, out: &mut RgbBatch| model.eval_cos_many(wo, wi, out);
    let r = integrate_cells(&batch, &cells, &accuracy).map_err(|e| AlbedoNonFinite {
        wi: e.direction,
        wo,
        value: e.value,
    })?;
    Ok(Albedo {
        theta_o,
        phi_o,
        channels: r.value,
        error_estimate: r.error,
        evaluations: evaluations + r.evaluations,
        converged: !r.exhausted,
    })
}
