//! The energy-preserving Oren–Nayar BRDF (EON) of the OpenPBR specification.

use std::f64::consts::{FRAC_1_PI, PI};

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::error::{BrdfError, check_in_range, check_unit_colour};
use crate::{Brdf, BrdfSample, Rgb};

/// 1/2 − 2/(3π), Fujii's constant in A = 1/(1 + c₁ r).
const C1: f64 = 0.5 - 2.0 / (3.0 * PI);
/// 2/3 − 28/(15π), in the average albedo Ē = A (1 + c₂ r).
const C2: f64 = 2.0 / 3.0 - 28.0 / (15.0 * PI);

/// How EON's compensation term gets the directional albedo E_FON(μ) of its single-scattering
/// lobe.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EonAlbedo {
    /// Fujii's closed form (exact): `E(μ) = A + (B/π) G(μ)` with
    /// `G = sin θ (θ − sin θ cos θ) + (2/3) (tan θ (1 − sin³θ) − sin θ)`.
    #[default]
    Exact,
    /// The paper's polynomial fit (Portsmouth et al., Listing 1, `E_FON_approx`):
    /// `E(μ) = (1 + r G̃(μ)) / (1 + c₁ r)`, `G̃ = m (g₁ + m (g₂ + m (g₃ + m g₄)))`, m = 1 − μ,
    /// quoted as accurate to 0.1 %.
    Fit,
}

impl EonAlbedo {
    /// The name as specs spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            EonAlbedo::Exact => "Exact",
            EonAlbedo::Fit => "Fit",
        }
    }
}

/// The energy-preserving Oren–Nayar BRDF (Portsmouth, Kutz & Hill, "EON: A Practical
/// Energy-Preserving Rough Diffuse BRDF", JCGT 14(1), 2025; the diffuse base of the OpenPBR
/// Surface specification), with roughness r ∈ [0, 1] (Fujii's σ, dimensionless — *not* the
/// slope angle of [`crate::OrenNayar`]) and single-scattering albedo ρ ∈ [0, 1]:
///
/// - the single-scattering lobe (Fujii's "improved Oren–Nayar", FON):
///   f_ss = ρ/π A (1 + r s/t), A = 1/(1 + c₁ r), s = wi·wo − μi μo, s/t = s / max(μi, μo) when
///   s > 0 and s otherwise, c₁ = 1/2 − 2/(3π);
/// - the energy-compensation lobe: f_ms = ρ_ms/π (1 − E(μo)) (1 − E(μi)) / (1 − Ē), with
///   E the directional albedo of FON's shape at ρ = 1 ([`EonAlbedo`]), Ē = A (1 + c₂ r) its
///   cosine-weighted average, c₂ = 2/3 − 28/(15π), ρ_ms = ρ² Ē / (1 − ρ (1 − Ē)).
///
/// With the exact E the albedo is ρ E(μo) + ρ_ms (1 − E(μo)) in closed form: exactly 1 at
/// ρ = 1 (the white furnace), below 1 for ρ < 1. The equations were found through the search
/// tool in code quoting the paper's Listing 1 (the `f_EON`, `E_FON_exact` and `E_FON_approx`
/// functions of the paper's reference implementation and of MaterialX's
/// `mx_oren_nayar_compensated_diffuse`). Reciprocal and isotropic. Sampled cosine-weighted
/// (the paper's CLTC sampling is not implemented): pdf cos θi/π.
///
/// ```
/// use brdf::{Brdf, Eon, EonAlbedo, Rgb};
/// use glam::DVec3;
/// // r = 0 is the Lambertian.
/// let m = Eon::new(0.0, Rgb::splat(0.5), EonAlbedo::Exact).unwrap();
/// let wi = brdf::geometry::spherical_direction(0.7, 1.0);
/// assert!((m.eval(wi, DVec3::Z).0[0] - 0.5 / std::f64::consts::PI).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eon {
    roughness: f64,
    albedo: Rgb,
    directional_albedo: EonAlbedo,
    /// A = 1/(1 + c₁ r)
    a: f64,
    /// Ē
    average: f64,
    /// ρ_ms / (π (1 − Ē)), per channel (0 when Ē = 1, i.e. r = 0).
    ms_scale: Rgb,
}

impl Eon {
    /// EON with roughness r ∈ [0, 1] and albedo ρ ∈ [0, 1].
    pub fn new(
        roughness: f64,
        albedo: Rgb,
        directional_albedo: EonAlbedo,
    ) -> Result<Self, BrdfError> {
        let r = check_in_range("Eon", "roughness", roughness, (0.0, 1.0), "must be in [0, 1]")?;
        let albedo = check_unit_colour("Eon", "albedo", albedo)?;
        let a = 1.0 / (1.0 + C1 * r);
        let average = a * (1.0 + C2 * r);
        let ms = albedo.map(|rho| {
            let loss = 1.0 - average;
            if loss <= 0.0 {
                return 0.0;
            }
            rho * rho * average / (1.0 - rho * loss) / (PI * loss)
        });
        Ok(Eon { roughness: r, albedo, directional_albedo, a, average, ms_scale: ms })
    }

    /// The roughness r.
    pub fn roughness(&self) -> f64 {
        self.roughness
    }

    /// The albedo ρ.
    pub fn albedo(&self) -> Rgb {
        self.albedo
    }

    /// Ē, the cosine-weighted average of E over the hemisphere.
    pub fn average_albedo(&self) -> f64 {
        self.average
    }

