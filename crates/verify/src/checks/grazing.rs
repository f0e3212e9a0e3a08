//! No NaN where a direction grazes the horizon: the pairs with z from 1e-13 down to the
//! smallest subnormal that `positivity` (f) and `pdf_support` (the pdf) add to their scans,
//! the outgoing directions `sample_weight` draws at, and the predicates they and the property
//! test `no_nan_at_grazing` share.
//!
//! Only NaN counts there. An infinity can be the correctly rounded value of a BRDF that grows
//! like 1/(cos θi cos θo) (Ward's, Dür's normalization: 10³²⁰ at cos θ = 10⁻¹⁶⁰), so the
//! general scan's "finite" (which stops at z ≈ 1e-12) is not asked of these pairs. Pairs that
//! graze on opposite sides matter most: their half vector wi + wo is as short as their z, and
//! formulas through its length or its powers underflow to 0/0 (the built-in GGX and Beckmann
//! did, from cos θ ≈ 10⁻¹⁰⁰, before their half vector was scaled first).

use std::f64::consts::TAU;

use brdf::{BrdfSample, Rgb};
use glam::DVec3;
use rayon::prelude::*;

use crate::directions::hemisphere_set;

/// The z of the grazing directions: 1e-13 down to the smallest subnormal, through the
/// underflow thresholds of z² (1e-154), z⁴ (1e-77) and products of two cosines.
const Z: [f64; 12] =
    [1e-13, 1e-30, 1e-77, 1e-100, 1e-155, 1e-162, 1e-200, 1e-250, 1e-300, 1e-308, 1e-315, 5e-324];

/// Azimuths of the grazing directions.
const AZIMUTHS: usize = 6;

/// The unit direction at azimuth φ with the given z (from z itself: through θ = acos z, a z
/// below 1e-16 would be lost to the rounding of cos θ).
pub fn direction(z: f64, phi: f64) -> DVec3 {
    let s = (1.0 - z * z).sqrt();
    DVec3::new(s * phi.cos(), s * phi.sin(), z)
}

/// The azimuth of the k-th grazing direction of each z.
fn azimuth(k: usize) -> f64 {
    0.3 + TAU * k as f64 / AZIMUTHS as f64
}

/// The grazing directions: 12 z × 6 azimuths (the outgoing directions `sample_weight` draws
/// at for a NaN).
pub fn directions() -> Vec<DVec3> {
    (0..AZIMUTHS).flat_map(|k| Z.iter().map(move |&z| direction(z, azimuth(k)))).collect()
}

/// The pairs (wi, wo): every grazing direction (12 z × 6 azimuths) with 8 directions of the
/// hemisphere either way, with every other z at the same azimuth, and at the opposite one.
pub fn pairs() -> Vec<(DVec3, DVec3)> {
    let others = hemisphere_set(8);
    let mut out = Vec::new();
    for k in 0..AZIMUTHS {
        let phi = azimuth(k);
        for &z in &Z {
            let g = direction(z, phi);
            for &w in &others {
                out.push((g, w));
                out.push((w, g));
            }
            for &z2 in &Z {
                out.push((g, direction(z2, phi)));
                out.push((g, direction(z2, phi + 0.5 * TAU)));
            }
        }
    }
    out
}

/// The first of [`pairs`] (in their order) at which `violates(wi, wo)`, and how many pairs
/// there are: the scan `positivity` and `pdf_support` add.
pub fn first_violating_pair(
    violates: impl Fn(DVec3, DVec3) -> bool + Sync,
) -> (Option<(DVec3, DVec3)>, usize) {
    let pairs = pairs();
    let first = pairs.par_iter().find_first(|&&(wi, wo)| violates(wi, wo)).copied();
    (first, pairs.len())
}

/// The property for f: no channel NaN. `Some` says what is wrong.
pub fn f_violation(f: Rgb) -> Option<String> {
    f.0.iter()
        .any(|v| v.is_nan())
        .then(|| format!("f = {f:?} where a direction grazes the horizon"))
}

/// The property for the pdf: not NaN.
pub fn pdf_violation(pdf: f64) -> Option<String> {
    pdf.is_nan().then(|| format!("pdf = {pdf} where a direction grazes the horizon"))
}

/// The property for a draw at a grazing wo: no NaN in its direction, density or weight.
pub fn sample_violation(s: &BrdfSample) -> Option<String> {
    (s.wi.is_nan() || s.pdf.is_nan() || s.weight.0.iter().any(|v| v.is_nan()))
        .then(|| format!("sample {s:?} at a grazing wo"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pairs_graze_down_to_the_smallest_subnormal() {
        let p = pairs();
        assert_eq!(p.len(), AZIMUTHS * Z.len() * (16 + 2 * Z.len()));
        let smallest = p.iter().map(|(a, b)| a.z.min(b.z)).fold(f64::INFINITY, f64::min);
        assert_eq!(smallest, 5e-324);
        assert!(p.iter().all(|(a, b)| a.z > 0.0 && b.z > 0.0));
        assert!(
            p.iter()
                .all(|(a, b)| (a.length() - 1.0).abs() < 1e-15 && (b.length() - 1.0).abs() < 1e-15)
        );
    }
}
