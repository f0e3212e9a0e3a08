//! The integrands — ambient occlusion, the notes' reflection occlusion, BRDF-weighted occlusion —
//! and the Monte Carlo estimators that approximate them.
//!
//! All integrals are over directions ω of the local shading frame (normal +z, ωo pointing to
//! the viewer), with V(x, ω) ∈ {0, 1} the visibility:
//!
//! - **Ambient occlusion** ([`Integrand::Ambient`]), notes §1:
//!   `AO = ∫_{S²} V(ω) max(n·ω, 0)/π dω`.
//! - **Reflection occlusion** ([`Integrand::Reflection`]), notes §5, exactly as written:
//!   `RO = ∫_{S²} (n+1)/(2π) max(R·ω, 0)ⁿ V(ω) dω`, R the mirror direction of ωo. There is no
//!   cosine factor: the lobe is a probability density over the whole sphere.
//! - **BRDF-weighted occlusion** ([`Integrand::Brdf`]), the generalization to any model:
//!   `∫_{H²} f_r(ωi, ωo) cos θi V(ωi) dωi` (for a white Lambertian, this is AO).
//!
//! The surface is opaque: V(ω) = 0 for ω at or below its tangent plane (the lobe of RO may reach
//! there when ωo is oblique). Every estimator is `(1/N) Σ g(ωi) V(ωi) / p(ωi)` for one of the
//! [`Technique`]s, and the uniform numbers come from a [`Sequence`]. Where the ratio `g/p` is a
//! constant the estimator uses that constant, exactly:
//!
//! - AO with cosine-weighted sampling: `g/p = (cos θ/π)/(cos θ/π) = 1`, the estimate is the mean
//!   of V — with V = 1 it is exactly 1 for every N (zero variance, the notes' experiment 2);
//! - RO with lobe sampling: `p` *is* the lobe, `g/p = 1`, the estimate is the mean of V (notes §5's
//!   "smart" estimator);
//! - BRDF-weighted occlusion with the model's own sampling: `g/p` is the model's sample weight.
//!
//! # Under an environment
//!
//! With a [`Light`] the integrals gain the incident radiance — the direct-illumination equation
//! of the notes' §2, `L_o = ∫ L_in(ω) V(ω) g(ω) dω` with `g = f_r cos θi` for a BRDF (the white
//! Lambertian's `cos θ/π` for [`Integrand::Ambient`], the lobe for RO) — and one more technique,
//! [`Technique::Light`]: drawing ω from the light's own importance sampling (luminance), with
//! the estimator `(1/N) Σ g(ωi) L(ωi) V(ωi) / p_light(ωi)`. The constants above become the
//! constant times `L_in(ωi)`; with `L_in = 1` (a constant light of radiance 1, the white
//! furnace) every estimator returns exactly what it returns without a light, bit for bit.
//! [`Technique::Mis`] then combines the matched technique with light sampling, the pairing of
//! Veach's classic figure. Light draws below the tangent plane count as samples that contribute
//! nothing.

use std::f64::consts::FRAC_1_PI;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use brdf::geometry::{Frame, reflect_about_normal};
use brdf::warp::{
    PhongLobe, cosine_hemisphere_pdf, phong_lobe_pdf, sample_cosine_hemisphere,
    sample_uniform_hemisphere, sample_uniform_sphere, uniform_hemisphere_pdf, uniform_sphere_pdf,
};
use brdf::{Brdf, Rgb};
use glam::{DVec2, DVec3};

use crate::environment::Light;
use crate::error::OcclusionError;
use crate::sequence::{Points, Sequence};

/// What is integrated against the visibility.
#[derive(Clone)]
pub enum Integrand {
    /// Ambient occlusion: `max(n·ω, 0)/π`.
    Ambient,
    /// The notes' reflection occlusion: the normalized Phong lobe `(n+1)/(2π) max(R·ω, 0)ⁿ`.
    Reflection {
        /// The exponent n.
        exponent: f64,
    },
    /// BRDF-weighted occlusion: `f_r(ωi, ωo) cos θi`.
    Brdf(Arc<dyn Brdf>),
}

