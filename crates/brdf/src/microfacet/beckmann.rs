//! The Beckmann distribution of microfacet normals, anisotropic.
//!
//! - D(h) = exp(−tan²θh (cos²φh/αx² + sin²φh/αy²)) / (π αx αy cos⁴θh) (Walter et al. 2007,
//!   eq. 25; anisotropic form: Heitz 2014, eq. 82), written for a unit `h` as
//!   `exp(−(hx²/αx² + hy²/αy²)/hz²) / (π αx αy hz⁴)`. α is √2 × the rms slope.
//! - Λ(w) = (erf(a) − 1)/2 + exp(−a²)/(2a√π), a = wz / √(αx² wx² + αy² wy²) (Heitz 2014,
//!   eq. 83), computed from one exponential by Cody's rational approximations of erfc
//!   ([`cody_erfc`]; for a > 4 in a form free of the cancellation of the textbook one).
//! - NDF sampling (density D(h) cos θh): the slope distribution of α = 1 is exp(−r²)/π, radial
//!   CDF 1 − exp(−r²), inverted as r² = −ln(1 − u₀), φ = 2π u₁; slopes stretched by (αx, αy)
//!   (Walter 2007, eqs. 28–29, in slope form).
//! - Visible normals: Heitz & d'Eon, "Importance Sampling Microfacet-Based BSDFs using the
//!   Distribution of Visible Normals", EGSR 2014, section 4 and appendix: stretch `wo` to the
//!   α = 1 configuration (θ, φ), draw the slope pair (x̃, ỹ) of the visible-slope density
//!   `(cos θ − x̃ sin θ)⁺ exp(−x̃² − ỹ²) / (π cos θ (1 + Λ))`, rotate it by φ, scale it by
//!   (αx, αy), and `h ∝ (−x, −y, 1)`. The density is separable: ỹ is Gaussian,
//!   ỹ = erf⁻¹(2u₁ − 1), and x̃ has the CDF (derived from the density, x̃ ≤ cot θ)
//!
//!   C(x̃) = [cos θ (1 + erf x̃) + sin θ exp(−x̃²)/√π] / [cos θ (1 + erf(cot θ)) + sin θ exp(−cot²θ)/√π].
//!
//!   The paper inverts C by a few Newton steps from a fitted first guess. Here ỹ, the case
//!   θ = 0, is the Gaussian quantile ỹ = Φ⁻¹(u₁)/√2 in closed form (Wichura's AS 241, ≤ 5 ulp:
//!   [`quantile`]), and C(x̃) = u₀ is solved by Householder's method of order 3 (quartic
//!   convergence, from the same e^{−x̃²} as C itself) inside a bisection bracket on
//!   [−8, min(cot θ, 8)], from the first guess of Heitz & d'Eon's appendix (e^{−x̃²} ≈
//!   1 − erf²x̃ turns C into a quadratic in erf x̃, solved, then mapped through AS 241) or, for
//!   u₀ near 1 below the cut-off x̃ = cot θ, from C's expansion there (a double root:
//!   1 − C ∝ (cot θ − x̃)²). A step of δ leaves an error of order δ⁴, so the iteration
//!   stops after a step below 3·10⁻⁵ (relative), leaving ≈ 10⁻¹⁸: the draw is exact to the
//!   accuracy of erfc (Cody's, from the iteration's own e^{−x̃²}, the [`exp`] kernel's:
//!   [`cody_erfc`]; the absolute
//!   error of C stays at its rounding), i.e. the samples' density is D_wo(h) up
//!   to rounding; `slope_inversion_is_exact_to_rounding` checks C(x̃) = u₀ to 1e-15 over a
//!   dense grid of (θ, u₀). The slope range [−8, 8] drops a probability of ≈ 1e-29 (erfc(8)).
//!   The draw is a [`Real`] kernel: four draws iterate together, each lane stopping by its own
//!   rule and then left as it is, so a batch is the scalar draws bit for bit (the quantile's
//!   tails, which need a logarithm, lane by lane).

use std::f64::consts::{FRAC_1_PI, FRAC_1_SQRT_2, TAU};

