//! Environment map files: Radiance RGBE (`.hdr`, Ward's format as written by Radiance and most
//! HDR tools) and OpenEXR (`.exr`), read and written with the `image` crate (its `exr` feature
//! uses the pure-Rust `exr` crate).
//!
//! The image's top row is the zenith (see [`super`] for the mapping). A file that cannot be
//! decoded — truncated, malformed, not the format its extension says — or whose pixels are
//! negative, NaN or infinite is an error that names the file; nothing here panics on bad input,
//! and decoding allocates at most the `image` crate's default limit (512 MiB).

use std::io::Cursor;
use std::path::Path;

use image::{DynamicImage, ImageFormat, ImageReader, Rgb32FImage};

use super::LatLongMap;
use crate::error::OcclusionError;

/// The environment map formats, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapFormat {
    /// Radiance RGBE, `.hdr` (also `.pic`).
    Hdr,
    /// OpenEXR, `.exr`.
    Exr,
}

impl MapFormat {
    /// The format of `path` from its extension, if it is an environment map's.
    pub fn of(path: &Path) -> Option<MapFormat> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "hdr" | "pic" => Some(MapFormat::Hdr),
            "exr" => Some(MapFormat::Exr),
            _ => None,
        }
    }

    fn image_format(self) -> ImageFormat {
        match self {
            MapFormat::Hdr => ImageFormat::Hdr,
            MapFormat::Exr => ImageFormat::OpenExr,
        }
    }

    fn name(self) -> &'static str {
        match self {
            MapFormat::Hdr => "Radiance .hdr",
            MapFormat::Exr => "OpenEXR",
        }
    }
}

fn light_error(path: &Path, message: impl Into<String>) -> OcclusionError {
    OcclusionError::Light { origin: path.display().to_string(), message: message.into() }
}

/// Reads a latitude–longitude map from a `.hdr` or `.exr` file.
pub fn read_map(path: &Path) -> Result<LatLongMap, OcclusionError> {
    let format = MapFormat::of(path).ok_or_else(|| {
        light_error(path, "not an environment map file (expected a .hdr or .exr extension)")
    })?;
    let bytes = std::fs::read(path)
        .map_err(|source| OcclusionError::Io { path: path.to_path_buf(), source })?;
    decode_map(&bytes, format, &path.display().to_string())
}

/// The largest map read, width × height in pixels (a "32K" lat-long map; the largest
/// published environment maps are 16K × 8K).
pub const MAX_MAP_SIZE: (u32, u32) = (32768, 16384);

