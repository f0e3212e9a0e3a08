//! The Blinn–Phong BRDF: a cosⁿ lobe of the half vector.

use std::f64::consts::{FRAC_1_PI, PI};

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use super::half_vector::{half_vector, incident_pdf, reflect_through};
use crate::error::{BrdfError, check_colour, check_non_negative};
use crate::geometry::reflect_about_normal;
use crate::warp::PhongLobe;
use crate::{Brdf, BrdfSample, LobeHint, Rgb};

/// Which constant C multiplies the Blinn–Phong lobe `(n·h)ⁿ`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum BlinnPhongNormalization {
    /// The constant that makes the albedo exactly 1 at normal incidence,
    /// `C = (n+2)(n+4) / (8π (n + 2^(−n/2)))` (derived in [`BlinnPhong`]'s documentation).
    #[default]
    Exact,
    /// The popular `C = (n+8)/(8π)` (Akenine-Möller, Haines & Hoffman, *Real-Time Rendering*,
    /// 3rd ed., 2008, §7.6), an approximation of the exact constant for large n that is
    /// `2/(8π)` too large: the albedo at normal incidence is
    /// `(n+8)(n + 2^(−n/2)) / ((n+2)(n+4)) > 1` for every n > 0.
    Approximate,
    /// An explicit constant, to test one's own normalization.
    Constant(f64),
}

impl BlinnPhongNormalization {
    /// The constant C for exponent `n`.
    pub fn constant(self, n: f64) -> f64 {
        match self {
            BlinnPhongNormalization::Exact => exact_constant(n),
            BlinnPhongNormalization::Approximate => (n + 8.0) / (8.0 * PI),
            BlinnPhongNormalization::Constant(c) => c,
        }
    }

    /// The constant as a formula, for reports.
    pub fn describe(self) -> String {
        match self {
            BlinnPhongNormalization::Exact => "(n+2)(n+4)/(8π(n+2^(-n/2)))".into(),
            BlinnPhongNormalization::Approximate => "(n+8)/(8π)".into(),
            BlinnPhongNormalization::Constant(c) => format!("{c}"),
        }
    }
}

/// `(n+2)(n+4) / (8π (n + 2^(−n/2)))`, the constant whose albedo at normal incidence is 1.
pub fn exact_constant(n: f64) -> f64 {
    (n + 2.0) * (n + 4.0) / (8.0 * PI * (n + (-0.5 * n).exp2()))
}

/// The albedo at normal incidence of `(n·h)ⁿ` with constant C = 1, in closed form:
/// `8π (n + 2^(−n/2)) / ((n+2)(n+4))` (so that C·this is the albedo of any constant C).
pub fn normal_incidence_albedo_per_unit_constant(n: f64) -> f64 {
    exact_constant(n).recip()
}