impl fmt::Debug for Integrand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe())
    }
}

impl Integrand {
    /// Reflection occlusion with exponent `n` (finite, ≥ 0).
    pub fn reflection(exponent: f64) -> Result<Integrand, OcclusionError> {
        if exponent.is_finite() && exponent >= 0.0 {
            Ok(Integrand::Reflection { exponent })
        } else {
            Err(OcclusionError::Config(format!("RO exponent = {exponent}: must be finite and ≥ 0")))
        }
    }

    /// BRDF-weighted occlusion with `model`.
    pub fn brdf(model: impl Brdf + 'static) -> Integrand {
        Integrand::Brdf(Arc::new(model))
    }

    /// A short name: `ao`, `ro` or `brdf`.
    pub fn kind(&self) -> &'static str {
        match self {
            Integrand::Ambient => "ao",
            Integrand::Reflection { .. } => "ro",
            Integrand::Brdf(_) => "brdf",
        }
    }

    /// A description with parameters, e.g. `RO (n = 10)`.
    pub fn describe(&self) -> String {
        match self {
            Integrand::Ambient => "AO".into(),
            Integrand::Reflection { exponent } => format!("RO (n = {exponent})"),
            Integrand::Brdf(m) => format!("BRDF-weighted occlusion, {}", m.name()),
        }
    }

    /// The technique whose density is proportional to the integrand (or, for a BRDF, the model's
    /// own sampling).
    pub fn matched_technique(&self) -> Technique {
        match self {
            Integrand::Ambient => Technique::Cosine,
            Integrand::Reflection { .. } => Technique::Lobe,
            Integrand::Brdf(_) => Technique::Brdf,
        }
    }

    /// The techniques that make an unbiased estimator of this integrand under uniform unit
    /// illumination (no [`Light`]).
    pub fn techniques(&self) -> &'static [Technique] {
        self.techniques_under(false)
    }

    /// The techniques that make an unbiased estimator of this integrand, under a [`Light`]
    /// (`lit`) or not: a light adds [`Technique::Light`], and MIS for AO (cosine + light).
    pub fn techniques_under(&self, lit: bool) -> &'static [Technique] {
        use Technique::*;
        if lit {
            return match self {
                Integrand::Ambient => &[
                    UniformSphere,
                    UniformHemisphere,
                    Cosine,
                    Technique::Light,
                    Mis(Heuristic::Balance),
                    Mis(Heuristic::Power),
                ],
                Integrand::Reflection { .. } => &[
                    UniformSphere,
                    UniformHemisphere,
                    Cosine,
                    Lobe,
                    Technique::Light,
                    Mis(Heuristic::Balance),
                    Mis(Heuristic::Power),
                ],
                Integrand::Brdf(_) => &[
                    UniformSphere,
                    UniformHemisphere,
                    Cosine,
                    Brdf,
                    Technique::Light,
                    Mis(Heuristic::Balance),
                    Mis(Heuristic::Power),
                ],
            };
        }
        match self {
            Integrand::Ambient => &[UniformSphere, UniformHemisphere, Cosine],
            Integrand::Reflection { .. } => &[
                UniformSphere,
                UniformHemisphere,
                Cosine,
                Lobe,
                Mis(Heuristic::Balance),
                Mis(Heuristic::Power),
            ],
            Integrand::Brdf(_) => &[
                UniformSphere,
                UniformHemisphere,
                Cosine,
                Brdf,
                Mis(Heuristic::Balance),
                Mis(Heuristic::Power),
            ],
        }
    }
}

