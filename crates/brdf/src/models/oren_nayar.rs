//! The Oren–Nayar BRDF of rough diffuse surfaces: the full model with its inter-reflection term,
//! and the qualitative one.

use std::f64::consts::{FRAC_1_PI, FRAC_2_PI, PI};

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::{BrdfError, check_colour, check_in_range};
use crate::{Brdf, BrdfSample, Rgb};

/// Which of Oren & Nayar's two models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum OrenNayarVariant {
    /// The full model: the direct term with C1, C2, C3 and the inter-reflection term.
    #[default]
    Full,
    /// The qualitative model: A + B max(0, cos(φi − φo)) sin α tan β.
    Qualitative,
}

impl OrenNayarVariant {
    /// The variant's name as specs spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            OrenNayarVariant::Full => "Full",
            OrenNayarVariant::Qualitative => "Qualitative",
        }
    }
}

/// The Oren–Nayar BRDF (Oren & Nayar, "Generalization of Lambert's Reflectance Model",
/// SIGGRAPH 1994), for a surface of V-cavities whose facet slopes have standard deviation σ
/// (**given in degrees** in specs and to [`OrenNayar::new`], used in radians in the formulas),
/// each facet Lambertian with albedo ρ. With α = max(θi, θo), β = min(θi, θo) and
/// Δφ = φi − φo:
///
/// - `Qualitative` (eq. 30): f = ρ/π (A + B max(0, cos Δφ) sin α tan β),
///   A = 1 − 0.5 σ²/(σ² + 0.33), B = 0.45 σ²/(σ² + 0.09);
/// - `Full` (eqs. 26–29): f = L1 + L2 with
///   L1 = ρ/π [C1 + cos Δφ C2 tan β + (1 − |cos Δφ|) C3 tan((α + β)/2)],
///   C1 = 1 − 0.5 σ²/(σ² + 0.33),
///   C2 = 0.45 σ²/(σ² + 0.09) sin α if cos Δφ ≥ 0, else 0.45 σ²/(σ² + 0.09) (sin α − (2β/π)³),
///   C3 = 0.125 σ²/(σ² + 0.09) (4αβ/π²)²,
///   L2 = 0.17 ρ²/π σ²/(σ² + 0.13) [1 − cos Δφ (2β/π)²] (the inter-reflection term).
///
/// Both are reciprocal (α, β and Δφ are symmetric in wi and wo) and reduce to the Lambertian
/// ρ/π at σ = 0. At normal incidence β = 0, so the albedo is ρA (qualitative) and
/// ρ C1 + 0.17 ρ² σ²/(σ² + 0.13) (full) in closed form. Sampled cosine-weighted (pdf cos θi/π).
///
/// ```
/// use brdf::{Brdf, OrenNayar, OrenNayarVariant, Rgb};
/// use glam::DVec3;
/// // σ = 0 is the Lambertian.
/// let m = OrenNayar::new(0.0, Rgb::splat(0.8), OrenNayarVariant::Full).unwrap();
/// let wi = brdf::geometry::spherical_direction(1.0, 2.0);
/// assert!((m.eval(wi, DVec3::Z).0[0] - 0.8 / std::f64::consts::PI).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrenNayar {
    sigma_deg: f64,
    albedo: Rgb,
    variant: OrenNayarVariant,
    /// σ² in radians².
    s2: f64,
}

impl OrenNayar {
    /// The model with slope deviation `sigma_deg` ∈ [0°, 90°] and facet albedo ρ ≥ 0.
    pub fn new(sigma_deg: f64, albedo: Rgb, variant: OrenNayarVariant) -> Result<Self, BrdfError> {
        let sigma_deg = check_in_range(
            "OrenNayar",
            "sigma",
            sigma_deg,
            (0.0, 90.0),
            "must be in [0, 90] (degrees)",
        )?;
        let albedo = check_colour("OrenNayar", "albedo", albedo)?;
        let s = sigma_deg.to_radians();
        Ok(OrenNayar { sigma_deg, albedo, variant, s2: s * s })
    }

    /// σ in degrees.
    pub fn sigma_degrees(&self) -> f64 {
        self.sigma_deg
    }

    /// The variant.
    pub fn variant(&self) -> OrenNayarVariant {
        self.variant
    }

    /// The qualitative model's A and B (A is also the full model's C1).
    pub fn qualitative_coefficients(&self) -> (f64, f64) {
        (1.0 - 0.5 * self.s2 / (self.s2 + 0.33), 0.45 * self.s2 / (self.s2 + 0.09))
    }
}

/// θ of a unit upper-hemisphere vector, accurate near the pole and the horizon.
fn polar(w: DVec3) -> f64 {
    (w.x * w.x + w.y * w.y).sqrt().atan2(w.z)
}

