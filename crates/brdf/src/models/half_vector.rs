//! What the half-vector models share (Blinn–Phong, Ward, Ashikhmin–Shirley): the half vector,
//! the reflection of `wo` through a drawn half vector, the Jacobian of that change of variables,
//! and the mixture of a half-vector lobe with cosine-weighted sampling for a diffuse part.
//!
//! A model that draws the half vector h with solid-angle density p_h(h) and sets
//! wi = 2 (wo·h) h − wo draws wi with density p_h(h) / (4 wo·h), h = (wi + wo)/‖wi + wo‖
//! (the Jacobian ‖dωh/dωi‖ = 1/(4 wi·h) of Torrance & Sparrow 1967, as in Walter et al. 2007,
//! eq. 14). The map wi ↔ h is one to one on the half vectors with wo·h > 0, so the density is
//! exact; draws whose wi falls below the horizon fail, and the pdf is 0 there.

use glam::DVec3;

use crate::simd::{Real, V3};
use crate::warp::{ONE_MINUS_EPSILON, cosine_hemisphere};

/// The unit half vector h = (wi + wo)/‖wi + wo‖ and cos θd = wi·h = wo·h = ‖wi + wo‖/2, or
/// `None` when wi = −wo. Computing cos θd from the length keeps it positive and symmetric in
/// wi and wo to the last bit, even where wi + wo nearly cancels (both directions at the horizon,
/// opposite azimuths), where the dot product wi·h would not.
#[inline]
pub(crate) fn half_vector(wi: DVec3, wo: DVec3) -> Option<(DVec3, f64)> {
    let h = wi + wo;
    let len = h.length();
    (len > 0.0).then(|| (h / len, 0.5 * len))
}

/// wi = 2 (wo·h) h − wo for a drawn unit half vector h, when it lies above the horizon
/// (`None` otherwise, which includes every h with wo·h ≤ 0).
#[inline]
pub(crate) fn reflect_through(wo: DVec3, h: DVec3) -> Option<DVec3> {
    let d = wo.dot(h);
    if d <= 0.0 {
        return None;
    }
    let wi = 2.0 * d * h - wo;
    (wi.z > 0.0).then_some(wi)
}

/// The density of wi from the density `h_pdf` of its half vector: p_h / (4 wo·h).
#[inline]
pub(crate) fn incident_pdf(h_pdf: f64, wo_dot_h: f64) -> f64 {
    if wo_dot_h > 0.0 { h_pdf / (4.0 * wo_dot_h) } else { 0.0 }
}

/// Where wi or wo is at or below the horizon, every lane (not where a coordinate is NaN, so
/// that a NaN direction gives a NaN value, as a scalar `if wi.z <= 0.0` test lets it).
#[inline(always)]
pub(crate) fn below_horizon<R: Real>(wi: V3<R>, wo: V3<R>) -> R::Mask {
    let zero = R::splat(0.0);
    R::or(wi.z.le(zero), wo.z.le(zero))
}

/// A diffuse part sampled with density cos θi/π, mixed with a lobe: the diffuse part is chosen
/// with probability `p_diffuse`, fixed by the model's parameters (so that the density of the
/// mixture, `p_diffuse cos θi/π + (1 − p_diffuse) pdf_lobe`, is known exactly). The choice only
/// affects the variance of estimates, never their expectation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DiffuseMixture {
    p_diffuse: f64,
}

impl DiffuseMixture {
    /// Chooses the diffuse part in proportion to `diffuse` against `lobe` (both ≥ 0, the
    /// parts' estimated albedos); a lobe-only model when both are 0.
    pub(crate) fn new(diffuse: f64, lobe: f64) -> Self {
        let total = diffuse + lobe;
        let p_diffuse = if total > 0.0 && total.is_finite() { diffuse / total } else { 0.0 };
        DiffuseMixture { p_diffuse }
    }

    /// The probability of choosing the diffuse part.
    #[cfg(test)]
    pub(crate) fn p_diffuse(&self) -> f64 {
        self.p_diffuse
    }

    /// Whether `u0` chooses the diffuse part, and what is left of it, every lane: pbrt-v4's
    /// `SampleDiscrete` over the weights (p, 1 − p) ([`crate::warp::sample_discrete`], whose
    /// arithmetic this is, written out for two weights: the diffuse part when p > 0 and
    /// u·W < p, or the lobe's weight is 0; remapped (u·W)/p or (u·W − p)/(1 − p), clamped
    /// to [0, 1)). W = p + (1 − p) is positive for every p ∈ [0, 1] that [`DiffuseMixture::new`]
    /// makes, so the choice never fails.
    #[inline(always)]
    pub(crate) fn choose<R: Real>(&self, u0: R) -> (R::Mask, R) {
        let (zero, top) = (R::splat(0.0), R::splat(ONE_MINUS_EPSILON));
        let (p, q) = (self.p_diffuse, 1.0 - self.p_diffuse);
        let clamp = |x: R| R::select(x.lt(zero), zero, R::select(x.gt(top), top, x));
        let target = clamp(u0) * R::splat(p + q);
        let (p4, q4) = (R::splat(p), R::splat(q));
        let diffuse = match (p > 0.0, q > 0.0) {
            (true, true) => target.lt(p4),
            (diffuse, _) => R::mask(diffuse),
        };
        let remapped = R::select(diffuse, target / p4, (target - p4) / q4);
        (diffuse, clamp(remapped))
    }

