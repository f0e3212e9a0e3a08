//! [`Ndf`]: GGX or Beckmann with their widths, the one type the models dispatch on (a `match`,
//! no virtual call), and the choices that go with it: [`Distribution`], [`Alpha`],
//! [`Masking`], [`VisibleNormalSampler`].

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use super::ggx_kernel::GgxDraw;
use super::{Beckmann, Ggx};
use crate::BrdfError;
use crate::batch::{Directions, Uniforms};
use crate::simd::{LANES, Real, V3, f64x4, load, store};

/// The family of the distribution of normals, as written in a spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Distribution {
    /// GGX / Trowbridge–Reitz ([`Ggx`]).
    #[serde(rename = "GGX")]
    Ggx,
    /// Beckmann ([`Beckmann`]).
    Beckmann,
}

impl Distribution {
    /// `GGX` or `Beckmann`.
    pub fn as_str(self) -> &'static str {
        match self {
            Distribution::Ggx => "GGX",
            Distribution::Beckmann => "Beckmann",
        }
    }
}

/// The width α of a distribution: one number (isotropic) or `(αx, αy)` along the frame's x
/// and y axes. α is the NDF's own parameter (Walter et al. 2007; pbrt-v4), not the
/// "perceptual roughness" r of game engines: α = r².
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Alpha {
    /// αx = αy = α.
    Isotropic(f64),
    /// (αx, αy).
    Anisotropic(f64, f64),
}

impl Alpha {
    /// (αx, αy).
    pub fn xy(self) -> (f64, f64) {
        match self {
            Alpha::Isotropic(a) => (a, a),
            Alpha::Anisotropic(x, y) => (x, y),
        }
    }
}

/// Which Smith masking-shadowing function G2 combines the two G1 = 1/(1 + Λ) (Heitz 2014).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Masking {
    /// G2 = 1 / (1 + Λ(wi) + Λ(wo)) (Heitz 2014, eq. 99): the heights of the microsurface
    /// mask and shadow together.
    #[default]
    HeightCorrelated,
    /// G2 = G1(wi) G1(wo) (Heitz 2014, eq. 98): masking and shadowing independent.
    Separable,
}

impl Masking {
    /// G2 from Λ(wi) and Λ(wo) (both directions on the front side of the microfacet).
    #[inline]
    pub fn g2(self, lambda_i: f64, lambda_o: f64) -> f64 {
        self.g2_lanes(lambda_i, lambda_o)
    }

    /// [`Masking::g2`] as a [`Real`] kernel (a lane is bit for bit the scalar value).
    #[inline(always)]
    pub(crate) fn g2_lanes<R: Real>(self, lambda_i: R, lambda_o: R) -> R {
        let one = R::splat(1.0);
        match self {
            Masking::HeightCorrelated => one / (one + lambda_i + lambda_o),
            Masking::Separable => one / ((one + lambda_i) * (one + lambda_o)),
        }
    }

    /// G2 / G1(wo): the weight of a wi sampled through the visible normals of wo (F = 1).
    #[inline]
    pub fn g2_over_g1o(self, lambda_i: f64, lambda_o: f64) -> f64 {
        match self {
            Masking::HeightCorrelated => (1.0 + lambda_o) / (1.0 + lambda_i + lambda_o),
            Masking::Separable => 1.0 / (1.0 + lambda_i),
        }
    }

    /// `height-correlated` or `separable`.
    pub fn as_str(self) -> &'static str {
        match self {
            Masking::HeightCorrelated => "height-correlated",
            Masking::Separable => "separable",
        }
    }
}

/// How visible normals are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VisibleNormalSampler {
    /// GGX: Heitz 2018.
    Heitz2018,
    /// GGX: Dupuy & Benyoub 2023, spherical caps.
    SphericalCap,
    /// Beckmann: Heitz & d'Eon 2014.
    HeitzDeon2014,
}

impl VisibleNormalSampler {
    /// The sampler's source, for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            VisibleNormalSampler::Heitz2018 => "VNDF (Heitz 2018)",
            VisibleNormalSampler::SphericalCap => "VNDF (Dupuy & Benyoub 2023 spherical caps)",
            VisibleNormalSampler::HeitzDeon2014 => "VNDF (Heitz & d'Eon 2014)",
        }
    }
}

/// A distribution of normals: GGX or Beckmann with its widths.
///
/// ```
/// use brdf::microfacet::{Distribution, Ndf};
/// use glam::DVec3;
/// let n = Ndf::new("Microfacet", Distribution::Ggx, 0.3, 0.6).unwrap();
/// assert!(n.d(DVec3::Z) > 0.0);
/// assert!(Ndf::new("Microfacet", Distribution::Beckmann, 0.0, 0.5).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ndf {
    /// GGX.
    Ggx(Ggx),
    /// Beckmann.
    Beckmann(Beckmann),
}