/// cos(φi − φo), 0 when either direction is at the pole (where every term it multiplies
/// vanishes with sin θ or tan β).
fn cos_delta_phi(wi: DVec3, wo: DVec3) -> f64 {
    let (a, b) = ((wi.x * wi.x + wi.y * wi.y).sqrt(), (wo.x * wo.x + wo.y * wo.y).sqrt());
    if a == 0.0 || b == 0.0 {
        return 0.0;
    }
    ((wi.x * wo.x + wi.y * wo.y) / (a * b)).clamp(-1.0, 1.0)
}

impl Brdf for OrenNayar {
    fn name(&self) -> String {
        format!(
            "OrenNayar(σ = {}°, ρ = {}, {})",
            self.sigma_deg,
            super::short_colour(self.albedo),
            self.variant.as_str()
        )
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let (ti, to) = (polar(wi), polar(wo));
        let (alpha, beta) = (ti.max(to), ti.min(to));
        let c = cos_delta_phi(wi, wo);
        let s2 = self.s2;
        match self.variant {
            OrenNayarVariant::Qualitative => {
                let (a, b) = self.qualitative_coefficients();
                self.albedo * (FRAC_1_PI * (a + b * c.max(0.0) * alpha.sin() * beta.tan()))
            }
            OrenNayarVariant::Full => {
                let c1 = 1.0 - 0.5 * s2 / (s2 + 0.33);
                let b2 = FRAC_2_PI * beta;
                let c2 = 0.45 * s2 / (s2 + 0.09)
                    * if c >= 0.0 { alpha.sin() } else { alpha.sin() - b2 * b2 * b2 };
                let ab = 4.0 * alpha * beta / (PI * PI);
                let c3 = 0.125 * s2 / (s2 + 0.09) * ab * ab;
                let direct =
                    c1 + c * c2 * beta.tan() + (1.0 - c.abs()) * c3 * (0.5 * (alpha + beta)).tan();
                let inter = 0.17 * s2 / (s2 + 0.13) * (1.0 - c * b2 * b2);
                (self.albedo * direct + self.albedo * self.albedo * inter) * FRAC_1_PI
            }
        }
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        super::cosine_sampled::sample(self, wo, u)
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        super::cosine_sampled::pdf(wi, wo)
    }

    fn incident_grid(&self, wo: DVec3) -> Option<crate::IncidentGrid> {
        Some(super::kinks::kink_grid(wo, true))
    }

    fn pdf_grid(&self, _wo: DVec3) -> Option<crate::IncidentGrid> {
        // The density is the smooth cos θi/π.
        None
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
    fn sigma_zero_is_lambertian_for_both_variants() {
        for v in [OrenNayarVariant::Full, OrenNayarVariant::Qualitative] {
            let m = OrenNayar::new(0.0, Rgb::splat(0.6), v).unwrap();
            for (a, b) in [((0.2, 0.1), (1.3, 2.0)), ((1.4, 0.0), (1.5, 0.1))] {
                let f = m.eval(spherical_direction(a.0, a.1), spherical_direction(b.0, b.1));
                assert!((f.0[0] - 0.6 * FRAC_1_PI).abs() < 1e-16, "{v:?}");
            }
        }
    }

    #[test]
    fn full_and_qualitative_agree_at_normal_incidence_up_to_the_inter_reflection_term() {
        let (sigma, rho) = (30.0f64, 0.7);
        let full = OrenNayar::new(sigma, Rgb::splat(rho), OrenNayarVariant::Full).unwrap();
        let q = OrenNayar::new(sigma, Rgb::splat(rho), OrenNayarVariant::Qualitative).unwrap();
        let wi = spherical_direction(0.9, 1.0);
        let s2 = sigma.to_radians().powi(2);
        let diff = full.eval(wi, DVec3::Z).0[0] - q.eval(wi, DVec3::Z).0[0];
        assert!((diff - 0.17 * rho * rho * s2 / (s2 + 0.13) * FRAC_1_PI).abs() < 1e-15);
    }

    #[test]
    fn reciprocal() {
        for v in [OrenNayarVariant::Full, OrenNayarVariant::Qualitative] {
            let m = OrenNayar::new(40.0, Rgb::new(0.9, 0.5, 0.1), v).unwrap();
            let (a, b) = (spherical_direction(0.4, 0.3), spherical_direction(1.3, 2.9));
            assert_eq!(m.eval(a, b), m.eval(b, a));
        }
    }

    #[test]
    fn invalid_parameters_are_errors_naming_the_field() {
        for s in [-1.0, f64::NAN, 91.0] {
            let e = OrenNayar::new(s, Rgb::ONE, OrenNayarVariant::Full).unwrap_err();
            assert!(e.to_string().starts_with("OrenNayar: `sigma`"), "{e}");
        }
        let e = OrenNayar::new(10.0, Rgb::splat(-1.0), OrenNayarVariant::Full).unwrap_err();
        assert!(e.to_string().starts_with("OrenNayar: `albedo[0]`"), "{e}");
    }
}
