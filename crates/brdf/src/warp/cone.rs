//! Uniform sampling of a cone of directions around +z (pbrt-v4's `SampleUniformCone`,
//! `UniformConePDF`), parameterized by `1 − cos α_max` rather than `cos α_max` so that cones of
//! a fraction of a degree (a sun disk) keep full precision.
//!
//! With h = 1 − cos α_max: 1 − cos α = u₀ h and φ = 2π u₁, uniform in solid angle because the
//! solid angle inside α is 2π (1 − cos α); the density is 1 / (2π h) inside the cone. The sine
//! comes from 1 − cos α directly, sin α = √((1 − cos α)(1 + cos α)), never from 1 − cos²α.

use std::f64::consts::TAU;

use glam::{DVec2, DVec3};

use crate::geometry::azimuth;
use crate::simd::trig::sin_cos_turns;

/// A direction uniformly distributed in the cone around +z whose half-angle α_max has
/// `1 − cos α_max = one_minus_cos_max` (in (0, 2]; 2 is the whole sphere).
///
/// ```
/// use brdf::warp::{invert_uniform_cone, sample_uniform_cone, uniform_cone_pdf};
/// use glam::DVec2;
/// let h = 1.0 - 10f64.to_radians().cos(); // a cone of half-angle 10°
/// let u = DVec2::new(0.3, 0.8);
/// let w = sample_uniform_cone(h, u);
/// assert!(w.z >= 1.0 - h);
/// assert!((uniform_cone_pdf(h) * std::f64::consts::TAU * h - 1.0).abs() < 1e-15);
/// assert!((invert_uniform_cone(h, w) - u).length() < 1e-12);
/// ```
#[inline]
pub fn sample_uniform_cone(one_minus_cos_max: f64, u: DVec2) -> DVec3 {
    let omc = u.x * one_minus_cos_max;
    let cos_a = 1.0 - omc;
    let sin_a = (omc * (2.0 - omc)).max(0.0).sqrt();
    let (sp, cp) = sin_cos_turns(u.y);
    DVec3::new(sin_a * cp, sin_a * sp, cos_a)
}

/// The density 1 / (2π (1 − cos α_max)) of [`sample_uniform_cone`] inside its cone (the caller
/// knows which directions are inside: this is the value there, as pbrt's `UniformConePDF`).
#[inline]
pub fn uniform_cone_pdf(one_minus_cos_max: f64) -> f64 {
    1.0 / (TAU * one_minus_cos_max)
}

/// The `u` that [`sample_uniform_cone`] maps to `w` (a unit direction inside the cone).
pub fn invert_uniform_cone(one_minus_cos_max: f64, w: DVec3) -> DVec2 {
    // 1 − cos α = sin²α / (1 + cos α), without cancellation near the axis.
    let sin2 = w.x * w.x + w.y * w.y;
    let omc = if w.z > 0.0 { sin2 / (1.0 + w.z) } else { 1.0 - w.z };
    DVec2::new(omc / one_minus_cos_max, azimuth(w) / TAU)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::test_points::{jacobian_density, unit_square_points};

    #[test]
    fn samples_stay_in_the_cone_invert_and_have_the_stated_density() {
        for degrees in [0.25f64, 5.0, 60.0, 90.0, 150.0, 180.0] {
            let half = (0.5 * degrees.to_radians()).sin();
            let h = 2.0 * half * half;
            for u in unit_square_points() {
                let w = sample_uniform_cone(h, u);
                assert!((w.length() - 1.0).abs() < 1e-15, "{degrees}° {u:?}");
                assert!(w.z >= 1.0 - h - 1e-15, "{degrees}° {u:?}: {w:?}");
                let back = invert_uniform_cone(h, w);
                assert!((back.x - u.x).abs() < 1e-12, "{degrees}° {u:?} -> {back:?}");
                if w.z < 1.0 - 1e-9 && w.z > -1.0 + 1e-9 {
                    assert!((back.y - u.y).abs() < 1e-9, "{degrees}° {u:?} -> {back:?}");
                }
            }
            // The density is the inverse of the map's Jacobian, away from the axis (where φ
            // degenerates) and from the rim.
            for (a, b) in [(0.3, 0.2), (0.6, 0.7), (0.9, 0.45)] {
                let u = DVec2::new(a, b);
                let jac = jacobian_density(|u| sample_uniform_cone(h, u), u);
                let p = uniform_cone_pdf(h);
                assert!((jac - p).abs() < 1e-5 * p, "{degrees}° at {u}: {jac} vs {p}");
            }
        }
    }

    #[test]
    fn a_sub_degree_cone_keeps_its_precision() {
        // 0.01°: 1 − cos α_max = 1.5e-8, which 1 − cos(α_max) in f64 gets to only ~1e-8 relative.
        let alpha = 0.01f64.to_radians();
        let h = 2.0 * (0.5 * alpha).sin().powi(2);
        let w = sample_uniform_cone(h, DVec2::new(1.0 - 1e-12, 0.25));
        let angle = w.x.hypot(w.y).atan2(w.z);
        assert!((angle - alpha).abs() < 1e-12 * alpha, "{angle} vs {alpha}");
    }
}
