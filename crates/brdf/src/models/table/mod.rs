//! Tabulated BRDFs: [`Table`], values of f_r on a regular grid of angles, interpolated
//! multilinearly and importance-sampled cell by cell.
//!
//! # The grid
//!
//! A table stores f_r (sr⁻¹, without the cosine, like every model of the crate) at the nodes of
//! a regular grid, in one of two [`Layout`]s:
//!
//! - **full**: the course notes' `f_r[θi][φi][θo][φo][colour]`;
//! - **isotropic**: `f_r[θi][θo][Δφ][colour]`, `Δφ = φi − φo` wrapped into `[0, 2π)`.
//!
//! Each axis has its own number of nodes:
//!
//! - θ axes (θi, θo): `n ≥ 2` nodes `θ_k = k · (π/2)/(n−1)`, `k = 0 … n−1`. The first node is
//!   the normal, the last the horizon: both ends are included, and there are `n − 1` cells.
//! - φ axes (φi, φo, Δφ): `n ≥ 1` nodes `φ_k = k · 2π/n`, `k = 0 … n−1`, periodic: 2π is node
//!   0 again, there are `n` cells, and the last one joins `φ_{n−1}` to `φ_0 + 2π`.
//!
//! The flat data array lists the nodes in that order with the last axis varying fastest and the
//! colour channel fastest of all: the value of channel `c` at node `(a, b, c', d)` of a full
//! table is `data[((a · nφi + b) · nθo + c') · nφo + d) · channels + c]`. Tables have 3 channels
//! (RGB) or 1 (grey, the same value in every channel of [`Brdf::eval`]).
//!
//! # Evaluation
//!
//! [`Brdf::eval`] returns 0 when either direction is at or below the horizon. Above it, the
//! angles of the pair are located on the grid — θ = `atan2(|w_xy|, w_z)`, φ from +x, and in the
//! isotropic layout Δφ from one `atan2` of the two azimuthal projections — and f_r is the
//! multilinear interpolation between the 2⁴ (isotropic: 2³) surrounding nodes, periodic in φ
//! and Δφ. A constant table is reproduced exactly, so tabulating a [`Lambertian`](crate::Lambertian)
//! loses nothing.
//!
//! # Accuracy
//!
//! Multilinear interpolation is second order: halving every step divides the error by about
//! 4. Measured on a table of Phong n = 10 with the notes' constant C = (n+1)/(2π), over 400 000
//! pairs of directions (half uniform, half drawn from the lobe), the largest |table − Phong| is
//!
//! | layout | nodes | largest error, % of the peak C |
//! |---|---|---|
//! | isotropic | 16×16×32 | 6.5 % |
//! | isotropic | **32×32×64** | **1.78 %** (tested) |
//! | isotropic | 64×64×128 | 0.45 % |
//! | full | 16×32×16×32 | 11.1 % |
//!
//! and the albedo of the 32×32×64 table is within 0.17 % of the reference values
//! (`../shared/references/values.json`, θo = 0°…80°). [`Table::deviation_from`] measures the
//! same figure for any model at the centres of the grid cells; `brdfkit tabulate` prints it.
//!
//! # Sampling
//!
//! [`Brdf::sample`] picks an incident cell with a piecewise-constant 2-D distribution
//! ([`Piecewise2D`](crate::warp::Piecewise2D)) over (θi, φi) — (θi, Δφ) in the isotropic
//! layout — built for the outgoing *cell* that contains `wo`, with cell masses
//! `A · ∫cos θ sin θ dθ · Δφ`, where `A` is the mean of `max(f, 0)` (mean over channels) at the
//! 16 (isotropic: 8) nodes at the corners of the incident × outgoing cell. Because the
//! interpolated f is a convex combination of exactly those corners, a cell has mass whenever f
//! can be positive in it, so the sampler covers the support of `f · cos θi` for every `wo`.
//! Inside the cell φ is uniform and `sin²θ` is uniform (density `∝ cos θ sin θ`), so that
//!
//! ```text
//! pdf(wi, wo) = P(cell) · cos θi / (∫_cell cos θ sin θ dθ · Δφ)
//! ```
//!
//! per unit solid angle: exactly the density `sample` draws from, bounded, and integrating
//! to 1.
//!
//! # Bad values
//!
//! - NaN and infinite entries are **rejected** with an error naming the entry
//!   (`θi[3] = 18°, φi[0] = 0°, θo[2] = 12°, φo[7] = 78.75°, channel 1`) and, from a file, the
//!   file; so are entries larger than [`MAX_ABS_VALUE`] in magnitude, which no reflectance
//!   comes near.
//! - Negative entries (measured data has them: noise, out-of-gamut RGB) are **loaded as they
//!   are**: `eval` returns them, so a positivity check reports them honestly, and
//!   [`Table::negative_entries`] counts them (the command line prints a warning with that
//!   count). They are clamped to 0 only inside the sampling weights.
//! - Wrong data length for the declared layout, zero or absurd node counts (more than
//!   [`MAX_NODES_PER_AXIS`] on an axis or [`MAX_VALUES`] values in all) are errors.
//!
//! # Files
//!
//! Two native formats, both round-tripping bit for bit: RON for small tables a person may read
//! ([`ron_format`]), and a little-endian binary format for large ones ([`binary_format`]).
//! [`Table::load`] and [`Table::write`] choose by extension (`.ron`, `.bin`).
//!
//! ```
//! use brdf::{Brdf, Phong, PhongNormalization, Rgb};
//! use brdf::models::table::{Layout, Table};
//! use brdf::geometry::spherical_direction;
//!
//! let phong = Phong::new(10.0, Rgb::ONE, PhongNormalization::Lobe)?;
//! let table = Table::tabulate(&phong, Layout::Isotropic { theta_i: 32, theta_o: 32, delta_phi: 64 })?;
//! let (wi, wo) = (spherical_direction(0.5, 3.0), spherical_direction(0.45, 0.1));
//! let (f, exact) = (table.eval(wi, wo).0[0], phong.eval(wi, wo).0[0]);
//! assert!((f - exact).abs() < 0.02 * phong.constant());
//! # Ok::<(), brdf::BrdfError>(())
//! ```

