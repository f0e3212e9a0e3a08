//! The MERL BRDF database's binary format (`.binary`; W. Matusik, H. Pfister, M. Brand and
//! L. McMillan, "A Data-Driven Reflectance Model", SIGGRAPH 2003): isotropic BRDFs tabulated
//! on Rusinkiewicz's half/difference angles ([`rusinkiewicz`](super::rusinkiewicz)).
//!
//! # The format
//!
//! The facts below are those of the database's reference reader, shared by the readers of
//! pbrt-v2, dj_brdf and libbsdf:
//!
//! - a header of three little-endian `i32`: 90, 90, 180, the numbers of bins in θh, θd and φd
//!   (their product, 1,458,000, is the number of bins);
//! - then 3 × 1,458,000 little-endian `f64`: all the red values, then all the green, then all
//!   the blue, bin `iφd + 180 · (iθd + 90 · iθh)` in each; a file is 34,992,012 bytes;
//! - f_r in sr⁻¹ is the stored value times 1/1500 (red), 1.15/1500 (green), 1.66/1500 (blue);
//! - the θh bins are not uniform: `iθh = floor(90 · sqrt(θh / (π/2)))`, clamped to 0…89 (0 when
//!   θh ≤ 0), so that they are densest near the specular peak; `iθd = floor(θd / (π/2) · 90)`,
//!   clamped to 0…89; φd is folded into `[0, π)` by adding π when it is negative (reciprocity
//!   sends φd to φd + π), `iφd = floor(φd / π · 180)` clamped to 0…179.
//!
//! # Policies
//!
//! - **Horizon.** The reference reader does not look at the horizon; [`Merl::eval`] returns 0
//!   when either direction is at or below it, like every model of the crate.
//! - **Unmeasured bins.** Bins that could not be measured hold negative values (often −1).
//!   The default policy, [`NegativeBins::Zero`], reads them as 0 (no reflection measured: the
//!   choice of pbrt-v2 and most renderers, and the one that keeps f_r ≥ 0); the reference
//!   reader's behaviour, [`NegativeBins::Keep`], returns them as they are (a positivity check
//!   then reports them). Either way [`Merl::negative_bins`] counts them per channel, and the
//!   stored values are kept, so [`Merl::write`] writes back exactly what was read.
//! - **NaN and infinite** values are errors naming the byte offset and the bin.
//! - **The fold of φd.** In the plane of incidence φd is 0 or ±π, and rounding decides on which
//!   side of the fold a pair lands: bin 0 or bin 179, here as in the reference. For isotropic
//!   data the two agree (f(φd) = f(−φd) = f(π − φd)); where a file's bins 0 and 179 differ, a
//!   reciprocity check probing in-plane pairs reports that difference.
//! - **Evaluation** is the reference's nearest bin by default; [`MerlInterpolation::Trilinear`]
//!   interpolates between bin centres in (θh-index space, θd, φd), periodic in φd with period π
//!   and clamped at the ends of the θ axes.
//!
//! # Sampling
//!
//! [`Merl::sample`] reuses the sampler of [`Table`]: on first use the MERL table is tabulated
//! on an isotropic grid ([`SAMPLER_LAYOUT`], 2° in θi and θo, 4° in Δφ), whose per-outgoing-
//! cell piecewise-constant distribution over (θi, Δφ) follows the data. Since a narrow peak
//! can fall between the nodes of that grid, the draw is a mixture: with probability
//! [`COSINE_FRACTION`] cosine-weighted, otherwise from the table, so that
//!
//! ```text
//! pdf(wi, wo) = c · cos θi / π + (1 − c) · pdf_table(wi, wo)
//! ```
//!
//! is exactly the density of the draw and positive wherever f_r · cos θi can be (the weight
//! f_r cos θi / pdf is bounded by π f_r / c). If the grid cannot be built (values beyond
//! [`MAX_ABS_VALUE`](crate::models::table::MAX_ABS_VALUE), which no file holds), sampling is
//! cosine-weighted only.
//!
//! ```
//! use brdf::measured::merl::{Merl, MerlBin};
//! use brdf::{Brdf, Rgb};
//! // A Lambertian of albedo 0.5, written as a MERL table (f_r = 0.5/π in every bin).
//! let merl = Merl::from_fn(|_bin: MerlBin| Rgb::splat(0.5 / std::f64::consts::PI));
//! let f = merl.eval(glam::DVec3::Z, brdf::geometry::spherical_direction(0.5, 1.0));
//! assert!((f.0[1] - 0.5 / std::f64::consts::PI).abs() < 1e-15);
//! ```

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use super::rusinkiewicz::{HalfDiff, directions, isotropic_angles, isotropic_cosines};
use crate::models::table::{Layout, Table};
use crate::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::{Brdf, BrdfError, BrdfSample, IncidentGrid, Rgb};

