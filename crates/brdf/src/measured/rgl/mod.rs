//! RGL's measured materials (`.bsdf`; J. Dupuy and W. Jakob, "An Adaptive Parameterization for
//! Efficient Material Acquisition and Rendering", SIGGRAPH Asia 2018): [`Rgl`], read,
//! evaluated and sampled as the database's reference reader does.
//!
//! One file per job: [`tensor_file`] (the container: named, typed arrays), [`fields`] (the
//! material's fields, their shapes checked against each other), [`parameterization`]
//! (directions ↔ the tensors' unit-square coordinates), [`marginal2d`] (bilinear interpolants
//! and their exact marginal–conditional sampling).
//!
//! # The model
//!
//! The material is stored as a microfacet-like factorization around a *first* direction — the
//! reference's `wi`, which is **our `wo`**: its `sample(first, u)` draws the second direction,
//! which is **our `wi`**, and its `eval(first, second)` returns f_r · cos θ(second). With
//! `m = (first + second)/‖first + second‖`, `u₁` the square coordinates of `first` and `u_m`
//! those of `m` (azimuth relative to `first`'s in isotropic files):
//!
//! ```text
//! f_r(wi, wo) · cos θi = R(s; wo) · D(u_m) / (4 σ(u₁)),   s = VNDF⁻¹(u_m; wo)
//! ```
//!
//! where `D` is the `ndf` table, `σ` the projected area `sigma`, `VNDF⁻¹` the inverse of the
//! warp of the `vndf` tensor at the parameter `(φo, θo)` — which maps `m` to the point `s` of
//! the VNDF's sample space where the reflectance `R` (the `rgb` tensor) is tabulated (paper,
//! eq. 12 and §5.3). [`Brdf::eval`] returns that divided by cos θi (f_r without the cosine,
//! like every model of the crate), and [`Brdf::eval_cos`] returns it as it is. All tables are
//! bilinear on their square and linear between the parameter nodes ([`marginal2d`]); when the
//! file's `jacobian` flag is 0 the factor D/(4σ) is left out (Mitsuba 3's reading; powitacq
//! always applies it; every database file has the flag set).
//!
//! The model conditions on `wo`: it is **not reciprocal** in general (σ and the VNDF are
//! taken at `wo`, and the `rgb` tensor is measured for each `wo` separately). A reciprocity
//! check reports the measured asymmetry; it is the representation's, not a bug.
//!
//! # Out-of-gamut colours
//!
//! The `rgb` tensor holds linear sRGB, and saturated materials have slightly negative entries
//! (the spectral measurement lies outside the gamut). The reference clamps each interpolated
//! channel at 0 ("negative values occur when the original spectral data goes out of gamut");
//! [`NegativeRgb::Clip`], the default, does the same. [`NegativeRgb::Keep`] returns them, for
//! a positivity check to report; [`Rgl::negative_entries`] counts them either way.
//!
//! # Sampling
//!
//! As the reference: the uniform numbers `(u₀, u₁)` become `(u₁, u₀)`, warped first by the
//! `luminance` tensor's [`Marginal2D`] (importance for the reflectance), then by the `vndf`
//! tensor's, giving `u_m` and so `m` (its azimuth shifted by φo in isotropic files); `wi` is
//! `wo` reflected about `m`, and the draw fails (`None`) when `wi` is below the horizon. The
//! density in solid angle is
//!
//! ```text
//! pdf(wi, wo) = p_vndf(u_m) · p_lum(s) / (max(2π² u_θ sin θm, 10⁻⁶) · 4 (wo · m))
//! ```
//!
//! ([`parameterization`]), computed by [`Brdf::pdf`] through the inverse warps, and
//! [`Brdf::sample`] returns exactly that value for its `wi` (bit for bit), with the weight
//! `eval_cos / pdf`. It integrates to 1 − P(None); the reference's floor under the Jacobian
//! lowers the density only where θm < 1.6·10⁻⁵ rad. Where the VNDF or the luminance vanish the
//! pdf is 0 even if f_r is not (a property of the data that a pdf-support check reports).
//!
//! # Differences from the reference
//!
//! - Arithmetic in `f64` (the file's `f32` values are widened exactly); the reference computes
//!   in `f32`. Polar angles come from `atan2(‖w_xy‖, w_z)` rather than `acos(w_z)`.
//! - The warps solve their quadratics in a cancellation-free form instead of switching to a
//!   constant density below a 10⁻⁴ slope ([`marginal2d`]).
//! - Below the horizon f_r and the pdf are 0 (the reference also returns 0 there).
//! - Anisotropic files may cover 2π/reduction of incident azimuth with reduction 1, 2 or 4
//!   (Mitsuba 3's symmetry folding, [`parameterization::Fold`]); powitacq and pbrt-v4 accept
//!   only 1.
//! - Spectral files (`spectra` + `wavelengths`, read by Mitsuba 3 and pbrt-v4) are converted
//!   to linear sRGB at the nodes ([`fields`]); the clamp then applies to RGB.
//!
//! ```no_run
//! use brdf::Brdf;
//! use brdf::geometry::{radians, spherical_direction};
//! let paper = brdf::measured::rgl::Rgl::load("../shared/measured/paper_white_rgb.bsdf".as_ref())?;
//! let wi = spherical_direction(radians(30.0), 0.0);
//! println!("{:?}", paper.eval(wi, glam::DVec3::Z)); // ≈ (0.2695, 0.2742, 0.3215)
//! # Ok::<(), brdf::BrdfError>(())
//! ```

