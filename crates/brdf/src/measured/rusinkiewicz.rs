//! Rusinkiewicz's half/difference angles: a pair of directions described by the half vector
//! `h` and the incident direction `d` seen from `h` (S. Rusinkiewicz, "A New Change of Variables
//! for Efficient BRDF Representation", Eurographics Workshop on Rendering 1998, section 3), in
//! the convention of the MERL database's reference reader (Matusik et al. 2003):
//!
//! - `h = normalize(wi + wo)`, `θh = acos h.z`, `φh = atan2(h.y, h.x)`;
//! - `d` is `wi` rotated about the normal (+z) by −φh, then about the binormal (+y) by −θh,
//!   which takes `h` to the normal; `θd = acos d.z`, `φd = atan2(d.y, d.x)`.
//!
//! θ's are computed with `atan2` of the two components (mathematically the same as `acos`,
//! and accurate near 0 where `acos` of a value close to 1 loses half its digits).
//!
//! At θh = 0 the azimuth φh is undefined (0 is returned for h = +z exactly) and φd is
//! measured from it, so near θh = 0 φd is ill-conditioned; an isotropic BRDF does not depend
//! on φd there.
//!
//! Swapping `wi` and `wo` leaves `h` unchanged and sends `d` to its mirror about `h`, i.e.
//! `φd → φd + π`: a reciprocal BRDF depends on φd modulo π.
//!
//! ```
//! use brdf::measured::rusinkiewicz::{HalfDiff, directions};
//! use brdf::geometry::spherical_direction;
//! let (wi, wo) = (spherical_direction(0.4, 0.3), spherical_direction(0.9, 2.5));
//! let hd = HalfDiff::from_directions(wi, wo);
//! let (wi2, wo2) = directions(&hd);
//! assert!((wi - wi2).length() < 1e-14 && (wo - wo2).length() < 1e-14);
//! ```

use glam::DVec3;

/// The half/difference angles of a pair of directions, in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfDiff {
    /// Polar angle of the half vector, in `[0, π]` (`[0, π/2]` for two directions above the
    /// horizon).
    pub theta_h: f64,
    /// Azimuth of the half vector, in `(−π, π]` (0 when `h` is the normal).
    pub phi_h: f64,
    /// Angle between `wi` and `h`, in `[0, π/2]`.
    pub theta_d: f64,
    /// Azimuth of `wi` in the frame of `h`, in `(−π, π]`.
    pub phi_d: f64,
}

impl HalfDiff {
    /// The half/difference angles of `(wi, wo)`. `wi + wo` must not be zero (it is not for two
    /// directions above the horizon).
    pub fn from_directions(wi: DVec3, wo: DVec3) -> HalfDiff {
        let (h, d) = half_and_difference(wi, wo);
        HalfDiff {
            theta_h: h.x.hypot(h.y).atan2(h.z),
            phi_h: h.y.atan2(h.x),
            theta_d: d.x.hypot(d.y).atan2(d.z),
            phi_d: d.y.atan2(d.x),
        }
    }
}

/// The unit half vector `h` and the difference vector `d` (`wi` in the frame that takes `h` to
/// the normal), without computing any angle.
#[inline]
pub fn half_and_difference(wi: DVec3, wo: DVec3) -> (DVec3, DVec3) {
    let h = (wi + wo).normalize();
    // Unit vectors: no overflow to guard against, so a plain square root (hypot is slower).
    let sin_h = (h.x * h.x + h.y * h.y).sqrt();
    let (cos_ph, sin_ph) = if sin_h > 0.0 { (h.x / sin_h, h.y / sin_h) } else { (1.0, 0.0) };
    // Rotation about +z by −φh.
    let t = DVec3::new(wi.x * cos_ph + wi.y * sin_ph, wi.y * cos_ph - wi.x * sin_ph, wi.z);
    // Rotation about +y by −θh (cos θh = h.z, sin θh = |h_xy|).
    let d = DVec3::new(t.x * h.z - t.z * sin_h, t.y, t.z * h.z + t.x * sin_h);
    (h, d)
}

/// `(cos θh, cos θd, φd)` of `(wi, wo)` (φh is not needed by an isotropic table) with as
/// little arithmetic as possible — the same values as [`HalfDiff::from_directions`] to
/// rounding:
///
/// - with `H = wi + wo` unnormalized, `cos θh = H_z / |H|` and, since rotations preserve dot
///   products, `cos θd = d_z = wi · H / |H|`;
/// - `d_x`, `d_y` scaled by the positive factor `|H_xy| |H|`, which leaves `atan2` unchanged:
///   `d_y ∝ (wi_y H_x − wi_x H_y) |H|`, `d_x ∝ (wi_x H_x + wi_y H_y) H_z − wi_z |H_xy|²`.
#[inline]
pub fn isotropic_cosines(wi: DVec3, wo: DVec3) -> (f64, f64, f64) {
    let h = wi + wo;
    let len = h.length();
    let xy2 = h.x * h.x + h.y * h.y;
    let cos_h = (h.z / len).clamp(-1.0, 1.0);
    let cos_d = (wi.dot(h) / len).clamp(-1.0, 1.0);
    let phi_d = if xy2 > 0.0 {
        let dy = (wi.y * h.x - wi.x * h.y) * len;
        let dx = (wi.x * h.x + wi.y * h.y) * h.z - wi.z * xy2;
        dy.atan2(dx)
    } else {
        // h = +z: φh = 0 and d = wi.
        wi.y.atan2(wi.x)
    };
    (cos_h, cos_d, phi_d)
}