impl Ndf {
    /// The distribution `family` with widths αx, αy, each finite and > 0; `model` names the
    /// model in the error (the field is `alpha`, or `alpha.0` / `alpha.1` when they differ).
    pub fn new(
        model: &'static str,
        family: Distribution,
        alpha_x: f64,
        alpha_y: f64,
    ) -> Result<Ndf, BrdfError> {
        let iso = alpha_x.to_bits() == alpha_y.to_bits();
        for (i, a) in [alpha_x, alpha_y].into_iter().enumerate() {
            if !(a.is_finite() && a > 0.0) {
                return Err(BrdfError::InvalidParameter {
                    model,
                    field: if iso { "alpha".into() } else { format!("alpha.{i}") },
                    value: a.to_string(),
                    requirement: "must be finite and > 0",
                });
            }
        }
        Ok(match family {
            Distribution::Ggx => Ndf::Ggx(Ggx::new(alpha_x, alpha_y)),
            Distribution::Beckmann => Ndf::Beckmann(Beckmann::new(alpha_x, alpha_y)),
        })
    }

    /// The family.
    pub fn family(&self) -> Distribution {
        match self {
            Ndf::Ggx(_) => Distribution::Ggx,
            Ndf::Beckmann(_) => Distribution::Beckmann,
        }
    }

    /// (αx, αy).
    pub fn alpha(&self) -> (f64, f64) {
        match self {
            Ndf::Ggx(g) => g.alpha(),
            Ndf::Beckmann(b) => b.alpha(),
        }
    }

    /// True when αx = αy.
    pub fn is_isotropic(&self) -> bool {
        let (x, y) = self.alpha();
        x == y
    }

    /// `GGX(α = 0.5)` or `GGX(αx = 0.3, αy = 0.6)`.
    pub fn describe(&self) -> String {
        let (x, y) = self.alpha();
        let name = self.family().as_str();
        if x == y { format!("{name}(α = {x})") } else { format!("{name}(αx = {x}, αy = {y})") }
    }

    /// D(h).
    #[inline]
    pub fn d(&self, h: DVec3) -> f64 {
        match self {
            Ndf::Ggx(g) => g.d(h),
            Ndf::Beckmann(b) => b.d(h),
        }
    }

    /// Λ(w).
    #[inline]
    pub fn lambda(&self, w: DVec3) -> f64 {
        match self {
            Ndf::Ggx(g) => g.lambda(w),
            Ndf::Beckmann(b) => b.lambda(w),
        }
    }

    /// A normal with density D(h) cos θh.
    #[inline]
    pub fn sample_normal(&self, u: DVec2) -> DVec3 {
        match self {
            Ndf::Ggx(g) => g.sample_normal(u),
            Ndf::Beckmann(b) => b.sample_normal(u),
        }
    }

    /// The density D(h) cos θh of [`Ndf::sample_normal`] (solid angle).
    #[inline]
    pub fn normal_pdf(&self, h: DVec3) -> f64 {
        self.d(h) * h.z.max(0.0)
    }

    /// The `u` that [`Ndf::sample_normal`] maps to `h`.
    pub fn invert_normal(&self, h: DVec3) -> DVec2 {
        match self {
            Ndf::Ggx(g) => g.invert_normal(h),
            Ndf::Beckmann(b) => b.invert_normal(h),
        }
    }

    /// The visible-normal sampler of this family: Heitz 2018 for GGX, Heitz & d'Eon 2014 for
    /// Beckmann.
    pub fn default_visible_sampler(&self) -> VisibleNormalSampler {
        match self {
            Ndf::Ggx(_) => VisibleNormalSampler::Heitz2018,
            Ndf::Beckmann(_) => VisibleNormalSampler::HeitzDeon2014,
        }
    }

    /// True when `sampler` can draw this family's visible normals (spherical caps and Heitz
    /// 2018 rest on GGX's stretch to a hemisphere; Heitz & d'Eon's slopes are Beckmann's).
    pub fn supports(&self, sampler: VisibleNormalSampler) -> bool {
        matches!(
            (self, sampler),
            (Ndf::Ggx(_), VisibleNormalSampler::Heitz2018 | VisibleNormalSampler::SphericalCap)
                | (Ndf::Beckmann(_), VisibleNormalSampler::HeitzDeon2014)
        )
    }

    /// A visible normal for `wo` (`wo_z > 0`), density D_wo(h), by `sampler` (which must be
    /// [supported](Ndf::supports); an unsupported one falls back to the family's default).
    #[inline]
    pub fn sample_visible_normal(
        &self,
        sampler: VisibleNormalSampler,
        wo: DVec3,
        u: DVec2,
    ) -> DVec3 {
        match (self, sampler) {
            (Ndf::Ggx(g), VisibleNormalSampler::SphericalCap) => g.sample_visible_normal_cap(wo, u),
            (Ndf::Ggx(g), _) => g.sample_visible_normal(wo, u),
            (Ndf::Beckmann(b), _) => b.sample_visible_normal(wo, u),
        }
    }