use glam::{DVec2, DVec3};
use libm::erfc;

use crate::geometry::azimuth;
use crate::simd::{Real, V3, exp_log::exp};

mod cody_erfc;
mod quantile;

use cody_erfc::erfc_with_exp;
use cody_erfc::lambda_of_a;
use quantile::normal_quantile;

/// 1/√π.
const FRAC_1_SQRT_PI: f64 = 0.564_189_583_547_756_3;
/// The largest |slope| the visible-normal sampler considers (erfc(8) ≈ 1e-29).
const SLOPE_LIMIT: f64 = 8.0;

/// The anisotropic Beckmann distribution with widths `alpha_x`, `alpha_y` (> 0, validated by
/// [`super::Ndf::new`]).
///
/// ```
/// use brdf::microfacet::Beckmann;
/// use glam::DVec3;
/// let b = Beckmann::new(0.5, 0.5);
/// // At the pole D = 1/(π α²).
/// assert!((b.d(DVec3::Z) - 1.0 / (std::f64::consts::PI * 0.25)).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beckmann {
    ax: f64,
    ay: f64,
}

impl Beckmann {
    /// Beckmann with widths αx, αy along the frame's x and y axes.
    pub fn new(alpha_x: f64, alpha_y: f64) -> Beckmann {
        debug_assert!(alpha_x > 0.0 && alpha_y > 0.0);
        Beckmann { ax: alpha_x, ay: alpha_y }
    }

    /// (αx, αy).
    pub fn alpha(&self) -> (f64, f64) {
        (self.ax, self.ay)
    }

    /// D(h) for a unit `h`; 0 for `h_z ≤ 0` (by the lane kernel `d_lanes`).
    #[inline]
    pub fn d(&self, h: DVec3) -> f64 {
        self.d_lanes(V3::of(h))
    }

    /// D(h) for a unit `h` as a [`Real`] kernel, `exp(−(hx²/αx² + hy²/αy²) q) q² / (π αx αy)`
    /// with q = 1/hz²: 0 for `h_z ≤ 0` and where the exponential underflows to 0 (also at
    /// `h_z² = 0`, which would otherwise be 0 · ∞), NaN kept; a lane is bit for bit
    /// [`Beckmann::d`].
    #[inline(always)]
    pub(crate) fn d_lanes<R: Real>(&self, h: V3<R>) -> R {
        let zero = R::splat(0.0);
        if R::all(h.z.le(zero)) {
            return zero;
        }
        // One division on the chain (1/h_z², for the exponent and the h_z⁴ of the
        // denominator), the constants' off it: the scalar D is latency-bound.
        let (x, y) = (h.x * R::splat(1.0 / self.ax), h.y * R::splat(1.0 / self.ay));
        let q = R::splat(1.0) / (h.z * h.z);
        // 0 − t rather than −t: the same value, but a NaN keeps its sign (a negated NaN meeting
        // an unnegated one makes the result's bits depend on the operands' order, which the
        // compiler may choose differently for `f64` and lanes).
        let e = exp((zero - (x * x + y * y)) * q);
        let v = R::splat(FRAC_1_PI / (self.ax * self.ay)) * e * (q * q);
        R::select(R::or(h.z.le(zero), e.eq(zero)), zero, v)
    }

    /// Smith's Λ(w) for a unit `w`; +∞ for `w_z ≤ 0` (G1 = 0) (by the lane kernel `lambda_lanes`).
    #[inline]
    pub fn lambda(&self, w: DVec3) -> f64 {
        self.lambda_lanes(V3::of(w))
    }

