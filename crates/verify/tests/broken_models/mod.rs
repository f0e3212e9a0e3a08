//! Models written wrong on purpose, one defect each, for the checks to catch.

#![allow(dead_code)]

mod microfacet;
#[allow(unused_imports)] // tests/checks.rs uses none of them
pub use microfacet::*;

use std::f64::consts::{FRAC_1_PI, PI};

use brdf::geometry::reflect_about_normal;
use brdf::warp::{PhongLobe, cosine_hemisphere_pdf, sample_cosine_hemisphere};
use brdf::{Brdf, BrdfSample, LobeHint, Phong, PhongNormalization, Rgb};
use glam::{DVec2, DVec3};

/// The course notes' cosine-folded Lambertian, taken literally as an f_r: f = cos θi/π.
pub struct CosineFolded;

impl Brdf for CosineFolded {
    fn name(&self) -> String {
        "notes' f = cos θi/π".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z > 0.0 && wo.z > 0.0 { Rgb::splat(wi.z * FRAC_1_PI) } else { Rgb::ZERO }
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// A Lambertian base minus a Phong lobe that is too strong: negative around the mirror
/// direction.
pub struct NegativeLobe;

impl Brdf for NegativeLobe {
    fn name(&self) -> String {
        "1/π − 0.5 cos²⁰".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let c = reflect_about_normal(wo).dot(wi).max(0.0);
        Rgb::splat(FRAC_1_PI - 0.5 * c.powi(20))
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// A Lambertian that returns NaN in a small cone of incident directions.
pub struct NanCone {
    /// The cone's axis (its half-angle is acos 0.999 ≈ 2.6°).
    pub axis: DVec3,
}

impl Brdf for NanCone {
    fn name(&self) -> String {
        "Lambertian with a NaN cone".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            Rgb::ZERO
        } else if wi.dot(self.axis) > 0.999 {
            Rgb::new(FRAC_1_PI, f64::NAN, FRAC_1_PI)
        } else {
            Rgb::splat(FRAC_1_PI)
        }
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        Some(BrdfSample { wi, pdf: cosine_hemisphere_pdf(wi), weight: self.eval(wi, wo) * PI })
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong whose `pdf` is the true density times `scale` (sampling and weights untouched, so
/// `sample.pdf` and `pdf()` disagree too).
pub struct ScaledPdf {
    /// The model.
    pub inner: Phong,
    /// The factor on its pdf.
    pub scale: f64,
}

impl Brdf for ScaledPdf {
    fn name(&self) -> String {
        format!("{} with pdf × {}", self.inner.name(), self.scale)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.inner.sample(wo, u)
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.scale * self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// A Lambertian whose sampler draws cos θ/π but whose pdf claims the normalized cos^1.04 θ
/// lobe: off by ≈ 2 % (more near the pole, less near the horizon), integrating to 1, with
/// weights consistent with the claimed pdf. Only the chi-square test can see it.
pub struct PdfShapeOff;

const SHAPE_N: f64 = 1.04;

impl Brdf for PdfShapeOff {
    fn name(&self) -> String {
        "Lambertian sampled by cos θ, pdf claims cos^1.04 θ".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z > 0.0 && wo.z > 0.0 { Rgb::splat(FRAC_1_PI) } else { Rgb::ZERO }
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { brdf::warp::phong_lobe_pdf(SHAPE_N, wi.z) } else { 0.0 }
    }
    fn lobe(&self, _wo: DVec3) -> Option<LobeHint> {
        Some(LobeHint::cosine_power(DVec3::Z, SHAPE_N))
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong n whose sampler draws the lobe of exponent 1.5 n while pdf and weights are those of
/// n: weights consistent with pdf, sampler not.
pub struct SamplerMismatch {
    /// The model.
    pub inner: Phong,
}

impl Brdf for SamplerMismatch {
    fn name(&self) -> String {
        format!("{} sampled with exponent × 1.5", self.inner.name())
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = PhongLobe::new(1.5 * self.inner.exponent()).sample(reflect_about_normal(wo), u);
        (wi.z > 0.0).then_some(())?;
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong whose sample weight forgets the cosine (weight = f/pdf).
pub struct WeightWithoutCosine {
    /// The model.
    pub inner: Phong,
}

impl Brdf for WeightWithoutCosine {
    fn name(&self) -> String {
        format!("{} with weight f/pdf", self.inner.name())
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.inner.sample(wo, u)?;
        Some(BrdfSample { weight: self.inner.eval(s.wi, wo) / s.pdf, ..s })
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// A diffuse + Phong model sampled (and given a pdf) by the Phong lobe only: the diffuse part
/// outside the lobe has f > 0 and pdf = 0.
pub struct LobeOnlySampling {
    /// The specular lobe.
    pub lobe: Phong,
}

impl Brdf for LobeOnlySampling {
    fn name(&self) -> String {
        "0.3/π + Phong, sampled by the lobe only".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        Rgb::splat(0.3 * FRAC_1_PI) + self.lobe.eval(wi, wo) * 0.5
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.lobe.sample(wo, u)?;
        BrdfSample::from_eval(s.wi, s.pdf, self.eval_cos(s.wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.lobe.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.lobe.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong with an explicit constant.
pub fn phong(n: f64, norm: PhongNormalization) -> Phong {
    Phong::new(n, Rgb::ONE, norm).unwrap()
}

/// A model (a table, in the tests) whose `pdf` is multiplied by `1 + tilt` where φi < π and
/// by `1 − tilt` elsewhere, sampling untouched: ∫ pdf stays 1 for a sampler symmetric in φ,
/// and the grid hints are forwarded, so the checks take their grid path.
pub struct TiltedPdf {
    /// The model.
    pub inner: Box<dyn Brdf>,
    /// The relative change of the density on each half.
    pub tilt: f64,
}

impl Brdf for TiltedPdf {
    fn name(&self) -> String {
        format!("{} with pdf tilted by ±{}", self.inner.name(), self.tilt)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.inner.sample(wo, u)
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        let sign = if wi.y >= 0.0 { 1.0 } else { -1.0 };
        (1.0 + sign * self.tilt) * self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn incident_grid(&self, wo: DVec3) -> Option<brdf::IncidentGrid> {
        self.inner.incident_grid(wo)
    }
    fn pdf_grid(&self, wo: DVec3) -> Option<brdf::IncidentGrid> {
        self.inner.pdf_grid(wo)
    }
    fn is_isotropic(&self) -> bool {
        self.inner.is_isotropic()
    }
}

/// f = (1 ± ½)/π on the two halves of the incident hemisphere cut by a vertical plane: albedo exactly 1 for
/// every wo (the halves contribute ¾ and ¼), with a jump across the panels that is not an edge
/// of the support (so no panel is cut there). Used for the energy check's unresolved case.
pub struct SteppedLambertian;

impl Brdf for SteppedLambertian {
    fn name(&self) -> String {
        "stepped Lambertian".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        // The plane through the normal at azimuth 0.37 rad: no panel edge of either frame.
        let side = wi.y * 0.37f64.cos() - wi.x * 0.37f64.sin();
        Rgb::splat(if side > 0.0 { 1.5 / PI } else { 0.5 / PI })
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let wi = sample_cosine_hemisphere(u);
        let pdf = cosine_hemisphere_pdf(wi);
        Some(BrdfSample { wi, pdf, weight: self.eval(wi, wo) * (wi.z / pdf) })
    }
    fn pdf(&self, wi: DVec3, _wo: DVec3) -> f64 {
        cosine_hemisphere_pdf(wi)
    }
}

/// Where a [`ConeGain`] adds its gain.
#[derive(Clone, Copy, Debug)]
pub enum GainRegion {
    /// wo within `half_angle` of `centre` (a cone of outgoing directions).
    Cone { centre: DVec3, half_angle: f64 },
    /// |θo − θc| < `half_width` (a band of polar angles, the isotropic analogue of a cone; a
    /// cap around the pole when θc = 0).
    Band { theta: f64, half_width: f64 },
    /// A smooth bump (1 − (a/h)²)² of the angle a from `centre`, h = `half_angle`: the albedo
    /// rises above 1 only in a cone narrower than h, and falls smoothly to the model's.
    Bump { centre: DVec3, half_angle: f64 },
    /// The cone about `centre` and its three images by the mirrors x → −x and y → −y: a gain
    /// that keeps a mirror-symmetric model mirror symmetric.
    MirroredCones { centre: DVec3, half_angle: f64 },
}

impl GainRegion {
    /// The weight of the gain at `wo`: 1 inside a cone or a band, 0 outside; the bump's value.
    pub fn weight(&self, wo: DVec3) -> f64 {
        match *self {
            GainRegion::Cone { centre, half_angle } => {
                if wo.dot(centre) > half_angle.cos() {
                    1.0
                } else {
                    0.0
                }
            }
            GainRegion::Band { theta, half_width } => {
                let inside = (wo.z.clamp(-1.0, 1.0).acos() - theta).abs() < half_width;
                if inside { 1.0 } else { 0.0 }
            }
            GainRegion::MirroredCones { centre, half_angle } => {
                let fold = |w: DVec3| DVec3::new(w.x.abs(), w.y.abs(), w.z);
                GainRegion::Cone { centre: fold(centre), half_angle }.weight(fold(wo))
            }
            GainRegion::Bump { centre, half_angle } => {
                let a = wo.dot(centre).clamp(-1.0, 1.0).acos() / half_angle;
                if a < 1.0 { (1.0 - a * a).powi(2) } else { 0.0 }
            }
        }
    }

    /// True where the weight is not 0.
    pub fn contains(&self, wo: DVec3) -> bool {
        self.weight(wo) > 0.0
    }
}

/// A correct model whose f is multiplied by 1 + `gain` for outgoing directions in a small
/// region: its albedo exceeds 1 there and nowhere else (when `gain` is large enough), a defect
/// a coarse scan of wo steps over. Everything else is the inner model's, its `lobe` hint and
/// isotropy included (a band keeps an isotropic model isotropic; a cone does not, and the
/// wrapper then says so).
pub struct ConeGain {
    /// The correct model.
    pub inner: Box<dyn Brdf>,
    /// Where the gain is.
    pub region: GainRegion,
    /// The relative gain.
    pub gain: f64,
}

impl ConeGain {
    fn factor(&self, wo: DVec3) -> f64 {
        1.0 + self.gain * self.region.weight(wo)
    }
}

impl Brdf for ConeGain {
    fn name(&self) -> String {
        format!("{} × (1 + {}) in {:?}", self.inner.name(), self.gain, self.region)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo) * self.factor(wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.inner.sample(wo, u)?;
        Some(BrdfSample { weight: s.weight * self.factor(wo), ..s })
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn incident_grid(&self, wo: DVec3) -> Option<brdf::IncidentGrid> {
        self.inner.incident_grid(wo)
    }
    fn is_isotropic(&self) -> bool {
        self.inner.is_isotropic() && matches!(self.region, GainRegion::Band { .. })
    }
    fn is_mirror_symmetric(&self) -> bool {
        self.inner.is_mirror_symmetric()
            && matches!(self.region, GainRegion::Band { .. } | GainRegion::MirroredCones { .. })
    }
}

/// A model that declares the symmetries it is given, true or not (as a user's type may):
/// everything else is the inner model's.
pub struct DeclaresSymmetry {
    /// The model.
    pub inner: Box<dyn Brdf>,
    /// What [`Brdf::is_isotropic`] says.
    pub isotropic: bool,
    /// What [`Brdf::is_mirror_symmetric`] says.
    pub mirror: bool,
}

impl Brdf for DeclaresSymmetry {
    fn name(&self) -> String {
        format!("{} (isotropic: {}, mirror: {})", self.inner.name(), self.isotropic, self.mirror)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.inner.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.inner.sample(wo, u)
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.inner.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.inner.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        self.isotropic
    }
    fn is_mirror_symmetric(&self) -> bool {
        self.mirror
    }
}

/// A Lambertian of the given albedo that says it is anisotropic (as a user's type may), so
/// that `verify` searches every outgoing direction.
pub struct AnisotropicLambertian(pub f64);

impl Brdf for AnisotropicLambertian {
    fn name(&self) -> String {
        format!("Lambertian {} (anisotropic by claim)", self.0)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z > 0.0 && wo.z > 0.0 { Rgb::splat(self.0 * FRAC_1_PI) } else { Rgb::ZERO }
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
}

/// 1/π − (1/π + `depth`)·cos²⁰ α around the mirror direction: f dips to −`depth` there. A
/// dip of 1e-14 is rounding (within the positivity tolerance, 1e-12 of max|f|), one of 1e-6
/// is not.
pub struct Dip {
    /// How far below 0 f goes.
    pub depth: f64,
}

impl Brdf for Dip {
    fn name(&self) -> String {
        format!("1/π − (1/π + {:e}) cos²⁰", self.depth)
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let c = reflect_about_normal(wo).dot(wi).max(0.0);
        Rgb::splat(FRAC_1_PI - (FRAC_1_PI + self.depth) * c.powi(20))
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        (wo.z > 0.0).then_some(())?;
        let wi = sample_cosine_hemisphere(u);
        BrdfSample::from_eval(wi, self.pdf(wi, wo), self.eval_cos(wi, wo))
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z > 0.0 && wo.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// Phong whose sampler draws a lobe `1 + width_error` times as wide as its `eval` and `pdf`
/// say: the exponent of the draws is n / (1 + ε)², since a cosⁿ lobe has width 1/√n. The
/// shape error only the chi-square test sees (the weights are f·cos θi / pdf of the claimed
/// density, so `sample_weight` passes; ∫ pdf = 1 − P(fail) as claimed, up to the small change
/// in the fraction of failed draws).
pub struct WidthOff {
    /// The claimed lobe.
    pub claimed: Phong,
    /// The lobe drawn.
    pub drawn: Phong,
}

impl WidthOff {
    /// Phong of exponent `n` (lobe normalization) drawn (1 + ε) times as wide.
    pub fn new(n: f64, width_error: f64) -> WidthOff {
        let drawn = n / (1.0 + width_error).powi(2);
        WidthOff {
            claimed: Phong::new(n, Rgb::ONE, PhongNormalization::Lobe).unwrap(),
            drawn: Phong::new(drawn, Rgb::ONE, PhongNormalization::Lobe).unwrap(),
        }
    }
}

impl Brdf for WidthOff {
    fn name(&self) -> String {
        format!("{} drawn as {}", self.claimed.name(), self.drawn.name())
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.claimed.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.drawn.sample(wo, u)?;
        let pdf = self.claimed.pdf(s.wi, wo);
        Some(BrdfSample { wi: s.wi, pdf, weight: self.claimed.eval_cos(s.wi, wo) / pdf })
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.claimed.pdf(wi, wo)
    }
    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        self.claimed.lobe(wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// GGX α = 0.3 written from the textbook: h = normalize(wi + wo) and Λ through tan²θ. Where
/// both directions graze the horizon on opposite sides, wi + wo is as short as their z, its
/// squared length underflows and h, D, f and the pdf are NaN; elsewhere it is the built-in
/// GGX (its sampler is the built-in's).
pub struct TextbookGgx(pub brdf::models::Microfacet);

impl TextbookGgx {
    fn d_and_lambdas(wi: DVec3, wo: DVec3) -> (f64, f64, f64) {
        let h = (wi + wo).normalize();
        let a2 = 0.09;
        let t = h.z * h.z * (a2 - 1.0) + 1.0;
        let lambda = |w: DVec3| {
            let s = a2 * (1.0 - w.z * w.z) / (w.z * w.z);
            s / (2.0 * (1.0 + (1.0 + s).sqrt()))
        };
        (a2 / (PI * t * t), lambda(wi), lambda(wo))
    }
}

impl Brdf for TextbookGgx {
    fn name(&self) -> String {
        "textbook GGX (α = 0.3)".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let (d, li, lo) = Self::d_and_lambdas(wi, wo);
        Rgb::splat(d / ((1.0 + li + lo) * 4.0 * wi.z * wo.z))
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.0.sample(wo, u)
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        // D_wo(h) / (4 wo·h) = D(h) / (4 (1 + Λ(wo)) cos θo).
        let (d, _, lo) = Self::d_and_lambdas(wi, wo);
        d / (4.0 * (1.0 + lo) * wo.z)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}

/// A Lambertian whose sample weight is computed as ρ·cos²θo/cos²θo: right wherever cos²θo does
/// not underflow, NaN (0/0) where wo grazes the horizon below cos θo ≈ 1.5e-162.
pub struct GrazingNanWeight(pub brdf::Lambertian);

impl Brdf for GrazingNanWeight {
    fn name(&self) -> String {
        "Lambertian with a weight through cos²θo".into()
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.0.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.0.sample(wo, u)?;
        let c2 = wo.z * wo.z;
        Some(BrdfSample { weight: s.weight * c2 / c2, ..s })
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.0.pdf(wi, wo)
    }
    fn is_isotropic(&self) -> bool {
        true
    }
}