/// `(θh, θd, φd)` of `(wi, wo)` from [`isotropic_cosines`], the θ's by `acos` as in the MERL
/// reference reader.
#[inline]
pub fn isotropic_angles(wi: DVec3, wo: DVec3) -> (f64, f64, f64) {
    let (cos_h, cos_d, phi_d) = isotropic_cosines(wi, wo);
    (cos_h.acos(), cos_d.acos(), phi_d)
}

/// The pair `(wi, wo)` with the given half/difference angles: the inverse of
/// [`HalfDiff::from_directions`]. `wo` is `wi` reflected about `h`.
pub fn directions(hd: &HalfDiff) -> (DVec3, DVec3) {
    let (sin_td, cos_td) = hd.theta_d.sin_cos();
    let (sin_pd, cos_pd) = hd.phi_d.sin_cos();
    let d = DVec3::new(sin_td * cos_pd, sin_td * sin_pd, cos_td);
    let (sin_th, cos_th) = hd.theta_h.sin_cos();
    let (sin_ph, cos_ph) = hd.phi_h.sin_cos();
    // Rotation about +y by +θh, then about +z by +φh.
    let t = DVec3::new(d.x * cos_th + d.z * sin_th, d.y, d.z * cos_th - d.x * sin_th);
    let wi = DVec3::new(t.x * cos_ph - t.y * sin_ph, t.x * sin_ph + t.y * cos_ph, t.z);
    let h = DVec3::new(sin_th * cos_ph, sin_th * sin_ph, cos_th);
    let wo = 2.0 * wi.dot(h) * h - wi;
    (wi, wo)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;
    use crate::geometry::{radians, spherical_direction};

    #[test]
    fn hand_computed_configurations() {
        // Both directions on the normal: h = d = +z.
        let hd = HalfDiff::from_directions(DVec3::Z, DVec3::Z);
        assert_eq!((hd.theta_h, hd.theta_d), (0.0, 0.0));
        // wi = wo: h = wi, d = +z.
        let w = spherical_direction(radians(30.0), radians(40.0));
        let hd = HalfDiff::from_directions(w, w);
        assert!((hd.theta_h - radians(30.0)).abs() < 1e-15);
        assert!((hd.phi_h - radians(40.0)).abs() < 1e-15);
        assert!(hd.theta_d.abs() < 1e-15);
        // A mirror pair about the normal: h = +z, d = wi. (Built exactly: with a rounded
        // h ≠ +z, φh and hence φd would be those of the rounding errors.)
        let (s, c) = radians(50.0).sin_cos();
        let (wi, wo) = (DVec3::new(0.0, s, c), DVec3::new(0.0, -s, c));
        let hd = HalfDiff::from_directions(wi, wo);
        assert!(hd.theta_h.abs() < 1e-15);
        assert!((hd.theta_d - radians(50.0)).abs() < 1e-15);
        assert!((hd.phi_d - radians(90.0)).abs() < 1e-15);
        // wi = 60° in the x-z plane, wo = normal: h at 30°, d at 30° in the same plane.
        let hd = HalfDiff::from_directions(spherical_direction(radians(60.0), 0.0), DVec3::Z);
        assert!((hd.theta_h - radians(30.0)).abs() < 1e-15);
        assert!((hd.theta_d - radians(30.0)).abs() < 1e-15);
        assert!(hd.phi_d.abs() < 1e-15);
    }

    #[test]
    fn isotropic_angles_agree_with_the_rotations() {
        for i in 0..40 {
            for j in 0..40 {
                let wi = spherical_direction(FRAC_PI_2 * (i as f64 + 0.5) / 40.0, 0.37 * j as f64);
                let wo = spherical_direction(FRAC_PI_2 * (j as f64 + 0.1) / 40.0, 1.3 * i as f64);
                let hd = HalfDiff::from_directions(wi, wo);
                let (th, td, pd) = isotropic_angles(wi, wo);
                assert!((th - hd.theta_h).abs() < 1e-7, "{th} vs {hd:?}");
                assert!((td - hd.theta_d).abs() < 1e-7, "{td} vs {hd:?}");
                if hd.theta_d > 1e-6 && hd.theta_h > 1e-6 {
                    let diff = (pd - hd.phi_d + PI).rem_euclid(2.0 * PI) - PI;
                    assert!(diff.abs() < 1e-9, "{pd} vs {hd:?}");
                }
            }
        }
        // h = +z exactly: φd is the azimuth of wi.
        let (s, c) = 0.4f64.sin_cos();
        let (_, _, pd) = isotropic_angles(DVec3::new(0.0, s, c), DVec3::new(0.0, -s, c));
        assert!((pd - FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn round_trip_and_reciprocity() {
        for i in 0..20 {
            for j in 0..20 {
                let wi = spherical_direction(
                    FRAC_PI_2 * (i as f64 + 0.5) / 20.0,
                    2.0 * PI * j as f64 / 20.0,
                );
                let wo =
                    spherical_direction(FRAC_PI_2 * (j as f64 + 0.3) / 20.0, 0.7 * i as f64 + 0.1);
                let hd = HalfDiff::from_directions(wi, wo);
                let (a, b) = directions(&hd);
                assert!((a - wi).length() < 1e-13 && (b - wo).length() < 1e-13, "{hd:?}");
                // Swapping the directions: same h and θd, φd shifted by π.
                let sw = HalfDiff::from_directions(wo, wi);
                assert!((sw.theta_h - hd.theta_h).abs() < 1e-13);
                assert!((sw.theta_d - hd.theta_d).abs() < 1e-13);
                let dphi = (sw.phi_d - hd.phi_d).rem_euclid(2.0 * PI);
                assert!((dphi - PI).abs() < 1e-9, "{dphi}");
            }
        }
    }
}