    /// Smith's Λ(w) (Heitz 2014, eq. 83: a = w_z / √(αx² w_x² + αy² w_y²), [`lambda_of_a`]) as
    /// a [`Real`] kernel: +∞ for `w_z ≤ 0`, 0 at the pole (a = ∞), NaN kept; a lane is bit for
    /// bit [`Beckmann::lambda`].
    #[inline(always)]
    pub(crate) fn lambda_lanes<R: Real>(&self, w: V3<R>) -> R {
        let zero = R::splat(0.0);
        let (x, y) = (R::splat(self.ax) * w.x, R::splat(self.ay) * w.y);
        let r = (x * x + y * y).sqrt();
        let (below, pole) = (w.z.le(zero), r.eq(zero));
        // Where every lane is below the horizon or at the pole, no Λ (the scalar early return).
        let l = if R::all(R::or(below, pole)) { zero } else { lambda_of_a(w.z / r) };
        let l = R::select(pole, zero, l);
        R::select(below, R::splat(f64::INFINITY), l)
    }

    /// A normal drawn with density D(h) cos θh.
    #[inline]
    pub fn sample_normal(&self, u: DVec2) -> DVec3 {
        let r = (-(-u.x).ln_1p()).sqrt();
        let (s, c) = (TAU * u.y).sin_cos();
        DVec3::new(self.ax * r * c, self.ay * r * s, 1.0).normalize()
    }

    /// The `u` that [`Beckmann::sample_normal`] maps to `h`.
    pub fn invert_normal(&self, h: DVec3) -> DVec2 {
        let (x, y) = (h.x / (h.z * self.ax), h.y / (h.z * self.ay));
        let r2 = x * x + y * y;
        DVec2::new(-(-r2).exp_m1(), azimuth(DVec3::new(x, y, 0.0)) / TAU)
    }

    /// The stretched `wo`: (cos θ, sin θ, cos φ, sin φ) of the α = 1 configuration.
    #[inline]
    fn stretched_angles(&self, wo: DVec3) -> (f64, f64, f64, f64) {
        let v = DVec3::new(self.ax * wo.x, self.ay * wo.y, wo.z).normalize();
        let sin_t = (v.x * v.x + v.y * v.y).sqrt();
        let (cos_p, sin_p) = if sin_t > 0.0 { (v.x / sin_t, v.y / sin_t) } else { (1.0, 0.0) };
        (v.z, sin_t, cos_p, sin_p)
    }

    /// A visible normal for `wo` (`wo_z > 0`) by Heitz & d'Eon 2014: density D_wo(h).
    #[inline]
    pub fn sample_visible_normal(&self, wo: DVec3, u: DVec2) -> DVec3 {
        self.sample_visible_normal_from(&self.visible_slopes(wo), u)
    }

    /// What [`Beckmann::sample_visible_normal`] computes from `wo` alone (`wo_z > 0`), for
    /// draws of many normals at one `wo` (a batch, a chi-square test).
    #[inline]
    pub fn visible_slopes(&self, wo: DVec3) -> VisibleSlopes {
        let (cos_t, sin_t, cos_p, sin_p) = self.stretched_angles(wo);
        VisibleSlopes { x: SlopeSetup::new(cos_t, sin_t), cos_p, sin_p }
    }

    /// [`Beckmann::sample_visible_normal`] at the `wo` of `slopes` (from
    /// [`Beckmann::visible_slopes`] of this distribution): the same bits.
    #[inline]
    pub fn sample_visible_normal_from(&self, slopes: &VisibleSlopes, u: DVec2) -> DVec3 {
        self.visible_normal_lanes(slopes, u.x, u.y).vec()
    }

    /// [`Beckmann::sample_visible_normal_from`] as a [`Real`] kernel: four draws at once from
    /// four pairs of uniforms, each lane bit for bit the scalar draw (the slope inversion
    /// iterates until every lane has stopped, a stopped lane left as it is).
    #[inline(always)]
    pub(crate) fn visible_normal_lanes<R: Real>(
        &self,
        slopes: &VisibleSlopes,
        u0: R,
        u1: R,
    ) -> V3<R> {
        let (cos_p, sin_p) = (R::splat(slopes.cos_p), R::splat(slopes.sin_p));
        let sx = slopes.x.invert(u0);
        let sy = gaussian_slope(u1);
        let x = (cos_p * sx - sin_p * sy) * R::splat(self.ax);
        let y = (sin_p * sx + cos_p * sy) * R::splat(self.ay);
        V3::new(-x, -y, R::splat(1.0)).normalized()
    }