/// Number of θh bins.
pub const THETA_H_BINS: usize = 90;
/// Number of θd bins.
pub const THETA_D_BINS: usize = 90;
/// Number of φd bins (over `[0, π)`).
pub const PHI_D_BINS: usize = 180;
/// Number of bins per channel: 90 · 90 · 180 = 1,458,000.
pub const BINS: usize = THETA_H_BINS * THETA_D_BINS * PHI_D_BINS;
/// Bytes of the header: three `i32`.
pub const HEADER_BYTES: usize = 12;
/// Bytes of a MERL file: the header and 3 · 1,458,000 `f64` = 34,992,012.
pub const FILE_BYTES: usize = HEADER_BYTES + 3 * BINS * 8;
/// The factors that turn stored values into f_r (sr⁻¹): red, green, blue.
pub const CHANNEL_SCALE: [f64; 3] = [1.0 / 1500.0, 1.15 / 1500.0, 1.66 / 1500.0];

/// The grid on which [`Merl::sample`] builds its distribution (46 × 46 × 90 nodes: 2°, 2°,
/// 4°).
pub const SAMPLER_LAYOUT: Layout = Layout::Isotropic { theta_i: 46, theta_o: 46, delta_phi: 90 };

/// The probability with which [`Merl::sample`] draws cosine-weighted rather than from the
/// tabulated distribution.
pub const COSINE_FRACTION: f64 = 0.1;

const CHANNEL_NAMES: [&str; 3] = ["red", "green", "blue"];

/// What [`Merl::eval`] does with the negative values that mark unmeasured bins.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NegativeBins {
    /// Read as 0 (the default).
    #[default]
    Zero,
    /// Returned as they are, like the reference reader.
    Keep,
}

/// How [`Merl::eval`] reads the table between bin centres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MerlInterpolation {
    /// The value of the bin that contains the pair (the reference reader's; the default).
    #[default]
    Nearest,
    /// Trilinear between the centres of the 8 surrounding bins.
    Trilinear,
}

/// One bin of the table, by its indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MerlBin {
    /// θh index, 0…89.
    pub theta_h: usize,
    /// θd index, 0…89.
    pub theta_d: usize,
    /// φd index, 0…179.
    pub phi_d: usize,
}

impl MerlBin {
    /// The bin with flat index `k` (`iφd + 180 · (iθd + 90 · iθh)`), `k < BINS`.
    pub fn from_index(k: usize) -> MerlBin {
        MerlBin {
            theta_h: k / (THETA_D_BINS * PHI_D_BINS),
            theta_d: (k / PHI_D_BINS) % THETA_D_BINS,
            phi_d: k % PHI_D_BINS,
        }
    }

    /// The flat index `iφd + 180 · (iθd + 90 · iθh)`.
    pub fn index(self) -> usize {
        self.phi_d + PHI_D_BINS * (self.theta_d + THETA_D_BINS * self.theta_h)
    }

    /// The bin that contains the half/difference angles `(θh, θd, φd)` (φd in `(−π, π]`).
    pub fn containing(theta_h: f64, theta_d: f64, phi_d: f64) -> MerlBin {
        MerlBin {
            theta_h: theta_h_index(theta_h),
            theta_d: theta_d_index(theta_d),
            phi_d: phi_d_index(phi_d),
        }
    }

