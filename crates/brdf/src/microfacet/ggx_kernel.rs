//! GGX's microfacet BRDF as [`Real`] kernels: the value, the densities and the draws of
//! [`crate::models::Microfacet`] with a GGX distribution, written once for one direction
//! (`f64`) and four (`f64x4`), so that the scalar calls and the batches give the same bits.
//!
//! The formulas are those of [`super::Ggx`] rearranged so that a call needs few divisions and
//! square roots (the conventions of [`crate::microfacet`]: unit directions, `+z` the normal):
//!
//! - With `m = wi + wo` (not normalized) and `h = m/‖m‖`, D(h) = `(m·m)² / (π αx αy t²)`,
//!   `t = m_x²/αx² + m_y²/αy² + m_z²` (Walter et al. 2007, eq. 33, in the form of [`super::Ggx::d`]
//!   multiplied through by ‖m‖⁴): no normalization of `m`.
//! - With B(w) = ‖(αx w_x, αy w_y, w_z)‖ (the length of the stretched `w`), GGX's
//!   Λ(w) = (B(w) − w_z)/(2 w_z) (Heitz 2014, eq. 86), so 1 + Λ(w) = (w_z + B(w))/(2 w_z) and
//!   1 + Λ(wi) + Λ(wo) = (wo_z B(wi) + wi_z B(wo))/(2 wi_z wo_z), a sum of positive terms
//!   (no cancellation). Hence, per Walter 2007 eq. 20 and Heitz 2014 eqs. 98–99:
//!   - height-correlated f = F D / (2 (wo_z B(wi) + wi_z B(wo))), separable
//!     f = F D / ((wi_z + B(wi)) (wo_z + B(wo)));
//!   - the visible-normal density of wi, D/(4 (1 + Λ(wo)) wo_z) = D / (2 (wo_z + B(wo)));
//!     the normals' density D h_z/(4 wo·h) = D m_z / (4 wo·m);
//!   - the visible-normal weight F G2/G1(wo): height-correlated
//!     F wi_z (wo_z + B(wo)) / (wo_z B(wi) + wi_z B(wo)), separable F · 2 wi_z/(wi_z + B(wi)).
//! - The cosine of Fresnel's angle wo·h = √((1 + wi·wo)/2) for unit wi, wo (wo·m = 1 + wi·wo
//!   and m·m = 2 (1 + wi·wo)).
//! - The draws give the microfacet normal unnormalized (`m_h`), and wi = 2 (wo·m_h)/(m_h·m_h)
//!   m_h − wo, the reflection about it, without its square root.
//!
//! `eval`, `pdf` and `sample` evaluate the density and value through the same functions at
//! `m = wi + wo`, so a draw's pdf is `pdf(wi, wo)` bit for bit.

use std::f64::consts::FRAC_1_PI;

use crate::microfacet::Masking;
use crate::simd::trig::sin_cos_turns;
use crate::simd::{Real, V3};
use crate::warp::{visible_hemisphere_cap_lanes, visible_hemisphere_lanes};

/// How a GGX normal is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GgxDraw {
    /// Visible normals, Heitz 2018.
    Heitz,
    /// Visible normals, Dupuy & Benyoub 2023.
    Cap,
    /// Normals, density D(h) cos θh (Walter 2007, eqs. 35–36).
    Normals,
}

/// GGX with widths (αx, αy) and the constants its kernels use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GgxKernel {
    ax: f64,
    ay: f64,
    inv_ax: f64,
    inv_ay: f64,
    /// 1/(π αx αy).
    norm: f64,
}

/// One draw of [`GgxKernel::sample`], every lane: zero where `valid` does not hold.
pub(crate) struct GgxDrawn<R: Real> {
    pub wi: V3<R>,
    pub pdf: R,
    /// F · this is the weight.
    pub ratio: R,
    /// wo·h for Fresnel.
    pub cos_h: R,
    pub valid: R::Mask,
}

impl GgxKernel {
    /// The kernel of GGX(αx, αy), α > 0.
    pub(crate) fn new(ax: f64, ay: f64) -> Self {
        GgxKernel { ax, ay, inv_ax: 1.0 / ax, inv_ay: 1.0 / ay, norm: FRAC_1_PI / (ax * ay) }
    }

    /// B(w) = ‖(αx w_x, αy w_y, w_z)‖.
    #[inline(always)]
    fn stretched_length<R: Real>(&self, w: V3<R>) -> R {
        let (x, y) = (R::splat(self.ax) * w.x, R::splat(self.ay) * w.y);
        (x * x + y * y + w.z * w.z).sqrt()
    }

    /// D at m/‖m‖ as (numerator, denominator) = (m·m)²/(π αx αy) and t², to be folded into
    /// the caller's one division; `m` as [`V3::unshrunk`] gives it.
    #[inline(always)]
    fn d_parts<R: Real>(&self, m: V3<R>) -> (R, R) {
        let mm = m.dot(m);
        let (x, y) = (m.x * R::splat(self.inv_ax), m.y * R::splat(self.inv_ay));
        let t = x * x + y * y + m.z * m.z;
        (R::splat(self.norm) * (mm * mm), t * t)
    }

    /// wo·h = √((1 + wi·wo)/2), the cosine Fresnel's factor takes.
    #[inline(always)]
    pub(crate) fn cos_h<R: Real>(wi: V3<R>, wo: V3<R>) -> R {
        (R::splat(0.5) * (R::splat(1.0) + wi.dot(wo))).max0().sqrt()
    }