    /// The `u` that [`Beckmann::sample_visible_normal`] maps to `h`.
    pub fn invert_visible_normal(&self, wo: DVec3, h: DVec3) -> DVec2 {
        let (cos_t, sin_t, cos_p, sin_p) = self.stretched_angles(wo);
        let (x, y) = (-h.x / (h.z * self.ax), -h.y / (h.z * self.ay));
        let sx = cos_p * x + sin_p * y;
        let sy = -sin_p * x + cos_p * y;
        DVec2::new(visible_slope_cdf(cos_t, sin_t, sx), visible_slope_cdf(1.0, 0.0, sy))
    }
}

/// The unnormalized CDF cos θ (1 + erf x) + sin θ exp(−x²)/√π of the visible slope x̃.
#[inline]
fn slope_cdf_numerator(cos_t: f64, sin_t: f64, x: f64) -> f64 {
    cos_t * erfc(-x) + sin_t * (-x * x).exp() * FRAC_1_SQRT_PI
}

/// The upper end of the visible slopes: cot θ, capped at [`SLOPE_LIMIT`].
#[inline]
fn slope_upper(cos_t: f64, sin_t: f64) -> f64 {
    if cos_t < SLOPE_LIMIT * sin_t { cos_t / sin_t } else { SLOPE_LIMIT }
}

/// C(x̃), the CDF of the visible slope x̃ in the incidence plane (α = 1).
fn visible_slope_cdf(cos_t: f64, sin_t: f64, x: f64) -> f64 {
    let hi = slope_upper(cos_t, sin_t);
    let x = x.clamp(-SLOPE_LIMIT, hi);
    slope_cdf_numerator(cos_t, sin_t, x) / slope_cdf_numerator(cos_t, sin_t, hi)
}

/// The slope ỹ of density exp(−ỹ²)/√π with CDF u: Φ⁻¹(u)/√2, within [−8, 8] (the CDF C at
/// θ = 0, whose truncation at ±8 moves it by erfc(8) ≈ 1e-29).
#[inline(always)]
fn gaussian_slope<R: Real>(u: R) -> R {
    clamp_slope(normal_quantile(u) * R::splat(FRAC_1_SQRT_2))
}

/// `x` clamped to [−8, 8] (NaN kept, as `f64::clamp` keeps it).
#[inline(always)]
fn clamp_slope<R: Real>(x: R) -> R {
    let (lo, hi) = (R::splat(-SLOPE_LIMIT), R::splat(SLOPE_LIMIT));
    R::select(x.lt(lo), lo, R::select(x.gt(hi), hi, x))
}

/// The visible-normal draw's constants at one `wo` (see [`Beckmann::visible_slopes`]): the
/// stretched azimuth and the slope inversion's setup.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisibleSlopes {
    x: SlopeSetup,
    cos_p: f64,
    sin_p: f64,
}

/// What [`invert_slope_cdf`] computes from θ alone: the upper end of the slopes, C's
/// normalization N(hi) (one exponential and one erfc when hi < 8), and the constants of the
/// first guess — each the expression the scalar draw evaluated, so a draw from the setup is
/// bit for bit the draw that computed it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SlopeSetup {
    cos_t: f64,
    sin_t: f64,
    /// min(cot θ, 8).
    hi: f64,
    /// hi < 8: C is cut off at cot θ.
    cut: bool,
    /// erfc(−hi) (2 at the cap).
    top: f64,
    /// sin θ e^{−hi²}/√π (0 at the cap).
    edge: f64,
    /// N(hi) = cos θ · top + edge.
    norm: f64,
    /// b = 2 cos θ + 4 sin θ/√π, b², 16 sin θ/√π: the quadratic of the first guess.
    b: f64,
    b2: f64,
    k16: f64,
    /// 1 + hi and 4 hi/3, of the guess near the cut-off.
    one_plus_hi: f64,
    four_thirds_hi: f64,
}

