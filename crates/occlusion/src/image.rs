//! [`Image`]: a float RGB image with a coverage mask, written as PFM (exact f32 values) or
//! converted to 8-bit sRGB for PNG.

use std::path::Path;

use brdf::Rgb;

use crate::error::OcclusionError;

/// A linear RGB image, row 0 at the top. Pixels where the camera ray met no surface are
/// "background": 0 in the float data and drawn in [`BACKGROUND_SRGB`] in 8-bit output — or,
/// in renders under an environment light (`background_is_radiance`), the radiance of the
/// environment seen along the ray, in the float data and in 8-bit output alike.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height` pixels, row by row from the top.
    pub pixels: Vec<Rgb>,
    /// True where a surface was seen.
    pub coverage: Vec<bool>,
    /// True when background pixels hold the environment's radiance (drawn as they are) rather
    /// than 0 (drawn in [`BACKGROUND_SRGB`]).
    pub background_is_radiance: bool,
}

/// The 8-bit colour of background pixels: a dark blue-grey, distinct from any occlusion value
/// (which are greys, or the model's colours).
pub const BACKGROUND_SRGB: [u8; 3] = [38, 44, 58];

/// The sRGB transfer function (IEC 61966-2-1) of a linear value clamped to [0, 1].
pub fn linear_to_srgb(v: f64) -> f64 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

impl Image {
    /// A black image with no coverage.
    pub fn new(width: u32, height: u32) -> Image {
        let n = width as usize * height as usize;
        Image {
            width,
            height,
            pixels: vec![Rgb::ZERO; n],
            coverage: vec![false; n],
            background_is_radiance: false,
        }
    }