pub mod binary_format;
mod grid;
mod interpolate;
pub mod ron_format;
mod sampling;
mod tabulate;

use std::fmt;
use std::path::Path;

use glam::{DVec2, DVec3};

pub use grid::{Layout, MAX_NODES_PER_AXIS, MAX_VALUES};
pub use tabulate::Deviation;

use self::grid::Grid;
use self::sampling::Sampler;
use crate::geometry::{azimuth, wrap_angle};
use crate::{Brdf, BrdfError, BrdfSample, IncidentGrid, Rgb};

/// The largest magnitude a table entry may have (10¹⁰⁰ sr⁻¹): far beyond any reflectance, and
/// small enough that every sum of sampling weights stays finite.
pub const MAX_ABS_VALUE: f64 = 1e100;

/// The colour channels of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channels {
    /// One value per node, the same in every channel of `eval`.
    Grey,
    /// Red, green and blue.
    Rgb,
}

impl Channels {
    /// 1 or 3.
    pub fn count(self) -> usize {
        match self {
            Channels::Grey => 1,
            Channels::Rgb => 3,
        }
    }

    /// `Grey` for 1, `Rgb` for 3, `None` otherwise.
    pub fn from_count(n: u64) -> Option<Channels> {
        match n {
            1 => Some(Channels::Grey),
            3 => Some(Channels::Rgb),
            _ => None,
        }
    }
}

/// A BRDF tabulated on a regular grid of angles (see the [module documentation](self) for the
/// grid, the interpolation, the sampling density and the policy on bad values).
#[derive(Clone, PartialEq)]
pub struct Table {
    grid: Grid,
    data: Vec<f64>,
    source: String,
    negative_entries: usize,
    sampler: Sampler,
}