impl SlopeSetup {
    #[inline]
    fn new(cos_t: f64, sin_t: f64) -> SlopeSetup {
        let hi = slope_upper(cos_t, sin_t);
        let k = sin_t * FRAC_1_SQRT_PI;
        // At the cap of 8 the numerator is 2 cos θ to rounding (erfc(−8) = 2 − 1e-29, and
        // k e^{−64} < 1e-28 against 2 cos θ ≥ 1.98).
        let cut = hi < SLOPE_LIMIT;
        let (top, edge) = if cut {
            let e = (-hi * hi).exp();
            (erfc_with_exp(-hi, e), k * e)
        } else {
            (2.0, 0.0)
        };
        let b = 2.0 * cos_t + 4.0 * k;
        SlopeSetup {
            cos_t,
            sin_t,
            hi,
            cut,
            top,
            edge,
            norm: cos_t * top + edge,
            b,
            b2: b * b,
            k16: 16.0 * k,
            one_plus_hi: 1.0 + hi,
            four_thirds_hi: 4.0 / 3.0 * hi,
        }
    }

    /// C⁻¹(u) (see [`invert_slope_cdf`]).
    #[inline(always)]
    fn invert<R: Real>(&self, u: R) -> R {
        if self.sin_t == 0.0 {
            return gaussian_slope(u);
        }
        invert_slope_cdf(self, u)
    }

    /// The first guess of the inversion (sin θ > 0) and the target `u · N(hi)` of C's
    /// numerator N.
    #[inline(always)]
    fn guess<R: Real>(&self, u: R) -> (R, R) {
        let (one, hi, norm, edge) =
            (R::splat(1.0), R::splat(self.hi), R::splat(self.norm), self.edge);
        let target = u * norm;
        let root = (R::splat(self.b2) - R::splat(self.k16) * target).max0().sqrt();
        let p = R::splat(2.0) * target / (R::splat(self.b) + root);
        // min(p, top/2), with f64::min's choice of the number over a NaN p.
        let cap = R::splat(0.5 * self.top);
        let x = normal_quantile(R::select(p.lt(cap), p, cap)) * R::splat(FRAC_1_SQRT_2);
        if self.cut && edge > 0.0 {
            let w = ((one - u) * norm / R::splat(edge)).sqrt();
            let w = w / (one + R::splat(self.four_thirds_hi) * w).sqrt();
            // The expansion where it holds (w small), or where the quadratic's guess sits at
            // the cut-off (the edge term 4p(1 − p) underestimates e^{−x̃²} there, so p comes
            // out too large) and the iteration would crawl along the flat end of C: hi − w,
            // to the left of the root (the truncated expansion overestimates w), where C's
            // slope is not small.
            let small = (w * R::splat(self.one_plus_hi)).lt(R::splat(0.05));
            let flat = R::and((hi - x).lt(R::splat(0.25) * w), (hi - w).gt(R::splat(-SLOPE_LIMIT)));
            return (R::select(R::or(small, flat), hi - w, x), target);
        }
        (x, target)
    }
}

/// The first guess of [`invert_slope_cdf`] (sin θ > 0) and the target `u · N(hi)` of C's
/// numerator N (see [`SlopeSetup::guess`]).
#[cfg(test)]
fn slope_guess(cos_t: f64, sin_t: f64, u: f64) -> (f64, f64) {
    SlopeSetup::new(cos_t, sin_t).guess(u)
}

/// C⁻¹(u) at θ (what the tests invert).
#[cfg(test)]
fn visible_slope_x(cos_t: f64, sin_t: f64, u: f64) -> f64 {
    SlopeSetup::new(cos_t, sin_t).invert(u)
}

