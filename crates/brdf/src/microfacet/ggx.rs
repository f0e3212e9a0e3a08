//! The GGX (Trowbridge–Reitz) distribution of microfacet normals, anisotropic.
//!
//! - D(h) = 1 / (π αx αy cos⁴θh (1 + tan²θh (cos²φh/αx² + sin²φh/αy²))²) (Walter et al.,
//!   "Microfacet Models for Refraction through Rough Surfaces", EGSR 2007, eq. 33; anisotropic
//!   form: Heitz, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
//!   JCGT 3(2), 2014, eq. 85), written for a unit `h` as
//!   `1 / (π αx αy (hx²/αx² + hy²/αy² + hz²)²)`.
//! - Λ(w) = (−1 + √(1 + 1/a²)) / 2 with 1/a² = (αx² wx² + αy² wy²) / wz² (Heitz 2014, eq. 86),
//!   computed as `(1/a²) / (2 (1 + √(1 + 1/a²)))`, free of cancellation for small slopes.
//! - NDF sampling (density D(h) cos θh): the slope distribution of α = 1 has the radial CDF
//!   r²/(1 + r²), inverted as r² = u₀/(1 − u₀), φ = 2π u₁; the slopes are stretched by
//!   (αx, αy) and `h ∝ (αx r cos φ, αy r sin φ, 1)` (Walter 2007, eqs. 35–36, in slope form).
//! - Visible normals (density D_wo(h)): Heitz 2018 ([`crate::warp::sample_visible_hemisphere`])
//!   and Dupuy & Benyoub 2023 ([`crate::warp::sample_visible_hemisphere_cap`]) in the stretched
//!   configuration: `v = normalize(αx wo_x, αy wo_y, wo_z)`, a normal `n` of the unit
//!   hemisphere drawn ∝ max(0, v·n), and `h = normalize(αx n_x, αy n_y, n_z)` (Heitz 2018,
//!   listing 1). The samplers run the kernels of [`crate::models::Microfacet`]'s `sample`
//!   (`ggx_kernel.rs`: the same map from `u`, with v and n left unnormalized until h), and
//!   the azimuth's sine and cosine are [`crate::simd::trig::sin_cos_turns`] (≤ 2 ulp).

use std::f64::consts::{FRAC_1_PI, TAU};

use glam::{DVec2, DVec3};

use crate::geometry::azimuth;
use crate::microfacet::ggx_kernel::{GgxDraw, GgxKernel};
use crate::simd::{Real, V3};
use crate::warp::{invert_visible_hemisphere, invert_visible_hemisphere_cap};

/// The anisotropic GGX distribution with widths `alpha_x`, `alpha_y` (> 0, validated by
/// [`super::Ndf::new`]).
///
/// ```
/// use brdf::microfacet::Ggx;
/// use glam::DVec3;
/// let g = Ggx::new(0.5, 0.5);
/// // At the pole D = 1/(π α²).
/// assert!((g.d(DVec3::Z) - 1.0 / (std::f64::consts::PI * 0.25)).abs() < 1e-15);
/// assert_eq!(g.lambda(DVec3::Z), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ggx {
    ax: f64,
    ay: f64,
    kernel: GgxKernel,
}

impl Ggx {
    /// GGX with widths αx, αy along the frame's x and y axes.
    pub fn new(alpha_x: f64, alpha_y: f64) -> Ggx {
        debug_assert!(alpha_x > 0.0 && alpha_y > 0.0);
        Ggx { ax: alpha_x, ay: alpha_y, kernel: GgxKernel::new(alpha_x, alpha_y) }
    }

    /// (αx, αy).
    pub fn alpha(&self) -> (f64, f64) {
        (self.ax, self.ay)
    }

    /// The kernels of the microfacet BRDF with this distribution.
    #[inline]
    pub(crate) fn kernel(&self) -> &GgxKernel {
        &self.kernel
    }

