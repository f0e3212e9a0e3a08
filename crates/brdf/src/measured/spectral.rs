//! Spectra to linear sRGB: reflectance spectra (here spectral BRDF values, sr⁻¹) → CIE XYZ
//! under illuminant D65 → linear sRGB.
//!
//! # Method
//!
//! - **Data** (shipped in `data/cie/`, with their sources in its README): the CIE 1931 2°
//!   standard observer x̄, ȳ, z̄ at 1 nm (CIE 015:2004, table T.4) and the relative spectral
//!   power S(λ) of illuminant D65 at 5 nm (CIE 015:2004, table T.1), linearly interpolated to
//!   1 nm.
//! - **Reconstruction.** A spectrum sampled at wavelengths λ₀ < … < λₙ is taken as the
//!   piecewise-linear function through its samples, extended as a constant beyond λ₀ and λₙ
//!   (so that a flat spectrum stays flat).
//! - **Integration** at every nanometre from 360 to 780 nm (where both tables are defined):
//!   `X = Σ r(λ) S(λ) x̄(λ) / Σ S(λ) ȳ(λ)`, likewise Y and Z: a perfect white reflector
//!   (r = 1) has Y = 1, and gives the D65 white point.
//! - **XYZ → linear sRGB** with the matrix of IEC 61966-2-1 (sRGB: the Rec. ITU-R BT.709
//!   primaries R (0.64, 0.33), G (0.30, 0.60), B (0.15, 0.06) and the D65 white), derived here
//!   from those chromaticities with the white point of D65 integrated from the same tables
//!   (x = 0.312726, y = 0.329023, which the standard rounds to (0.3127, 0.3290)): the flat
//!   spectrum r = c gives exactly (c, c, c) up to rounding, and the matrix agrees with the one
//!   printed in the standard to its 4 digits. No gamma: the values stay linear, as f_r must.
//!   Spectra outside the sRGB gamut give negative channels, returned as they are.
//!
//! Because every step is linear, a [`SpectrumToRgb`] is a 3 × n matrix computed once per set
//! of wavelengths.
//!
//! ```
//! use brdf::measured::spectral::SpectrumToRgb;
//! let wavelengths: Vec<f64> = (0..31).map(|k| 400.0 + 10.0 * k as f64).collect();
//! let to_rgb = SpectrumToRgb::new(&wavelengths).unwrap();
//! let grey = to_rgb.convert(&[0.25; 31]);
//! assert!((grey - brdf::Rgb::splat(0.25)).max_channel().abs() < 1e-14);
//! ```

use std::sync::OnceLock;

use glam::{DMat3, DVec3};

use crate::Rgb;

const CMF_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/cie/cie1931_2deg_xyz_1nm.csv"));
const D65_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/cie/cie_d65_5nm.csv"));

/// The first and last wavelengths (nm) of the integration.
pub const INTEGRATION_RANGE: (u32, u32) = (360, 780);

/// The shortest and longest sample wavelengths accepted (nm): spectra must at least overlap
/// the visible range for their colour to mean anything.
pub const ACCEPTED_WAVELENGTHS: (f64, f64) = (200.0, 2000.0);

/// The colour-matching functions times D65 at each nanometre of [`INTEGRATION_RANGE`], divided
/// by `Σ S ȳ`: `w[λ] = S(λ) (x̄, ȳ, z̄)(λ) / Σ S ȳ`.
fn weighted_cmfs() -> &'static [(f64, DVec3)] {
    static TABLE: OnceLock<Vec<(f64, DVec3)>> = OnceLock::new();
    TABLE.get_or_init(|| {
        let rows = |text: &'static str| {
            text.lines().skip(1).filter(|l| !l.trim().is_empty()).map(|l| {
                l.split(',').map(|v| v.trim().parse::<f64>().expect("CIE data shipped in data/cie"))
            })
        };
        let cmf: Vec<(f64, DVec3)> = rows(CMF_CSV)
            .map(|mut r| {
                let l = r.next().unwrap();
                (l, DVec3::new(r.next().unwrap(), r.next().unwrap(), r.next().unwrap()))
            })
            .collect();
        let d65: Vec<(f64, f64)> =
            rows(D65_CSV).map(|mut r| (r.next().unwrap(), r.next().unwrap())).collect();
        let d65_at = |l: f64| {
            let k = d65.partition_point(|&(w, _)| w <= l).clamp(1, d65.len() - 1);
            let ((l0, s0), (l1, s1)) = (d65[k - 1], d65[k]);
            s0 + (s1 - s0) * (l - l0) / (l1 - l0)
        };
        let (lo, hi) = (f64::from(INTEGRATION_RANGE.0), f64::from(INTEGRATION_RANGE.1));
        let mut table: Vec<(f64, DVec3)> = cmf
            .into_iter()
            .filter(|&(l, _)| (lo..=hi).contains(&l))
            .map(|(l, xyz)| (l, xyz * d65_at(l)))
            .collect();
        let norm: f64 = table.iter().map(|(_, w)| w.y).sum();
        for (_, w) in &mut table {
            *w /= norm;
        }
        table
    })
}

