//! The Ashikhmin–Shirley anisotropic Phong BRDF: a Fresnel-weighted anisotropic half-vector
//! lobe and the diffuse term coupled to it.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;

use super::half_vector::DiffuseMixture;
use crate::error::{BrdfError, check_colour, check_non_negative, check_unit_colour};
use crate::geometry::reflect_about_normal;
use crate::simd::exp_log::{exp_m1, ln_1p};
use crate::simd::trig::sin_cos_turns;
use crate::simd::{Real, V3};
use crate::{Brdf, LobeHint, Rgb};

/// The Ashikhmin–Shirley BRDF (Ashikhmin & Shirley, "An Anisotropic Phong BRDF Model", JGT
/// 5(2), 2000): with the unit half vector h, k = wi or wo (k·h is the same for both) and the
/// exponent `e(h) = (nu h_x² + nv h_y²) / (1 − h_z²)` (= nu cos²φh + nv sin²φh),
///
/// - specular (eq. 4): `ρs = √((nu+1)(nv+1)) / (8π) · h_zᵉ / ((k·h) max(cos θi, cos θo)) · F(k·h)`
///   with Schlick's `F(c) = Rs + (1 − Rs)(1 − c)⁵` (eq. 5);
/// - diffuse (eq. 5): `ρd = 28 Rd / (23π) (1 − Rs) (1 − (1 − cos θi/2)⁵) (1 − (1 − cos θo/2)⁵)`.
///
/// The model is reciprocal by construction. The diffuse term's albedo has the closed form
/// `Rd (1 − Rs) (1 − (1 − cos θo/2)⁵)`, since 2π∫₀¹ (1 − (1 − μ/2)⁵) μ dμ = 23π/28 (tests).
///
/// # Sampling (the paper's §3)
///
/// The half vector: φ = atan(√((nu+1)/(nv+1)) tan(πξ/2)) in each quadrant (ξ from one
/// quarter of u₁, mirrored so that the map is continuous), cos θh = (1 − u₀)^{1/(e(φ)+1)},
/// whose density is exactly `p_h = √((nu+1)(nv+1)) / (2π) h_zᵉ` (eq. 6); wi = 2 (wo·h) h − wo
/// with p(wi) = p_h / (4 wo·h) (eq. 8). The diffuse term is sampled cosine-weighted, chosen in
/// proportion to its albedo at normal incidence mean(Rd)(1 − mean(Rs)) against the specular
/// term's mean(Rs) + (1 − mean(Rs))/21 (Schlick's factor averaged over the cosine-weighted
/// hemisphere); the density is the mixture's.
///
/// ```
/// use brdf::{AshikhminShirley, Brdf, Rgb};
/// use glam::DVec3;
/// let m = AshikhminShirley::new(100.0, 100.0, Rgb::splat(0.05), Rgb::ZERO).unwrap();
/// // Mirror configuration at normal incidence: √((n+1)²)/(8π) · F(1) = 101/(8π) · 0.05.
/// let f = m.eval(DVec3::Z, DVec3::Z).0[0];
/// assert!((f - 101.0 / (8.0 * std::f64::consts::PI) * 0.05).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AshikhminShirley {
    nu: f64,
    nv: f64,
    rs: Rgb,
    rd: Rgb,
    /// √((nu+1)(nv+1)) / (8π)
    specular_scale: f64,
    /// 28 Rd (1 − Rs) / (23π)
    diffuse_scale: Rgb,
    /// √((nu+1)/(nv+1)), the slope of the azimuth warp.
    aspect: f64,
    mixture: DiffuseMixture,
}

impl AshikhminShirley {
    /// The model with exponents `nu`, `nv` ≥ 0 (along the frame's x and y), specular
    /// reflectance at normal incidence `rs` ∈ [0, 1] and diffuse reflectance `rd` ≥ 0.
    pub fn new(nu: f64, nv: f64, rs: Rgb, rd: Rgb) -> Result<Self, BrdfError> {
        let nu = check_non_negative("AshikhminShirley", "nu", nu)?;
        let nv = check_non_negative("AshikhminShirley", "nv", nv)?;
        let rs = check_unit_colour("AshikhminShirley", "rs", rs)?;
        let rd = check_colour("AshikhminShirley", "rd", rd)?;
        let diffuse_scale = rd * (Rgb::ONE - rs) * (28.0 / (23.0 * PI));
        let (s, d) = (rs.mean(), rd.mean() * (1.0 - rs.mean()));
        Ok(AshikhminShirley {
            nu,
            nv,
            rs,
            rd,
            specular_scale: ((nu + 1.0) * (nv + 1.0)).sqrt() / (8.0 * PI),
            diffuse_scale,
            aspect: ((nu + 1.0) / (nv + 1.0)).sqrt(),
            mixture: DiffuseMixture::new(d, s + (1.0 - s) / 21.0),
        })
    }