    /// E(μ), the directional albedo of the single-scattering lobe at ρ = 1, as the model
    /// computes it (exact or fitted).
    pub fn single_scattering_albedo(&self, mu: f64) -> f64 {
        match self.directional_albedo {
            EonAlbedo::Exact => fujii_albedo(mu, self.roughness),
            EonAlbedo::Fit => fitted_albedo(mu, self.roughness),
        }
    }

    /// The albedo ρ E(μo) + ρ_ms (1 − E(μo)) the model has when E is exact (the closed form
    /// the verifier's integral is compared with).
    pub fn closed_form_albedo(&self, mu_o: f64) -> Rgb {
        let e = fujii_albedo(mu_o, self.roughness);
        let loss = 1.0 - self.average;
        self.albedo.map(|rho| {
            let rho_ms =
                if loss > 0.0 { rho * rho * self.average / (1.0 - rho * loss) } else { 0.0 };
            rho * e + rho_ms * (1.0 - e)
        })
    }
}

/// Fujii's exact directional albedo of the FON lobe at ρ = 1:
/// E(μ) = A + (B/π) [sin θ (θ − sin θ cos θ) + (2/3) (tan θ (1 − sin³θ) − sin θ)], B = r A,
/// with tan θ (1 − sin³θ) written as sin θ cos θ (1 + s + s²)/(1 + s) (s = sin θ) so that it
/// stays finite at the horizon.
pub fn fujii_albedo(mu: f64, r: f64) -> f64 {
    let a = 1.0 / (1.0 + C1 * r);
    let c = mu.clamp(0.0, 1.0);
    let s = (1.0 - c * c).max(0.0).sqrt();
    let theta = s.atan2(c);
    // (1 − s³)/c = c (1 + s + s²)/(1 + s), since 1 − s = c²/(1 + s).
    let tan_term = s * c * (1.0 + s + s * s) / (1.0 + s);
    let g = s * (theta - s * c) + 2.0 / 3.0 * (tan_term - s);
    a + r * a * FRAC_1_PI * g
}

/// The paper's fit of E (Listing 1's `E_FON_approx`).
pub fn fitted_albedo(mu: f64, r: f64) -> f64 {
    const G: [f64; 4] = [0.057_108_528_9, 0.491_881_867, -0.332_181_442, 0.071_442_995_3];
    let m = 1.0 - mu.clamp(0.0, 1.0);
    let g_over_pi = m * (G[0] + m * (G[1] + m * (G[2] + m * G[3])));
    (1.0 + r * g_over_pi) / (1.0 + C1 * r)
}

impl Brdf for Eon {
    fn name(&self) -> String {
        let fit = match self.directional_albedo {
            EonAlbedo::Exact => "",
            EonAlbedo::Fit => ", E fitted",
        };
        format!("Eon(r = {}, ρ = {}{fit})", self.roughness, super::short_colour(self.albedo))
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let (mi, mo) = (wi.z, wo.z);
        let s = wi.dot(wo) - mi * mo;
        let s_over_t = if s > 0.0 { s / mi.max(mo) } else { s };
        let single = self.albedo * (FRAC_1_PI * self.a * (1.0 + self.roughness * s_over_t));
        let (ei, eo) = (self.single_scattering_albedo(mi), self.single_scattering_albedo(mo));
        single + self.ms_scale * ((1.0 - eo) * (1.0 - ei))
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

    /// Ē = 2 ∫₀¹ E(μ) μ dμ: the closed form A (1 + c₂ r) against a midpoint rule of Fujii's E.
    #[test]
    fn average_albedo_is_the_cosine_weighted_mean_of_the_exact_albedo() {
        for r in [0.0, 0.3, 1.0] {
            let m = 200_000;
            let mean: f64 = (0..m)
                .map(|i| {
                    let mu = (i as f64 + 0.5) / m as f64;
                    2.0 * fujii_albedo(mu, r) * mu / m as f64
                })
                .sum();
            let e = Eon::new(r, Rgb::ONE, EonAlbedo::Exact).unwrap();
            assert!((mean - e.average_albedo()).abs() < 1e-9, "r = {r}: {mean}");
        }
    }

    #[test]
    fn the_fit_is_within_its_stated_accuracy_of_the_exact_albedo() {
        let mut worst: f64 = 0.0;
        for i in 0..=1000 {
            let mu = i as f64 / 1000.0;
            let (e, f) = (fujii_albedo(mu, 1.0), fitted_albedo(mu, 1.0));
            worst = worst.max((f / e - 1.0).abs());
        }
        assert!(worst < 2e-3, "{worst}");
        // Exact at the pole: G(1) = 0, E = A.
        assert!((fujii_albedo(1.0, 0.7) - 1.0 / (1.0 + C1 * 0.7)).abs() < 1e-15);
        // Finite at the horizon: G(0) = π/2 − 2/3.
        let g0 = fujii_albedo(0.0, 1.0) * (1.0 + C1) - 1.0;
        assert!((g0 - (std::f64::consts::FRAC_PI_2 - 2.0 / 3.0) * FRAC_1_PI).abs() < 1e-15);
    }

    #[test]
    fn invalid_parameters_are_errors_naming_the_field() {
        for r in [-0.1, 1.5, f64::NAN] {
            let e = Eon::new(r, Rgb::ONE, EonAlbedo::Exact).unwrap_err();
            assert!(e.to_string().starts_with("Eon: `roughness`"), "{e}");
        }
        let e = Eon::new(0.5, Rgb::new(0.5, 1.2, 0.5), EonAlbedo::Exact).unwrap_err();
        assert!(e.to_string().starts_with("Eon: `albedo[1]`"), "{e}");
    }
}