    /// The pixel at (x, y).
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        self.pixels[(y * self.width + x) as usize]
    }

    /// 8-bit sRGB bytes (RGB, row by row from the top): values clamped to [0, 1] and encoded
    /// with the sRGB curve, background in [`BACKGROUND_SRGB`].
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.to_srgb8_exposed(1.0)
    }

    /// 8-bit sRGB bytes of the image multiplied by `exposure` (a linear factor applied before
    /// clamping to [0, 1]).
    pub fn to_srgb8_exposed(&self, exposure: f64) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 3);
        for (p, &covered) in self.pixels.iter().zip(&self.coverage) {
            if covered || self.background_is_radiance {
                for c in p.0 {
                    out.push((linear_to_srgb(c * exposure) * 255.0).round() as u8);
                }
            } else {
                out.extend_from_slice(&BACKGROUND_SRGB);
            }
        }
        out
    }

    /// The PFM bytes: `PF`, the size, scale −1 (little-endian), then f32 RGB rows from the bottom
    /// up (the format's convention).
    pub fn to_pfm(&self) -> Vec<u8> {
        let mut out = format!("PF\n{} {}\n-1.0\n", self.width, self.height).into_bytes();
        out.reserve(self.pixels.len() * 12);
        for y in (0..self.height).rev() {
            for x in 0..self.width {
                for c in self.get(x, y).0 {
                    out.extend_from_slice(&(c as f32).to_le_bytes());
                }
            }
        }
        out
    }

    /// Writes the image as PFM, atomically.
    pub fn write_pfm(&self, path: &Path) -> Result<(), OcclusionError> {
        let bytes = self.to_pfm();
        brdf::io::write_atomic(path, |w| w.write_all(&bytes))?;
        Ok(())
    }

    /// The mean over the surface pixels (coverage in both) of |a − b|² / 2 per channel, averaged
    /// over the channels: for two renders that differ only in their seed, an unbiased estimate
    /// of the mean per-pixel variance of one render. `None` when the sizes or coverages differ
    /// or nothing is covered.
    pub fn half_mean_squared_difference(&self, other: &Image) -> Option<f64> {
        if (self.width, self.height) != (other.width, other.height)
            || self.coverage != other.coverage
        {
            return None;
        }
        let mut sum = 0.0;
        let mut count = 0usize;
        for ((a, b), &c) in self.pixels.iter().zip(&other.pixels).zip(&self.coverage) {
            if c {
                let d = *a - *b;
                sum += (d.0[0] * d.0[0] + d.0[1] * d.0[1] + d.0[2] * d.0[2]) / 3.0;
                count += 1;
            }
        }
        (count > 0).then(|| 0.5 * sum / count as f64)
    }

    /// The mean over the surface pixels of the mean of the channels.
    pub fn surface_mean(&self) -> Option<f64> {
        let (sum, count) = self
            .pixels
            .iter()
            .zip(&self.coverage)
            .filter(|(_, c)| **c)
            .fold((0.0, 0usize), |(s, n), (p, _)| (s + p.mean(), n + 1));
        (count > 0).then(|| sum / count as f64)
    }

    /// Reads a colour PFM file (both byte orders). Coverage is set everywhere.
    pub fn read_pfm(path: &Path) -> Result<Image, OcclusionError> {
        let bytes = std::fs::read(path)
            .map_err(|source| OcclusionError::Io { path: path.to_path_buf(), source })?;
        Image::from_pfm(&bytes)
            .map_err(|m| OcclusionError::Parse { origin: path.display().to_string(), message: m })
    }

    /// Parses colour PFM bytes.
    pub fn from_pfm(bytes: &[u8]) -> Result<Image, String> {
        let mut fields = Vec::new();
        let mut pos = 0;
        while fields.len() < 4 {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            let start = pos;
            while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if start == pos {
                return Err("truncated PFM header".into());
            }
            fields.push(String::from_utf8_lossy(&bytes[start..pos]).into_owned());
        }
        pos += 1; // the single whitespace byte after the scale
        if fields[0] != "PF" {
            return Err(format!("`{}`: not a colour PFM file (expected PF)", fields[0]));
        }
        let dim = |s: &str| s.parse::<u32>().map_err(|_| format!("bad PFM size `{s}`"));
        let (w, h) = (dim(&fields[1])?, dim(&fields[2])?);
        let scale: f64 = fields[3].parse().map_err(|_| format!("bad PFM scale `{}`", fields[3]))?;
        let little = scale < 0.0;
        let n = w as usize * h as usize;
        let data = bytes.get(pos..).unwrap_or(&[]);
        if data.len() != n * 12 {
            return Err(format!("{} bytes of pixel data for {w} × {h} pixels", data.len()));
        }
        let mut img = Image::new(w, h);
        for (i, px) in data.chunks_exact(12).enumerate() {
            let (x, y_from_bottom) = (i % w as usize, i / w as usize);
            let y = h as usize - 1 - y_from_bottom;
            let mut c = [0.0; 3];
            for (k, b) in px.chunks_exact(4).enumerate() {
                let arr = [b[0], b[1], b[2], b[3]];
                c[k] =
                    if little { f32::from_le_bytes(arr) } else { f32::from_be_bytes(arr) } as f64;
            }
            img.pixels[y * w as usize + x] = Rgb(c);
            img.coverage[y * w as usize + x] = true;
        }
        Ok(img)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pfm_round_trips_exactly_for_f32_values() {
        let mut img = Image::new(3, 2);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            *p = Rgb::new(i as f64 * 0.25, 1.0, (i as f32 / 7.0) as f64);
        }
        let back = Image::from_pfm(&img.to_pfm()).unwrap();
        assert_eq!(back.pixels, img.pixels);
        assert!(Image::from_pfm(b"P6\n1 1\n255\n").is_err());
        assert!(Image::from_pfm(b"PF\n2 2\n-1.0\n1234").is_err());
    }

    #[test]
    fn srgb_encoding_and_background() {
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-12);
        assert!((linear_to_srgb(0.5) - 0.735_356_983).abs() < 1e-6);
        let mut img = Image::new(2, 1);
        img.pixels[0] = Rgb::ONE;
        img.coverage[0] = true;
        assert_eq!(img.to_srgb8(), vec![255, 255, 255, 38, 44, 58]);
    }
}