    /// [`Ndf::sample_visible_normal`] for each pair of `u` at one `wo` (`wo_z > 0`), four
    /// lanes at a time, what depends on `wo` alone computed once: element `i` is bit for bit
    /// `sample_visible_normal(sampler, wo, u[i])`.
    pub fn sample_visible_normals_many(
        &self,
        sampler: VisibleNormalSampler,
        wo: DVec3,
        u: &Uniforms,
        out: &mut Directions,
    ) {
        match self {
            Ndf::Beckmann(b) => {
                let slopes = b.visible_slopes(wo);
                draw_quads(u, out, |u0, u1| b.visible_normal_lanes(&slopes, u0, u1));
            }
            Ndf::Ggx(g) => {
                let draw = match sampler {
                    VisibleNormalSampler::SphericalCap => GgxDraw::Cap,
                    _ => GgxDraw::Heitz,
                };
                let wo = V3::splat(wo);
                draw_quads(u, out, |u0, u1| g.draw_lanes(draw, wo, u0, u1));
            }
        }
    }

    /// The `u` that [`Ndf::sample_visible_normal`] maps to `h`.
    pub fn invert_visible_normal(
        &self,
        sampler: VisibleNormalSampler,
        wo: DVec3,
        h: DVec3,
    ) -> DVec2 {
        match (self, sampler) {
            (Ndf::Ggx(g), VisibleNormalSampler::SphericalCap) => g.invert_visible_normal_cap(wo, h),
            (Ndf::Ggx(g), _) => g.invert_visible_normal(wo, h),
            (Ndf::Beckmann(b), _) => b.invert_visible_normal(wo, h),
        }
    }

    /// The visible-normal density D_wo(h) = G1(wo) max(0, wo·h) D(h) / cos θo (Heitz 2014,
    /// eq. 38 with Smith's G1 = 1/(1 + Λ), eq. 43).
    #[inline]
    pub fn visible_normal_pdf(&self, wo: DVec3, h: DVec3) -> f64 {
        let c = wo.dot(h);
        if wo.z <= 0.0 || c <= 0.0 {
            return 0.0;
        }
        c * self.d(h) / ((1.0 + self.lambda(wo)) * wo.z)
    }

    /// The angular width of the BRDF lobe around the mirror direction, for integrators: about
    /// twice the angle at which D falls to e^{−1/2} of its peak (GGX: tan θh ≈ 0.53 α;
    /// Beckmann: tan θh = α/√2), with the smaller α.
    pub fn lobe_width(&self) -> f64 {
        let (x, y) = self.alpha();
        let a = x.min(y);
        let half = match self {
            Ndf::Ggx(_) => (0.533 * a).atan(),
            Ndf::Beckmann(_) => (std::f64::consts::FRAC_1_SQRT_2 * a).atan(),
        };
        (2.0 * half).min(std::f64::consts::FRAC_PI_2)
    }

    /// The elliptical cross-section of the BRDF lobe around the mirror direction of `wo`
    /// ([`crate::Elongation::of_slopes`], with Beckmann's slope widths α/√2 per axis); `None`
    /// for an isotropic distribution, and for GGX: its heavy-tailed lobe is not peaked in the
    /// azimuth far from its axis as a Gaussian one is, and the warped cells of the max-albedo
    /// search saved 17 % of GGX (0.1, 0.4)'s evaluations but cost 13–15 % more CPU time
    /// (measured against main, `brdfkit verify`, the scan's check rule then at 5 points; again
    /// with the 4-point check rule and the warp in lanes: 2 % fewer albedos computed, 0.71–0.87
    /// → 0.86–0.94 CPU s for the energy check), while Beckmann (0.05, 0.2)'s scan and settling
    /// spent 28 % fewer evaluations.
    pub fn elongation(&self, wo: DVec3) -> Option<crate::Elongation> {
        let (x, y) = self.alpha();
        match self {
            Ndf::Ggx(_) => None,
            Ndf::Beckmann(_) => {
                let k = std::f64::consts::FRAC_1_SQRT_2;
                crate::Elongation::of_slopes(wo, k * x, k * y)
            }
        }
    }
}

/// `out[i] = draw(u[i])`, four pairs of uniforms at a time (a short tail padded with ½).
#[inline(always)]
fn draw_quads(u: &Uniforms, out: &mut Directions, draw: impl Fn(f64x4, f64x4) -> V3<f64x4>) {
    out.resize(u.len());
    for i in (0..u.len()).step_by(LANES) {
        let h = draw(load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
        store(&mut out.x, i, h.x);
        store(&mut out.y, i, h.y);
        store(&mut out.z, i, h.z);
    }
}
