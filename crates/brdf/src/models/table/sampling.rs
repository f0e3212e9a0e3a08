//! Importance sampling of a table: one piecewise-constant distribution over the incident cells
//! per outgoing cell.
//!
//! # The density
//!
//! For the outgoing cell `o` that contains `wo` (a θo × φo cell, or a θo cell in the isotropic
//! layout), each incident cell `c = [θ_p, θ_{p+1}] × [φ_q, φ_{q+1}]` (φ stands for Δφ in the
//! isotropic layout) gets the mass
//!
//! ```text
//! m(c) = A(c, o) · I_p · Δφ,    I_p = ∫_{θ_p}^{θ_{p+1}} cos θ sin θ dθ = sin(θ_{p+1} − θ_p) sin(θ_{p+1} + θ_p) / 2,
//! ```
//!
//! where `A(c, o)` is the mean over the 16 (isotropic: 8) grid nodes at the corners of the
//! cell `c × o` of the scalar `s = mean over channels of max(f, 0)`. The mean of a multilinear
//! function over a box is the mean of its corner values, so `A` is the mean of the clamped
//! interpolated f over the whole cell. It is > 0 whenever the interpolated f can be > 0
//! anywhere in `c × o` — whatever `wo` is inside `o` — because the interpolant is a convex
//! combination of exactly those corners. That is what makes the sampler unbiased: a
//! distribution built from one outgoing *node* would give zero mass to incident cells where the
//! interpolated f (which also blends the neighbouring outgoing nodes) is positive.
//!
//! A cell is chosen with probability `P(c) = m(c) / Σ m` by [`Piecewise2D`] (marginal over θ
//! rows, conditional over φ). Inside the cell, φ is uniform and θ is drawn with density
//! `∝ cos θ sin θ`, i.e. `sin²θ` uniform between `sin²θ_p` and `sin²θ_{p+1}`. The density of
//! `wi` is therefore, per unit of (θ, φ), `P(c) cos θ sin θ / (I_p Δφ)`, and per unit of solid
//! angle (divide by sin θ)
//!
//! ```text
//! pdf(wi) = P(c) · cos θi / (I_p · Δφ),
//! ```
//!
//! which is bounded (no 1/sin θ blow-up at the pole), integrates to 1 over the hemisphere, and
//! makes the weight `f cos θi / pdf = f · I_p Δφ / P(c)` proportional to `f / A(c, o)`: close
//! to constant where the table is smooth. `sample` never returns `None` for `wo` above the
//! horizon (except on a set of measure zero: a draw on a cell boundary whose neighbour has no
//! mass), so the density integrates to 1 = 1 − P(None).
//!
//! When every cell of an outgoing cell has zero mass (f ≤ 0 throughout), the distribution is
//! uniform over the cells ([`Piecewise2D`]'s convention): still a density, with weights 0.

use glam::DVec2;

use super::grid::{Axis, Grid};
use super::interpolate::{Incident, Outgoing};
use crate::BrdfError;
use crate::warp::Piecewise2D;

/// The per-outgoing-cell distributions of a table and the incident grid they live on.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Sampler {
    /// One distribution per outgoing cell, indexed `θo cell · (φo cells) + φo cell`
    /// (isotropic: `θo cell`). Rows are θi cells, columns φi (or Δφ) cells.
    dists: Vec<Piecewise2D>,
    /// The incident θ axis.
    theta: Axis,
    /// The incident φ (or Δφ) axis.
    phi: Axis,
    /// Number of φo cells (1 for the isotropic layout).
    phi_o_cells: usize,
    /// `sin²θ_k` and `cos²θ_k` at each incident θ node.
    sin2: Vec<f64>,
    cos2: Vec<f64>,
    /// `2 I_p` per incident θ cell.
    two_i: Vec<f64>,
    /// Per outgoing cell and incident cell, `(Piecewise2D density of the cell) · Δθ / I_p`: the
    /// solid-angle pdf is this times cos θi. Same indexing as `dists` × (θ cells · φ cells).
    pdf_table: Vec<f64>,
}

