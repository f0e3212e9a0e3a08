//! The diffuse term of the Disney principled BRDF (Burley 2012).

use std::f64::consts::FRAC_1_PI;

use glam::{DVec2, DVec3};

use crate::error::{BrdfError, check_colour, check_in_range};
use crate::{Brdf, BrdfSample, Rgb};

/// Burley's diffuse BRDF (Burley, "Physically-Based Shading at Disney", SIGGRAPH 2012 course
/// notes, §5.3): with the roughness r ∈ [0, 1] and cos θd = wi·h = √((1 + wi·wo)/2),
///
/// f = ρ/π (1 + (F_D90 − 1)(1 − cos θi)⁵) (1 + (F_D90 − 1)(1 − cos θo)⁵),
/// F_D90 = 1/2 + 2 r cos²θd.
///
/// Reciprocal and isotropic; sampled cosine-weighted (pdf cos θi/π). Its albedo has closed
/// forms at the two ends of the hemisphere (derived in crates/verify/tests/classic_models.rs
/// from ∫₀¹ μᵃ (1 − μ)⁵ dμ = B(a+1, 6)): with ρ = 1,
/// ρ(0°) = 1 + (r − 1/2)/21 + r/84 and, writing a = 1/2 + r,
/// ρ(90°) = a + (a² − a)/21 + 11 r²/504. The first exceeds 1 for r > 0.4 (1.0357 at r = 1),
/// the second for r > 0.495 (1.5575 at r = 1): the term does not conserve energy.
///
/// ```
/// use brdf::{Brdf, Burley, Rgb};
/// use glam::DVec3;
/// let m = Burley::new(0.5, Rgb::ONE).unwrap();
/// // At normal incidence and normal viewing both Schlick factors are 1: f = ρ/π.
/// assert!((m.eval(DVec3::Z, DVec3::Z).0[0] - 1.0 / std::f64::consts::PI).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burley {
    roughness: f64,
    albedo: Rgb,
}

impl Burley {
    /// Burley's diffuse term with roughness r ∈ [0, 1] and base colour ρ ≥ 0.
    pub fn new(roughness: f64, albedo: Rgb) -> Result<Self, BrdfError> {
        let roughness =
            check_in_range("Burley", "roughness", roughness, (0.0, 1.0), "must be in [0, 1]")?;
        Ok(Burley { roughness, albedo: check_colour("Burley", "albedo", albedo)? })
    }

    /// The roughness r.
    pub fn roughness(&self) -> f64 {
        self.roughness
    }
}

impl Brdf for Burley {
    fn name(&self) -> String {
        format!("Burley(r = {}, ρ = {})", self.roughness, super::short_colour(self.albedo))
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let cos2_d = 0.5 * (1.0 + wi.dot(wo));
        let f90 = 0.5 + 2.0 * self.roughness * cos2_d;
        let schlick = |c: f64| {
            let m = 1.0 - c;
            let m2 = m * m;
            1.0 + (f90 - 1.0) * m2 * m2 * m
        };
        self.albedo * (FRAC_1_PI * schlick(wi.z) * schlick(wo.z))
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        super::cosine_sampled::sample(self, wo, u)
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        super::cosine_sampled::pdf(wi, wo)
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
    use super::*;
    use crate::geometry::spherical_direction;

    #[test]
    fn grazing_retro_reflection_is_f_d90_squared() {
        // wi = wo at grazing: cos θd = 1, both Schlick factors F_D90.
        let m = Burley::new(1.0, Rgb::ONE).unwrap();
        let w = spherical_direction(std::f64::consts::FRAC_PI_2 - 1e-9, 0.3);
        let f = m.eval(w, w).0[0];
        assert!((f - 2.5 * 2.5 * FRAC_1_PI).abs() < 1e-7, "{f}");
    }

    #[test]
    fn invalid_parameters_are_errors_naming_the_field() {
        for r in [-0.5, 2.0, f64::NAN] {
            let e = Burley::new(r, Rgb::ONE).unwrap_err();
            assert!(e.to_string().starts_with("Burley: `roughness`"), "{e}");
        }
        assert!(Burley::new(0.5, Rgb::splat(f64::INFINITY)).is_err());
    }
}
