//! Grids of numbers as pictures: one block of pixels per cell, with a sequential colour map
//! for counts and a diverging one for signed differences.

use image::{Rgb, RgbImage};

/// How values map to colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourMap {
    /// 0 → black, through purple and orange, to the maximum → pale yellow (magma-like).
    Sequential,
    /// −m → blue, 0 → white, +m → red, with m the largest |value|.
    Diverging,
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
}

fn sequential(t: f64) -> [f64; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.02],
        [0.32, 0.07, 0.5],
        [0.72, 0.21, 0.47],
        [0.98, 0.56, 0.35],
        [0.99, 0.99, 0.75],
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x as usize).min(STOPS.len() - 2);
    lerp(STOPS[i], STOPS[i + 1], x - i as f64)
}

fn diverging(t: f64) -> [f64; 3] {
    let t = t.clamp(-1.0, 1.0);
    if t < 0.0 {
        lerp([1.0, 1.0, 1.0], [0.13, 0.3, 0.75], -t)
    } else {
        lerp([1.0, 1.0, 1.0], [0.8, 0.1, 0.1], t)
    }
}

/// The `rows × cols` grid `values` (row-major, row 0 on top) as an image of `cell × cell`
/// pixels per value. Non-finite values are drawn green.
///
/// ```
/// let img = brdfkit::plot::heatmap(&[0.0, 1.0, 2.0, 3.0], 2, 2, 4, brdfkit::plot::ColourMap::Sequential);
/// assert_eq!(img.dimensions(), (8, 8));
/// ```
pub fn heatmap(values: &[f64], rows: usize, cols: usize, cell: u32, map: ColourMap) -> RgbImage {
    let scale = values.iter().filter(|v| v.is_finite()).fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if scale > 0.0 { scale } else { 1.0 };
    RgbImage::from_fn(cols as u32 * cell, rows as u32 * cell, |x, y| {
        let (r, c) = ((y / cell) as usize, (x / cell) as usize);
        let v = values.get(r * cols + c).copied().unwrap_or(f64::NAN);
        if !v.is_finite() {
            return Rgb([0, 200, 0]);
        }
        let rgb = match map {
            ColourMap::Sequential => sequential(v / scale),
            ColourMap::Diverging => diverging(v / scale),
        };
        Rgb(rgb.map(|c| (c * 255.0).round().clamp(0.0, 255.0) as u8))
    })
}