impl Table {
    /// A table with the given layout, channels and values (in the storage order of the
    /// [module documentation](self)). `source` says where the values came from (a model's
    /// name, a measurement); it may be empty.
    ///
    /// Errors: a layout with too few or too many nodes, a data length that does not match,
    /// a NaN, infinite or absurdly large entry (named by its indices).
    pub fn new(
        layout: Layout,
        channels: Channels,
        data: Vec<f64>,
        source: impl Into<String>,
    ) -> Result<Table, BrdfError> {
        let grid = Grid::new(layout, channels.count()).map_err(BrdfError::Table)?;
        if data.len() != grid.len {
            return Err(BrdfError::Table(format!(
                "{} values, but {} with {} channel(s) needs {}",
                data.len(),
                layout.describe(),
                grid.channels,
                grid.len
            )));
        }
        if let Some((_, message)) = find_bad_value(&grid, &data) {
            return Err(BrdfError::Table(message));
        }
        let negative_entries = data.iter().filter(|&&v| v < 0.0).count();
        let sampler = Sampler::new(&grid, &data)?;
        Ok(Table { grid, data, source: source.into(), negative_entries, sampler })
    }

    /// The layout and node counts.
    pub fn layout(&self) -> Layout {
        self.grid.layout
    }

    /// Grey or RGB.
    pub fn channels(&self) -> Channels {
        if self.grid.channels == 1 { Channels::Grey } else { Channels::Rgb }
    }

    /// The values in storage order.
    pub fn values(&self) -> &[f64] {
        &self.data
    }

    /// Where the values came from (may be empty).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// How many entries (counting each channel) are negative.
    pub fn negative_entries(&self) -> usize {
        self.negative_entries
    }

    /// The angle of node `k` on axis `axis` (storage order), in radians; `None` out of range.
    pub fn node_angle(&self, axis: usize, k: usize) -> Option<f64> {
        let a = self.grid.axes().get(axis)?;
        (k < a.nodes).then(|| a.node(k))
    }

    /// Reads a table file, `.ron` ([`ron_format`]) or `.bin` ([`binary_format`]).
    pub fn load(path: &Path) -> Result<Table, BrdfError> {
        match TableFormat::from_path(path)? {
            TableFormat::Ron => {
                let text = std::fs::read_to_string(path).map_err(|e| BrdfError::io(path, e))?;
                ron_format::from_str(&text, path)
            }
            TableFormat::Binary => {
                let bytes = std::fs::read(path).map_err(|e| BrdfError::io(path, e))?;
                binary_format::from_bytes(&bytes, path)
            }
        }
    }

    /// Writes the table to `path` in the format its extension names (`.ron` or `.bin`),
    /// atomically: on failure no partial file is left.
    pub fn write(&self, path: &Path) -> Result<(), BrdfError> {
        let format = TableFormat::from_path(path)?;
        crate::io::write_atomic(path, |w| match format {
            TableFormat::Ron => w.write_all(ron_format::to_string(self).as_bytes()),
            TableFormat::Binary => binary_format::write(self, w),
        })
    }
}

/// The first entry that is NaN, infinite or larger than [`MAX_ABS_VALUE`] in magnitude: its
/// flat index and a message naming it.
pub(crate) fn find_bad_value(grid: &Grid, data: &[f64]) -> Option<(usize, String)> {
    let k = data.iter().position(|v| v.is_nan() || v.abs() > MAX_ABS_VALUE)?;
    let v = data[k];
    let why = if v.is_finite() {
        format!("exceeds {MAX_ABS_VALUE:e} in magnitude, which no reflectance comes near")
    } else {
        "is not finite: NaN and infinite entries are rejected".to_string()
    };
    Some((k, format!("entry {} = {v} {why}", grid.describe_index(k))))
}

/// The native file formats of tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// `.ron`: [`ron_format`].
    Ron,
    /// `.bin`: [`binary_format`].
    Binary,
}