/// A way of drawing directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Technique {
    /// Uniform over the sphere, p = 1/(4π) (the notes' naive estimator).
    UniformSphere,
    /// Uniform over the upper hemisphere, p = 1/(2π).
    UniformHemisphere,
    /// Cosine-weighted over the upper hemisphere, p = cos θ/π (Malley's method).
    Cosine,
    /// The Phong lobe around R, p = (n+1)/(2π) max(R·ω, 0)ⁿ (RO only).
    Lobe,
    /// The model's own importance sampling (BRDF-weighted occlusion only).
    Brdf,
    /// The light's own importance sampling, by luminance (under a [`Light`] only).
    Light,
    /// Multiple importance sampling, Veach's multi-sample model (Veach, *Robust Monte Carlo
    /// Methods for Light Transport Simulation*, PhD thesis, Stanford 1997, §9.2): of N samples,
    /// ⌈N/2⌉ come from the matched technique (cosine, lobe or BRDF) and ⌊N/2⌋ from its partner —
    /// cosine sampling under uniform illumination, light sampling under a [`Light`] — combined
    /// with the given heuristic. (At N = 1 only the matched technique is drawn.)
    Mis(Heuristic),
}

/// The weighting heuristic of multiple importance sampling (Veach 1997, §9.2.2 and §9.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Heuristic {
    /// w_i = n_i p_i / Σ_k n_k p_k.
    Balance,
    /// w_i = (n_i p_i)² / Σ_k (n_k p_k)² (the power heuristic with β = 2).
    Power,
}

impl Technique {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Technique::UniformSphere => "uniform-sphere",
            Technique::UniformHemisphere => "uniform-hemisphere",
            Technique::Cosine => "cosine",
            Technique::Lobe => "lobe",
            Technique::Brdf => "brdf",
            Technique::Light => "light",
            Technique::Mis(Heuristic::Balance) => "mis-balance",
            Technique::Mis(Heuristic::Power) => "mis-power",
        }
    }

    const ALL: [Technique; 8] = [
        Technique::UniformSphere,
        Technique::UniformHemisphere,
        Technique::Cosine,
        Technique::Lobe,
        Technique::Brdf,
        Technique::Light,
        Technique::Mis(Heuristic::Balance),
        Technique::Mis(Heuristic::Power),
    ];
}

/// A Monte Carlo estimator: a technique and a sequence, written `TECHNIQUE[+SEQUENCE]` on the
/// command line, e.g. `cosine`, `uniform-sphere+stratified`, `lobe+sobol`, `mis-power`.
///
/// ```
/// use occlusion::{Estimator, Sequence, Technique};
/// let e: Estimator = "lobe+sobol".parse().unwrap();
/// assert_eq!(e, Estimator::new(Technique::Lobe, Sequence::Sobol));
/// assert_eq!(e.to_string(), "lobe+sobol");
/// assert!("cosin".parse::<Estimator>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Estimator {
    /// How directions are drawn.
    pub technique: Technique,
    /// Where the uniform numbers come from.
    pub sequence: Sequence,
}

impl Estimator {
    /// The estimator with this technique and sequence.
    pub const fn new(technique: Technique, sequence: Sequence) -> Estimator {
        Estimator { technique, sequence }
    }

    /// Plain Monte Carlo with this technique.
    pub const fn random(technique: Technique) -> Estimator {
        Estimator { technique, sequence: Sequence::Random }
    }

    /// Every estimator of `integrand`: each valid technique with each sequence.
    pub fn all_for(integrand: &Integrand) -> Vec<Estimator> {
        Estimator::all_under(integrand, false)
    }

    /// Every estimator of `integrand` under a light (`lit`) or not.
    pub fn all_under(integrand: &Integrand, lit: bool) -> Vec<Estimator> {
        let mut v = Vec::new();
        for seq in [Sequence::Random, Sequence::Stratified, Sequence::Sobol] {
            for &t in integrand.techniques_under(lit) {
                v.push(Estimator::new(t, seq));
            }
        }
        v
    }