/// The Blinn–Phong BRDF (Blinn, "Models of Light Reflection for Computer Synthesized Pictures",
/// SIGGRAPH 1977): `f_r(wi, wo) = ks · C · (n·h)ⁿ`, h = (wi + wo)/‖wi + wo‖, 0 when either
/// direction is below the horizon. Reciprocal (h is symmetric in wi and wo) and isotropic.
///
/// # The exact normalization
///
/// At normal incidence (wo = n) the half vector of wi = (θ, φ) is at θ/2, so with C = 1
///
/// ρ = 2π ∫₀^{π/2} cosⁿ(θ/2) cos θ sin θ dθ.
///
/// With t = θ/2 (dθ = 2 dt, cos θ = 2cos²t − 1, sin θ = 2 sin t cos t) and then x = cos t
/// (x from 1 to 1/√2):
///
/// ρ = 8π ∫_{1/√2}^{1} x^{n+1} (2x² − 1) dx = 8π [2x^{n+4}/(n+4) − x^{n+2}/(n+2)]_{1/√2}^{1}
///   = 8π [n/((n+2)(n+4)) + 2^{−n/2}/((n+2)(n+4))] = 8π (n + 2^{−n/2}) / ((n+2)(n+4)),
///
/// so `C = (n+2)(n+4) / (8π (n + 2^{−n/2}))` makes ρ(normal) = 1 (n = 0 gives 1/π, the
/// Lambertian). The verifier checks it by integration (crates/verify/tests/classic_models.rs),
/// and finds that the albedo falls away from normal incidence, so the exact constant
/// conserves energy everywhere.
///
/// # Sampling
///
/// The half vector is drawn from the cosⁿ lobe around the normal, p_h = (n+1)/(2π) (n·h)ⁿ
/// ([`PhongLobe`]), and wi = 2 (wo·h) h − wo, so p(wi) = p_h / (4 wo·h); draws below the
/// horizon fail. The weight is f cos θi / p = ks C 8π (wo·h) cos θi / (n+1).
///
/// ```
/// use brdf::{BlinnPhong, BlinnPhongNormalization, Brdf, Rgb};
/// use glam::DVec3;
/// let m = BlinnPhong::new(20.0, Rgb::ONE, BlinnPhongNormalization::Exact).unwrap();
/// // At the mirror configuration h = n and f = C.
/// let c = brdf::models::blinn_phong::exact_constant(20.0);
/// assert!((m.eval(DVec3::Z, DVec3::Z).0[0] - c).abs() < 1e-14);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlinnPhong {
    exponent: f64,
    specular: Rgb,
    normalization: BlinnPhongNormalization,
    /// ks · C
    scale: Rgb,
    lobe: PhongLobe,
}

impl BlinnPhong {
    /// The Blinn–Phong BRDF with exponent `n ≥ 0`, specular colour `ks ≥ 0` and a
    /// normalization.
    pub fn new(
        exponent: f64,
        specular: Rgb,
        normalization: BlinnPhongNormalization,
    ) -> Result<Self, BrdfError> {
        let n = check_non_negative("BlinnPhong", "exponent", exponent)?;
        let ks = check_colour("BlinnPhong", "specular", specular)?;
        if let BlinnPhongNormalization::Constant(c) = normalization {
            check_non_negative("BlinnPhong", "normalization", c)?;
        }
        let c = normalization.constant(n);
        Ok(BlinnPhong {
            exponent: n,
            specular: ks,
            normalization,
            scale: ks * c,
            lobe: PhongLobe::new(n),
        })
    }

    /// The exponent n.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// The normalization.
    pub fn normalization(&self) -> BlinnPhongNormalization {
        self.normalization
    }

    /// The constant C.
    pub fn constant(&self) -> f64 {
        self.normalization.constant(self.exponent)
    }

    /// f and the density of `wi` together (one power of n·h serves both).
    fn eval_and_pdf(&self, wi: DVec3, wo: DVec3) -> (Rgb, f64) {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return (Rgb::ZERO, 0.0);
        }
        let Some((h, cos_d)) = half_vector(wi, wo) else { return (Rgb::ZERO, 0.0) };
        let lobe = if h.z > 0.0 { h.z.powf(self.exponent) } else { 0.0 };
        let h_pdf = (self.exponent + 1.0) * 0.5 * FRAC_1_PI * lobe;
        (self.scale * lobe, incident_pdf(h_pdf, cos_d))
    }
}