    /// The exponents (nu, nv).
    pub fn exponents(&self) -> (f64, f64) {
        (self.nu, self.nv)
    }

    /// h_zᵉ for the unit half vector h, with e = (nu h_x² + nv h_y²)/(h_x² + h_y²) (any e
    /// gives 1 at h = n; 0 for h_z ≤ 0), every lane; the power is `f64::powf` lane by lane.
    #[inline(always)]
    fn half_vector_power<R: Real>(&self, h: V3<R>) -> R {
        let zero = R::splat(0.0);
        let s2 = h.x * h.x + h.y * h.y;
        let e = (R::splat(self.nu) * h.x * h.x + R::splat(self.nv) * h.y * h.y) / s2;
        let p = h.z.map2(e, f64::powf);
        R::select(s2.eq(zero), R::splat(1.0), R::select(h.z.le(zero), zero, p))
    }

    /// The density of the half-vector draw at the unit half vector h, every lane.
    #[cfg(test)]
    fn half_vector_pdf<R: Real>(&self, h: V3<R>) -> R {
        R::splat(4.0 * self.specular_scale) * self.half_vector_power(h)
    }

    /// The paper's half-vector draw (local frame), every lane; ln(1 − u₀) and the expm1 of
    /// cos θ by the [`ln_1p`] and [`exp_m1`] kernels (within 1 ulp of `f64::ln_1p` and, on
    /// the draw's range x ≤ 0, of `f64::exp_m1`), as in the cosⁿ lobe's draw.
    #[inline(always)]
    fn sample_half_vector<R: Real>(&self, u0: R, u1: R) -> V3<R> {
        let (zero, one, three) = (R::splat(0.0), R::splat(1.0), R::splat(3.0));
        // Quadrant q of u₁, and the position t ∈ [0, 1) inside it (mirrored in quadrants 1
        // and 3 so that φ is continuous in u₁).
        let v = R::splat(4.0) * u1;
        let q = v.floor();
        let q = R::select(q.lt(zero), zero, R::select(q.gt(three), three, q));
        let (q1, q2, q3) = (q.eq(one), q.eq(R::splat(2.0)), q.eq(three));
        let t = v - q;
        let t = R::select(R::or(q1, q3), one - t, t);
        // tan φ' = aspect · tan(πt/2), φ' ∈ [0, π/2].
        let (s, c) = sin_cos_turns(R::splat(0.25) * t);
        let (x, y) = (c, R::splat(self.aspect) * s);
        let norm = (x * x + y * y).sqrt();
        let (cos_p, sin_p) = (x / norm, y / norm);
        // Quadrant 1 negates the cosine, 3 the sine, 2 both.
        let cos_phi = R::select(R::or(q1, q2), -cos_p, cos_p);
        let sin_phi = R::select(R::or(q2, q3), -sin_p, sin_p);
        let e = R::splat(self.nu) * cos_phi * cos_phi + R::splat(self.nv) * sin_phi * sin_phi;
        // cos θ = (1 − u₀)^{1/(e+1)}, computed as in `PhongLobe` to keep sin θ accurate.
        let m = exp_m1(ln_1p(-u0) / (e + one));
        let cos_theta = one + m;
        let sin_theta = (-m * (R::splat(2.0) + m)).max0().sqrt();
        V3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
    }

    /// Schlick's F(c) = Rs + (1 − Rs)(1 − c)⁵ per channel, every lane.
    #[inline(always)]
    fn schlick<R: Real>(&self, c: R) -> [R; 3] {
        let (zero, one) = (R::splat(0.0), R::splat(1.0));
        let m = one - c;
        let m = R::select(m.lt(zero), zero, R::select(m.gt(one), one, m));
        let m5 = m * m * m * m * m;
        [0, 1, 2].map(|k| R::splat(self.rs.0[k]) + R::splat(1.0 - self.rs.0[k]) * m5)
    }