/// The XYZ of D65 (Y = 1) integrated from the shipped tables: the XYZ of a perfect white
/// reflector.
pub fn d65_white() -> DVec3 {
    weighted_cmfs().iter().map(|(_, w)| *w).sum()
}

/// The XYZ → linear sRGB matrix, derived from the sRGB primaries (IEC 61966-2-1) and the
/// [`d65_white`] point by the standard method (SMPTE RP 177-1993): the primaries' XYZ are
/// scaled so that RGB (1, 1, 1) is the white.
pub fn xyz_to_linear_srgb_matrix() -> DMat3 {
    let xyz = |x: f64, y: f64| DVec3::new(x / y, 1.0, (1.0 - x - y) / y);
    let primaries = DMat3::from_cols(xyz(0.64, 0.33), xyz(0.30, 0.60), xyz(0.15, 0.06));
    let white = d65_white();
    let scale = primaries.inverse() * white;
    let rgb_to_xyz = DMat3::from_cols(
        primaries.x_axis * scale.x,
        primaries.y_axis * scale.y,
        primaries.z_axis * scale.z,
    );
    rgb_to_xyz.inverse()
}

/// The CIE XYZ (Y = 1 for a perfect white reflector under D65) of the spectrum with `values`
/// at `wavelengths` (nm, strictly increasing), reconstructed as described in the
/// [module documentation](self).
pub fn spectrum_to_xyz(wavelengths: &[f64], values: &[f64]) -> DVec3 {
    basis_weights(wavelengths).iter().zip(values).map(|(w, &v)| *w * v).sum()
}

/// The XYZ of each "hat" basis function of the piecewise-linear reconstruction: the spectrum
/// with value 1 at sample k and 0 at the others.
fn basis_weights(wavelengths: &[f64]) -> Vec<DVec3> {
    let n = wavelengths.len();
    let mut weights = vec![DVec3::ZERO; n];
    for &(l, w) in weighted_cmfs() {
        let k = wavelengths.partition_point(|&x| x <= l);
        if k == 0 {
            weights[0] += w;
        } else if k == n {
            weights[n - 1] += w;
        } else {
            let (l0, l1) = (wavelengths[k - 1], wavelengths[k]);
            let t = (l - l0) / (l1 - l0);
            weights[k - 1] += w * (1.0 - t);
            weights[k] += w * t;
        }
    }
    weights
}

/// The linear map from spectra sampled at a fixed set of wavelengths to linear sRGB.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectrumToRgb {
    wavelengths: Vec<f64>,
    /// The linear sRGB of each basis function.
    weights: Vec<DVec3>,
}

impl SpectrumToRgb {
    /// The conversion for spectra sampled at `wavelengths` (nm). Errors (as a message for the
    /// caller to place in its file): none given, a non-finite wavelength, one outside
    /// [`ACCEPTED_WAVELENGTHS`], or wavelengths not strictly increasing.
    pub fn new(wavelengths: &[f64]) -> Result<SpectrumToRgb, String> {
        if wavelengths.is_empty() {
            return Err("no wavelengths".into());
        }
        let (lo, hi) = ACCEPTED_WAVELENGTHS;
        for (k, &l) in wavelengths.iter().enumerate() {
            if !(l.is_finite() && (lo..=hi).contains(&l)) {
                return Err(format!(
                    "wavelength {} = {l} nm: must be a finite number of nanometres in \
                     [{lo}, {hi}]",
                    k + 1
                ));
            }
            if k > 0 && l <= wavelengths[k - 1] {
                return Err(format!(
                    "wavelength {} = {l} nm does not follow {} nm: wavelengths must be \
                     strictly increasing",
                    k + 1,
                    wavelengths[k - 1]
                ));
            }
        }
        let m = xyz_to_linear_srgb_matrix();
        let weights = basis_weights(wavelengths).into_iter().map(|w| m * w).collect();
        Ok(SpectrumToRgb { wavelengths: wavelengths.to_vec(), weights })
    }

