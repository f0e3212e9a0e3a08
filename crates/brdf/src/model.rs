//! The [`Brdf`] trait: the contract every reflectance model meets, and [`BrdfSample`].

use glam::{DVec2, DVec3};

use crate::Rgb;
use crate::batch::{DirectionDraws, Directions, RgbBatch, SampleBatch, Uniforms};
use crate::microfacet::MicrofacetDistribution;

/// A bidirectional reflectance distribution function in the local shading frame.
///
/// The conventions are those of the crate documentation ([`crate`]): normal +z, both directions
/// pointing away from the surface, `eval` without the cosine factor, 0 below the horizon, and
/// densities with respect to solid angle.
///
/// The trait is object safe; models are used as `&dyn Brdf` or `Box<dyn Brdf>` throughout the
/// toolkit, and `Send + Sync` so that integrators can evaluate them from several threads.
///
/// ```
/// use brdf::{Brdf, Lambertian, Rgb};
/// use glam::{DVec2, DVec3};
/// let m = Lambertian::new(Rgb::splat(0.5)).unwrap();
/// let wo = DVec3::Z;
/// let s = m.sample(wo, DVec2::new(0.3, 0.6)).unwrap();
/// assert!((s.pdf - m.pdf(s.wi, wo)).abs() < 1e-15);
/// // weight = f · cos θi / pdf = albedo for cosine-weighted sampling of a Lambertian.
/// assert!((s.weight - Rgb::splat(0.5)).max_channel().abs() < 1e-15);
/// ```
pub trait Brdf: Send + Sync {
    /// A short description with the parameters, e.g. `Phong(n = 100, C = (n+2)/(2π))`.
    fn name(&self) -> String;

    /// f_r(wi, wo) in sr⁻¹ per channel, without the cosine factor; 0 when either direction is
    /// at or below the horizon.
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb;

    /// Draws an incident direction for the outgoing direction `wo` from the uniform numbers
    /// `u ∈ [0,1)²`. Returns `None` when the draw falls outside the upper hemisphere (or `wo`
    /// is below it); [`Brdf::pdf`] accounts for those failures, so that ∫ pdf = 1 − P(None).
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample>;

    /// The solid-angle density with which [`Brdf::sample`] draws `wi` for this `wo`.
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64;

    /// Where the model concentrates its reflection for `wo`, when it has one lobe: integrators
    /// split their panels around it. `None` (the default) means "no hint".
    fn lobe(&self, _wo: DVec3) -> Option<LobeHint> {
        None
    }

    /// The lines of the incident hemisphere along which `eval(·, wo)` and `pdf(·, wo)` may have
    /// kinks or jumps, for models that are smooth between them (tables). Integrators align
    /// their panels with these lines instead of searching for the kinks. `None` (the default)
    /// means "no such structure is known". A model with a [`Brdf::lobe`] is not smooth
    /// between lines that ignore it: the albedo integrators use the grid only for models that
    /// declare no lobe.
    fn incident_grid(&self, _wo: DVec3) -> Option<IncidentGrid> {
        None
    }

    /// Like [`Brdf::incident_grid`], for `pdf(·, wo)` alone: models whose density is tabulated
    /// but whose value is not (measured data sampled through a table) give the density's lines
    /// here. The default is [`Brdf::incident_grid`].
    fn pdf_grid(&self, wo: DVec3) -> Option<IncidentGrid> {
        self.incident_grid(wo)
    }

    /// True when f_r depends on the azimuths only through φi − φo (rotation about the normal
    /// leaves it unchanged). The default, `false`, is always safe.
    fn is_isotropic(&self) -> bool {
        false
    }

    /// True when f_r is unchanged by mirroring both directions in the xz-plane (y → −y) and
    /// in the yz-plane (x → −x): an anisotropic model whose axes are x and y (Ward, the
    /// anisotropic microfacet models, Ashikhmin–Shirley), or an isotropic one whose value
    /// depends on φi − φo only through its cosine. The albedo is then the same at
    /// (θo, ±φo) and (θo, π ± φo), and `verify`'s energy scan covers a quarter of the
    /// hemisphere — after checking the claim on pairs of directions. The default, `false`, is
    /// always safe.
    fn is_mirror_symmetric(&self) -> bool {
        false
    }

    /// f_r · max(cos θi, 0): the integrand of the reflection equation under unit illumination.
    fn eval_cos(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.eval(wi, wo) * wi.z.max(0.0)
    }