    /// f and the density of wi drawn through the half vector, computed together (one power
    /// h_zᵉ serves both), every lane, for wi and wo above the horizon (0 where wi = −wo).
    #[inline(always)]
    fn eval_and_lobe_pdf<R: Real>(&self, wi: V3<R>, wo: V3<R>) -> ([R; 3], R) {
        let (zero, one) = (R::splat(0.0), R::splat(1.0));
        // The half vector and cos θd = ‖wi + wo‖/2 (see `half_vector::half_vector`).
        let big_h = wi + wo;
        let len = big_h.dot(big_h).sqrt();
        let h = V3::new(big_h.x / len, big_h.y / len, big_h.z / len);
        let kh = R::splat(0.5) * len;
        let power = self.half_vector_power(h);
        let cos_max = R::select(wi.z.lt(wo.z), wo.z, wi.z);
        // The lobe is 0 where h_zᵉ is, even where kh · max(cos θi, cos θo) underflows with it
        // (wi and wo grazing on opposite sides, cos θ ≈ 1e-308): 0/0 there.
        let lobe =
            R::select(power.eq(zero), zero, R::splat(self.specular_scale) * power / (kh * cos_max));
        let pow5 = |c: R| {
            let m = one - R::splat(0.5) * c;
            one - m * m * m * m * m
        };
        let coupled = pow5(wi.z) * pow5(wo.z);
        let fresnel = self.schlick(kh);
        let f = [0, 1, 2].map(|k| fresnel[k] * lobe + R::splat(self.diffuse_scale.0[k]) * coupled);
        // The density of wi, p_h / (4 k·h).
        let pdf = R::splat(4.0 * self.specular_scale) * power / (R::splat(4.0) * kh);
        let some = len.gt(zero);
        (f.map(|f| R::select(some, f, zero)), R::select(some, pdf, zero))
    }

    /// A draw for `wo`, every lane: (wi, pdf, weight, valid), as [`Brdf::sample`] makes it.
    #[inline(always)]
    fn sample_lanes<R: Real>(&self, wo: V3<R>, u0: R, u1: R) -> (V3<R>, R, [R; 3], R::Mask) {
        let zero = R::splat(0.0);
        let (wi, drawn) =
            self.mixture.draw_incident_lanes(wo, u0, u1, |a, b| self.sample_half_vector(a, b));
        let (f, lobe_pdf) = self.eval_and_lobe_pdf(wi, wo);
        let pdf = self.mixture.pdf_lanes(wi.z, lobe_pdf);
        let valid = R::and(
            R::and(wo.z.gt(zero), drawn),
            R::and(pdf.gt(zero), pdf.lt(R::splat(f64::INFINITY))),
        );
        (wi, pdf, f.map(|f| (f * wi.z) / pdf), valid)
    }

    /// [`Brdf::eval`], every lane.
    #[inline(always)]
    fn eval_lanes<R: Real>(&self, wi: V3<R>, wo: V3<R>) -> [R; 3] {
        let below = super::half_vector::below_horizon(wi, wo);
        self.eval_and_lobe_pdf(wi, wo).0.map(|f| R::select(below, R::splat(0.0), f))
    }

    /// [`Brdf::pdf`], every lane.
    #[inline(always)]
    fn pdf_lanes<R: Real>(&self, wi: V3<R>, wo: V3<R>) -> R {
        let below = super::half_vector::below_horizon(wi, wo);
        let p = self.mixture.pdf_lanes(wi.z, self.eval_and_lobe_pdf(wi, wo).1);
        R::select(below, R::splat(0.0), p)
    }
}

impl Brdf for AshikhminShirley {
    fn name(&self) -> String {
        format!(
            "AshikhminShirley(nu = {}, nv = {}, Rs = {}, Rd = {})",
            self.nu,
            self.nv,
            super::short_colour(self.rs),
            super::short_colour(self.rd)
        )
    }