/// The scalar a node contributes to the sampling weights: the mean of its channels, each
/// clamped at 0 (negative measured values never make a density negative).
fn node_scalar(values: &[f64]) -> f64 {
    values.iter().map(|v| v.max(0.0)).sum::<f64>() / values.len() as f64
}

impl Sampler {
    pub fn new(grid: &Grid, data: &[f64]) -> Result<Sampler, BrdfError> {
        let scalars: Vec<f64> = data.chunks_exact(grid.channels).map(node_scalar).collect();
        let iso = grid.layout.is_isotropic();
        // Storage axes: full (θi, φi, θo, φo), isotropic (θi, θo, Δφ).
        let (theta, phi) =
            if iso { (grid.axes()[0], grid.axes()[2]) } else { (grid.axes()[0], grid.axes()[1]) };
        let (theta_o, phi_o) =
            if iso { (grid.axes()[1], None) } else { (grid.axes()[2], Some(grid.axes()[3])) };
        let node_stride = |d: usize| grid.strides()[d] / grid.channels;

        let sin2: Vec<f64> = (0..theta.nodes).map(|k| theta.node(k).sin().powi(2)).collect();
        let cos2: Vec<f64> = (0..theta.nodes).map(|k| theta.node(k).cos().powi(2)).collect();
        let two_i: Vec<f64> = (0..theta.cells())
            .map(|p| {
                let (a, b) = (theta.node(p), theta.node(p + 1));
                (b - a).sin() * (b + a).sin()
            })
            .collect();
        let pdf_scale: Vec<f64> = two_i.iter().map(|&t| 2.0 * theta.step / t).collect();
        let incident_cells = theta.cells() * phi.cells();

        let (n_ti, n_pi) = (theta.nodes, phi.nodes);
        let phi_o_cells = phi_o.map_or(1, |a| a.cells());
        let mut dists = Vec::with_capacity(theta_o.cells() * phi_o_cells);
        let mut pdf_table = Vec::with_capacity(theta_o.cells() * phi_o_cells * incident_cells);
        // Sum over the outgoing corners of the scalar, for every incident node.
        let mut corner_sum = vec![0.0; n_ti * n_pi];
        let mut func = vec![0.0; theta.cells() * phi.cells()];
        for a in 0..theta_o.cells() {
            for b in 0..phi_o_cells {
                let out_nodes: Vec<usize> = match phi_o {
                    None => vec![a * node_stride(1), (a + 1) * node_stride(1)],
                    Some(axis) => {
                        let b1 = if b + 1 == axis.nodes { 0 } else { b + 1 };
                        let (s2, s3) = (node_stride(2), node_stride(3));
                        vec![
                            a * s2 + b * s3,
                            a * s2 + b1 * s3,
                            (a + 1) * s2 + b * s3,
                            (a + 1) * s2 + b1 * s3,
                        ]
                    }
                };
                let phi_in_stride = if iso { node_stride(2) } else { node_stride(1) };
                for i in 0..n_ti {
                    for j in 0..n_pi {
                        let base = i * node_stride(0) + j * phi_in_stride;
                        corner_sum[i * n_pi + j] =
                            out_nodes.iter().map(|&o| scalars[base + o]).sum();
                    }
                }
                let corners = (4 * out_nodes.len()) as f64;
                for p in 0..theta.cells() {
                    // Density per unit (θ, φ) of Piecewise2D: mass / (Δθ Δφ) = A · I_p / Δθ.
                    let scale = 0.5 * two_i[p] / theta.step / corners;
                    for q in 0..phi.cells() {
                        let q1 = if q + 1 == n_pi { 0 } else { q + 1 };
                        let sum = corner_sum[p * n_pi + q]
                            + corner_sum[p * n_pi + q1]
                            + corner_sum[(p + 1) * n_pi + q]
                            + corner_sum[(p + 1) * n_pi + q1];
                        func[p * phi.cells() + q] = sum * scale;
                    }
                }
                let dist = Piecewise2D::new(
                    &func,
                    phi.cells(),
                    theta.cells(),
                    phi.kind.range(),
                    theta.kind.range(),
                )?;
                // The density of each cell, read back from the distribution itself at the
                // cell's centre (never on a boundary), so that `pdf` is exactly the density
                // `sample` draws with.
                for (p, scale) in pdf_scale.iter().enumerate() {
                    for q in 0..phi.cells() {
                        let centre =
                            DVec2::new((q as f64 + 0.5) * phi.step, (p as f64 + 0.5) * theta.step);
                        pdf_table.push(dist.pdf(centre) * scale);
                    }
                }
                dists.push(dist);
            }
        }
        Ok(Sampler { dists, theta, phi, phi_o_cells, sin2, cos2, two_i, pdf_table })
    }