    /// Checks that this estimator is unbiased for `integrand` under uniform illumination.
    pub fn check(&self, integrand: &Integrand) -> Result<(), OcclusionError> {
        self.check_under(integrand, false)
    }

    /// Checks that this estimator is unbiased for `integrand`, under a light (`lit`) or not.
    pub fn check_under(&self, integrand: &Integrand, lit: bool) -> Result<(), OcclusionError> {
        let valid = integrand.techniques_under(lit);
        if valid.contains(&self.technique) {
            return Ok(());
        }
        let names: Vec<&str> = valid.iter().map(|t| t.name()).collect();
        let why = if self.technique == Technique::Light && !lit {
            " without an environment (give a light)"
        } else {
            ""
        };
        Err(OcclusionError::Config(format!(
            "estimator `{self}` does not apply to {}{why}: use one of {}",
            integrand.describe(),
            names.join(", ")
        )))
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.sequence {
            Sequence::Random => f.write_str(self.technique.name()),
            s => write!(f, "{}+{}", self.technique.name(), s.name()),
        }
    }
}

impl FromStr for Estimator {
    type Err = OcclusionError;

    fn from_str(s: &str) -> Result<Estimator, OcclusionError> {
        let (t, seq) = match s.split_once('+') {
            Some((t, q)) => (t, Some(q)),
            None => (s, None),
        };
        let technique =
            Technique::ALL.iter().copied().find(|x| x.name() == t).ok_or_else(|| {
                let names: Vec<&str> = Technique::ALL.iter().map(|x| x.name()).collect();
                OcclusionError::Config(format!(
                    "unknown estimator `{t}` (expected one of {}, optionally followed by \
                 +random, +stratified or +sobol)",
                    names.join(", ")
                ))
            })?;
        let sequence = match seq {
            None | Some("random") => Sequence::Random,
            Some("stratified") => Sequence::Stratified,
            Some("sobol") => Sequence::Sobol,
            Some(other) => {
                return Err(OcclusionError::Config(format!(
                    "unknown sequence `{other}` in `{s}` (expected random, stratified or sobol)"
                )));
            }
        };
        Ok(Estimator { technique, sequence })
    }
}

/// A [`Light`] seen from one shading point: directions in its local frame (normal +z), which
/// `frame` maps to the world, where the light is looked up (see [`crate::environment`]).
#[derive(Clone, Copy, Debug)]
pub struct LocalLight<'a> {
    light: &'a Light,
    frame: Frame,
}

impl<'a> LocalLight<'a> {
    /// `light` around a shading point whose local frame is `frame` (its axis the normal).
    pub fn new(light: &'a Light, frame: Frame) -> LocalLight<'a> {
        LocalLight { light, frame }
    }

    /// The light.
    pub fn light(&self) -> &'a Light {
        self.light
    }

    /// The radiance from the local direction `wi`.
    #[inline]
    pub fn radiance(&self, wi: DVec3) -> Rgb {
        self.light.radiance(self.frame.from_frame(wi))
    }

    /// The light's density at the local direction `wi`.
    #[inline]
    pub fn pdf(&self, wi: DVec3) -> f64 {
        self.light.pdf(self.frame.from_frame(wi))
    }

    /// A light sample as a local direction, its density and its radiance.
    #[inline]
    pub fn sample(&self, u: DVec2) -> Option<(DVec3, f64, Rgb)> {
        let s = self.light.sample(u)?;
        Some((self.frame.to_frame(s.dir), s.pdf, s.radiance))
    }
}

/// One integrand prepared for one ωo.
struct Prepared<'a> {
    integrand: &'a Integrand,
    wo: DVec3,
    /// The RO lobe, its axis R and a frame around it.
    lobe: Option<(PhongLobe, Frame)>,
    light: Option<&'a LocalLight<'a>>,
}