    crate::batch::brdf_by_lane_kernels!();

    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        // The wider of the two cosⁿ lobes, twice as wide in wi as in h.
        let n = self.nu.min(self.nv);
        let width = if n > 0.0 { 2.0 / n.sqrt() } else { f64::INFINITY };
        // h_zᵉ ≈ exp(−(nu sₓ² + nv s_y²)/2) in the slopes of h: widths 1/√nu and 1/√nv.
        let slope = |n: f64| if n > 0.0 { n.sqrt().recip() } else { f64::INFINITY };
        let elongation = crate::Elongation::of_slopes(wo, slope(self.nu), slope(self.nv));
        Some(LobeHint { axis: reflect_about_normal(wo), width: width.min(FRAC_PI_2), elongation })
    }

    // No `incident_grid`: a grid promises a model smooth between its lines, and the lobe
    // (exponents up to thousands) is not. With the kink θi = θo as its grid, the integrators
    // took two cells in (θ, φ) whose tensor rules both missed the lobe: at θo = 85° the albedo
    // came out 0.2495 ± 1.6e-2 against 0.39124 (tests/albedo_errors.rs,
    // `ashikhmin_shirley_albedos_agree_with_the_mean_sample_weight`).

    fn pdf_grid(&self, _wo: DVec3) -> Option<crate::IncidentGrid> {
        None
    }

    fn is_isotropic(&self) -> bool {
        self.nu == self.nv
    }

    /// The exponent depends on h_x² and h_y², the rest on dot products.
    fn is_mirror_symmetric(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::geometry::spherical_direction;

    #[test]
    fn half_vector_density_integrates_to_one_and_draws_invert_the_azimuth() {
        let m = AshikhminShirley::new(10.0, 200.0, Rgb::ONE, Rgb::ZERO).unwrap();
        let (nt, np) = (3000, 600);
        let mut sum = 0.0;
        for i in 0..nt {
            let t = (i as f64 + 0.5) / nt as f64 * FRAC_PI_2;
            for j in 0..np {
                let p = (j as f64 + 0.5) / np as f64 * TAU;
                sum += m.half_vector_pdf(V3::of(spherical_direction(t, p))) * t.sin();
            }
        }
        sum *= FRAC_PI_2 / nt as f64 * TAU / np as f64;
        assert!((sum - 1.0).abs() < 1e-5, "{sum}");
        // The azimuth warp is monotonic over [0, 1): the draws go round once.
        let mut last = -1.0;
        for i in 0..400 {
            let h = m.sample_half_vector(0.5, i as f64 / 400.0).vec();
            let phi = crate::geometry::azimuth(h);
            assert!(phi >= last - 1e-12, "{i}: {phi} after {last}");
            last = phi;
        }
    }

    #[test]
    fn reciprocal_and_zero_below_the_horizon() {
        let m =
            AshikhminShirley::new(5.0, 50.0, Rgb::new(0.05, 0.5, 0.9), Rgb::splat(0.7)).unwrap();
        let (a, b) = (spherical_direction(0.3, 0.2), spherical_direction(1.2, 2.0));
        let (x, y) = (m.eval(a, b), m.eval(b, a));
        assert!((x - y).max_channel().abs() < 1e-15 * x.max_channel(), "{x:?} {y:?}");
        assert_eq!(m.eval(DVec3::new(0.6, 0.0, -0.8), b), Rgb::ZERO);
    }

    #[test]
    fn invalid_parameters_are_errors_naming_the_field() {
        let e = AshikhminShirley::new(-1.0, 1.0, Rgb::ONE, Rgb::ZERO).unwrap_err();
        assert!(e.to_string().starts_with("AshikhminShirley: `nu`"), "{e}");
        let e = AshikhminShirley::new(1.0, f64::NAN, Rgb::ONE, Rgb::ZERO).unwrap_err();
        assert!(e.to_string().starts_with("AshikhminShirley: `nv`"), "{e}");
        let e = AshikhminShirley::new(1.0, 1.0, Rgb::splat(1.5), Rgb::ZERO).unwrap_err();
        assert!(e.to_string().starts_with("AshikhminShirley: `rs[0]`"), "{e}");
        let e = AshikhminShirley::new(1.0, 1.0, Rgb::ONE, Rgb::splat(-0.1)).unwrap_err();
        assert!(e.to_string().starts_with("AshikhminShirley: `rd[0]`"), "{e}");
    }
}