    /// `D G2 / (4 cos θi cos θo)` where both directions are above the horizon, else 0.
    #[inline(always)]
    pub(crate) fn shape<R: Real>(&self, masking: Masking, wi: V3<R>, wo: V3<R>) -> R {
        let zero = R::splat(0.0);
        let up = R::and(wi.z.gt(zero), wo.z.gt(zero));
        let (dn, dd) = self.d_parts((wi + wo).unshrunk());
        let (bi, bo) = (self.stretched_length(wi), self.stretched_length(wo));
        let den = match masking {
            Masking::HeightCorrelated => R::splat(2.0) * (wo.z * bi + wi.z * bo),
            Masking::Separable => (wi.z + bi) * (wo.z + bo),
        };
        R::select(up, dn / (dd * den), zero)
    }

    /// The density of wi drawn by `draw`, given `bo` = B(wo), at `m = wi + wo` as
    /// [`V3::unshrunk`] gives it (no check of the horizon).
    #[inline(always)]
    fn density<R: Real>(&self, draw: GgxDraw, wo: V3<R>, m: V3<R>, bo: R) -> R {
        let (dn, dd) = self.d_parts(m);
        match draw {
            GgxDraw::Normals => (dn * m.z) / (dd * (R::splat(4.0) * wo.dot(m))),
            _ => dn / (dd * (R::splat(2.0) * (wo.z + bo))),
        }
    }

    /// The density of wi drawn by `draw` where both directions are above the horizon, else 0.
    #[inline(always)]
    pub(crate) fn pdf<R: Real>(&self, draw: GgxDraw, wi: V3<R>, wo: V3<R>) -> R {
        let zero = R::splat(0.0);
        let up = R::and(wi.z.gt(zero), wo.z.gt(zero));
        let p = self.density(draw, wo, (wi + wo).unshrunk(), self.stretched_length(wo));
        R::select(up, p, zero)
    }

    /// A microfacet normal drawn by `draw` for `wo` (`wo_z > 0`), unnormalized, and B(wo).
    #[inline(always)]
    pub(crate) fn draw_normal<R: Real>(
        &self,
        draw: GgxDraw,
        wo: V3<R>,
        u0: R,
        u1: R,
    ) -> (V3<R>, R) {
        let (ax, ay) = (R::splat(self.ax), R::splat(self.ay));
        let s = V3::new(ax * wo.x, ay * wo.y, wo.z);
        let bo = s.dot(s).sqrt();
        let n = match draw {
            GgxDraw::Heitz => visible_hemisphere_lanes(s, bo, u0, u1),
            GgxDraw::Cap => visible_hemisphere_cap_lanes(s, bo, u0, u1),
            GgxDraw::Normals => {
                // Slopes of radius √(u₀/(1 − u₀)) (the radial CDF r²/(1 + r²)) stretched.
                let r = (u0 / (R::splat(1.0) - u0)).sqrt();
                let (sin, cos) = sin_cos_turns(u1);
                return (V3::new(ax * (r * cos), ay * (r * sin), R::splat(1.0)), bo);
            }
        };
        (V3::new(ax * n.x, ay * n.y, n.z.max0()), bo)
    }

    /// A draw for `wo` from `(u0, u1)`: wi reflected about the drawn normal, its density and
    /// its weight over F (`ratio`); invalid where wo or wi is not above the horizon, the normal
    /// faces away from wo, or the density is not positive and finite.
    #[inline(always)]
    pub(crate) fn sample<R: Real>(
        &self,
        draw: GgxDraw,
        masking: Masking,
        wo: V3<R>,
        u0: R,
        u1: R,
    ) -> GgxDrawn<R> {
        let (zero, two) = (R::splat(0.0), R::splat(2.0));
        let (mh, bo) = self.draw_normal(draw, wo, u0, u1);
        let c = wo.dot(mh);
        let k = two * c / mh.dot(mh);
        let wi = mh.scale_sub(k, wo);
        // Unshrunk for the ratios of m below as for D (a draw at a grazing wo can leave
        // wi + wo as short as wo's z: wo·m and m_z·(…) underflowed to 0/0).
        let m = (wi + wo).unshrunk();
        let pdf = self.density(draw, wo, m, bo);
        // B(wi) from the stretched wi = k (αx mh_x, αy mh_y, mh_z) − (αx wo_x, αy wo_y, wo_z),
        // whose products by α do not wait for k (one multiplication less after the division
        // than stretching wi).
        let (ax, ay) = (R::splat(self.ax), R::splat(self.ay));
        let sw = V3::new(k * (ax * mh.x) - ax * wo.x, k * (ay * mh.y) - ay * wo.y, wi.z);
        let bi = sw.dot(sw).sqrt();
        let ratio = match (draw, masking) {
            (GgxDraw::Normals, Masking::HeightCorrelated) => {
                (two * wi.z * wo.dot(m)) / (m.z * (wo.z * bi + wi.z * bo))
            }
            (GgxDraw::Normals, Masking::Separable) => {
                (R::splat(4.0) * wi.z * wo.dot(m)) / (m.z * ((wi.z + bi) * (wo.z + bo)))
            }
            (_, Masking::HeightCorrelated) => (wi.z * (wo.z + bo)) / (wo.z * bi + wi.z * bo),
            (_, Masking::Separable) => (two * wi.z) / (wi.z + bi),
        };
        let valid = R::and(
            R::and(wo.z.gt(zero), wi.z.gt(zero)),
            R::and(c.gt(zero), R::and(pdf.gt(zero), pdf.lt(R::splat(f64::INFINITY)))),
        );
        let keep = |v: R| R::select(valid, v, zero);
        GgxDrawn {
            wi: V3::new(keep(wi.x), keep(wi.y), keep(wi.z)),
            pdf: keep(pdf),
            ratio: keep(ratio),
            cos_h: Self::cos_h(wi, wo),
            valid,
        }
    }
}