impl<'a> Prepared<'a> {
    fn new(integrand: &'a Integrand, wo: DVec3, light: Option<&'a LocalLight<'a>>) -> Prepared<'a> {
        let lobe = match integrand {
            Integrand::Reflection { exponent } => {
                Some((PhongLobe::new(*exponent), Frame::from_axis(reflect_about_normal(wo))))
            }
            _ => None,
        };
        Prepared { integrand, wo, lobe, light }
    }

    /// `w · L_in(ωi)` under a light, `w` otherwise.
    #[inline]
    fn lit(&self, wi: DVec3, w: Rgb) -> Rgb {
        match self.light {
            Some(l) => w * l.radiance(wi),
            None => w,
        }
    }

    /// g(ωi) L_in(ωi), the integrand without V.
    #[inline]
    fn value(&self, wi: DVec3) -> Rgb {
        self.lit(wi, self.g(wi))
    }

    /// g(ωi), the integrand without V and without the light.
    #[inline]
    fn g(&self, wi: DVec3) -> Rgb {
        match self.integrand {
            Integrand::Ambient => Rgb::splat(wi.z.max(0.0) * FRAC_1_PI),
            Integrand::Reflection { exponent } => {
                let axis = self.lobe.as_ref().map_or(DVec3::Z, |(_, f)| f.n);
                Rgb::splat(phong_lobe_pdf(*exponent, axis.dot(wi)))
            }
            Integrand::Brdf(m) => m.eval_cos(wi, self.wo),
        }
    }

    /// The density of a single technique at ωi.
    #[inline]
    fn pdf(&self, t: Technique, wi: DVec3) -> f64 {
        match t {
            Technique::UniformSphere => uniform_sphere_pdf(),
            Technique::UniformHemisphere => uniform_hemisphere_pdf(wi),
            Technique::Cosine => cosine_hemisphere_pdf(wi),
            Technique::Lobe => self.lobe.as_ref().map_or(0.0, |(l, f)| l.pdf_cos(f.n.dot(wi))),
            Technique::Brdf => match self.integrand {
                Integrand::Brdf(m) => m.pdf(wi, self.wo),
                _ => 0.0,
            },
            Technique::Light => self.light.map_or(0.0, |l| l.pdf(wi)),
            Technique::Mis(_) => 0.0,
        }
    }

    /// One draw of a single technique: the direction, its density, and g/p (None when the
    /// sample contributes nothing).
    #[inline]
    fn draw(&self, t: Technique, u: DVec2) -> Option<(DVec3, f64, Rgb)> {
        match t {
            Technique::UniformSphere => {
                let wi = sample_uniform_sphere(u);
                let p = uniform_sphere_pdf();
                Some((wi, p, self.value(wi) / p))
            }
            Technique::UniformHemisphere => {
                let wi = sample_uniform_hemisphere(u);
                let p = uniform_hemisphere_pdf(wi);
                (p > 0.0).then(|| (wi, p, self.value(wi) / p))
            }
            Technique::Cosine => {
                // u = 0 in either coordinate is the rim of the concentric disk: a horizon
                // direction of density 0 (Sobol points reach it, with probability 2^-24). Moving
                // such u inside by 2^-52 changes a set of measure zero and keeps every direction
                // strictly above the horizon.
                let wi = sample_cosine_hemisphere(u.max(DVec2::splat(f64::EPSILON)));
                let p = cosine_hemisphere_pdf(wi);
                match self.integrand {
                    // (cos θ/π) / (cos θ/π) = 1 exactly, the rim included as a limit.
                    Integrand::Ambient => Some((wi, p, self.lit(wi, Rgb::ONE))),
                    _ => (p > 0.0).then(|| (wi, p, self.value(wi) / p)),
                }
            }
            Technique::Lobe => {
                let (lobe, frame) = self.lobe.as_ref()?;
                let wi = frame.from_frame(lobe.sample_local(u));
                // The density is the integrand itself: g/p = 1 exactly.
                Some((wi, lobe.pdf_cos(frame.n.dot(wi)), self.lit(wi, Rgb::ONE)))
            }
            Technique::Brdf => match self.integrand {
                Integrand::Brdf(m) => {
                    m.sample(self.wo, u).map(|s| (s.wi, s.pdf, self.lit(s.wi, s.weight)))
                }
                _ => None,
            },
            Technique::Light => {
                let (wi, p, radiance) = self.light?.sample(u)?;
                Some((wi, p, self.g(wi) * radiance / p))
            }
            Technique::Mis(_) => None,
        }
    }
}

impl Estimator {
    /// The estimate of `integrand` for the outgoing direction `wo` (local frame) from `n`
    /// samples keyed by `key`, with `visible(ωi)` the visibility of a local direction.
    ///
    /// The caller has checked the estimator ([`Estimator::check`]) and the sample count
    /// ([`Sequence::check_count`]). `visible` is only called for directions whose weight is not
    /// zero and that lie above the horizon.
    pub fn estimate_with<V: FnMut(DVec3) -> bool>(
        &self,
        integrand: &Integrand,
        wo: DVec3,
        n: u32,
        key: u64,
        visible: V,
    ) -> Rgb {
        self.estimate_lit_with(integrand, None, wo, n, key, visible)
    }