    /// The angles `(θh, θd, φd)` of the bin's centre: the middle of its range in each index
    /// coordinate (for θh, `θh = (i + ½)² / 90² · π/2`).
    pub fn centre(self) -> (f64, f64, f64) {
        let th = (self.theta_h as f64 + 0.5) / THETA_H_BINS as f64;
        (
            th * th * FRAC_PI_2,
            (self.theta_d as f64 + 0.5) / THETA_D_BINS as f64 * FRAC_PI_2,
            (self.phi_d as f64 + 0.5) / PHI_D_BINS as f64 * PI,
        )
    }

    /// A pair of directions `(wi, wo)` at the bin's centre, with φh = 0. Either may be below
    /// the horizon (large θh + θd).
    pub fn centre_directions(self) -> (DVec3, DVec3) {
        let (theta_h, theta_d, phi_d) = self.centre();
        directions(&HalfDiff { theta_h, phi_h: 0.0, theta_d, phi_d })
    }
}

impl fmt::Display for MerlBin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "θh index {}, θd index {}, φd index {}", self.theta_h, self.theta_d, self.phi_d)
    }
}

/// The largest `f64` below 1.
const ONE_BELOW: f64 = crate::warp::ONE_MINUS_EPSILON;

/// `floor(90 · sqrt(θh / (π/2)))` clamped to 0…89; 0 for θh ≤ 0 (and NaN).
#[inline]
pub fn theta_h_index(theta_h: f64) -> usize {
    if theta_h.is_nan() || theta_h <= 0.0 {
        return 0;
    }
    let x = (theta_h / FRAC_PI_2).sqrt() * THETA_H_BINS as f64;
    (x as usize).min(THETA_H_BINS - 1)
}

/// The cosines of the bin boundaries, decreasing: `[k]` is the cosine of the lower end of θh
/// (or θd) bin k, `[90]` that of the upper end of bin 89 (π/2).
struct CosineBounds {
    theta_h: [f64; THETA_H_BINS + 1],
    theta_d: [f64; THETA_D_BINS + 1],
}

static COSINE_BOUNDS: std::sync::LazyLock<CosineBounds> = std::sync::LazyLock::new(|| {
    let mut b = CosineBounds { theta_h: [0.0; THETA_H_BINS + 1], theta_d: [0.0; THETA_D_BINS + 1] };
    for k in 0..=THETA_H_BINS {
        let t = k as f64 / THETA_H_BINS as f64;
        b.theta_h[k] = (t * t * FRAC_PI_2).cos();
    }
    for k in 0..=THETA_D_BINS {
        b.theta_d[k] = (k as f64 / THETA_D_BINS as f64 * FRAC_PI_2).cos();
    }
    b
});

/// acos to ~7·10⁻⁵ rad on [−1, 1] (Abramowitz & Stegun 4.4.45), a first guess only.
#[inline]
fn acos_guess(x: f64) -> f64 {
    let a = x.abs();
    let r =
        (1.0 - a).sqrt() * (1.570_728_8 + a * (-0.212_114_4 + a * (0.074_261_0 - 0.018_729_3 * a)));
    if x < 0.0 { std::f64::consts::PI - r } else { r }
}

/// The bin `k` with `bounds[k] ≥ c > bounds[k + 1]` (the bin of acos c), from the guess `k`:
/// exact whatever the guess, a step or two from a good one.
#[inline]
fn walk_to_bin(bounds: &[f64], c: f64, guess: usize) -> usize {
    let last = bounds.len() - 2;
    let mut k = guess.min(last);
    while k > 0 && c > bounds[k] {
        k -= 1;
    }
    while k < last && c <= bounds[k + 1] {
        k += 1;
    }
    k
}

/// [`theta_h_index`] of `acos(cos_h)`, found by comparing `cos_h` with the cosines of the
/// bin boundaries rather than computing acos: the same bin except for an angle within
/// rounding of a boundary.
#[inline]
pub fn theta_h_index_from_cos(cos_h: f64) -> usize {
    let guess = theta_h_index(acos_guess(cos_h));
    walk_to_bin(&COSINE_BOUNDS.theta_h, cos_h, guess)
}