    /// [`Brdf::eval`] at every direction of `wi` for one outgoing direction `wo`, into `out`
    /// (resized to `wi.len()`). Element `i` is bit for bit `eval(wi[i], wo)`: the default
    /// calls it, models with a vectorised kernel compute four lanes at a time
    /// ([`crate::batch`]).
    fn eval_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        crate::batch::eval_each(self, wo, wi, out)
    }

    /// [`Brdf::eval_cos`] at every direction of `wi`, as [`Brdf::eval_many`].
    fn eval_cos_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        crate::batch::eval_cos_each(self, wo, wi, out)
    }

    /// [`Brdf::pdf`] at every direction of `wi` for one `wo`, into `out` (resized); element `i`
    /// is bit for bit `pdf(wi[i], wo)`.
    fn pdf_many(&self, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) {
        crate::batch::pdf_each(self, wo, wi, out)
    }

    /// [`Brdf::sample`] for one `wo` at every pair of `u`, into `out` (resized to `u.len()`);
    /// draw `i` is bit for bit `sample(wo, u[i])`, a `None` recorded as `valid[i] = false`.
    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        crate::batch::sample_each(self, wo, u, out)
    }

    /// The directions of [`Brdf::sample_many`] alone, into `out` (resized to `u.len()`): draw
    /// `i` is bit for bit `sample(wo, u[i])`'s `wi`, and `valid[i]` whether it is `Some` —
    /// what a test of the sampler counts ([`crate::sampler::BrdfAt`]). The default is
    /// [`Brdf::sample_many`]'s; a model whose weight costs a large part of its draw
    /// (Beckmann's Λ(wi)) skips the weight.
    fn sample_directions_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        let mut s = SampleBatch::default();
        self.sample_many(wo, u, &mut s);
        out.copy_from(&s);
    }

    /// The model's microfacets (distribution, masking, visible-normal sampler), for models
    /// built on microfacet theory: the verifier then runs the checks of the field on them
    /// (normalization of D, the projected-area identity, the visible-normal sampler, the
    /// white furnace). `None` (the default) for every other model.
    fn microfacet(&self) -> Option<&dyn MicrofacetDistribution> {
        None
    }

    /// A cheap, deterministic estimate of the directional albedo ρ(wo), averaged over the
    /// channels, where the model knows one in closed form (a Lambertian's albedo). Mixtures
    /// ([`crate::models::Sum`]) choose between their lobes in proportion to it; the estimate
    /// only affects their variance, never the exactness of their pdf. `None` (the default):
    /// unknown, and a mixture tabulates it (see [`crate::models::Sum`]).
    fn albedo_estimate(&self, _wo: DVec3) -> Option<f64> {
        None
    }
}

/// One draw of [`Brdf::sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfSample {
    /// The incident direction, a unit vector of the upper hemisphere.
    pub wi: DVec3,
    /// Its solid-angle density, > 0.
    pub pdf: f64,
    /// The Monte Carlo weight f_r(wi, wo) · cos θi / pdf.
    pub weight: Rgb,
}

impl BrdfSample {
    /// The sample `wi` with density `pdf`, weighted by `f_cos / pdf` (`f_cos` = f_r · cos θi).
    /// `None` when the density is not positive and finite, so that no caller ever divides by 0.
    pub fn from_eval(wi: DVec3, pdf: f64, f_cos: Rgb) -> Option<BrdfSample> {
        (pdf > 0.0 && pdf.is_finite()).then(|| BrdfSample { wi, pdf, weight: f_cos / pdf })
    }
}

/// A hint about the shape of a model's reflection for one outgoing direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeHint {
    /// The unit direction of the peak (for Phong, the mirror direction R of wo).
    pub axis: DVec3,
    /// The lobe's angular scale in radians: the angle from the axis at which it has fallen to
    /// about e^{-1/2} of its peak (`≈ 1/√n` for a cosⁿ lobe; π/2 or more for a broad one).
    pub width: f64,
    /// For a lobe that is not round about its axis (an anisotropic model's), the axes of its
    /// ellipse; `None` for a round lobe, or when unknown (integrators then treat it as round).
    pub elongation: Option<Elongation>,
}

/// The elliptical cross-section of a lobe about its axis: the lobe falls off as about
/// `exp(−(x²/long² + y²/short²)/2)` with `x` the angle from the axis along `direction` and `y`
/// the angle across it. Only the direction and the ratio `long/short` shape an integrator's
/// cells; [`LobeHint::width`] still places its breaks in the angle from the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elongation {
    /// The unit direction of the long axis, orthogonal to [`LobeHint::axis`] (a tangent of the
    /// sphere at the lobe's peak).
    pub direction: DVec3,
    /// The lobe's angular width along `direction` (radians, > 0).
    pub long: f64,
    /// Its angular width across `direction` (radians, 0 < short ≤ long).
    pub short: f64,
}