    fn outgoing_index(&self, o: &Outgoing) -> usize {
        o.locs[0].cell * self.phi_o_cells + o.locs[1].cell
    }

    /// Draws the incident direction's θ (as `sin θ`, `cos θ`) and φ coordinate (φi, or Δφ in
    /// the isotropic layout) for the outgoing cell `o`.
    pub fn sample(&self, o: &Outgoing, u: DVec2) -> (f64, f64, f64) {
        let (p, _) = self.dists[self.outgoing_index(o)].sample(u);
        // p.y is uniform inside the chosen θ row; re-map it so that sin²θ is uniform instead.
        // The map is continuous across rows, so a draw on a row boundary is the same point
        // whichever row it is attributed to.
        let loc = self.theta.locate(p.y);
        let (sin_theta, cos_theta) = self.warp_theta(loc.cell, loc.t);
        (sin_theta, cos_theta, p.x)
    }

    /// The point at fraction `t` of θ cell `k` when `sin²θ` is spread uniformly over the cell:
    /// `sin²θ = sin²θ_k + t (sin²θ_{k+1} − sin²θ_k)`, computed from whichever end keeps it
    /// accurate (sin² from the lower node, cos² from the upper one, so that neither the pole
    /// nor the horizon loses digits). Returns `(sin θ, cos θ)`.
    fn warp_theta(&self, k: usize, t: f64) -> (f64, f64) {
        let sin2 = self.sin2[k] + t * self.two_i[k];
        let cos2 = self.cos2[k + 1] + (1.0 - t) * self.two_i[k];
        (sin2.sqrt(), cos2.sqrt())
    }

    /// The solid-angle density of [`Sampler::sample`] at the located incident direction.
    #[inline]
    pub fn pdf(&self, i: &Incident, o: &Outgoing, cos_theta_i: f64) -> f64 {
        let cells = self.theta.cells() * self.phi.cells();
        let cell = i.locs[0].cell * self.phi.cells() + i.locs[1].cell;
        self.pdf_table[self.outgoing_index(o) * cells + cell] * cos_theta_i
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::table::grid::Layout;

    #[test]
    fn within_cell_warp_spans_the_cell_uniformly_in_sin_squared() {
        let grid =
            Grid::new(Layout::Isotropic { theta_i: 5, theta_o: 2, delta_phi: 1 }, 1).unwrap();
        let s = Sampler::new(&grid, &vec![1.0; grid.len]).unwrap();
        for k in 0..4 {
            let (lo, hi) = (s.theta.node(k), s.theta.node(k + 1));
            for (t, theta) in [(0.0, lo), (1.0, hi)] {
                let (sin, cos) = s.warp_theta(k, t);
                assert!((sin - theta.sin()).abs() < 1e-15 && (cos - theta.cos()).abs() < 1e-15);
            }
            let (sin, cos) = s.warp_theta(k, 0.25);
            assert!((sin * sin + cos * cos - 1.0).abs() < 1e-15);
            let expect = lo.sin().powi(2) + 0.25 * (hi.sin().powi(2) - lo.sin().powi(2));
            assert!((sin * sin - expect).abs() < 1e-15);
        }
    }
}