/// C⁻¹(u): Householder's iteration of order 3, safeguarded by bisection, in the bracket
/// [−8, min(cot θ, 8)].
///
/// The first guess (Heitz & d'Eon 2014, appendix): with b = erf x̃ and e^{−x̃²} ≈ 1 − b²,
/// C's numerator cos θ (1 + b) + (sin θ/√π)(1 − b²) = target is a quadratic in b; in
/// p = (1 + b)/2, `cos θ · 2p + k · 4p(1 − p) = target` (k = sin θ/√π) has the root
/// p = 2 target / (2c + 4k + √((2c + 4k)² − 16 k target)) (no cancellation), and
/// x̃ = Φ⁻¹(p)/√2. Near the cut-off x̃ = cot θ the density vanishes linearly, and
/// `N(cot θ) − N(x̃) = k e^{−cot²θ} w² (1 + 4 cot θ w/3 + O(w²))`, w = cot θ − x̃, gives the
/// guess there (see [`SlopeSetup::guess`]). Householder's step of order 3 (Householder, "The
/// Numerical Treatment of a Single Nonlinear Equation", 1970:
/// x − f (6f′² − 3f f″) / (6f′³ − 6f f′ f″ + f² f‴)) converges
/// quartically, and C's derivatives cost no transcendental function beyond the e^{−x̃²} of f
/// itself, so the iteration stops after a step below 3·10⁻⁵ (relative): the error it leaves
/// is of order 10⁻¹⁸ (a bisection step never ends it). Most draws take two evaluations of C.
///
/// This is the case sin θ > 0, from the setup at θ ([`SlopeSetup`]).
///
/// A [`Real`] kernel: the lanes iterate together until each has stopped (by its own rule, at
/// its own step), a stopped lane's values kept, so each lane is the scalar iteration.
#[inline(always)]
fn invert_slope_cdf<R: Real>(setup: &SlopeSetup, u: R) -> R {
    let (cos_t, sin_t) = (R::splat(setup.cos_t), R::splat(setup.sin_t));
    let (zero, half, limit) = (R::splat(0.0), R::splat(0.5), R::splat(-SLOPE_LIMIT));
    let (mut lo, mut hi) = (limit, R::splat(setup.hi));
    let (mut x, target) = setup.guess(u);
    // C(−8) ≈ 1e-29: a guess at or below −8 means u is below it, and the draw is −8.
    let below = x.le(lo);
    let restart = R::or(R::not(x.eq(x)), x.ge(hi));
    x = R::select(below, lo, R::select(restart, half * (lo + hi), x));
    let mut done = below;
    for _ in 0..100 {
        if R::all(done) {
            break;
        }
        let g = exp(zero - x * x);
        let e = g * R::splat(FRAC_1_SQRT_PI);
        let f = cos_t * erfc_with_exp(-x, g) + sin_t * e - target;
        // f = 0: the root, x stays.
        let active = R::and(R::not(done), R::not(f.eq(zero)));
        let left = f.lt(zero);
        lo = R::select(R::and(active, left), x, lo);
        hi = R::select(R::and(active, R::not(left)), x, hi);
        // N′, N″, N‴ of the numerator N = cos θ erfc(−x) + sin θ e^{−x²}/√π, all e^{−x²} times
        // a polynomial: N′ = 2e (cos θ − x sin θ), N″ = −2e (2x (cos θ − x sin θ) + sin θ),
        // N‴ = 4e ((2x² − 1)(cos θ − x sin θ) + 2x sin θ), e = e^{−x²}/√π.
        let (two, six) = (R::splat(2.0), R::splat(6.0));
        let slope = cos_t - x * sin_t;
        let d1 = two * e * slope;
        let d2 = -two * e * (two * x * slope + sin_t);
        let d3 = R::splat(4.0) * e * ((two * x * x - R::splat(1.0)) * slope + two * x * sin_t);
        // Householder's step of order 3 (quartic convergence).
        let step = f * (six * d1 * d1 - R::splat(3.0) * f * d2)
            / (six * d1 * d1 * d1 - six * f * d1 * d2 + f * f * d3);
        let next = x - step;
        let householder = R::and(next.ge(lo), next.le(hi));
        let next = R::select(householder, next, half * (lo + hi));
        let moved = (next - x).abs();
        let scale = next.abs();
        let scale = R::select(scale.gt(R::splat(1.0)), scale, R::splat(1.0));
        x = R::select(active, next, x);
        // A step of δ leaves an error of order δ⁴ (times a constant of order one on the slopes'
        // range): one of 3·10⁻⁵ or less leaves ≈ 10⁻¹⁸ and is the last.
        let converged = R::or(
            R::and(householder, moved.le(R::splat(3e-5) * scale)),
            (hi - lo).le(R::splat(1e-15) * scale),
        );
        done = R::or(done, R::or(R::not(active), converged));
    }
    x
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_2;

    use super::*;

    /// Λ's closed form against its definition for α = 1 (Heitz 2014, eq. 72 in slope form):
    /// Λ(a) = ∫_{x̃ > a} (x̃ − a) P₂(x̃) dx̃ / a with the marginal slope density
    /// P₂(x̃) = exp(−x̃²)/√π, integrated by Simpson's rule; the values at a = 1 and 4 are
    /// also those of an arbitrary-precision evaluation (mpmath, 30 digits).
    #[test]
    fn lambda_matches_its_defining_integral() {
        for a in [0.1, 0.5, 1.0, 2.0, 4.0] {
            let m = 200_000;
            let h = 10.0 / m as f64;
            let f = |x: f64| (x - a) * (-x * x).exp() * FRAC_1_SQRT_PI;
            let mut sum = f(a) + f(a + 10.0);
            for i in 1..m {
                sum += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
            }
            let reference = sum * h / 3.0 / a;
            let l = lambda_of_a(a);
            assert!((l - reference).abs() < 1e-12 * l, "a = {a}: {l} vs {reference}");
        }
        assert!((lambda_of_a(1.0) - 0.025_127_270_830_006_11).abs() < 1e-17);
        assert!((lambda_of_a(4.0) / 2.277_677_197_765_895e-10 - 1.0).abs() < 1e-13);
    }

    /// The angles and uniforms of the inversion tests: θ from 0 to within 1e-7 of 90°, u on a
    /// dense grid and down to 1e-300 and 1 − 2⁻⁵³ at both ends.
    fn inversion_grid() -> (Vec<f64>, Vec<f64>) {
        let mut thetas: Vec<f64> = (0..40).map(|i| i as f64 * (FRAC_PI_2 - 1e-4) / 39.0).collect();
        thetas.extend([1e-4, 0.01, 0.124, 1.57, 1.5706, 1.570_796_2]);
        let mut us: Vec<f64> = (0..4000).map(|i| (i as f64 + 0.5) / 4000.0).collect();
        us.extend((1..=30).map(|k| 10f64.powi(-10 * k)));
        us.extend((1..=16).map(|k| 1.0 - 10f64.powi(-k)));
        us.push(1.0 - f64::EPSILON / 2.0);
        (thetas, us)
    }

    /// C(C⁻¹(u)) = u to 1e-15 (absolute: the rounding of C's numerator near 1 is 2e-16) over
    /// the grid, and the first guess alone misses by far more (so the bound can fail).
    #[test]
    fn slope_inversion_is_exact_to_rounding() {
        let (thetas, us) = inversion_grid();
        let mut guess_error: f64 = 0.0;
        for &theta in &thetas {
            let (s, c) = theta.sin_cos();
            for &u in &us {
                let x = visible_slope_x(c, s, u);
                let cdf = visible_slope_cdf(c, s, x);
                assert!((cdf - u).abs() < 1e-15, "θ = {theta}, u = {u}: x = {x}, C = {cdf}");
                if s > 0.0 {
                    let (g, _) = slope_guess(c, s, u);
                    guess_error = guess_error.max((visible_slope_cdf(c, s, g) - u).abs());
                }
            }
        }
        assert!(guess_error > 1e-4, "the first guess alone: {guess_error:e}");
    }

    /// ỹ = Φ⁻¹(u)/√2 has the CDF of the slopes at θ = 0, erfc(−ỹ)/2, to rounding.
    #[test]
    fn gaussian_slope_has_the_slope_cdf() {
        let (_, us) = inversion_grid();
        for u in us {
            let y = gaussian_slope(u);
            let cdf = visible_slope_cdf(1.0, 0.0, y);
            assert!((cdf - u).abs() < 1e-15, "u = {u}: {cdf}");
        }
    }
}