/// Decodes map bytes in `format`; `origin` names the data in messages. Maps larger than
/// [`MAX_MAP_SIZE`] are errors.
pub fn decode_map(
    bytes: &[u8],
    format: MapFormat,
    origin: &str,
) -> Result<LatLongMap, OcclusionError> {
    let err = |m: String| OcclusionError::Light { origin: origin.to_string(), message: m };
    let unreadable = |e: image::ImageError| {
        let truncated = matches!(&e, image::ImageError::IoError(io)
                if io.kind() == std::io::ErrorKind::UnexpectedEof);
        let why = if truncated { "the file ends early (truncated?)".into() } else { e.to_string() };
        err(format!("not a readable {} file: {why}", format.name()))
    };
    let reader = || ImageReader::with_format(Cursor::new(bytes), format.image_format());
    // The size first, from the header alone: a damaged header can declare millions of pixels
    // that a decoder such as OpenEXR's then fills in, and building the sampler of such a map
    // would take seconds before anything said the file is wrong.
    let (w, h) = reader().into_dimensions().map_err(unreadable)?;
    let (max_w, max_h) = MAX_MAP_SIZE;
    if w > max_w || h > max_h {
        return Err(err(format!(
            "{w} × {h} pixels: a latitude–longitude map is at most {max_w} × {max_h}"
        )));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(max_w);
    limits.max_image_height = Some(max_h);
    let mut reader = reader();
    reader.limits(limits);
    let img = reader.decode().map_err(unreadable)?;
    let rgb = img.to_rgb32f();
    let (w, h) = rgb.dimensions();
    let pixels: Vec<[f32; 3]> = rgb.pixels().map(|p| p.0).collect();
    LatLongMap::new(w as usize, h as usize, pixels, origin)
}

/// The map's pixels (scale applied) as `format` bytes.
pub fn encode_map(map: &LatLongMap, format: MapFormat) -> Result<Vec<u8>, OcclusionError> {
    let s = map.scale() as f32;
    let data: Vec<f32> = map.pixels().iter().flat_map(|p| p.map(|c| c * s)).collect();
    let img =
        Rgb32FImage::from_raw(map.width() as u32, map.height() as u32, data).ok_or_else(|| {
            OcclusionError::Light {
                origin: map.origin().to_string(),
                message: "pixel buffer of the wrong size".into(),
            }
        })?;
    let mut out = Cursor::new(Vec::new());
    DynamicImage::ImageRgb32F(img).write_to(&mut out, format.image_format()).map_err(|e| {
        OcclusionError::Light {
            origin: map.origin().to_string(),
            message: format!("encoding as {}: {e}", format.name()),
        }
    })?;
    Ok(out.into_inner())
}

/// Writes a map as `.hdr` or `.exr` (by the extension of `path`), atomically.
pub fn write_map(map: &LatLongMap, path: &Path) -> Result<(), OcclusionError> {
    let format = MapFormat::of(path)
        .ok_or_else(|| light_error(path, "an environment map must be written as .hdr or .exr"))?;
    let bytes = encode_map(map, format)?;
    brdf::io::write_atomic(path, |w| w.write_all(&bytes))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small_map() -> LatLongMap {
        let pixels = (0..8 * 4)
            .map(|i| [(i % 8) as f32 * 0.25 + 0.125, (i / 8) as f32, 3.0e3 * (i % 3) as f32])
            .collect();
        LatLongMap::new(8, 4, pixels, "small").unwrap()
    }

    #[test]
    fn exr_round_trips_exactly_and_hdr_to_rgbe_precision() {
        let map = small_map();
        let exr = decode_map(&encode_map(&map, MapFormat::Exr).unwrap(), MapFormat::Exr, "m.exr")
            .unwrap();
        assert_eq!(exr.pixels(), map.pixels());
        let hdr = decode_map(&encode_map(&map, MapFormat::Hdr).unwrap(), MapFormat::Hdr, "m.hdr")
            .unwrap();
        assert_eq!((hdr.width(), hdr.height()), (8, 4));
        for (a, b) in hdr.pixels().iter().zip(map.pixels()) {
            // RGBE: an 8-bit mantissa shared by the three channels, relative to the largest.
            let m = b.iter().fold(0.0f32, |x, &y| x.max(y));
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() <= m / 128.0, "{a:?} vs {b:?}");
            }
        }
    }

    #[test]
    fn truncated_and_malformed_files_are_errors_naming_the_file() {
        let map = small_map();
        for format in [MapFormat::Hdr, MapFormat::Exr] {
            let good = encode_map(&map, format).unwrap();
            for cut in (0..good.len()).step_by(7) {
                let e = decode_map(&good[..cut], format, "cut.file")
                    .expect_err("a truncated file is an error")
                    .to_string();
                assert!(e.starts_with("cut.file: "), "{e}");
            }
            // Every header byte flipped in turn: an error or a valid map, never a panic.
            for i in 0..good.len().min(400) {
                let mut bad = good.clone();
                bad[i] ^= 0x5A;
                let _ = decode_map(&bad, format, "flipped");
            }
            assert!(decode_map(b"", format, "empty").is_err());
            let huge = LatLongMap::new(
                MAX_MAP_SIZE.0 as usize + 1,
                1,
                vec![[1.0; 3]; MAX_MAP_SIZE.0 as usize + 1],
                "huge",
            )
            .unwrap();
            let e = decode_map(&encode_map(&huge, format).unwrap(), format, "huge.file")
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("huge.file: 32769 × 1 pixels: a latitude–longitude map is at most"),
                "{e}"
            );
            assert!(decode_map(b"P6\n1 1\n255\n\0\0\0", format, "ppm").is_err());
        }
        let e = read_map(Path::new("/nonexistent/sky.hdr")).unwrap_err().to_string();
        assert!(e.contains("/nonexistent/sky.hdr"), "{e}");
        let e = read_map(Path::new("sky.png")).unwrap_err().to_string();
        assert!(e.contains("sky.png") && e.contains(".hdr"), "{e}");
    }
}
