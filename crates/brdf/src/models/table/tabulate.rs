//! Building a table from any model, and measuring how far the table is from it.

use std::f64::consts::TAU;

use glam::DVec3;

use super::grid::{AxisKind, Grid, Layout};
use super::{Channels, Table};
use crate::geometry::spherical_direction;
use crate::{Brdf, BrdfError, Rgb};

/// How far a table is from a model, measured at the centres of the table's cells (between
/// nodes, where interpolation is least accurate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviation {
    /// The largest |table − model| over the probes and the channels, in sr⁻¹.
    pub max_abs: f64,
    /// The pair of directions where it occurs.
    pub wi: DVec3,
    /// See `wi`.
    pub wo: DVec3,
    /// The largest value of the model over the probes (a scale for `max_abs`).
    pub model_max: f64,
    /// The number of pairs of directions compared.
    pub probes: usize,
}

impl Deviation {
    /// `max_abs / model_max` (0 for a model that is 0 at every probe and a table that agrees).
    pub fn relative_to_peak(&self) -> f64 {
        if self.model_max > 0.0 {
            self.max_abs / self.model_max
        } else if self.max_abs == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }
}

/// The pair of directions at the grid angles `angles` (storage order): the full layout uses
/// them as they are; the isotropic one puts `wo` at φo = `phi_o` and `wi` at φi = φo + Δφ.
fn directions(layout: &Layout, angles: &[f64], phi_o: f64) -> (DVec3, DVec3) {
    match layout {
        Layout::Full { .. } => {
            (spherical_direction(angles[0], angles[1]), spherical_direction(angles[2], angles[3]))
        }
        Layout::Isotropic { .. } => (
            spherical_direction(angles[0], phi_o + angles[2]),
            spherical_direction(angles[1], phi_o),
        ),
    }
}

impl Table {
    /// Tabulates `model` (RGB) at the nodes of `layout`. See [`Table::tabulate_with`].
    ///
    /// ```
    /// use brdf::{Brdf, Lambertian, Rgb};
    /// use brdf::models::table::{Layout, Table};
    /// let white = Lambertian::new(Rgb::new(0.8, 0.5, 0.2))?;
    /// let table = Table::tabulate(&white, Layout::Isotropic { theta_i: 4, theta_o: 4, delta_phi: 8 })?;
    /// let (wi, wo) = (brdf::geometry::spherical_direction(0.3, 1.0), glam::DVec3::Z);
    /// assert_eq!(table.eval(wi, wo), white.eval(wi, wo)); // constant: exact
    /// # Ok::<(), brdf::BrdfError>(())
    /// ```
    pub fn tabulate(model: &dyn Brdf, layout: Layout) -> Result<Table, BrdfError> {
        Table::tabulate_with(model, layout, Channels::Rgb, &mut |_, _| {})
    }

    /// Tabulates `model` at the nodes of `layout`: the full layout evaluates
    /// `model.eval(ω(θi, φi), ω(θo, φo))` at every node, the isotropic one
    /// `model.eval(ω(θi, Δφ), ω(θo, 0))` (which describes the model only if it is isotropic).
    /// Horizon nodes are evaluated at θ = π/2 as `f64` (cos θ = 6.1·10⁻¹⁷ > 0), i.e. just above
    /// the horizon. `Channels::Grey` stores the mean of the model's three channels.
    ///
    /// `progress(done, total)` is called from time to time with the number of nodes done.
    /// A model value that is NaN or infinite is an error naming the node.
    pub fn tabulate_with(
        model: &dyn Brdf,
        layout: Layout,
        channels: Channels,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<Table, BrdfError> {
        let grid = Grid::new(layout, channels.count()).map_err(BrdfError::Table)?;
        let nodes = grid.len / grid.channels;
        let report_every = (nodes / 200).max(1);
        let mut data = Vec::with_capacity(grid.len);
        let mut angles = vec![0.0; grid.axes().len()];
        for n in 0..nodes {
            let (idx, _) = grid.unflatten(n * grid.channels);
            for ((a, axis), &k) in angles.iter_mut().zip(grid.axes()).zip(&idx) {
                *a = axis.node(k);
            }
            let (wi, wo) = directions(&layout, &angles, 0.0);
            let f = model.eval(wi, wo);
            if !f.is_finite() {
                return Err(BrdfError::Table(format!(
                    "{} returned {f} at {}",
                    model.name(),
                    grid.describe_index(n * grid.channels).replace(", channel 0", "")
                )));
            }
            match channels {
                Channels::Rgb => data.extend_from_slice(&f.0),
                Channels::Grey => data.push(f.mean()),
            }
            if (n + 1) % report_every == 0 || n + 1 == nodes {
                progress(n + 1, nodes);
            }
        }
        Table::new(layout, channels, data, model.name())
    }

    /// Compares the table with `model` at the centre of every cell of the grid (the midpoint
    /// of each θ and φ cell), where multilinear interpolation is furthest from the nodes. An
    /// isotropic table is probed at φo spread over [0, 2π) and φi = φo + Δφ, so that the
    /// difference also shows how far the model is from isotropic.
    pub fn deviation_from(&self, model: &dyn Brdf) -> Deviation {
        let layout = self.grid.layout;
        let axes = self.grid.axes();
        let cells: Vec<usize> = axes.iter().map(|a| a.cells()).collect();
        let total: usize = cells.iter().product();
        let mut dev =
            Deviation { max_abs: 0.0, wi: DVec3::Z, wo: DVec3::Z, model_max: 0.0, probes: total };
        let mut angles = vec![0.0; axes.len()];
        for n in 0..total {
            let mut rest = n;
            for ((a, axis), &c) in angles.iter_mut().zip(axes).zip(&cells).rev() {
                let k = rest % c;
                rest /= c;
                *a = match axis.kind {
                    AxisKind::Polar => 0.5 * (axis.node(k) + axis.node(k + 1)),
                    AxisKind::Azimuthal => (k as f64 + 0.5) * axis.step,
                };
            }
            // Isotropic tables are probed at azimuths φo spread over the circle (a golden-ratio
            // sequence), so that a model that is not isotropic shows its difference.
            let phi_o = TAU * (n as f64 * 0.618_033_988_749_894_9).fract();
            let (wi, wo) = directions(&layout, &angles, phi_o);
            let exact = model.eval(wi, wo);
            let diff = (self.eval(wi, wo) - exact).map(f64::abs);
            // NaN never compares greater: a NaN difference must still be reported.
            let d = if diff.is_finite() { diff.max_channel() } else { f64::NAN };
            if d.is_nan() || d > dev.max_abs {
                dev.max_abs = d;
                dev.wi = wi;
                dev.wo = wo;
                if d.is_nan() {
                    break;
                }
            }
            dev.model_max = dev.model_max.max(exact.max_channel());
        }
        dev
    }

    /// The value at the node with indices `idx` (storage order), or `None` if out of range.
    pub fn node_value(&self, idx: &[usize]) -> Option<Rgb> {
        if idx.len() != self.grid.axes().len()
            || idx.iter().zip(self.grid.axes()).any(|(&i, a)| i >= a.nodes)
        {
            return None;
        }
        let k = self.grid.offset(idx);
        Some(if self.grid.channels == 3 {
            Rgb::new(self.data[k], self.data[k + 1], self.data[k + 2])
        } else {
            Rgb::splat(self.data[k])
        })
    }
}