/// [`theta_d_index`] of `acos(cos_d)`, like [`theta_h_index_from_cos`].
#[inline]
pub fn theta_d_index_from_cos(cos_d: f64) -> usize {
    let guess = theta_d_index(acos_guess(cos_d));
    walk_to_bin(&COSINE_BOUNDS.theta_d, cos_d, guess)
}

/// `floor(θd / (π/2) · 90)` clamped to 0…89.
#[inline]
pub fn theta_d_index(theta_d: f64) -> usize {
    let x = theta_d / FRAC_PI_2 * THETA_D_BINS as f64;
    // `as usize` sends negative values and NaN to 0.
    (x as usize).min(THETA_D_BINS - 1)
}

/// φd folded into `[0, π)` (π added when negative), then `floor(φd / π · 180)` clamped to
/// 0…179.
#[inline]
pub fn phi_d_index(phi_d: f64) -> usize {
    let folded = if phi_d < 0.0 { phi_d + PI } else { phi_d };
    let x = folded / PI * PHI_D_BINS as f64;
    (x as usize).min(PHI_D_BINS - 1)
}

/// A MERL BRDF: 1,458,000 RGB bins, evaluated by nearest bin or trilinearly, sampled
/// cosine-weighted.
#[derive(Clone)]
pub struct Merl {
    /// The stored values (before the channel scales), interleaved: `raw[3 · bin + channel]`.
    raw: Vec<f64>,
    negative_bins: [usize; 3],
    negative: NegativeBins,
    interpolation: MerlInterpolation,
    source: String,
    /// The tabulated distribution of [`Merl::sample`], built on first use (`None` if the grid
    /// cannot be built).
    sampler: OnceLock<Option<Table>>,
}

impl fmt::Debug for Merl {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Merl")
            .field("source", &self.source)
            .field("negative_bins", &self.negative_bins)
            .field("negative", &self.negative)
            .field("interpolation", &self.interpolation)
            .finish()
    }
}

impl Merl {
    /// Reads a `.binary` file. Errors name the file and the byte offset at fault: a short or
    /// long file, a header other than 90, 90, 180, a NaN or infinite value.
    pub fn load(path: &Path) -> Result<Merl, BrdfError> {
        let bytes = std::fs::read(path).map_err(|e| BrdfError::io(path, e))?;
        Merl::from_bytes(&bytes, path)
    }