impl Elongation {
    /// The elongation of a microfacet lobe around the mirror direction of `wo`, whose
    /// half-vector density falls off as `exp(−(sₓ²/σₓ² + s_y²/σ_y²)/2)` in the slopes
    /// `(sₓ, s_y)` of h (Beckmann and Ward: σ = α/√2; Ashikhmin–Shirley: σ = 1/√n; GGX about
    /// the same near its peak). To first order about h = z, a slope `d` of h in the local
    /// frame moves `wi = 2 (wo·h) h − wo` by `2 (d·e∥) u + 2 cos θo (d·e⊥) e⊥` (e∥, e⊥ the
    /// horizontal directions in and across the plane of incidence, u the tangent of the
    /// mirror direction's meridian towards the normal): the long slope axis maps to the
    /// direction `(d·e∥) u + (d·e⊥) e⊥`, the factor cos θo, which shortens the lobe across the
    /// plane of incidence towards grazing, left out (the hint is a first-order shape, and the
    /// horizon clips those lobes anyway). `None` when σₓ = σ_y (a round lobe).
    pub fn of_slopes(wo: DVec3, sigma_x: f64, sigma_y: f64) -> Option<Elongation> {
        if sigma_x == sigma_y || !(sigma_x > 0.0 && sigma_y > 0.0) {
            return None;
        }
        let (long, short, d) = if sigma_x > sigma_y {
            (sigma_x, sigma_y, DVec3::X)
        } else {
            (sigma_y, sigma_x, DVec3::Y)
        };
        let horizontal = DVec3::new(wo.x, wo.y, 0.0);
        let len = horizontal.length();
        let e_par = if len > 1e-12 { horizontal / len } else { DVec3::X };
        let e_perp = DVec3::new(-e_par.y, e_par.x, 0.0);
        let cos_o = wo.z.clamp(-1.0, 1.0);
        let sin_o = len.min(1.0);
        // The tangent at R = −sin θo e∥ + cos θo z towards the normal.
        let u = cos_o * e_par + sin_o * DVec3::Z;
        let direction = (d.dot(e_par) * u + d.dot(e_perp) * e_perp).normalize();
        Some(Elongation { direction, long: 2.0 * long, short: 2.0 * short })
    }
}

impl LobeHint {
    /// A round lobe of the given width around `axis`.
    pub fn round(axis: DVec3, width: f64) -> LobeHint {
        LobeHint { axis, width, elongation: None }
    }

    /// The hint for a cosⁿ lobe around `axis`: cosⁿ α ≈ exp(−n α²/2), so the width is 1/√n,
    /// capped at π/2.
    pub fn cosine_power(axis: DVec3, exponent: f64) -> LobeHint {
        let width = if exponent > 0.0 { exponent.sqrt().recip() } else { f64::INFINITY };
        LobeHint::round(axis, width.min(std::f64::consts::FRAC_PI_2))
    }
}

/// Circles of constant θi and meridians of constant φi (local frame) that cut the incident
/// hemisphere (or, for a density over the whole sphere, the sphere) into cells inside each of
/// which a model is smooth (see [`Brdf::incident_grid`]).
#[derive(Clone, Debug, PartialEq)]
pub struct IncidentGrid {
    /// Polar angles in [0, π], ascending (0 and π/2 may be omitted: they are always lines).
    /// BRDFs need only [0, π/2]; densities over the whole sphere (environment maps) give lines
    /// below the horizon too, which hemisphere integrators ignore.
    pub theta: Vec<f64>,
    /// Azimuths in [0, 2π), ascending (the meridian φ = 0 is always a line).
    pub phi: Vec<f64>,
}

macro_rules! forward_brdf {
    ($($ptr:ty),*) => {$(
        impl<T: Brdf + ?Sized> Brdf for $ptr {
            fn name(&self) -> String { (**self).name() }
            fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb { (**self).eval(wi, wo) }
            fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> { (**self).sample(wo, u) }
            fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 { (**self).pdf(wi, wo) }
            fn lobe(&self, wo: DVec3) -> Option<LobeHint> { (**self).lobe(wo) }
            fn incident_grid(&self, wo: DVec3) -> Option<IncidentGrid> { (**self).incident_grid(wo) }
            fn pdf_grid(&self, wo: DVec3) -> Option<IncidentGrid> { (**self).pdf_grid(wo) }
            fn is_isotropic(&self) -> bool { (**self).is_isotropic() }
            fn is_mirror_symmetric(&self) -> bool { (**self).is_mirror_symmetric() }
            fn eval_cos(&self, wi: DVec3, wo: DVec3) -> Rgb { (**self).eval_cos(wi, wo) }
            fn eval_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) { (**self).eval_many(wo, wi, out) }
            fn eval_cos_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) { (**self).eval_cos_many(wo, wi, out) }
            fn pdf_many(&self, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) { (**self).pdf_many(wo, wi, out) }
            fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) { (**self).sample_many(wo, u, out) }
            fn sample_directions_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) { (**self).sample_directions_many(wo, u, out) }
            fn microfacet(&self) -> Option<&dyn MicrofacetDistribution> { (**self).microfacet() }
            fn albedo_estimate(&self, wo: DVec3) -> Option<f64> { (**self).albedo_estimate(wo) }
        }
    )*};
}

forward_brdf!(&T, Box<T>, std::sync::Arc<T>);

/// A model prints as its [`Brdf::name`], so that `Box<dyn Brdf>` can appear in assertions and
/// property-test reports.
impl std::fmt::Debug for dyn Brdf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}