pub mod fields;
pub mod marginal2d;
pub mod parameterization;
pub mod tensor_file;

#[cfg(test)]
mod tests;

use std::f64::consts::TAU;
use std::path::Path;

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::{Brdf, BrdfError, BrdfSample, LobeHint, Rgb};
use fields::Colour;
use marginal2d::{Interpolant, Marginal2D, ParamGrid, SliceMix};
use parameterization::{
    Fold, azimuth, elevation, jacobian, phi_to_u, theta_to_u, u_to_phi, u_to_theta, wrap,
};
use tensor_file::TensorFile;

/// The widest reflection lobe (rad) for which [`Brdf::lobe`] gives a hint.
pub const GLOSSY_WIDTH: f64 = std::f64::consts::FRAC_PI_8;

/// What [`Rgl::eval`](Brdf::eval) does with negative (out-of-gamut) interpolated channels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NegativeRgb {
    /// Clamped to 0, as the reference does (the default).
    #[default]
    Clip,
    /// Returned as they are.
    Keep,
}

/// An RGL material file (see the [module documentation](self)).
#[derive(Clone, Debug)]
pub struct Rgl {
    file_name: String,
    description: String,
    colour: Colour,
    /// The parameters (φi, θi) of the per-incident tensors.
    params: ParamGrid,
    ndf: Interpolant,
    sigma: Interpolant,
    vndf: Marginal2D,
    luminance: Marginal2D,
    rgb: Interpolant,
    /// The reference's flag: at most two `phi_i` nodes, m's azimuth relative to wo's.
    isotropic: bool,
    /// True when f_r is unchanged by rotations about the normal.
    rotation_invariant: bool,
    jacobian: bool,
    reduction: u32,
    negative_rgb: NegativeRgb,
    negative_entries: [usize; 3],
    rgb_entries: usize,
    /// The angular width of the specular lobe, from the NDF ([`lobe_width`]).
    lobe_width: f64,
    /// The key of [`LAST_FIRST`]: unique to the loaded file (its clones share it, and share
    /// every table [`First`] depends on).
    id: u64,
}

impl Rgl {
    /// Reads a `.bsdf` file.
    pub fn load(path: &Path) -> Result<Rgl, BrdfError> {
        let bytes = std::fs::read(path).map_err(|e| BrdfError::io(path, e))?;
        Rgl::from_bytes(&bytes, path)
    }