impl Brdf for BlinnPhong {
    fn name(&self) -> String {
        let ks = if self.specular == Rgb::ONE {
            String::new()
        } else {
            format!(", ks = {}", super::short_colour(self.specular))
        };
        format!("BlinnPhong(n = {}, C = {}{ks})", self.exponent, self.normalization.describe())
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.eval_and_pdf(wi, wo).0
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = reflect_through(wo, self.lobe.sample_local(u))?;
        // Value and density from wi itself, so that they agree with `eval` and `pdf` to the
        // last bit (the drawn h and the h of wi + wo differ by rounding, much more than that
        // where wi + wo nearly cancels at grazing angles).
        let (f, pdf) = self.eval_and_pdf(wi, wo);
        BrdfSample::from_eval(wi, pdf, f * wi.z)
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.eval_and_pdf(wi, wo).1
    }

    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        // A tilt δ of h moves wi by about 2δ: the lobe of wi is twice as wide as cosⁿ's.
        let half = LobeHint::cosine_power(reflect_about_normal(wo), self.exponent);
        Some(LobeHint { width: (2.0 * half.width).min(std::f64::consts::FRAC_PI_2), ..half })
    }

    fn is_isotropic(&self) -> bool {
        true
    }

    /// Its value depends on φi − φo only through cos(φi − φo) (or wi·wo).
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
    fn constants_are_the_closed_forms() {
        assert!((exact_constant(0.0) - FRAC_1_PI).abs() < 1e-16);
        // n = 2: 4·6/(8π(2 + 1/2)) = 24/(20π).
        assert!((exact_constant(2.0) - 24.0 / (20.0 * PI)).abs() < 1e-15);
        assert_eq!(BlinnPhongNormalization::Approximate.constant(8.0), 16.0 / (8.0 * PI));
        assert_eq!(BlinnPhongNormalization::Constant(0.5).constant(8.0), 0.5);
        // The approximation is larger than the exact constant for n > 0.
        for n in [1.0, 10.0, 100.0, 1e4] {
            assert!(BlinnPhongNormalization::Approximate.constant(n) > exact_constant(n));
        }
    }

    /// ρ(normal) = C · 2π ∫ cosⁿ(θ/2) cos θ sin θ dθ by a fine midpoint rule in θ: the closed
    /// form of the derivation, from the integral it starts from.
    #[test]
    fn normal_incidence_integral_matches_the_derivation() {
        for n in [0.0, 1.0, 3.5, 20.0, 200.0] {
            let m = 200_000;
            let d = std::f64::consts::FRAC_PI_2 / m as f64;
            let sum: f64 = (0..m)
                .map(|i| {
                    let t = (i as f64 + 0.5) * d;
                    (t / 2.0).cos().powf(n) * t.cos() * t.sin() * d
                })
                .sum();
            let closed = normal_incidence_albedo_per_unit_constant(n);
            assert!((TAU * sum / closed - 1.0).abs() < 1e-8, "n = {n}: {} vs {closed}", TAU * sum);
        }
    }

    #[test]
    fn sample_is_consistent_with_eval_and_pdf() {
        let m =
            BlinnPhong::new(40.0, Rgb::new(0.9, 0.5, 0.2), BlinnPhongNormalization::Exact).unwrap();
        let wo = spherical_direction(1.0, 0.4);
        let mut drawn = 0;
        for i in 0..200 {
            let u = DVec2::new((i as f64 + 0.5) / 200.0, (i as f64 * 0.618_034).fract());
            let Some(s) = m.sample(wo, u) else { continue };
            drawn += 1;
            assert!((s.pdf - m.pdf(s.wi, wo)).abs() <= 1e-12 * s.pdf);
            let w = m.eval_cos(s.wi, wo) / s.pdf;
            assert!((s.weight - w).max_channel().abs() <= 1e-12 * w.max_channel());
        }
        assert!(drawn > 150, "{drawn}");
        assert!(
            (m.eval(wo, spherical_direction(0.3, 2.0)) - m.eval(spherical_direction(0.3, 2.0), wo))
                .max_channel()
                .abs()
                < 1e-15
        );
    }

    #[test]
    fn invalid_parameters_are_errors_naming_the_field() {
        let e = BlinnPhong::new(-1.0, Rgb::ONE, BlinnPhongNormalization::Exact).unwrap_err();
        assert!(e.to_string().starts_with("BlinnPhong: `exponent`"), "{e}");
        let e = BlinnPhong::new(1.0, Rgb::ONE, BlinnPhongNormalization::Constant(f64::NAN))
            .unwrap_err();
        assert!(e.to_string().starts_with("BlinnPhong: `normalization`"), "{e}");
        assert!(BlinnPhong::new(1.0, Rgb::splat(-0.5), BlinnPhongNormalization::Exact).is_err());
    }
}
