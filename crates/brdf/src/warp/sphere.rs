//! Uniform sampling of the sphere and of the upper hemisphere (Archimedes' hat-box theorem:
//! `z` uniform gives area-uniform points).

use std::f64::consts::{FRAC_1_PI, TAU};

use glam::{DVec2, DVec3};

use crate::geometry::{azimuth, direction_from_cos_theta};

/// A direction uniformly distributed over the whole sphere: `z = 1 − 2 u₀`, `φ = 2π u₁`.
///
/// ```
/// use brdf::warp::{invert_uniform_sphere, sample_uniform_sphere, uniform_sphere_pdf};
/// use glam::DVec2;
/// let u = DVec2::new(0.3, 0.8);
/// let w = sample_uniform_sphere(u);
/// assert!((uniform_sphere_pdf() - 0.25 / std::f64::consts::PI).abs() < 1e-16);
/// assert!((invert_uniform_sphere(w) - u).length() < 1e-12);
/// ```
pub fn sample_uniform_sphere(u: DVec2) -> DVec3 {
    direction_from_cos_theta(1.0 - 2.0 * u.x, TAU * u.y)
}

/// The density 1/(4π) of [`sample_uniform_sphere`].
pub fn uniform_sphere_pdf() -> f64 {
    0.25 * FRAC_1_PI
}

/// The `u` that [`sample_uniform_sphere`] maps to `w`.
pub fn invert_uniform_sphere(w: DVec3) -> DVec2 {
    DVec2::new((1.0 - w.z) * 0.5, azimuth(w) / TAU)
}

/// A direction uniformly distributed over the upper hemisphere `z > 0`: `z = 1 − u₀`, `φ = 2π u₁`.
///
/// `z = 1 − u₀` rather than `u₀` keeps every sample strictly above the horizon.
pub fn sample_uniform_hemisphere(u: DVec2) -> DVec3 {
    direction_from_cos_theta(1.0 - u.x, TAU * u.y)
}

/// The density of [`sample_uniform_hemisphere`]: 1/(2π) above the horizon, 0 below it.
pub fn uniform_hemisphere_pdf(w: DVec3) -> f64 {
    if w.z > 0.0 { 0.5 * FRAC_1_PI } else { 0.0 }
}

/// The `u` that [`sample_uniform_hemisphere`] maps to `w`.
pub fn invert_uniform_hemisphere(w: DVec3) -> DVec2 {
    DVec2::new(1.0 - w.z, azimuth(w) / TAU)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::test_points::unit_square_points;

    #[test]
    fn sphere_samples_are_unit_and_invert() {
        for u in unit_square_points() {
            let w = sample_uniform_sphere(u);
            assert!((w.length() - 1.0).abs() < 1e-15, "{u:?}");
            let back = invert_uniform_sphere(w);
            // At the poles φ is undefined; only z must invert there.
            assert!((back.x - u.x).abs() < 1e-12, "{u:?} -> {back:?}");
            if w.z.abs() < 1.0 - 1e-9 {
                assert!((back.y - u.y).abs() < 1e-9, "{u:?} -> {back:?}");
            }
        }
    }

    #[test]
    fn hemisphere_samples_stay_above_the_horizon_and_invert() {
        for u in unit_square_points() {
            let w = sample_uniform_hemisphere(u);
            assert!(w.z > 0.0, "{u:?} gave {w:?}");
            assert!(uniform_hemisphere_pdf(w) > 0.0);
            let back = invert_uniform_hemisphere(w);
            assert!((back.x - u.x).abs() < 1e-12);
            if w.z < 1.0 - 1e-9 {
                assert!((back.y - u.y).abs() < 1e-9, "{u:?} -> {back:?}");
            }
        }
        assert_eq!(uniform_hemisphere_pdf(DVec3::new(1.0, 0.0, 0.0)), 0.0);
    }
}
