//! What the half-vector models share (Blinn–Phong, Ward, Ashikhmin–Shirley): the half vector,
//! the reflection of `wo` through a drawn half vector, the Jacobian of that change of variables,
//! and the mixture of a half-vector lobe with cosine-weighted sampling for a diffuse part.
//!
//! A model that draws the half vector h with solid-angle density p_h(h) and sets
//! wi = 2 (wo·h) h − wo draws wi with density p_h(h) / (4 wo·h), h = (wi + wo)/‖wi + wo‖
//! (the Jacobian ‖dωh/dωi‖ = 1/(4 wi·h) of Torrance & Sparrow 1967, as in Walter et al. 2007,
//! eq. 14). The map wi ↔ h is one to one on the half vectors with wo·h > 0, so the density is
//! exact; draws whose wi falls below the horizon fail, and the pdf is 0 there.

use glam::{DVec2, DVec3};

use crate::warp::{cosine_hemisphere_pdf, sample_cosine_hemisphere, sample_discrete};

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

/// A diffuse part sampled with density cos θi/π, mixed with a lobe: the diffuse part is chosen
/// with probability `p_diffuse`, fixed by the model's parameters (so that the density of the
/// mixture, `p_diffuse cos θi/π + (1 − p_diffuse) pdf_lobe`, is known exactly). The choice only
/// affects the variance of estimates, never their expectation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DiffuseMixture {
    p_diffuse: f64,
}

/// What [`DiffuseMixture::draw`] chose, with the uniform numbers left for the chosen part.
enum Part {
    /// The cosine-weighted diffuse part, already drawn.
    Diffuse(DVec3),
    /// The lobe, to be drawn from these numbers.
    Lobe(DVec2),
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

    /// Chooses a part from `u.x` and reuses what is left of it ([`sample_discrete`]).
    fn draw(&self, u: DVec2) -> Part {
        let weights = [self.p_diffuse, 1.0 - self.p_diffuse];
        match sample_discrete(&weights, u.x) {
            Some(d) if d.index == 0 => {
                Part::Diffuse(sample_cosine_hemisphere(DVec2::new(d.remapped, u.y)))
            }
            Some(d) => Part::Lobe(DVec2::new(d.remapped, u.y)),
            None => Part::Lobe(u),
        }
    }

    /// An incident direction for `wo` (`wo_z > 0`) from the mixture: the diffuse part's, or
    /// the reflection of `wo` through the half vector `half_vector` draws from the numbers
    /// left; `None` when it falls below the horizon (the draw fails, as the pdf, which counts
    /// only wi above it, says).
    pub(crate) fn draw_incident(
        &self,
        wo: DVec3,
        u: DVec2,
        half_vector: impl FnOnce(DVec2) -> DVec3,
    ) -> Option<DVec3> {
        let wi = match self.draw(u) {
            Part::Diffuse(wi) => wi,
            Part::Lobe(u) => reflect_through(wo, half_vector(u))?,
        };
        (wi.z > 0.0).then_some(wi)
    }

    /// The density of the mixture at `wi`, given the lobe's density there.
    pub(crate) fn pdf(&self, wi: DVec3, lobe_pdf: f64) -> f64 {
        self.p_diffuse * cosine_hemisphere_pdf(wi) + (1.0 - self.p_diffuse) * lobe_pdf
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
        let m = DiffuseMixture::new(0.0, 1.0);
        assert!(matches!(m.draw(DVec2::new(0.0, 0.5)), Part::Lobe(_)));
        let m = DiffuseMixture::new(1.0, 0.0);
        assert!(matches!(m.draw(DVec2::new(0.99, 0.5)), Part::Diffuse(_)));
    }
}