    /// Parses the bytes of a `.binary` file; `path` is only used in error messages.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Merl, BrdfError> {
        let err = |message: String| BrdfError::format(path, message);
        if bytes.len() < HEADER_BYTES {
            return Err(err(format!(
                "truncated: the file ends at byte {} inside the 12-byte header (three \
                 little-endian int32 resolutions 90, 90, 180)",
                bytes.len()
            )));
        }
        let dims: Vec<i32> = bytes[..HEADER_BYTES]
            .chunks_exact(4)
            .map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        let expected = [THETA_H_BINS as i32, THETA_D_BINS as i32, PHI_D_BINS as i32];
        if dims[..] != expected[..] {
            let product = dims.iter().map(|&d| i128::from(d)).product::<i128>();
            return Err(err(format!(
                "header (bytes 0–11): resolutions θh × θd × φd = {} × {} × {} (product \
                 {product}), expected 90 × 90 × 180 (product {BINS}): not a MERL file",
                dims[0], dims[1], dims[2]
            )));
        }
        if bytes.len() < FILE_BYTES {
            let body = bytes.len() - HEADER_BYTES;
            let value = body / 8;
            return Err(err(format!(
                "truncated: the file is {} bytes long, a MERL file is {FILE_BYTES}; the data \
                 stop at byte {} in the {} channel, bin {} of {BINS}",
                bytes.len(),
                bytes.len(),
                CHANNEL_NAMES[(value / BINS).min(2)],
                value % BINS
            )));
        }
        if bytes.len() > FILE_BYTES {
            return Err(err(format!(
                "{} unexpected bytes after the end of the data at byte {FILE_BYTES} (a MERL \
                 file is exactly {FILE_BYTES} bytes)",
                bytes.len() - FILE_BYTES
            )));
        }
        let mut raw = vec![0.0; 3 * BINS];
        let mut negative_bins = [0; 3];
        for (c, channel) in bytes[HEADER_BYTES..].chunks_exact(8 * BINS).enumerate() {
            for (bin, b) in channel.chunks_exact(8).enumerate() {
                let v = f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]);
                if !v.is_finite() {
                    return Err(err(format!(
                        "byte {}: {} value of bin {bin} ({}) is {v}: NaN and infinite values \
                         are rejected",
                        HEADER_BYTES + 8 * (c * BINS + bin),
                        CHANNEL_NAMES[c],
                        MerlBin::from_index(bin)
                    )));
                }
                if v < 0.0 {
                    negative_bins[c] += 1;
                }
                raw[3 * bin + c] = v;
            }
        }
        Ok(Merl {
            raw,
            negative_bins,
            negative: NegativeBins::Zero,
            interpolation: MerlInterpolation::Nearest,
            source: path.display().to_string(),
            sampler: OnceLock::new(),
        })
    }

    /// A table with f_r = `f(bin)` (sr⁻¹) in every bin. Values are stored divided by the
    /// channel scales, as a file stores them. Non-finite values are the caller's
    /// responsibility: they are rejected when the table is read back from a file.
    pub fn from_fn(mut f: impl FnMut(MerlBin) -> Rgb) -> Merl {
        let mut raw = vec![0.0; 3 * BINS];
        let mut negative_bins = [0; 3];
        for bin in 0..BINS {
            let v = f(MerlBin::from_index(bin));
            for c in 0..3 {
                let stored = v.0[c] / CHANNEL_SCALE[c];
                if stored < 0.0 {
                    negative_bins[c] += 1;
                }
                raw[3 * bin + c] = stored;
            }
        }
        Merl {
            raw,
            negative_bins,
            negative: NegativeBins::Zero,
            interpolation: MerlInterpolation::Nearest,
            source: String::new(),
            sampler: OnceLock::new(),
        }
    }

    /// Tabulates `model` at the centre of every bin ([`MerlBin::centre_directions`]). Bins
    /// whose centre lies below the horizon store −1 in every channel, the database's mark of
    /// an unmeasured bin (read as 0 under the default [`NegativeBins::Zero`]). Model values
    /// that are not finite are an error naming the bin.
    pub fn tabulate(model: &dyn Brdf) -> Result<Merl, BrdfError> {
        let unmeasured = Rgb::new(-CHANNEL_SCALE[0], -CHANNEL_SCALE[1], -CHANNEL_SCALE[2]);
        let mut bad = None;
        let merl = Merl::from_fn(|bin| {
            let (wi, wo) = bin.centre_directions();
            if wi.z <= 0.0 || wo.z <= 0.0 {
                return unmeasured;
            }
            let f = model.eval(wi, wo);
            if !f.is_finite() && bad.is_none() {
                bad = Some((bin, f));
            }
            f
        });
        match bad {
            Some((bin, f)) => Err(BrdfError::InvalidParameter {
                model: "Merl",
                field: format!("f_r at the centre of bin {bin}"),
                value: f.to_string(),
                requirement: "the tabulated model must be finite",
            }),
            None => Ok(merl.with_source(model.name())),
        }
    }

    /// The same table with another policy for unmeasured (negative) bins.
    pub fn with_negative_bins(mut self, policy: NegativeBins) -> Merl {
        self.negative = policy;
        self.sampler = OnceLock::new();
        self
    }

    /// The same table evaluated with another interpolation.
    pub fn with_interpolation(mut self, interpolation: MerlInterpolation) -> Merl {
        self.interpolation = interpolation;
        self.sampler = OnceLock::new();
        self
    }

    /// The tabulated distribution of [`Merl::sample`] (see the [module documentation](self)),
    /// built on first use; `None` when the grid cannot be built.
    pub fn sampling_table(&self) -> Option<&Table> {
        self.sampler
            .get_or_init(|| Table::tabulate(self as &dyn Brdf, SAMPLER_LAYOUT).ok())
            .as_ref()
    }

    /// The same table with another description of where it came from.
    pub fn with_source(mut self, source: impl Into<String>) -> Merl {
        self.source = source.into();
        self
    }

    /// How many bins hold a negative (unmeasured) value, per channel (red, green, blue).
    pub fn negative_bins(&self) -> [usize; 3] {
        self.negative_bins
    }

    /// Where the table came from (a file, a model's name), possibly empty.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// f_r stored in `bin` (sr⁻¹), under the table's policy for negative bins.
    #[inline]
    pub fn bin_value(&self, bin: usize) -> Rgb {
        let r = &self.raw[3 * bin..3 * bin + 3];
        let v = Rgb::new(r[0] * CHANNEL_SCALE[0], r[1] * CHANNEL_SCALE[1], r[2] * CHANNEL_SCALE[2]);
        match self.negative {
            NegativeBins::Zero => v.map(|c| c.max(0.0)),
            NegativeBins::Keep => v,
        }
    }

    /// The stored values of `bin` as they are in a file (before the channel scales).
    pub fn stored(&self, bin: MerlBin) -> [f64; 3] {
        let k = 3 * bin.index();
        [self.raw[k], self.raw[k + 1], self.raw[k + 2]]
    }

    /// The file's bytes: header and planar little-endian `f64` channels.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(FILE_BYTES);
        for d in [THETA_H_BINS, THETA_D_BINS, PHI_D_BINS] {
            out.extend_from_slice(&(d as i32).to_le_bytes());
        }
        for c in 0..3 {
            for bin in 0..BINS {
                out.extend_from_slice(&self.raw[3 * bin + c].to_le_bytes());
            }
        }
        out
    }

    /// Writes the table as a `.binary` file, atomically (no partial file on failure).
    pub fn write(&self, path: &Path) -> Result<(), BrdfError> {
        let bytes = self.to_bytes();
        crate::io::write_atomic(path, |w| w.write_all(&bytes))
    }

    /// The trilinear interpolation at the continuous index coordinates of `(θh, θd, φd)`.
    fn trilinear(&self, theta_h: f64, theta_d: f64, phi_d: f64) -> Rgb {
        // Continuous coordinates in which bin centres sit at integers.
        let xh = (theta_h.max(0.0) / FRAC_PI_2).sqrt() * THETA_H_BINS as f64 - 0.5;
        let xd = theta_d / FRAC_PI_2 * THETA_D_BINS as f64 - 0.5;
        let folded = if phi_d < 0.0 { phi_d + PI } else { phi_d };
        let xp = folded / PI * PHI_D_BINS as f64 - 0.5;
        let clamped = |x: f64, n: usize| -> (usize, usize, f64) {
            let x = x.clamp(0.0, (n - 1) as f64);
            let i = (x as usize).min(n - 2);
            (i, i + 1, x - i as f64)
        };
        let (h0, h1, th) = clamped(xh, THETA_H_BINS);
        let (d0, d1, td) = clamped(xd, THETA_D_BINS);
        let xp = xp.rem_euclid(PHI_D_BINS as f64);
        let p0 = (xp as usize).min(PHI_D_BINS - 1);
        let p1 = (p0 + 1) % PHI_D_BINS;
        let tp = xp - p0 as f64;
        let at =
            |h: usize, d: usize, p: usize| self.bin_value(p + PHI_D_BINS * (d + THETA_D_BINS * h));
        let lerp = |a: Rgb, b: Rgb, t: f64| a * (1.0 - t) + b * t;
        let plane = |h: usize| {
            lerp(lerp(at(h, d0, p0), at(h, d0, p1), tp), lerp(at(h, d1, p0), at(h, d1, p1), tp), td)
        };
        lerp(plane(h0), plane(h1), th)
    }
}