    /// The estimate of `integrand` under `light` (`None`: uniform unit illumination, exactly
    /// [`Estimator::estimate_with`]); the caller has checked the estimator with
    /// [`Estimator::check_under`].
    pub fn estimate_lit_with<V: FnMut(DVec3) -> bool>(
        &self,
        integrand: &Integrand,
        light: Option<&LocalLight<'_>>,
        wo: DVec3,
        n: u32,
        key: u64,
        mut visible: V,
    ) -> Rgb {
        let prep = Prepared::new(integrand, wo, light);
        let mut vis = |wi: DVec3| wi.z > 0.0 && visible(wi);
        match self.technique {
            Technique::Mis(h) => {
                let a = integrand.matched_technique();
                let b = if light.is_some() { Technique::Light } else { Technique::Cosine };
                let n_a = n.div_ceil(2);
                let n_b = n - n_a;
                let (fa, fb) = (n_a as f64, n_b as f64);
                let weight = |p_self: f64, n_self: f64, p_other: f64, n_other: f64| -> f64 {
                    let (s, o) = (n_self * p_self, n_other * p_other);
                    match h {
                        Heuristic::Balance => 1.0 / (s + o),
                        Heuristic::Power => s / (s * s + o * o),
                    }
                };
                let mut sum = Rgb::ZERO;
                for (tech, other, count, n_self, n_other, index) in
                    [(a, b, n_a, fa, fb, 0), (b, a, n_b, fb, fa, 1)]
                {
                    let mut pts = Points::new(self.sequence, count, key, index);
                    for i in 0..count {
                        let u = pts.get(i);
                        let Some((wi, p, _)) = prep.draw(tech, u) else { continue };
                        if p <= 0.0 {
                            continue;
                        }
                        let g = prep.value(wi);
                        if g.is_black() || !vis(wi) {
                            continue;
                        }
                        sum += g * weight(p, n_self, prep.pdf(other, wi), n_other);
                    }
                }
                sum
            }
            t => {
                let mut pts = Points::new(self.sequence, n, key, 0);
                let mut sum = Rgb::ZERO;
                for i in 0..n {
                    let u = pts.get(i);
                    if let Some((wi, _, w)) = prep.draw(t, u)
                        && !w.is_black()
                        && vis(wi)
                    {
                        sum += w;
                    }
                }
                sum / n as f64
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use brdf::{Lambertian, Phong, PhongNormalization};

    #[test]
    fn estimator_names_round_trip() {
        for t in Technique::ALL {
            for s in [Sequence::Random, Sequence::Stratified, Sequence::Sobol] {
                let e = Estimator::new(t, s);
                assert_eq!(e.to_string().parse::<Estimator>().unwrap(), e);
            }
        }
        assert_eq!(
            "cosine+random".parse::<Estimator>().unwrap(),
            Estimator::random(Technique::Cosine)
        );
        let e = "cosine+halton".parse::<Estimator>().unwrap_err().to_string();
        assert!(e.contains("halton"), "{e}");
    }

    #[test]
    fn combinations_are_checked() {
        let lobe = Estimator::random(Technique::Lobe);
        let e = lobe.check(&Integrand::Ambient).unwrap_err().to_string();
        assert!(e.contains("lobe") && e.contains("cosine"), "{e}");
        assert!(lobe.check(&Integrand::reflection(10.0).unwrap()).is_ok());
        let m = Integrand::brdf(Lambertian::new(Rgb::ONE).unwrap());
        assert!(Estimator::random(Technique::Brdf).check(&m).is_ok());
        assert!(Estimator::random(Technique::Lobe).check(&m).is_err());
        assert!(Integrand::reflection(f64::NAN).is_err());
    }

    /// With V = 1 the matched estimators return the exact value bitwise, for any N and key.
    #[test]
    fn matched_estimators_are_exact_without_occlusion() {
        for seq in [Sequence::Random, Sequence::Stratified, Sequence::Sobol] {
            for n in [1, 2, 7, 64] {
                for key in 0..20 {
                    let ao = Estimator::new(Technique::Cosine, seq).estimate_with(
                        &Integrand::Ambient,
                        DVec3::Z,
                        n,
                        key,
                        |_| true,
                    );
                    assert_eq!(ao, Rgb::ONE);
                    let ro = Estimator::new(Technique::Lobe, seq).estimate_with(
                        &Integrand::reflection(100.0).unwrap(),
                        DVec3::Z,
                        n,
                        key,
                        |_| true,
                    );
                    assert_eq!(ro, Rgb::ONE);
                }
            }
        }
        // Sobol points include u = 0, the rim of the concentric disk (a horizon direction, which
        // V would call occluded): cosine draws stay strictly above the horizon.
        let prep = Prepared::new(&Integrand::Ambient, DVec3::Z, None);
        for u in [DVec2::new(0.0, 0.3), DVec2::new(0.7, 0.0), DVec2::ZERO] {
            let (wi, p, w) = prep.draw(Technique::Cosine, u).unwrap();
            assert!(wi.z > 0.0 && p > 0.0, "{u:?} -> {wi:?}");
            assert_eq!(w, Rgb::ONE);
        }
        // The naive estimators are not.
        let naive = Estimator::random(Technique::UniformSphere).estimate_with(
            &Integrand::Ambient,
            DVec3::Z,
            1,
            3,
            |_| true,
        );
        assert_ne!(naive, Rgb::ONE);
    }

    /// Without occlusion every estimator of a BRDF integrand converges to its albedo; for a
    /// Lambertian with cosine or BRDF sampling the weight is the albedo exactly.
    #[test]
    fn brdf_estimators_give_the_albedo_without_occlusion() {
        let lam = Integrand::brdf(Lambertian::new(Rgb::splat(0.5)).unwrap());
        for t in [Technique::Cosine, Technique::Brdf] {
            let v = Estimator::random(t).estimate_with(&lam, DVec3::Z, 16, 9, |_| true);
            assert!((v - Rgb::splat(0.5)).max_channel().abs() < 1e-15, "{t:?}: {v}");
        }
        // Phong (n = 10, Energy) at normal incidence: albedo 1 (values.json: 0.9999999999999999).
        let phong =
            Integrand::brdf(Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap());
        for e in Estimator::all_for(&phong) {
            let n = 1 << 14;
            let v = e.estimate_with(&phong, DVec3::Z, n, 5, |_| true).0[0];
            let tol = match e.technique {
                Technique::UniformSphere | Technique::UniformHemisphere | Technique::Cosine => 0.08,
                _ => 0.01,
            };
            assert!((v - 1.0).abs() < tol, "{e}: {v}");
        }
    }
}
