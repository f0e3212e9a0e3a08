//! Microfacet theory: distributions of normals (GGX, Beckmann; isotropic and anisotropic),
//! Smith masking, visible-normal and NDF sampling, and [`MicrofacetDistribution`], the trait
//! through which a model shows its microfacets to the verifier.
//!
//! # Conventions
//!
//! - The microsurface's mean normal is +z; `h` is a microfacet normal (for reflection the half
//!   vector `(wi + wo)/‖wi + wo‖`), unit, with `h_z > 0`.
//! - `D(h)` is the distribution of normals per unit solid angle, normalized so that the
//!   projected microfacet area is the macro-surface's: `∫ D(h) cos θh dωh = 1` (Walter et al.
//!   2007, eq. 4).
//! - Smith's masking `G1(w, h) = χ⁺(w·h) / (1 + Λ(w))` (Heitz 2014, eq. 43), Λ in closed form
//!   per distribution; it satisfies the projected-area identity (the "weak white furnace")
//!   `∫ G1(wo, h) max(0, wo·h) D(h) dωh = cos θo` (Heitz 2014, eq. 22).
//! - The visible normals of `wo` have density `D_wo(h) = G1(wo, h) max(0, wo·h) D(h) / cos θo`
//!   (Heitz 2014, eq. 38; Heitz & d'Eon 2014, eq. 2); a `wi` reflected about such an `h` has
//!   the solid-angle density `D_wo(h) / (4 wo·h)`.
//! - α is the distribution's own width (Walter et al. 2007, pbrt-v4): GGX's α, Beckmann's α =
//!   √2 × rms slope. Engines that expose a "perceptual roughness" r in [0, 1] use α = r²;
//!   anisotropic (αx, αy) act along the frame's x and y axes.
//!
//! ```
//! use brdf::microfacet::{Distribution, Ndf};
//! use glam::{DVec2, DVec3};
//! let ggx = Ndf::new("example", Distribution::Ggx, 0.3, 0.3)?;
//! let wo = DVec3::new(0.6, 0.0, 0.8);
//! let h = ggx.sample_visible_normal(ggx.default_visible_sampler(), wo, DVec2::new(0.2, 0.7));
//! assert!(h.z > 0.0 && wo.dot(h) > 0.0 && ggx.visible_normal_pdf(wo, h) > 0.0);
//! # Ok::<(), brdf::BrdfError>(())
//! ```

mod beckmann;
mod ggx;
pub(crate) mod ggx_kernel;
mod ndf;

pub use beckmann::{Beckmann, VisibleSlopes};
pub use ggx::Ggx;
pub use ndf::{Alpha, Distribution, Masking, Ndf, VisibleNormalSampler};

use glam::{DVec2, DVec3};

use crate::batch::{DirectionDraws, Uniforms};
use crate::sampler::DirectionSampler;
use crate::{BrdfError, LobeHint};

/// What a microfacet model shows the verifier: its distribution D, Smith's Λ and G1, its G2,
/// its visible-normal density and sampler, and the distribution's name and widths.
///
/// `verify` integrates D and G1 to check their normalization and the projected-area identity,
/// tests the visible-normal sampler by chi-square against [`visible_normal_pdf`], and
/// integrates `D G2 / (4 cos θo)` (F = 1) for the white-furnace curve. A model exposes it
/// through [`crate::Brdf::microfacet`].
///
/// [`visible_normal_pdf`]: MicrofacetDistribution::visible_normal_pdf
pub trait MicrofacetDistribution: Send + Sync {
    /// The distribution, its widths, masking and visible-normal sampler, e.g.
    /// `GGX(α = 0.5), height-correlated, VNDF (Heitz 2018)`.
    fn describe(&self) -> String;

    /// (αx, αy).
    fn alpha(&self) -> (f64, f64);

    /// The distribution of normals D(h) (sr⁻¹) at a unit `h`; 0 for `h_z ≤ 0`.
    fn d(&self, h: DVec3) -> f64;

    /// Smith's Λ(w) at a unit `w` with `w_z > 0`.
    fn lambda(&self, w: DVec3) -> f64;

    /// Smith's masking G1(w, h) = χ⁺(w·h) / (1 + Λ(w)).
    fn g1(&self, w: DVec3, h: DVec3) -> f64 {
        if w.dot(h) <= 0.0 || w.z <= 0.0 { 0.0 } else { 1.0 / (1.0 + self.lambda(w)) }
    }

    /// The model's masking-shadowing G2(wi, wo, h) (0 unless both directions are on the front
    /// side of `h`).
    fn g2(&self, wi: DVec3, wo: DVec3, h: DVec3) -> f64;