    /// D(h) for a unit `h`; 0 for `h_z ≤ 0`.
    #[inline]
    pub fn d(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (x, y) = (h.x / self.ax, h.y / self.ay);
        let t = x * x + y * y + h.z * h.z;
        FRAC_1_PI / (self.ax * self.ay * t * t)
    }

    /// Smith's Λ(w) for a unit `w`; +∞ for `w_z ≤ 0` (G1 = 0).
    #[inline]
    pub fn lambda(&self, w: DVec3) -> f64 {
        if w.z <= 0.0 {
            return f64::INFINITY;
        }
        let (x, y) = (self.ax * w.x, self.ay * w.y);
        let s = (x * x + y * y) / (w.z * w.z);
        s / (2.0 * (1.0 + (1.0 + s).sqrt()))
    }

    /// A normal drawn with density D(h) cos θh.
    #[inline]
    pub fn sample_normal(&self, u: DVec2) -> DVec3 {
        self.draw(GgxDraw::Normals, DVec3::Z, u)
    }

    /// The normal of [`GgxKernel::draw_normal`], the same map as the model's `sample`.
    #[inline]
    fn draw(&self, draw: GgxDraw, wo: DVec3, u: DVec2) -> DVec3 {
        self.draw_lanes(draw, V3::of(wo), u.x, u.y).vec()
    }

    /// [`Ggx::draw`] as a [`Real`] kernel (the unit normal; a lane is bit for bit the scalar
    /// draw).
    #[inline(always)]
    pub(crate) fn draw_lanes<R: Real>(&self, draw: GgxDraw, wo: V3<R>, u0: R, u1: R) -> V3<R> {
        self.kernel.draw_normal(draw, wo, u0, u1).0.normalized()
    }

    /// The `u` that [`Ggx::sample_normal`] maps to `h`.
    pub fn invert_normal(&self, h: DVec3) -> DVec2 {
        let (x, y) = (h.x / (h.z * self.ax), h.y / (h.z * self.ay));
        let r2 = x * x + y * y;
        DVec2::new(r2 / (1.0 + r2), azimuth(DVec3::new(x, y, 0.0)) / TAU)
    }

    /// `wo` in the stretched configuration, where the microfacets are the unit hemisphere.
    #[inline]
    fn stretch(&self, wo: DVec3) -> DVec3 {
        DVec3::new(self.ax * wo.x, self.ay * wo.y, wo.z).normalize()
    }

    /// The hemisphere normal of the stretched configuration of `h` (the inverse of the
    /// un-stretch `normalize(αx n_x, αy n_y, n_z)`).
    #[inline]
    fn hemisphere_normal(&self, h: DVec3) -> DVec3 {
        DVec3::new(h.x / self.ax, h.y / self.ay, h.z).normalize()
    }

    /// A visible normal for `wo` (`wo_z > 0`) by Heitz 2018: density D_wo(h).
    #[inline]
    pub fn sample_visible_normal(&self, wo: DVec3, u: DVec2) -> DVec3 {
        self.draw(GgxDraw::Heitz, wo, u)
    }

    /// The `u` that [`Ggx::sample_visible_normal`] maps to `h`.
    pub fn invert_visible_normal(&self, wo: DVec3, h: DVec3) -> DVec2 {
        invert_visible_hemisphere(self.stretch(wo), self.hemisphere_normal(h))
    }

    /// A visible normal for `wo` (`wo_z > 0`) by Dupuy & Benyoub 2023: density D_wo(h).
    #[inline]
    pub fn sample_visible_normal_cap(&self, wo: DVec3, u: DVec2) -> DVec3 {
        self.draw(GgxDraw::Cap, wo, u)
    }

    /// The `u` that [`Ggx::sample_visible_normal_cap`] maps to `h`.
    pub fn invert_visible_normal_cap(&self, wo: DVec3, h: DVec3) -> DVec2 {
        invert_visible_hemisphere_cap(self.stretch(wo), self.hemisphere_normal(h))
    }
}