impl Brdf for Merl {
    fn name(&self) -> String {
        let source =
            if self.source.is_empty() { "generated".to_string() } else { self.source.clone() };
        let negative: usize = self.negative_bins.iter().sum();
        let negatives = if negative == 0 {
            String::new()
        } else {
            let [r, g, b] = self.negative_bins;
            let policy = match self.negative {
                NegativeBins::Zero => "read as 0",
                NegativeBins::Keep => "kept",
            };
            format!(", negative bins {r}/{g}/{b} (R/G/B) {policy}")
        };
        let interp = match self.interpolation {
            MerlInterpolation::Nearest => "nearest bin",
            MerlInterpolation::Trilinear => "trilinear",
        };
        format!("Merl({source}, {interp}{negatives})")
    }

    #[inline]
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        match self.interpolation {
            MerlInterpolation::Nearest => {
                let (cos_h, cos_d, phi_d) = isotropic_cosines(wi, wo);
                let bin = MerlBin {
                    theta_h: theta_h_index_from_cos(cos_h),
                    theta_d: theta_d_index_from_cos(cos_d),
                    phi_d: phi_d_index(phi_d),
                };
                self.bin_value(bin.index())
            }
            MerlInterpolation::Trilinear => {
                let (theta_h, theta_d, phi_d) = isotropic_angles(wi, wo);
                self.trilinear(theta_h, theta_d, phi_d)
            }
        }
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let table = self.sampling_table();
        let wi = match table {
            Some(t) if u.x >= COSINE_FRACTION => {
                // Rescaled, (u.x − c)/(1 − c) is uniform on [0, 1) again.
                let ux = ((u.x - COSINE_FRACTION) / (1.0 - COSINE_FRACTION)).min(ONE_BELOW);
                t.sample(wo, DVec2::new(ux, u.y))?.wi
            }
            Some(_) => {
                sample_cosine_hemisphere(DVec2::new((u.x / COSINE_FRACTION).min(ONE_BELOW), u.y))
            }
            None => sample_cosine_hemisphere(u),
        };
        if wi.z <= 0.0 {
            return None;
        }
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval(wi, wo) * wi.z)
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        match self.sampling_table() {
            Some(t) => {
                COSINE_FRACTION * cosine_hemisphere_pdf(wi)
                    + (1.0 - COSINE_FRACTION) * t.pdf(wi, wo)
            }
            None => cosine_hemisphere_pdf(wi),
        }
    }

    /// The density is the sampling table's, mixed with a cosine: smooth between the table's
    /// lines (the nearest-bin value itself jumps along curves that follow no such grid).
    fn pdf_grid(&self, wo: DVec3) -> Option<IncidentGrid> {
        self.sampling_table().and_then(|t| t.incident_grid(wo))
    }

    fn is_isotropic(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bins found from cosines are those of the reference formulas on `acos`, except for
    /// angles within 10⁻¹² rad of a boundary (where acos's own rounding decides).
    #[test]
    fn bins_from_cosines_match_the_reference_formulas() {
        let near_boundary = |theta: f64, bounds: &dyn Fn(usize) -> f64| {
            (0..=90).any(|k| (theta - bounds(k)).abs() < 1e-12)
        };
        let hb = |k: usize| (k as f64 / 90.0).powi(2) * FRAC_PI_2;
        let db = |k: usize| k as f64 / 90.0 * FRAC_PI_2;
        let mut cosines: Vec<f64> = (0..=200_000).map(|i| i as f64 / 200_000.0).collect();
        // Exactly on, and one ulp either side of, every boundary.
        for k in 0..=90 {
            for b in [hb(k).cos(), db(k).cos()] {
                cosines.extend([
                    b,
                    f64::from_bits(b.to_bits() + 1),
                    f64::from_bits(b.to_bits() - 1),
                ]);
            }
        }
        cosines.extend([1.0, 0.0, 1e-300, 1.0 - f64::EPSILON]);
        for c in cosines.into_iter().filter(|c| (0.0..=1.0).contains(c)) {
            let theta = c.acos();
            if !near_boundary(theta, &hb) {
                assert_eq!(theta_h_index_from_cos(c), theta_h_index(theta), "cos θh = {c}");
            }
            if !near_boundary(theta, &db) {
                assert_eq!(theta_d_index_from_cos(c), theta_d_index(theta), "cos θd = {c}");
            }
        }
    }
}
