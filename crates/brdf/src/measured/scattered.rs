//! [`Measurement`]: BRDF values measured at scattered pairs of directions, with their spectra
//! and their linear sRGB — what the Cornell ASTM reader ([`astm`](super::astm)) and the pbrt-v2
//! text reader ([`pbrt_text`](super::pbrt_text)) produce, and what
//! [`resample`](super::resample) puts on a regular table.
//!
//! # Directions
//!
//! A point gives `(θi, φi)` for the light and `(θs, φs)` for the viewer, in radians, both
//! pointing away from the surface: `wi = ω(θi, φi)`, `wo = ω(θs, φs)` in the crate's frame (θ
//! from the normal, φ from +x). In the Cornell files φi = 0 and the specular peak sits near
//! φs = π — where the mirror of `wi` is in this convention, so no change of angles is needed.

use std::path::Path;

use glam::DVec3;

use super::spectral::SpectrumToRgb;
use crate::geometry::spherical_direction;
use crate::{BrdfError, Rgb};

/// One measured value: the two directions, the line of the file it was read from and its
/// linear sRGB (sr⁻¹).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredPoint {
    /// Polar angle of the incident (light) direction, radians.
    pub theta_i: f64,
    /// Azimuth of the incident direction, radians.
    pub phi_i: f64,
    /// Polar angle of the scattered (viewer) direction, radians.
    pub theta_s: f64,
    /// Azimuth of the scattered direction, radians.
    pub phi_s: f64,
    /// f_r in linear sRGB, sr⁻¹.
    pub rgb: Rgb,
    /// The line of the file (1-based) that holds the point.
    pub line: usize,
}

impl MeasuredPoint {
    /// `(wi, wo)` in the crate's convention.
    pub fn directions(&self) -> (DVec3, DVec3) {
        (
            spherical_direction(self.theta_i, self.phi_i),
            spherical_direction(self.theta_s, self.phi_s),
        )
    }
}

/// A scattered, spectral BRDF measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Where it was read from.
    pub source: String,
    /// The header fields (`KEY value`) of the file, in order, when the format has any.
    pub header: Vec<(String, String)>,
    /// The sample wavelengths, nm.
    pub wavelengths: Vec<f64>,
    /// The points.
    pub points: Vec<MeasuredPoint>,
    /// The spectra, one per point: `spectra[k · wavelengths.len() + j]` (sr⁻¹).
    pub spectra: Vec<f64>,
}

impl Measurement {
    /// The spectrum of point `k`.
    pub fn spectrum(&self, k: usize) -> &[f64] {
        let n = self.wavelengths.len();
        &self.spectra[k * n..(k + 1) * n]
    }

    /// The value of a header field.
    pub fn header_value(&self, key: &str) -> Option<&str> {
        self.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The range `[min, max]` of the incident polar angles, radians.
    pub fn theta_i_range(&self) -> (f64, f64) {
        range(self.points.iter().map(|p| p.theta_i))
    }

    /// The range `[min, max]` of the scattered polar angles, radians.
    pub fn theta_s_range(&self) -> (f64, f64) {
        range(self.points.iter().map(|p| p.theta_s))
    }
}

fn range(it: impl Iterator<Item = f64>) -> (f64, f64) {
    it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// Accumulates the rows of a file into a [`Measurement`], checking each value; shared by the
/// two text readers so that the same measurement gives the same result bit for bit.
pub(crate) struct Builder<'a> {
    path: &'a Path,
    to_rgb: SpectrumToRgb,
    measurement: Measurement,
}

/// Polar angles may exceed π/2 by this much (rounding in the files) and are then clamped.
const POLAR_SLACK: f64 = 1e-6;

impl<'a> Builder<'a> {
    /// A builder for spectra at `wavelengths`; `wavelength_line` is where they were read, for
    /// the error message.
    pub fn new(
        path: &'a Path,
        header: Vec<(String, String)>,
        wavelengths: Vec<f64>,
        wavelength_line: usize,
    ) -> Result<Builder<'a>, BrdfError> {
        let to_rgb = SpectrumToRgb::new(&wavelengths)
            .map_err(|m| BrdfError::format(path, format!("line {wavelength_line}: {m}")))?;
        Ok(Builder {
            path,
            to_rgb,
            measurement: Measurement {
                source: path.display().to_string(),
                header,
                wavelengths,
                points: Vec::new(),
                spectra: Vec::new(),
            },
        })
    }

    /// The number of values of a row: four angles and the spectrum.
    pub fn row_len(&self) -> usize {
        4 + self.measurement.wavelengths.len()
    }

    /// The number of rows so far.
    pub fn rows(&self) -> usize {
        self.measurement.points.len()
    }

    /// Adds a row of [`Builder::row_len`] values read on `line`, whose names are given by
    /// `name(k)` in error messages.
    pub fn push(
        &mut self,
        line: usize,
        row: &[f64],
        name: &dyn Fn(usize) -> String,
    ) -> Result<(), BrdfError> {
        debug_assert_eq!(row.len(), self.row_len());
        let err = |m: String| BrdfError::format(self.path, format!("line {line}: {m}"));
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            return Err(err(format!("{} = {}: values must be finite", name(k), row[k])));
        }
        let mut angles = [0.0; 4];
        for (k, a) in angles.iter_mut().enumerate() {
            let v = row[k];
            *a = if k % 2 == 0 {
                if !(-POLAR_SLACK..=std::f64::consts::FRAC_PI_2 + POLAR_SLACK).contains(&v) {
                    return Err(err(format!(
                        "{} = {v}: a polar angle in radians must lie in [0, π/2] (reflection \
                         only; angles in degrees are not this format)",
                        name(k)
                    )));
                }
                v.clamp(0.0, std::f64::consts::FRAC_PI_2)
            } else {
                if v.abs() > 4.0 * std::f64::consts::PI {
                    return Err(err(format!(
                        "{} = {v}: an azimuth in radians must lie in [−4π, 4π]",
                        name(k)
                    )));
                }
                v
            };
        }
        let spectrum = &row[4..];
        if let Some(k) = spectrum.iter().position(|v| v.abs() > 1e12) {
            return Err(err(format!(
                "{} = {}: larger than any reflectance (|f_r| ≤ 10¹² sr⁻¹)",
                name(4 + k),
                spectrum[k]
            )));
        }
        let [theta_i, phi_i, theta_s, phi_s] = angles;
        self.measurement.points.push(MeasuredPoint {
            theta_i,
            phi_i,
            theta_s,
            phi_s,
            rgb: self.to_rgb.convert(spectrum),
            line,
        });
        self.measurement.spectra.extend_from_slice(spectrum);
        Ok(())
    }

    /// The measurement; an error if it has no point.
    pub fn finish(self, end_line: usize) -> Result<Measurement, BrdfError> {
        if self.measurement.points.is_empty() {
            return Err(BrdfError::format(
                self.path,
                format!("line {end_line}: the file ends before any measurement"),
            ));
        }
        Ok(self.measurement)
    }
}

/// The text of a file given as bytes, or an error naming the line of the first byte that is
/// not UTF-8.
pub(crate) fn text_of<'b>(bytes: &'b [u8], path: &Path) -> Result<&'b str, BrdfError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        BrdfError::format(path, format!("line {line}: byte {at} is not UTF-8 text"))
    })
}