    /// The wavelengths (nm).
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// The linear sRGB of a spectrum with one value per wavelength (extra values are ignored,
    /// missing ones count as 0).
    pub fn convert(&self, values: &[f64]) -> Rgb {
        let v: DVec3 = self.weights.iter().zip(values).map(|(w, &v)| *w * v).sum();
        Rgb::new(v.x, v.y, v.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chromaticity of D65 integrated with the 1931 observer is the published white point
    /// x = 0.31271, y = 0.32902 (CIE 015:2004, table T.3).
    #[test]
    fn white_reflector_gives_the_d65_white_point() {
        let wl: Vec<f64> = (0..31).map(|k| 400.0 + 10.0 * k as f64).collect();
        let xyz = spectrum_to_xyz(&wl, &[1.0; 31]);
        assert!((xyz.y - 1.0).abs() < 1e-14);
        let s = xyz.x + xyz.y + xyz.z;
        assert!((xyz.x / s - 0.31271).abs() < 2e-5, "x = {}", xyz.x / s);
        assert!((xyz.y / s - 0.32902).abs() < 2e-5, "y = {}", xyz.y / s);
        let rgb = SpectrumToRgb::new(&wl).unwrap().convert(&[1.0; 31]);
        assert!((rgb - Rgb::ONE).map(f64::abs).max_channel() < 1e-14, "{rgb}");
    }

    /// The derived matrix against the one printed in IEC 61966-2-1 (rounded to 4 digits).
    #[test]
    fn matrix_matches_the_standard() {
        let printed =
            [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];
        let m = xyz_to_linear_srgb_matrix();
        for (r, row) in printed.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                assert!((m.col(c)[r] - v).abs() < 6e-4, "({r},{c}): {} vs {v}", m.col(c)[r]);
            }
        }
    }

    #[test]
    fn conversion_is_linear_and_reddish_spectra_are_red() {
        let wl: Vec<f64> = (0..31).map(|k| 400.0 + 10.0 * k as f64).collect();
        let c = SpectrumToRgb::new(&wl).unwrap();
        let red: Vec<f64> = wl.iter().map(|&l| if l >= 600.0 { 0.8 } else { 0.05 }).collect();
        let blue: Vec<f64> = wl.iter().map(|&l| if l <= 480.0 { 0.6 } else { 0.02 }).collect();
        let (r, b) = (c.convert(&red), c.convert(&blue));
        assert!(r.0[0] > 2.0 * r.0[1] && r.0[0] > 2.0 * r.0[2], "{r}");
        assert!(b.0[2] > 2.0 * b.0[0] && b.0[2] > 2.0 * b.0[1], "{b}");
        let sum: Vec<f64> = red.iter().zip(&blue).map(|(a, b)| 2.0 * a + b).collect();
        let lin = c.convert(&sum) - (r * 2.0 + b);
        assert!(lin.map(f64::abs).max_channel() < 1e-14);
    }

    #[test]
    fn bad_wavelengths_are_errors() {
        assert!(SpectrumToRgb::new(&[]).is_err());
        assert!(SpectrumToRgb::new(&[400.0, f64::NAN]).unwrap_err().contains("wavelength 2"));
        assert!(SpectrumToRgb::new(&[500.0, 400.0]).unwrap_err().contains("increasing"));
        assert!(SpectrumToRgb::new(&[400.0, 400.0]).is_err());
        assert!(SpectrumToRgb::new(&[0.5]).unwrap_err().contains("nanometres"));
        // A single wavelength is a flat spectrum.
        let one = SpectrumToRgb::new(&[550.0]).unwrap().convert(&[0.5]);
        assert!((one - Rgb::splat(0.5)).map(f64::abs).max_channel() < 1e-14);
    }
}