    /// An incident direction for `wo` (`wo_z > 0`) from the mixture, every lane: the diffuse
    /// part's, or the reflection of `wo` through the half vector `half_vector` draws from the
    /// numbers left, and whether the draw holds (the half vector faces `wo`, and wi is above
    /// the horizon: a draw below it fails, as the pdf, which counts only wi above it, says).
    #[inline(always)]
    pub(crate) fn draw_incident_lanes<R: Real>(
        &self,
        wo: V3<R>,
        u0: R,
        u1: R,
        half_vector: impl FnOnce(R, R) -> V3<R>,
    ) -> (V3<R>, R::Mask) {
        let zero = R::splat(0.0);
        let (diffuse, remapped) = self.choose(u0);
        // Each part only where some lane chose it (a scalar call draws one); the lanes that
        // did not choose a part never see its values.
        let (x, y, z) =
            if R::any(diffuse) { cosine_hemisphere(remapped, u1) } else { (zero, zero, zero) };
        let (wl, d) = if R::all(diffuse) {
            (V3::new(zero, zero, zero), zero)
        } else {
            let h = half_vector(remapped, u1);
            let d = wo.dot(h);
            (h.scale_sub(R::splat(2.0) * d, wo), d)
        };
        let wi = V3::new(
            R::select(diffuse, x, wl.x),
            R::select(diffuse, y, wl.y),
            R::select(diffuse, z, wl.z),
        );
        (wi, R::and(R::or(diffuse, d.gt(zero)), wi.z.gt(zero)))
    }

    /// The density of the mixture at `wi`, given the lobe's density there, every lane (of
    /// `wi_z`, the cosine that the diffuse part's density cos θi/π takes).
    #[inline(always)]
    pub(crate) fn pdf_lanes<R: Real>(&self, wi_z: R, lobe_pdf: R) -> R {
        let cosine = wi_z.max0() * R::splat(std::f64::consts::FRAC_1_PI);
        R::splat(self.p_diffuse) * cosine + R::splat(1.0 - self.p_diffuse) * lobe_pdf
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spherical_direction;

    #[test]
    fn reflection_through_the_half_vector_gives_back_wi() {
        let wo = spherical_direction(0.7, 0.3);
        let wi = spherical_direction(0.4, 2.5);
        let (h, cos_d) = half_vector(wi, wo).unwrap();
        assert!((cos_d - wi.dot(h)).abs() < 1e-15 && (cos_d - wo.dot(h)).abs() < 1e-15);
        let back = reflect_through(wo, h).unwrap();
        assert!((back - wi).length() < 1e-15, "{back:?} {wi:?}");
        assert!(half_vector(wi, -wi).is_none());
        // A half vector facing away from wo reflects below the horizon.
        assert!(
            reflect_through(wo, spherical_direction(1.5, 0.3 + std::f64::consts::PI)).is_none()
        );
    }

    /// The Jacobian 1/(4 wo·h), by finite differences of the map h → wi on the sphere.
    #[test]
    fn jacobian_of_the_reflection_is_one_over_four_wo_dot_h() {
        let wo = spherical_direction(0.5, 0.0);
        let (t, p, d) = (0.3, 1.0, 1e-6);
        let wi = |t: f64, p: f64| reflect_through(wo, spherical_direction(t, p)).unwrap();
        let a = wi(t, p);
        let dt = wi(t + d, p) - a;
        let dp = wi(t, p + d) - a;
        // Solid angle of the image over the solid angle sin θ dθ dφ of the h patch.
        let ratio = dt.cross(dp).length() / (t.sin() * d * d);
        let h = spherical_direction(t, p);
        assert!((ratio - 4.0 * wo.dot(h)).abs() < 1e-4, "{ratio} vs {}", 4.0 * wo.dot(h));
    }

    #[test]
    fn mixture_probabilities() {
        assert_eq!(DiffuseMixture::new(1.0, 3.0).p_diffuse(), 0.25);
        assert_eq!(DiffuseMixture::new(0.0, 0.0).p_diffuse(), 0.0);
        // A lobe-only mixture never chooses the diffuse part, a diffuse-only one always.
        assert!(!DiffuseMixture::new(0.0, 1.0).choose(0.0_f64).0);
        assert!(DiffuseMixture::new(1.0, 0.0).choose(0.99_f64).0);
        // The choice and the number left are sample_discrete's over (p, 1 − p).
        let m = DiffuseMixture::new(1.0, 3.0);
        for i in 0..1000 {
            let u = (i as f64 + 0.5) / 1000.0;
            let d = crate::warp::sample_discrete(&[0.25, 0.75], u).unwrap();
            assert_eq!(m.choose(u), (d.index == 0, d.remapped), "{u}");
        }
    }
}