    /// Reads a `.bsdf` file's bytes; `path` names it in errors and in [`Brdf::name`].
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Rgl, BrdfError> {
        let file = TensorFile::parse(bytes, path)?;
        let f = fields::read(&file, path)?;
        let err = |field: &str, message: String| {
            BrdfError::format(path, format!("field `{field}`: {message}"))
        };
        let isotropic = f.phi_i.len() <= 2;
        let reduction = if isotropic {
            1
        } else {
            let span = f.phi_i[f.phi_i.len() - 1] - f.phi_i[0];
            let r = (TAU / span).round();
            if ![1.0, 2.0, 4.0].contains(&r) {
                return Err(err(
                    "phi_i",
                    format!(
                        "the nodes span {span} rad, 2π/{r}: only 2π, π and π/2 (reduction 1, 2, \
                         4) are defined"
                    ),
                ));
            }
            r as u32
        };
        let params = ParamGrid::new(vec![f.phi_i.clone(), f.theta_i.clone()])
            .map_err(|e| err("phi_i", e))?;
        let none = ParamGrid::new(vec![]).expect("no parameters");
        let (n_phi, n_theta) = (f.phi_i.len(), f.theta_i.len());
        let slice_text =
            |s: usize| format!("the slice of phi_i[{}], theta_i[{}]", s / n_theta, s % n_theta);
        let table_err = |name: &str, shape: &[usize], e: marginal2d::TableError| {
            err(name, e.describe(&|k| fields::index_text(shape, k), &slice_text))
        };
        let plane = |name: &str, t: &fields::Table2| {
            Interpolant::new(t.nx, t.ny, 1, t.data.clone(), &none)
                .map_err(|e| table_err(name, &[t.ny, t.nx], e))
        };
        let ndf = plane("ndf", &f.ndf)?;
        let sigma = plane("sigma", &f.sigma)?;
        if let Some(k) = f.sigma.data.iter().position(|&v| v <= 0.0) {
            return Err(err(
                "sigma",
                format!(
                    "entry {} is {}: a projected area must be positive",
                    fields::index_text(&[f.sigma.ny, f.sigma.nx], k),
                    f.sigma.data[k]
                ),
            ));
        }
        let sampled = |name: &str, t: &fields::Table2| {
            Marginal2D::new(t.nx, t.ny, &t.data, &params)
                .map_err(|e| table_err(name, &[n_phi, n_theta, t.ny, t.nx], e))
        };
        let vndf = sampled("vndf", &f.vndf)?;
        let luminance = sampled("luminance", &f.luminance)?;
        let colour_name = if f.colour == Colour::Rgb { "rgb" } else { "spectra" };
        let rgb = Interpolant::new(f.rgb.nx, f.rgb.ny, 3, f.rgb.data.clone(), &params)
            .map_err(|e| table_err(colour_name, &[n_phi, n_theta, 3, f.rgb.ny, f.rgb.nx], e))?;
        let n = f.rgb.nx * f.rgb.ny;
        let mut negative_entries = [0; 3];
        for (k, v) in f.rgb.data.iter().enumerate() {
            if *v < 0.0 {
                negative_entries[(k / n) % 3] += 1;
            }
        }
        let rotation_invariant = isotropic && rotation_invariant(&f);
        let file_name = path
            .file_name()
            .map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
        Ok(Rgl {
            file_name,
            description: f.description,
            colour: f.colour,
            params,
            ndf,
            sigma,
            vndf,
            luminance,
            rgb,
            isotropic,
            rotation_invariant,
            jacobian: f.jacobian,
            reduction,
            negative_rgb: NegativeRgb::Clip,
            negative_entries,
            rgb_entries: f.rgb.data.len() / 3,
            lobe_width: lobe_width(&f.ndf),
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }

    /// The same material with another policy for negative channels.
    pub fn with_negative_rgb(mut self, policy: NegativeRgb) -> Rgl {
        self.negative_rgb = policy;
        self
    }

    /// The policy for negative channels.
    pub fn negative_rgb(&self) -> NegativeRgb {
        self.negative_rgb
    }

    /// The number of negative entries of the colour tensor, per channel.
    pub fn negative_entries(&self) -> [usize; 3] {
        self.negative_entries
    }

    /// The number of entries of the colour tensor per channel.
    pub fn colour_entries(&self) -> usize {
        self.rgb_entries
    }

    /// The material's `description` field.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// True for a spectral file (converted to RGB at load).
    pub fn is_spectral(&self) -> bool {
        matches!(self.colour, Colour::Spectral(_))
    }

    /// The parameter nodes `(phi_i, theta_i)` (radians): the outgoing directions at which the
    /// material was measured.
    pub fn incident_nodes(&self) -> (&[f64], &[f64]) {
        (self.params.axis(0), self.params.axis(1))
    }

    /// The symmetry reduction of an anisotropic file (1 for isotropic ones).
    pub fn reduction(&self) -> u32 {
        self.reduction
    }

    /// [`Rgl::locate_first`] of `wo`, from this thread's last one when it is the same model
    /// and the same direction bit for bit ([`LAST_FIRST`]).
    #[inline]
    fn first(&self, wo: DVec3) -> First {
        let key: FirstKey = (self.id, [wo.x.to_bits(), wo.y.to_bits(), wo.z.to_bits()]);
        LAST_FIRST.with(|last| match last.get() {
            Some((k, f)) if k == key => f,
            _ => {
                let f = self.locate_first(wo);
                last.set(Some((key, f)));
                f
            }
        })
    }

    /// The first direction — our `wo`, above the horizon — folded, with its polar angle,
    /// the azimuth the tensors see (0 for a rotation-invariant file) and its slices.
    #[inline]
    fn locate_first(&self, wo: DVec3) -> First {
        let fold = Fold::for_first(self.reduction, wo);
        let first = fold.apply(wo);
        let theta = elevation(first);
        let phi = if self.rotation_invariant { 0.0 } else { azimuth(first) };
        First { fold, first, theta, phi, mix: self.params.mix(&[phi, theta]) }
    }

    /// The pair `(first, second)` — our `(wo, wi)`, both above the horizon — folded and
    /// located in the tensors' coordinates, with the inverse VNDF warp of m.
    #[inline]
    fn locate(&self, first: DVec3, second: DVec3) -> Located {
        self.locate_from(&self.first(first), second)
    }

    /// [`Rgl::locate`] with the first direction already located ([`Rgl::first`]): `sample`
    /// reuses the one it drew from, which is the same value bit for bit.
    #[inline]
    fn locate_from(&self, f: &First, second: DVec3) -> Located {
        let (first, second) = (f.first, f.fold.apply(second));
        let m = (first + second).normalize();
        let sin_theta_m = (m.x * m.x + m.y * m.y).sqrt();
        let theta_m = sin_theta_m.atan2(m.z);
        // φm (absolute, or relative to φ1). A rotation-invariant file does not depend on φ1:
        // one atan2 gives φm − φ1 (φm itself when `first` is the normal, as φ1 = atan2(0, 0)
        // = 0 there).
        let phi = if self.rotation_invariant {
            let (fx, fy) = (first.x, first.y);
            if fx == 0.0 && fy == 0.0 {
                azimuth(m)
            } else {
                (fx * m.y - fy * m.x).atan2(fx * m.x + fy * m.y)
            }
        } else {
            let phi_m = azimuth(m);
            if self.isotropic { phi_m - f.phi } else { phi_m }
        };
        let u_m = DVec2::new(theta_to_u(theta_m), wrap(phi_to_u(phi)));
        let (s, vndf_pdf) = self.vndf.invert(u_m, &f.mix);
        Located {
            first_dot_m: first.dot(m),
            sin_theta_m,
            u_first: DVec2::new(theta_to_u(f.theta), phi_to_u(f.phi)),
            u_m,
            mix: f.mix,
            s,
            vndf_pdf,
        }
    }

    /// The reference's `eval(first, second)` = f_r · cos θ(second) at a located pair.
    #[inline]
    fn f_cos(&self, at: &Located) -> Rgb {
        let [r, g, b] = self.rgb.eval3(at.s, &at.mix);
        let r = match self.negative_rgb {
            NegativeRgb::Clip => Rgb::new(r.max(0.0), g.max(0.0), b.max(0.0)),
            NegativeRgb::Keep => Rgb::new(r, g, b),
        };
        if self.jacobian {
            let d = self.ndf.eval_plane(at.u_m);
            let sigma = self.sigma.eval_plane(at.u_first);
            r * (d / (4.0 * sigma))
        } else {
            r
        }
    }

    /// The solid-angle density of `sample` at a located pair.
    #[inline]
    fn pdf_at(&self, at: &Located) -> f64 {
        if at.vndf_pdf <= 0.0 {
            return 0.0;
        }
        let lum_pdf = self.luminance.eval(at.s, &at.mix);
        at.vndf_pdf * lum_pdf / jacobian(at.u_m.x, at.sin_theta_m, at.first_dot_m)
    }
}

/// A model's id and the bits of `wo`.
type FirstKey = (u64, [u64; 3]);

/// The source of [`Rgl`]'s ids.
static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

thread_local! {
    /// The last [`First`] located on this thread, keyed by the model's id and `wo`'s bits: the
    /// integrals and scans of `verify` and `albedo` call `eval`/`pdf` at one `wo` for
    /// thousands of `wi` in a row, and locating `wo` (its fold, one or two arc tangents, its
    /// parameter slices) is about a sixth of a call. A pure function's memo: the values are
    /// those of [`Rgl::locate_first`] bit for bit.
    static LAST_FIRST: std::cell::Cell<Option<(FirstKey, First)>> =
        const { std::cell::Cell::new(None) };
}

/// The first direction of a pair (our `wo`) in the tensors' coordinates.
#[derive(Clone, Copy)]
struct First {
    /// The symmetry fold of the pair (the identity for reduction 1).
    fold: Fold,
    /// The folded direction.
    first: DVec3,
    /// Its polar angle.
    theta: f64,
    /// Its azimuth as the tensors see it: 0 in a rotation-invariant file.
    phi: f64,
    /// Its slices.
    mix: SliceMix,
}

/// A pair located in the tensors' coordinates.
struct Located {
    /// `first · m` (folded).
    first_dot_m: f64,
    /// sin θm (from m's components, as θm itself).
    sin_theta_m: f64,
    /// The square coordinates of the first direction (σ's).
    u_first: DVec2,
    /// The square coordinates of m (the NDF's and the VNDF's).
    u_m: DVec2,
    /// The slices of the first direction.
    mix: SliceMix,
    /// m through the inverse VNDF warp: where the reflectance and the luminance are read.
    s: DVec2,
    /// The VNDF's density at `u_m`.
    vndf_pdf: f64,
}

/// The width of the reflection lobe around the mirror direction that the NDF implies: twice
/// the θm at which D falls to e^{−1/2} of its value at the normal (reflection doubles the angle
/// between m and the normal), the largest over the NDF's rows, at most π/2 (a broad or
/// off-specular NDF gives π/2: no narrow lobe to follow).
fn lobe_width(ndf: &fields::Table2) -> f64 {
    let mut widest: f64 = 0.0;
    for row in ndf.data.chunks_exact(ndf.nx) {
        let threshold = row[0] * (-0.5f64).exp();
        let half = (1..ndf.nx).find(|&i| row[i] < threshold).map_or(f64::INFINITY, |i| {
            // Linear between the nodes i − 1 and i, in the square's coordinate.
            let t = (row[i - 1] - threshold) / (row[i - 1] - row[i]);
            u_to_theta((i as f64 - 1.0 + t) / (ndf.nx - 1) as f64)
        });
        widest = widest.max(2.0 * half);
    }
    widest.min(std::f64::consts::FRAC_PI_2)
}

/// True when an isotropic file's values do not depend on the absolute azimuth: its `phi_i`
/// slices agree and the rows of `sigma` (evaluated at the absolute φ of `wo`) are equal.
fn rotation_invariant(f: &fields::Fields) -> bool {
    let slices_agree = |t: &fields::Table2, per_slice: usize| {
        let n_theta = f.theta_i.len();
        let stride = n_theta * per_slice;
        f.phi_i.len() < 2 || t.data[..stride] == t.data[stride..2 * stride]
    };
    let rows_equal =
        f.sigma.data.chunks_exact(f.sigma.nx).all(|r| r == &f.sigma.data[..f.sigma.nx]);
    let plane = |t: &fields::Table2| t.nx * t.ny;
    rows_equal
        && slices_agree(&f.vndf, plane(&f.vndf))
        && slices_agree(&f.luminance, plane(&f.luminance))
        && slices_agree(&f.rgb, 3 * plane(&f.rgb))
}

impl Brdf for Rgl {
    fn name(&self) -> String {
        let kind = match &self.colour {
            Colour::Rgb => "RGB".to_string(),
            Colour::Spectral(w) => format!("spectral, {} wavelengths", w.len()),
        };
        let symmetry = if self.isotropic {
            "isotropic".to_string()
        } else {
            format!("anisotropic, reduction {}", self.reduction)
        };
        format!("Rgl({}: \"{}\", {kind}, {symmetry})", self.file_name, self.description)
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.f_cos(&self.locate(wo, wi)) / wi.z
    }

    fn eval_cos(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.f_cos(&self.locate(wo, wi))
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f = self.first(wo);
        let (s, _) = self.luminance.sample(DVec2::new(u.y, u.x), &f.mix);
        let (u_m, _) = self.vndf.sample(s, &f.mix);
        let theta_m = u_to_theta(u_m.x);
        // In isotropic files m's azimuth is relative to the first direction's (its true
        // azimuth, also for rotation-invariant files, whose tensors ignore it).
        let phi_m = u_to_phi(u_m.y)
            + match (self.isotropic, self.rotation_invariant) {
                (false, _) => 0.0,
                (true, false) => f.phi,
                (true, true) => azimuth(f.first),
            };
        let m = crate::geometry::spherical_direction(theta_m, phi_m);
        let second = 2.0 * m.dot(f.first) * m - f.first;
        if second.z <= 0.0 {
            return None;
        }
        let wi = f.fold.apply(second.normalize());
        // The density and the value from `wi` itself, as `pdf` and `eval_cos` compute them,
        // so that the draw's pdf is `pdf(wi, wo)` bit for bit.
        let at = self.locate_from(&f, wi);
        BrdfSample::from_eval(wi, self.pdf_at(&at), self.f_cos(&at))
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        self.pdf_at(&self.locate(wo, wi))
    }

    /// For glossy materials (an NDF whose lobe is narrower than [`GLOSSY_WIDTH`]): the mirror
    /// direction of `wo`, with the width the NDF implies. Broader materials give no hint
    /// (measured: a hint of width 1.04 rad doubled the cost of the paper's albedos, while
    /// the 0.1 rad lobe of the car-wrap film saved 10–25 %).
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        (wo.z > 0.0 && self.lobe_width <= GLOSSY_WIDTH).then(|| LobeHint {
            axis: crate::geometry::reflect_about_normal(wo),
            width: self.lobe_width,
            elongation: None,
        })
    }

    fn is_isotropic(&self) -> bool {
        self.rotation_invariant
    }
}