impl TableFormat {
    /// The format named by the extension of `path` (case-insensitive `.ron` or `.bin`).
    pub fn from_path(path: &Path) -> Result<TableFormat, BrdfError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        match ext.as_str() {
            "ron" => Ok(TableFormat::Ron),
            "bin" => Ok(TableFormat::Binary),
            _ => Err(BrdfError::format(
                path,
                format!("unknown table file extension `.{ext}` (expected .ron or .bin)"),
            )),
        }
    }
}

impl fmt::Debug for Table {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Table")
            .field("layout", &self.grid.layout)
            .field("channels", &self.channels())
            .field("source", &self.source)
            .field("values", &self.data.len())
            .field("negative_entries", &self.negative_entries)
            .finish()
    }
}

impl Brdf for Table {
    fn name(&self) -> String {
        let channels = if self.grid.channels == 1 { "grey" } else { "RGB" };
        let source =
            if self.source.is_empty() { String::new() } else { format!(", from {}", self.source) };
        let negative = match self.negative_entries {
            0 => String::new(),
            1 => ", 1 negative entry".to_string(),
            n => format!(", {n} negative entries"),
        };
        format!("Table({}, {channels}{source}{negative})", self.grid.layout.describe())
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let o = self.grid.locate_outgoing(wo);
        let i = self.grid.locate_incident(wi, wo);
        self.grid.interpolate(&self.data, &i, &o)
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let o = self.grid.locate_outgoing(wo);
        let (sin_theta, cos_theta, phi) = self.sampler.sample(&o, u);
        let (mut sin_phi, mut cos_phi) = phi.sin_cos();
        if self.grid.layout.is_isotropic() {
            // The isotropic sampler draws Δφ = φi − φo: rotate by φo, whose cosine and sine
            // are those of wo's projection (φo = 0 on the normal, the azimuth convention).
            let r = wo.x.hypot(wo.y);
            let (c, s) = if r > 0.0 { (wo.x / r, wo.y / r) } else { (1.0, 0.0) };
            (sin_phi, cos_phi) = (s * cos_phi + c * sin_phi, c * cos_phi - s * sin_phi);
        }
        let wi = DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta);
        if wi.z <= 0.0 {
            return None;
        }
        // The density and the value are those of the returned `wi`, located exactly as `pdf`
        // and `eval` locate it, so `pdf(s.wi, wo) == s.pdf` holds bit for bit.
        let i = self.grid.locate_incident(wi, wo);
        let pdf = self.sampler.pdf(&i, &o, wi.z);
        let f = self.grid.interpolate(&self.data, &i, &o);
        BrdfSample::from_eval(wi, pdf, f * wi.z)
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let o = self.grid.locate_outgoing(wo);
        let i = self.grid.locate_incident(wi, wo);
        self.sampler.pdf(&i, &o, wi.z)
    }

    /// The table's θi nodes and its φi nodes (full layout) or φo + Δφ nodes (isotropic): the
    /// interpolant and the sampling density are smooth inside each cell between them.
    fn incident_grid(&self, wo: DVec3) -> Option<IncidentGrid> {
        let theta_axis = self.grid.axis(0);
        let theta = (0..theta_axis.nodes).map(|k| theta_axis.node(k)).collect();
        let (phi_axis, offset) = if self.grid.layout.is_isotropic() {
            // Δφ is measured from φo, with the azimuth convention φ(+z) = 0 of `delta_phi`.
            (self.grid.axis(2), if wo.x == 0.0 && wo.y == 0.0 { 0.0 } else { azimuth(wo) })
        } else {
            (self.grid.axis(1), 0.0)
        };
        let mut phi: Vec<f64> =
            (0..phi_axis.nodes).map(|k| wrap_angle(phi_axis.node(k) + offset)).collect();
        phi.sort_by(f64::total_cmp);
        Some(IncidentGrid { theta, phi })
    }

    fn is_isotropic(&self) -> bool {
        self.grid.layout.is_isotropic()
    }
}

#[cfg(test)]
mod tests;