    /// G2 at a fixed `wo`, what depends on `wo` alone (its Λ) computed once, for integrals
    /// over wi at one wo (the white furnace): `g2_at(wo)(wi, h)` is `g2(wi, wo, h)` bit for
    /// bit. The default calls [`MicrofacetDistribution::g2`].
    fn g2_at<'a>(&'a self, wo: DVec3) -> Box<dyn Fn(DVec3, DVec3) -> f64 + Sync + 'a> {
        Box::new(move |wi, h| self.g2(wi, wo, h))
    }

    /// The visible-normal density D_wo(h) = G1(wo, h) max(0, wo·h) D(h) / cos θo.
    fn visible_normal_pdf(&self, wo: DVec3, h: DVec3) -> f64 {
        if wo.z <= 0.0 {
            return 0.0;
        }
        self.g1(wo, h) * wo.dot(h).max(0.0) * self.d(h) / wo.z
    }

    /// A visible normal of `wo` drawn from `u ∈ [0,1)²` with density
    /// [`MicrofacetDistribution::visible_normal_pdf`]; `None` when `wo_z ≤ 0`.
    fn sample_visible_normal(&self, wo: DVec3, u: DVec2) -> Option<DVec3>;

    /// [`MicrofacetDistribution::sample_visible_normal`] for each pair of `u` at one `wo`:
    /// element `i` is bit for bit the scalar draw (the default loops over it; the built-in
    /// models draw four lanes at a time).
    fn sample_visible_normals_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        out.resize(u.len());
        for i in 0..u.len() {
            out.set(i, self.sample_visible_normal(wo, u.get(i)));
        }
    }

    /// The elliptical cross-section of the BRDF lobe about the mirror direction of `wo`, when
    /// the distribution knows one (integrators align their panels with it); `None`, the
    /// default, for none.
    fn lobe_elongation(&self, wo: DVec3) -> Option<crate::Elongation> {
        let _ = wo;
        None
    }

    /// The same distribution family with other widths (the verifier checks D's normalization
    /// over a grid of α), with this one's masking and sampler.
    fn with_alpha(
        &self,
        alpha_x: f64,
        alpha_y: f64,
    ) -> Result<Box<dyn MicrofacetDistribution>, BrdfError>;
}

/// The visible normals of one outgoing direction as a [`DirectionSampler`]: `sample` is the
/// model's visible-normal sampler at `wo`, `pdf` its claimed density D_wo(h) (0 below the
/// horizon), the hint a lobe around the normal of the distribution's width — for chi-square
/// tests of the sampler alone.
///
/// ```
/// use brdf::microfacet::VisibleNormals;
/// use brdf::sampler::DirectionSampler;
/// use brdf::models::{Microfacet, MicrofacetSampling, Fresnel};
/// use brdf::microfacet::{Alpha, Distribution, Masking};
/// let m = Microfacet::new(Distribution::Ggx, Alpha::Isotropic(0.3), Masking::HeightCorrelated,
///     Fresnel::One, MicrofacetSampling::Vndf)?;
/// let wo = glam::DVec3::new(0.6, 0.0, 0.8);
/// let s = VisibleNormals { microfacets: &m, wo };
/// let h = s.sample(glam::DVec2::new(0.4, 0.2)).unwrap();
/// assert!(s.pdf(h) > 0.0 && h.dot(wo) > 0.0);
/// # Ok::<(), brdf::BrdfError>(())
/// ```
pub struct VisibleNormals<'a> {
    /// The model's microfacets.
    pub microfacets: &'a dyn MicrofacetDistribution,
    /// The outgoing direction (unit, `z > 0`).
    pub wo: DVec3,
}

impl DirectionSampler for VisibleNormals<'_> {
    fn name(&self) -> String {
        format!("visible normals of {} at wo = {}", self.microfacets.describe(), self.wo)
    }

    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.microfacets.sample_visible_normal(self.wo, u)
    }

    fn pdf(&self, h: DVec3) -> f64 {
        self.microfacets.visible_normal_pdf(self.wo, h)
    }

    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        self.microfacets.sample_visible_normals_many(self.wo, u, out)
    }

    fn lobe(&self) -> Option<LobeHint> {
        let (x, y) = self.microfacets.alpha();
        let width = (0.6 * x.min(y)).atan().min(std::f64::consts::FRAC_PI_2);
        Some(LobeHint::round(DVec3::Z, width))
    }
}

#[cfg(test)]
mod tests;
