//! Models written outside the crate as a user would write them: the `Brdf` trait implemented
//! from the formulas, with no `lobe` hint and no grid, so that `verify` has to find their lobes
//! itself. Used by the tests and by the benchmarks (`benches/verify.rs` includes this file).

#![allow(dead_code)]

use std::f64::consts::{FRAC_1_PI, PI, TAU};

use brdf::warp::PhongLobe;
use brdf::{Brdf, BrdfSample, Rgb};
use glam::{DVec2, DVec3};

/// The GGX (Trowbridge–Reitz) microfacet BRDF with F = 1 and the height-correlated Smith
/// masking–shadowing, sampled through its visible normals — written by its formulas:
///
/// - D(h) = 1 / (π αx αy (hx²/αx² + hy²/αy² + hz²)²) (Walter et al. 2007, eq. 33; Heitz 2014,
///   eq. 85 for the anisotropic form);
/// - Λ(w) = (√(1 + (αx² wx² + αy² wy²)/wz²) − 1)/2, G2 = 1/(1 + Λ(wi) + Λ(wo)) (Heitz 2014,
///   eqs. 86 and 99);
/// - f = D G2 / (4 cos θi cos θo);
/// - wi = reflect(wo, h) with h drawn from D_wo(h) = G1(wo) max(0, wo·h) D(h)/cos θo by Heitz
///   2018 ("Sampling the GGX distribution of visible normals", listing 1); the pdf of wi is
///   D_wo(h)/(4 wo·h).
///
/// It gives no [`brdf::LobeHint`]; `isotropic` says what [`Brdf::is_isotropic`] answers (a
/// user may well not say it).
#[derive(Clone, Copy, Debug)]
pub struct UserGgx {
    /// α along x.
    pub alpha_x: f64,
    /// α along y.
    pub alpha_y: f64,
    /// What `is_isotropic` answers.
    pub isotropic: bool,
}

impl UserGgx {
    /// The isotropic GGX of width α, saying it is isotropic.
    pub fn isotropic(alpha: f64) -> Self {
        UserGgx { alpha_x: alpha, alpha_y: alpha, isotropic: true }
    }

    fn d(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let e = (h.x / ax).powi(2) + (h.y / ay).powi(2) + h.z * h.z;
        1.0 / (PI * ax * ay * e * e)
    }

    fn lambda(&self, w: DVec3) -> f64 {
        let t = ((self.alpha_x * w.x).powi(2) + (self.alpha_y * w.y).powi(2)) / (w.z * w.z);
        0.5 * ((1.0 + t).sqrt() - 1.0)
    }

    fn g1(&self, w: DVec3) -> f64 {
        1.0 / (1.0 + self.lambda(w))
    }
}

impl Brdf for UserGgx {
    fn name(&self) -> String {
        format!("user GGX (αx = {}, αy = {}, no hint)", self.alpha_x, self.alpha_y)
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let g2 = 1.0 / (1.0 + self.lambda(wi) + self.lambda(wo));
        // A direction so close to the horizon that Λ overflows is masked entirely: f = 0 there,
        // where D G2 / (4 cos θi cos θo) would be 0/0 (the fix `verify`'s grazing pairs ask of
        // the textbook formula).
        if g2 == 0.0 {
            return Rgb::ZERO;
        }
        let h = (wi + wo).normalize();
        Rgb::splat(self.d(h) * g2 / (4.0 * wi.z * wo.z))
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let vh = DVec3::new(ax * wo.x, ay * wo.y, wo.z).normalize();
        let lensq = vh.x * vh.x + vh.y * vh.y;
        let t1 = if lensq > 0.0 { DVec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt() } else { DVec3::X };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let phi = TAU * u.y;
        let (p1, p2) = (r * phi.cos(), r * phi.sin());
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * p2;
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * vh;
        let h = DVec3::new(ax * nh.x, ay * nh.y, nh.z.max(0.0)).normalize();
        let wi = 2.0 * wo.dot(h) * h - wo;
        if wi.z <= 0.0 {
            return None;
        }
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        // wo masked entirely (Λ overflowed at a grazing wo): no visible normal.
        let g1 = self.g1(wo);
        if g1 == 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        let wo_h = wo.dot(h);
        if wo_h <= 0.0 {
            return 0.0;
        }
        // D_wo(h) / (4 wo·h) = G1(wo) D(h) / (4 cos θo).
        g1 * self.d(h) / (4.0 * wo.z)
    }

    fn is_isotropic(&self) -> bool {
        self.isotropic
    }
}

/// Phong f = (n+2)/(2π) max(0, R·wi)ⁿ (R the mirror direction of wo), energy normalized as in
/// Lafortune & Willems 1994, sampled by the cosⁿ lobe around R — without a hint.
#[derive(Clone, Copy, Debug)]
pub struct UserPhong {
    /// The exponent n.
    pub exponent: f64,
}

impl Brdf for UserPhong {
    fn name(&self) -> String {
        format!("user Phong (n = {}, no hint)", self.exponent)
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let r = DVec3::new(-wo.x, -wo.y, wo.z);
        let c = r.dot(wi).max(0.0);
        Rgb::splat((self.exponent + 2.0) * 0.5 * FRAC_1_PI * c.powf(self.exponent))
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let r = DVec3::new(-wo.x, -wo.y, wo.z);
        let wi = PhongLobe::new(self.exponent).sample(r, u);
        if wi.z <= 0.0 {
            return None;
        }
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        PhongLobe::new(self.exponent).pdf(DVec3::new(-wo.x, -wo.y, wo.z), wi)
    }

    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong n (energy normalized, as [`UserPhong`]) with its lobe written as
/// exp(ln C + n ln cos α), as a user avoiding `powf` may write it, and its pdf as
/// (n+1)/(2π) cosⁿ α: both exact, but cosⁿ α underflows to 0 about 6 units of n ln cos α
/// before exp(ln C + n ln cos α) does, so far out in the lobe (α ≈ 70° at n = 1000) f·cos θi
/// is a subnormal (~1e-322) where the pdf is 0 — rounding, not a hole in the support.
#[derive(Clone, Copy, Debug)]
pub struct LogFormPhong {
    /// The exponent n.
    pub exponent: f64,
}

impl LogFormPhong {
    fn lobe(&self, wi: DVec3, wo: DVec3) -> Option<f64> {
        let c = DVec3::new(-wo.x, -wo.y, wo.z).dot(wi);
        (wi.z > 0.0 && wo.z > 0.0 && c > 0.0).then_some(c)
    }
}

impl Brdf for LogFormPhong {
    fn name(&self) -> String {
        format!("user Phong (n = {}, exp-log form, no hint)", self.exponent)
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        let Some(c) = self.lobe(wi, wo) else { return Rgb::ZERO };
        let ln_scale = ((self.exponent + 2.0) * 0.5 * FRAC_1_PI).ln();
        Rgb::splat((ln_scale + self.exponent * c.ln()).exp())
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = PhongLobe::new(self.exponent).sample(DVec3::new(-wo.x, -wo.y, wo.z), u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        match self.lobe(wi, wo) {
            Some(c) => (self.exponent + 1.0) * 0.5 * FRAC_1_PI * c.powf(self.exponent),
            None => 0.0,
        }
    }

    fn is_isotropic(&self) -> bool {
        true
    }
}
