//! The microfacet BRDF: GGX or Beckmann normals, Smith masking, a Fresnel factor, sampled
//! through the visible normals or the distribution of normals.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::batch::{DirectionDraws, Directions, RgbBatch, SampleBatch, Uniforms};
use crate::geometry::reflect_about_normal;
use crate::microfacet::ggx_kernel::{GgxDraw, GgxKernel};
use crate::microfacet::{
    Alpha, Beckmann, Distribution, Masking, MicrofacetDistribution, Ndf, VisibleNormalSampler,
    VisibleSlopes,
};
use crate::models::Fresnel;
use crate::simd::{LANES, Real, V3, f64x4, load, mask_lanes, store, store_mask};
use crate::{Brdf, BrdfError, BrdfSample, LobeHint, Rgb};

/// How [`Microfacet`] draws its incident directions, as written in a spec.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MicrofacetSampling {
    /// Through the visible normals of wo: Heitz 2018 for GGX, Heitz & d'Eon 2014 for Beckmann.
    #[default]
    Vndf,
    /// Through the visible normals of wo by Dupuy & Benyoub 2023's spherical caps (GGX only).
    VndfSphericalCap,
    /// Through the distribution of normals, density D(h) cos θh (Walter et al. 2007).
    Ndf,
}

/// The microfacet BRDF of Walter et al., "Microfacet Models for Refraction through Rough
/// Surfaces", EGSR 2007, eq. 20 (Cook & Torrance's form):
///
/// `f_r(wi, wo) = F(wo·h) D(h) G2(wi, wo, h) / (4 cos θi cos θo)`, `h = (wi + wo)/‖wi + wo‖`,
///
/// with D GGX (eq. 33) or Beckmann (eq. 25), anisotropic through (αx, αy) (Heitz 2014,
/// eqs. 82 and 85), Smith's G2 separable or height-correlated (Heitz 2014, eqs. 98–99) from the
/// closed-form Λ (eqs. 83 and 86), and F one of [`Fresnel`]. It is reciprocal (h, G2 and F are
/// symmetric in wi and wo).
///
/// **Sampling.** A normal h is drawn, and wi = 2 (wo·h) h − wo; draws below the horizon fail.
/// - Visible normals (Heitz & d'Eon 2014; Heitz 2018; Dupuy & Benyoub 2023): density
///   D_wo(h) = G1(wo) (wo·h) D(h) / cos θo, so pdf(wi) = D_wo(h) / (4 wo·h)
///   = D(h) / (4 (1 + Λ(wo)) cos θo) and the weight f cos θi / pdf = F(wo·h) G2 / G1(wo),
///   which is (1 + Λ(wo)) / (1 + Λ(wi) + Λ(wo)) ≤ 1 for height-correlated masking.
/// - Normals (Walter 2007, eqs. 35–36 for GGX, 28–29 for Beckmann): density D(h) cos θh, so
///   pdf(wi) = D(h) cos θh / (4 wo·h) (eq. 14).
///
/// [`Brdf::pdf`] evaluates these formulas at h = normalize(wi + wo), and so does
/// [`Brdf::sample`] once it has its wi (not at the h it drew, which at grazing wo differs from
/// it by rounding amplified by 1/(wo·h)): `sample(wo, u).pdf == pdf(wi, wo)` bit for bit.
///
/// ```
/// use brdf::{Brdf, models::{Microfacet, MicrofacetSampling, Fresnel}};
/// use brdf::microfacet::{Alpha, Distribution, Masking};
/// use glam::{DVec2, DVec3};
/// let m = Microfacet::new(Distribution::Ggx, Alpha::Isotropic(0.3), Masking::HeightCorrelated,
///     Fresnel::Dielectric { eta: 1.5 }, MicrofacetSampling::Vndf)?;
/// let wo = DVec3::new(0.6, 0.0, 0.8);
/// let s = m.sample(wo, DVec2::new(0.3, 0.6)).unwrap();
/// assert!((s.pdf / m.pdf(s.wi, wo) - 1.0).abs() < 1e-12);
/// let f_cos = m.eval(s.wi, wo) * s.wi.z;
/// assert!(((f_cos / s.pdf) - s.weight).max_channel().abs() < 1e-12);
/// # Ok::<(), brdf::BrdfError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    ndf: Ndf,
    masking: Masking,
    fresnel: Fresnel,
    sampling: MicrofacetSampling,
    visible: VisibleNormalSampler,
}

impl Microfacet {
    /// The model; α must be finite and > 0, the Fresnel parameters valid, and the sampling
    /// supported by the distribution (spherical caps are GGX's).
    pub fn new(
        distribution: Distribution,
        alpha: Alpha,
        masking: Masking,
        fresnel: Fresnel,
        sampling: MicrofacetSampling,
    ) -> Result<Self, BrdfError> {
        let (ax, ay) = alpha.xy();
        let ndf = Ndf::new("Microfacet", distribution, ax, ay)?;
        let fresnel = fresnel.validate("Microfacet")?;
        let visible = match sampling {
            MicrofacetSampling::VndfSphericalCap => VisibleNormalSampler::SphericalCap,
            _ => ndf.default_visible_sampler(),
        };
        if !ndf.supports(visible) {
            return Err(BrdfError::InvalidParameter {
                model: "Microfacet",
                field: "sampling".into(),
                value: format!("{sampling:?} with distribution {}", distribution.as_str()),
                requirement: "spherical caps sample GGX's visible normals only (use Vndf or Ndf \
                              with Beckmann)",
            });
        }
        Ok(Microfacet { ndf, masking, fresnel, sampling, visible })
    }

    /// The distribution of normals.
    pub fn ndf(&self) -> &Ndf {
        &self.ndf
    }

    /// The masking-shadowing function.
    pub fn masking(&self) -> Masking {
        self.masking
    }

    /// The Fresnel factor.
    pub fn fresnel(&self) -> Fresnel {
        self.fresnel
    }

    /// The sampling strategy.
    pub fn sampling(&self) -> MicrofacetSampling {
        self.sampling
    }

    /// The same model with F = 1 (its white-furnace albedo is the single-scattering energy).
    pub fn with_fresnel_one(&self) -> Microfacet {
        Microfacet { fresnel: Fresnel::One, ..*self }
    }

    /// The GGX kernels and how this model draws its normals, for GGX.
    #[inline]
    fn ggx(&self) -> Option<(&GgxKernel, GgxDraw)> {
        match &self.ndf {
            Ndf::Ggx(g) => Some((g.kernel(), self.ggx_draw())),
            Ndf::Beckmann(_) => None,
        }
    }

    fn ggx_draw(&self) -> GgxDraw {
        match (self.sampling, self.visible) {
            (MicrofacetSampling::Ndf, _) => GgxDraw::Normals,
            (_, VisibleNormalSampler::SphericalCap) => GgxDraw::Cap,
            _ => GgxDraw::Heitz,
        }
    }

    /// f_r by the GGX kernel, every lane.
    #[inline(always)]
    fn ggx_eval<R: Real>(&self, k: &GgxKernel, wi: V3<R>, wo: V3<R>) -> [R; 3] {
        let shape = k.shape(self.masking, wi, wo);
        match &self.fresnel {
            Fresnel::One => [shape; 3],
            f => fresnel_times(f, GgxKernel::cos_h(wi, wo), shape),
        }
    }

    /// [`Brdf::eval`] for GGX: the F = 1 case returns its one value without going through
    /// the array of the three channels.
    #[inline(always)]
    fn ggx_eval_one(&self, k: &GgxKernel, wi: DVec3, wo: DVec3) -> Rgb {
        let (wi, wo) = (V3::of_split(wi), V3::of_split(wo));
        match &self.fresnel {
            Fresnel::One => Rgb::splat(k.shape(self.masking, wi, wo)),
            f => {
                let shape = k.shape(self.masking, wi, wo);
                Rgb(fresnel_times(f, GgxKernel::cos_h(wi, wo), shape))
            }
        }
    }

    /// A draw by the GGX kernel, every lane: (wi, pdf, weight, valid), zero where not valid.
    #[inline(always)]
    fn ggx_sample<R: Real>(
        &self,
        k: &GgxKernel,
        draw: GgxDraw,
        wo: V3<R>,
        u0: R,
        u1: R,
    ) -> (V3<R>, R, [R; 3], R::Mask) {
        let s = k.sample(draw, self.masking, wo, u0, u1);
        let weight = match self.fresnel {
            Fresnel::One => [s.ratio; 3],
            f => f.eval_lanes(s.cos_h).map(|f| R::select(s.valid, f * s.ratio, R::splat(0.0))),
        };
        (s.wi, s.pdf, weight, s.valid)
    }

    /// f_r by Beckmann's kernels, every lane, given Λ(wo): 0 where wi or wo is below the
    /// horizon (a NaN cosine is not: its NaN is kept) or D(h) G2 is 0, else
    /// F(wo·h) D(h) G2 / (4 cos θi cos θo) at h = normalize(wi + wo) (glam's `normalize`: m
    /// times 1/‖m‖). Λ(wi), Beckmann's costliest term, is skipped where every lane is 0
    /// already (for `f64`, the scalar call's early return).
    #[inline(always)]
    fn beckmann_eval<R: Real>(&self, b: &Beckmann, wi: V3<R>, wo: V3<R>, lambda_o: R) -> [R; 3] {
        let zero = R::splat(0.0);
        let below = R::or(wi.z.le(zero), wo.z.le(zero));
        let h = (wi + wo).normalized();
        let d = b.d_lanes(h);
        let none = R::or(below, d.eq(zero));
        if R::all(none) {
            return [zero; 3];
        }
        let g2 = self.masking.g2_lanes(b.lambda_lanes(wi), lambda_o);
        let shape = d * g2 / (R::splat(4.0) * wi.z * wo.z);
        // G2 = 0 is 0 even where 4 cos θi cos θo underflows with it (a subnormal cos θi, whose
        // Λ is ∞): 0/0 there.
        let skip = R::or(R::or(none, g2.eq(zero)), shape.eq(zero));
        let f = match self.fresnel {
            Fresnel::One => [shape; 3],
            f => fresnel_times(&f, wo.dot(h), shape),
        };
        f.map(|f| R::select(skip, zero, f))
    }

    /// [`Brdf::eval`] by Beckmann's kernels, one lane.
    #[inline(never)]
    fn eval_general(&self, b: &Beckmann, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        let (wi, wo) = (V3::of(wi), V3::of(wo));
        Rgb(self.beckmann_eval(b, wi, wo, b.lambda_lanes(wo)))
    }

    /// [`Brdf::eval_many`] (`COS = false`) or [`Brdf::eval_cos_many`] (`COS = true`) of a
    /// Beckmann model, four lanes at a time by [`Microfacet::beckmann_eval`], Λ(wo) computed
    /// once for the batch: element `i` is bit for bit `eval(wi[i], wo)` (times
    /// `max(cos θi, 0)`).
    fn beckmann_eval_many<const COS: bool>(
        &self,
        b: &Beckmann,
        wo: DVec3,
        wi: &Directions,
        out: &mut RgbBatch,
    ) {
        out.resize(wi.len());
        let lambda_o = f64x4::splat(b.lambda(wo));
        let wo = V3::splat(wo);
        for i in (0..wi.len()).step_by(LANES) {
            let w = V3::load(wi, i, 0.0);
            let mut f = self.beckmann_eval(b, w, wo, lambda_o);
            if COS {
                let cos = w.z.max0();
                f = f.map(|f| f * cos);
            }
            let [r, g, bl] = f;
            store(&mut out.r, i, r);
            store(&mut out.g, i, g);
            store(&mut out.b, i, bl);
        }
    }

    /// The density of wi by Beckmann's kernels, every lane, given the visible-normal
    /// density's denominator `vndf_den` = 4 (1 + Λ(wo)) cos θo (unused for NDF sampling): 0
    /// where wi or wo is below the horizon (a NaN cosine keeps its NaN), else
    /// D(h) cos θh / (4 wo·h) or D(h) / vndf_den at h = normalize(wi + wo).
    #[inline(always)]
    fn beckmann_pdf<R: Real>(&self, b: &Beckmann, wi: V3<R>, wo: V3<R>, vndf_den: R) -> R {
        let zero = R::splat(0.0);
        let below = R::or(wi.z.le(zero), wo.z.le(zero));
        let h = (wi + wo).normalized();
        let d = b.d_lanes(h);
        let p = match self.sampling {
            MicrofacetSampling::Ndf => d * h.z / (R::splat(4.0) * wo.dot(h)),
            _ => d / vndf_den,
        };
        R::select(below, zero, p)
    }

    /// 4 (1 + Λ(wo)) cos θo, the visible-normal density's denominator (0, unused, for NDF
    /// sampling).
    #[inline]
    fn vndf_den(&self, b: &Beckmann, wo: DVec3) -> f64 {
        match self.sampling {
            MicrofacetSampling::Ndf => 0.0,
            _ => vndf_denominator(b.lambda(wo), wo.z),
        }
    }

    /// What a Beckmann draw or density at `wo` computes from `wo` alone (`None` below the
    /// horizon): Λ(wo) and, for visible-normal sampling, the slopes' setup.
    #[inline]
    fn general_at(&self, wo: DVec3) -> Option<GeneralAt> {
        if wo.z <= 0.0 {
            return None;
        }
        let slopes = match (&self.ndf, self.sampling) {
            (_, MicrofacetSampling::Ndf) => None,
            (Ndf::Beckmann(b), _) => Some((*b, b.visible_slopes(wo))),
            (Ndf::Ggx(_), _) => None,
        };
        let lambda_o = self.ndf.lambda(wo);
        Some(GeneralAt { wo, lambda_o, vndf_den: vndf_denominator(lambda_o, wo.z), slopes })
    }

    /// [`Brdf::sample`] by the distribution's own sampler, D and Λ (Beckmann).
    #[inline(never)]
    fn sample_general(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.sample_general_at(&self.general_at(wo)?, u)
    }

    /// [`Microfacet::sample_general`] at the `wo` of `at`: the same bits, `wo`'s part
    /// computed once for a batch (out of line, so that the scalar call and the batch run the
    /// same code).
    #[inline(never)]
    fn sample_general_at(&self, at: &GeneralAt, u: DVec2) -> Option<BrdfSample> {
        let (wi, h, d) = self.draw_general_at(at, u)?;
        self.weigh_general_at(at, wi, h, d, self.ndf.lambda(wi))
    }

    /// The rest of [`Microfacet::sample_general_at`] after its draw (wi, h', D(h')), given
    /// Λ(wi): its density and weight (out of line, so that the scalar call and the batch,
    /// whose Λ(wi) come from lanes, run the same code).
    #[inline(never)]
    fn weigh_general_at(
        &self,
        at: &GeneralAt,
        wi: DVec3,
        h: DVec3,
        d: f64,
        lambda_i: f64,
    ) -> Option<BrdfSample> {
        let wo = at.wo;
        let c = wo.dot(h);
        let lambda_o = at.lambda_o;
        match self.sampling {
            MicrofacetSampling::Ndf => {
                let pdf = d * h.z / (4.0 * c);
                let g2 = self.masking.g2(lambda_i, lambda_o);
                let f_cos = self.fresnel.eval(c) * (d * g2 / (4.0 * wo.z));
                BrdfSample::from_eval(wi, pdf, f_cos)
            }
            _ => {
                let pdf = visible_pdf(d, at)?;
                // f cos θi / pdf = F G2 / G1(wo), in closed form.
                let ratio = self.masking.g2_over_g1o(lambda_i, lambda_o);
                Some(BrdfSample { wi, pdf, weight: self.fresnel.eval(c) * ratio })
            }
        }
    }

    /// The draw of [`Microfacet::sample_general_at`] up to its density: wi, h' =
    /// normalize(wi + wo) and D(h'); `None` when wi is not above the horizon or h faces away
    /// from wo.
    #[inline(always)]
    fn draw_general_at(&self, at: &GeneralAt, u: DVec2) -> Option<(DVec3, DVec3, f64)> {
        let wo = at.wo;
        let h = match &at.slopes {
            Some((b, slopes)) => {
                let (wi, h, d, valid) = visible_draw_lanes(b, slopes, V3::of(wo), u.x, u.y);
                return valid.then(|| (wi.vec(), h.vec(), d));
            }
            None => match self.sampling {
                MicrofacetSampling::Ndf => self.ndf.sample_normal(u),
                _ => self.ndf.sample_visible_normal(self.visible, wo, u),
            },
        };
        let wi = 2.0 * wo.dot(h) * h - wo;
        if wi.z <= 0.0 || wo.dot(h) <= 0.0 {
            return None;
        }
        // The density, value and weight at h' = normalize(wi + wo), as `pdf` and `eval`
        // compute them: at grazing wo the drawn h and h' differ by rounding amplified by
        // 1/(wo·h), and the sample must agree with `pdf(wi, wo)`.
        let h = V3::of(wi + wo).normalized().vec();
        Some((wi, h, self.ndf.d(h)))
    }

    /// [`Brdf::sample_many`] of a Beckmann model: the draws four lanes at a time (by visible
    /// normals; one at a time by the NDF), their Λ(wi) in lanes, what depends on `wo` alone
    /// (Λ(wo), the slopes' setup) once, the weights lane by lane: element `i` is bit for bit
    /// `sample(wo, u[i])`.
    fn beckmann_sample_many(&self, b: &Beckmann, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        let n = u.len();
        out.resize(n);
        let Some(at) = self.general_at(wo) else {
            for i in 0..n {
                out.set(i, None);
            }
            return;
        };
        for i in (0..n).step_by(LANES) {
            let end = (i + LANES).min(n);
            let draws: [Option<(DVec3, DVec3, f64)>; LANES] = match &at.slopes {
                Some((b, slopes)) => {
                    let (u0, u1) = (load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
                    let (wi, h, d, valid) = visible_draw_lanes(b, slopes, V3::splat(wo), u0, u1);
                    let (wi, h, d) = (wi.lanes(), h.lanes(), d.to_array());
                    let valid = mask_lanes(valid);
                    std::array::from_fn(|l| valid[l].then(|| (wi[l], h[l], d[l])))
                }
                None => std::array::from_fn(|l| {
                    (i + l < end).then(|| self.draw_general_at(&at, u.get(i + l))).flatten()
                }),
            };
            // A failed draw's lane holds the pole (Λ = 0, and unused).
            let wi = draws.map(|d| d.map_or(DVec3::Z, |d| d.0));
            let lanes = V3::new(
                f64x4::new(wi.map(|w| w.x)),
                f64x4::new(wi.map(|w| w.y)),
                f64x4::new(wi.map(|w| w.z)),
            );
            let lambda_i = b.lambda_lanes(lanes).to_array();
            for l in 0..end - i {
                let s = draws[l]
                    .and_then(|(wi, h, d)| self.weigh_general_at(&at, wi, h, d, lambda_i[l]));
                out.set(i + l, s);
            }
        }
    }

    /// [`Brdf::sample_directions_many`] of a Beckmann model sampled by visible normals: the
    /// draws of [`Microfacet::sample_general_at`] four lanes at a time and their validity (the
    /// density positive and finite) without the weight and its Λ(wi).
    fn visible_directions_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        let n = u.len();
        out.resize(n);
        let Some((at, (b, slopes))) = self.general_at(wo).and_then(|at| at.slopes.map(|s| (at, s)))
        else {
            for i in 0..n {
                out.set(i, None);
            }
            return;
        };
        let (zero, den) = (f64x4::ZERO, f64x4::splat(at.vndf_den));
        for i in (0..n).step_by(LANES) {
            let (u0, u1) = (load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
            let (wi, _, d, valid) = visible_draw_lanes(&b, &slopes, V3::splat(wo), u0, u1);
            // The density's test of `visible_pdf`: positive and finite.
            let pdf = d / den;
            let valid = valid & pdf.simd_gt(zero) & pdf.simd_lt(f64x4::splat(f64::INFINITY));
            store(&mut out.w.x, i, valid.select(wi.x, zero));
            store(&mut out.w.y, i, valid.select(wi.y, zero));
            store(&mut out.w.z, i, valid.select(wi.z, zero));
            store_mask(&mut out.valid, i, valid);
        }
    }

    /// [`Brdf::pdf`] by Beckmann's kernels, one lane.
    #[inline(never)]
    fn pdf_general(&self, b: &Beckmann, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        self.beckmann_pdf(b, V3::of(wi), V3::of(wo), self.vndf_den(b, wo))
    }
}

/// A Beckmann model's constants at one `wo` above the horizon (see
/// [`Microfacet::general_at`]): each the expression the scalar call evaluates, so the batches
/// built on them are bit for bit the scalar calls.
#[derive(Clone, Copy, Debug)]
struct GeneralAt {
    wo: DVec3,
    /// Λ(wo).
    lambda_o: f64,
    /// 4 (1 + Λ(wo)) cos θo, the visible-normal density's denominator.
    vndf_den: f64,
    /// The distribution and its visible slopes' setup at `wo` (visible-normal sampling).
    slopes: Option<(Beckmann, VisibleSlopes)>,
}

/// A Beckmann draw by visible normals at `wo` as a [`Real`] kernel: wi (h reflected), h' =
/// normalize(wi + wo), D(h') and whether wi is above the horizon and h faces `wo` (the test of
/// [`Microfacet::draw_general_at`], which calls it with `f64`).
#[inline(always)]
fn visible_draw_lanes<R: Real>(
    b: &Beckmann,
    slopes: &VisibleSlopes,
    wo: V3<R>,
    u0: R,
    u1: R,
) -> (V3<R>, V3<R>, R, R::Mask) {
    let zero = R::splat(0.0);
    let h = b.visible_normal_lanes(slopes, u0, u1);
    let c = wo.dot(h);
    let wi = h.scale_sub(R::splat(2.0) * c, wo);
    let valid = R::not(R::or(wi.z.le(zero), c.le(zero)));
    // The density, value and weight at h' = normalize(wi + wo), as `pdf` and `eval`
    // compute them: at grazing wo the drawn h and h' differ by rounding amplified by
    // 1/(wo·h), and the sample must agree with `pdf(wi, wo)`.
    let h = (wi + wo).normalized();
    (wi, h, b.d_lanes(h), valid)
}

/// 4 (1 + Λ(wo)) cos θo, the visible-normal density's denominator (Heitz 2014, eq. 38:
/// D_wo(h) = G1(wo) max(0, wo·h) D(h) / cos θo, and wi's density D_wo(h)/(4 wo·h)).
#[inline(always)]
fn vndf_denominator(lambda_o: f64, cos_o: f64) -> f64 {
    4.0 * (1.0 + lambda_o) * cos_o
}

/// The visible-normal density D(h')/(4 (1 + Λ(wo)) cos θo) of a Beckmann draw, `None` when it
/// is not positive and finite (the draw then fails).
#[inline(always)]
fn visible_pdf(d: f64, at: &GeneralAt) -> Option<f64> {
    let pdf = d / at.vndf_den;
    (pdf > 0.0 && pdf.is_finite()).then_some(pdf)
}

/// `F(cos_h) · v` per channel, out of line so that the F = 1 path stays small.
#[inline(never)]
fn fresnel_times<R: Real>(f: &Fresnel, cos_h: R, v: R) -> [R; 3] {
    f.eval_lanes(cos_h).map(|f| f * v)
}

impl Brdf for Microfacet {
    fn name(&self) -> String {
        let sampling = match self.sampling {
            MicrofacetSampling::Ndf => "NDF sampling",
            _ => self.visible.as_str(),
        };
        format!(
            "Microfacet({}, {}, {}, {sampling})",
            self.ndf.describe(),
            self.masking.as_str(),
            self.fresnel.describe()
        )
    }

    #[inline(always)]
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        match &self.ndf {
            Ndf::Ggx(g) => self.ggx_eval_one(g.kernel(), wi, wo),
            Ndf::Beckmann(b) => self.eval_general(b, wi, wo),
        }
    }

    /// f_r · max(cos θi, 0), with the cosine as [`Brdf::eval_cos_many`] takes it.
    fn eval_cos(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.eval(wi, wo) * wi.z.max0()
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let Some((k, draw)) = self.ggx() else { return self.sample_general(wo, u) };
        let (wi, pdf, weight, valid) = self.ggx_sample(k, draw, V3::of_split(wo), u.x, u.y);
        valid.then(|| BrdfSample { wi: wi.vec(), pdf, weight: Rgb(weight) })
    }

    #[inline]
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        match &self.ndf {
            Ndf::Ggx(g) => g.kernel().pdf(self.ggx_draw(), V3::of_split(wi), V3::of_split(wo)),
            Ndf::Beckmann(b) => self.pdf_general(b, wi, wo),
        }
    }

    /// Four lanes at a time (the kernels of the scalar call), Beckmann's Λ(wo) once.
    fn eval_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        let k = match &self.ndf {
            Ndf::Ggx(g) => g.kernel(),
            Ndf::Beckmann(b) => return self.beckmann_eval_many::<false>(b, wo, wi, out),
        };
        out.resize(wi.len());
        let wo = V3::splat(wo);
        for i in (0..wi.len()).step_by(LANES) {
            let [r, g, b] = self.ggx_eval(k, V3::load(wi, i, 0.0), wo);
            store(&mut out.r, i, r);
            store(&mut out.g, i, g);
            store(&mut out.b, i, b);
        }
    }

    /// Four lanes at a time, Beckmann's Λ(wo) once.
    fn eval_cos_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        let k = match &self.ndf {
            Ndf::Ggx(g) => g.kernel(),
            Ndf::Beckmann(b) => return self.beckmann_eval_many::<true>(b, wo, wi, out),
        };
        out.resize(wi.len());
        let wo = V3::splat(wo);
        for i in (0..wi.len()).step_by(LANES) {
            let w = V3::load(wi, i, 0.0);
            let cos = w.z.max0();
            let [r, g, b] = self.ggx_eval(k, w, wo);
            store(&mut out.r, i, r * cos);
            store(&mut out.g, i, g * cos);
            store(&mut out.b, i, b * cos);
        }
    }

    /// Four lanes at a time, Beckmann's Λ(wo) once.
    fn pdf_many(&self, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) {
        out.resize(wi.len(), 0.0);
        let wo4 = V3::splat(wo);
        match &self.ndf {
            Ndf::Ggx(g) => {
                let (k, draw) = (g.kernel(), self.ggx_draw());
                for i in (0..wi.len()).step_by(LANES) {
                    store(out, i, k.pdf(draw, V3::load(wi, i, 0.0), wo4));
                }
            }
            Ndf::Beckmann(b) => {
                let vndf_den = f64x4::splat(self.vndf_den(b, wo));
                for i in (0..wi.len()).step_by(LANES) {
                    store(out, i, self.beckmann_pdf(b, V3::load(wi, i, 0.0), wo4, vndf_den));
                }
            }
        }
    }

    /// GGX four lanes at a time; Beckmann one draw at a time but its Λ(wi) in lanes, what
    /// depends on `wo` alone (Λ(wo), the visible slopes' setup) once.
    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        let (k, draw) = match &self.ndf {
            Ndf::Ggx(g) => (g.kernel(), self.ggx_draw()),
            Ndf::Beckmann(b) => return self.beckmann_sample_many(b, wo, u, out),
        };
        let n = u.len();
        out.resize(n);
        let wo = V3::splat(wo);
        for i in (0..n).step_by(LANES) {
            let (u0, u1) = (load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
            let (wi, pdf, [r, g, b], valid) = self.ggx_sample(k, draw, wo, u0, u1);
            store(&mut out.wi.x, i, wi.x);
            store(&mut out.wi.y, i, wi.y);
            store(&mut out.wi.z, i, wi.z);
            store(&mut out.pdf, i, pdf);
            store(&mut out.weight.r, i, r);
            store(&mut out.weight.g, i, g);
            store(&mut out.weight.b, i, b);
            let lanes = mask_lanes(valid);
            let end = (i + LANES).min(n);
            out.valid[i..end].copy_from_slice(&lanes[..end - i]);
        }
    }

    /// Beckmann by visible normals without the weights (their Λ(wi): an erfc and an exponential);
    /// the others as [`Brdf::sample_many`].
    fn sample_directions_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        match (&self.ndf, self.sampling) {
            (Ndf::Beckmann(_), MicrofacetSampling::Vndf) => {
                self.visible_directions_many(wo, u, out)
            }
            _ => {
                let mut s = SampleBatch::default();
                self.sample_many(wo, u, &mut s);
                out.copy_from(&s);
            }
        }
    }

    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        Some(LobeHint {
            axis: reflect_about_normal(wo),
            width: self.ndf.lobe_width(),
            elongation: self.ndf.elongation(wo),
        })
    }

    fn is_isotropic(&self) -> bool {
        self.ndf.is_isotropic()
    }

    /// The distribution's axes are x and y: D, Λ and the Fresnel term depend on the slopes'
    /// squares and on dot products, unchanged by y → −y and by x → −x.
    fn is_mirror_symmetric(&self) -> bool {
        true
    }

    fn microfacet(&self) -> Option<&dyn MicrofacetDistribution> {
        Some(self)
    }
}

impl MicrofacetDistribution for Microfacet {
    fn describe(&self) -> String {
        format!("{}, {}, {}", self.ndf.describe(), self.masking.as_str(), self.visible.as_str())
    }

    fn alpha(&self) -> (f64, f64) {
        self.ndf.alpha()
    }

    fn d(&self, h: DVec3) -> f64 {
        self.ndf.d(h)
    }

    fn lambda(&self, w: DVec3) -> f64 {
        self.ndf.lambda(w)
    }

    fn g2(&self, wi: DVec3, wo: DVec3, h: DVec3) -> f64 {
        if wi.dot(h) <= 0.0 || wo.dot(h) <= 0.0 || wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        self.masking.g2(self.ndf.lambda(wi), self.ndf.lambda(wo))
    }

    /// Λ(wo) once (for Beckmann an exponential and an erfc per call saved).
    fn g2_at<'a>(&'a self, wo: DVec3) -> Box<dyn Fn(DVec3, DVec3) -> f64 + Sync + 'a> {
        let lambda_o = if wo.z > 0.0 { self.ndf.lambda(wo) } else { f64::INFINITY };
        Box::new(move |wi, h| {
            if wi.dot(h) <= 0.0 || wo.dot(h) <= 0.0 || wi.z <= 0.0 || wo.z <= 0.0 {
                return 0.0;
            }
            self.masking.g2(self.ndf.lambda(wi), lambda_o)
        })
    }

    fn visible_normal_pdf(&self, wo: DVec3, h: DVec3) -> f64 {
        self.ndf.visible_normal_pdf(wo, h)
    }

    fn sample_visible_normal(&self, wo: DVec3, u: DVec2) -> Option<DVec3> {
        (wo.z > 0.0).then(|| self.ndf.sample_visible_normal(self.visible, wo, u))
    }

    /// [`Ndf::elongation`]: Beckmann's anisotropic lobes (GGX's heavy tails are not peaked on
    /// its long axis far from the mirror direction).
    fn lobe_elongation(&self, wo: DVec3) -> Option<crate::Elongation> {
        self.ndf.elongation(wo)
    }

    /// Four lanes at a time ([`Ndf::sample_visible_normals_many`]); all `None` for `wo_z ≤ 0`.
    fn sample_visible_normals_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        out.resize(u.len());
        if wo.z > 0.0 {
            self.ndf.sample_visible_normals_many(self.visible, wo, u, &mut out.w);
            out.valid.fill(true);
        } else {
            (0..u.len()).for_each(|i| out.set(i, None));
        }
    }

    fn with_alpha(
        &self,
        alpha_x: f64,
        alpha_y: f64,
    ) -> Result<Box<dyn MicrofacetDistribution>, BrdfError> {
        Ok(Box::new(Microfacet {
            ndf: Ndf::new("Microfacet", self.ndf.family(), alpha_x, alpha_y)?,
            fresnel: Fresnel::One,
            ..*self
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spherical_direction;

    fn models() -> Vec<Microfacet> {
        let mut v = Vec::new();
        for (d, s) in [
            (Distribution::Ggx, MicrofacetSampling::Vndf),
            (Distribution::Ggx, MicrofacetSampling::VndfSphericalCap),
            (Distribution::Ggx, MicrofacetSampling::Ndf),
            (Distribution::Beckmann, MicrofacetSampling::Vndf),
            (Distribution::Beckmann, MicrofacetSampling::Ndf),
        ] {
            for alpha in [Alpha::Isotropic(0.4), Alpha::Anisotropic(0.2, 0.7)] {
                for masking in [Masking::HeightCorrelated, Masking::Separable] {
                    let fresnel = Fresnel::Conductor {
                        eta: Rgb::new(0.2, 0.9, 1.1),
                        k: Rgb::new(3.9, 2.4, 2.2),
                    };
                    v.push(Microfacet::new(d, alpha, masking, fresnel, s).unwrap());
                }
            }
        }
        v
    }

    /// G2 at a fixed wo is G2 bit for bit, above and below the horizon and with h facing
    /// away, for every distribution and masking.
    #[test]
    fn g2_at_a_fixed_wo_is_g2() {
        for m in models() {
            for wo in [spherical_direction(0.0, 0.0), spherical_direction(1.3, 0.4), -DVec3::Z] {
                let g2 = m.g2_at(wo);
                for k in 0..500 {
                    let wi = spherical_direction(k as f64 * 0.0071, k as f64 * 2.4);
                    for h in [(wi + wo).normalize(), DVec3::Z, -wi] {
                        let (a, b) = (g2(wi, h), m.g2(wi, wo, h));
                        assert_eq!(a.to_bits(), b.to_bits(), "{} {wo} {wi} {h}", m.name());
                    }
                }
            }
        }
    }

    #[test]
    fn sample_weight_and_pdf_agree_with_eval_and_pdf() {
        for m in models() {
            for (t, p) in [(0.1, 0.0), (0.8, 1.0), (1.45, 2.0)] {
                let wo = spherical_direction(t, p);
                let mut ok = 0;
                for i in 0..200 {
                    let u = DVec2::new((i as f64 + 0.5) / 200.0, (i as f64 * 0.618_034).fract());
                    let Some(s) = m.sample(wo, u) else { continue };
                    ok += 1;
                    let pdf = m.pdf(s.wi, wo);
                    assert_eq!(s.pdf.to_bits(), pdf.to_bits(), "{} θo {t}: {s:?}", m.name());
                    let w = m.eval(s.wi, wo) * s.wi.z / s.pdf;
                    let err = (w - s.weight).max_channel().abs().max((s.weight - w).max_channel());
                    assert!(
                        err < 1e-10 * w.max_channel(),
                        "{} θo {t}: {w} vs {}",
                        m.name(),
                        s.weight
                    );
                }
                assert!(ok > 100, "{} θo {t}: {ok}", m.name());
            }
        }
    }

    /// GGX's kernels (D without normalizing h, Λ through the stretched lengths, one
    /// division) against the textbook form evaluated by `Ggx::d` and `Ggx::lambda` (the
    /// formulas the normalization and projected-area tests of `microfacet::tests` integrate):
    /// f = F(wo·h) D(h) G2(Λ(wi), Λ(wo)) / (4 cos θi cos θo), h = normalize(wi + wo), and both
    /// densities.
    #[test]
    fn ggx_kernels_equal_the_textbook_formulas() {
        let textbook = |m: &Microfacet, wi: DVec3, wo: DVec3| {
            let h = (wi + wo).normalize();
            let (n, mask) = (m.ndf(), m.masking());
            let g2 = mask.g2(n.lambda(wi), n.lambda(wo));
            let f = m.fresnel().eval(wo.dot(h)) * (n.d(h) * g2 / (4.0 * wi.z * wo.z));
            let pdf = match m.sampling() {
                MicrofacetSampling::Ndf => n.d(h) * h.z / (4.0 * wo.dot(h)),
                _ => n.d(h) / (4.0 * (1.0 + n.lambda(wo)) * wo.z),
            };
            (f, pdf)
        };
        let mut checked = 0;
        let fresnels = [
            Fresnel::One,
            Fresnel::Schlick { f0: Rgb::new(0.04, 0.5, 0.9) },
            Fresnel::Dielectric { eta: 1.5 },
            Fresnel::Dielectric { eta: 0.7 },
        ];
        let ggx = models().into_iter().filter(|m| m.ndf().family() == Distribution::Ggx);
        for m in ggx.flat_map(|m| {
            fresnels.into_iter().map(move |f| Microfacet { fresnel: f, ..m }).chain([m])
        }) {
            for (ti, pi, to, po) in [
                (0.1, 0.0, 0.2, 1.0),
                (0.8, 1.0, 1.2, 4.0),
                (1.45, 2.0, 0.4, 2.5),
                (1.5, 0.3, 1.5, 3.4),
            ] {
                let (wi, wo) = (spherical_direction(ti, pi), spherical_direction(to, po));
                let (f, pdf) = textbook(&m, wi, wo);
                let (g, q) = (m.eval(wi, wo), m.pdf(wi, wo));
                for c in 0..3 {
                    assert!((g[c] / f[c] - 1.0).abs() < 1e-13, "{}: {g} vs {f}", m.name());
                }
                assert!((q / pdf - 1.0).abs() < 1e-13, "{}: {q} vs {pdf}", m.name());
                checked += 1;
            }
        }
        assert_eq!(checked, 12 * 5 * 4);
    }

    #[test]
    fn eval_is_reciprocal_and_the_closed_form_at_normal_incidence() {
        for m in models() {
            let (a, b) = (spherical_direction(0.3, 0.4), spherical_direction(0.9, 2.8));
            let (x, y) = (m.eval(a, b), m.eval(b, a));
            assert!((x - y).max_channel().abs() < 1e-15 * x.max_channel(), "{}", m.name());
        }
        // wi = wo = z: h = z, G2 = 1, f = F(1) D(z)/4 = F(1)/(4π αx αy) for both families.
        let m = Microfacet::new(
            Distribution::Beckmann,
            Alpha::Anisotropic(0.3, 0.5),
            Masking::Separable,
            Fresnel::Dielectric { eta: 1.5 },
            MicrofacetSampling::Ndf,
        )
        .unwrap();
        let f = m.eval(DVec3::Z, DVec3::Z)[0];
        assert!((f - 0.04 / (4.0 * std::f64::consts::PI * 0.15)).abs() < 1e-15, "{f}");
    }

    #[test]
    fn bad_parameters_are_errors_naming_the_field() {
        let new = |d, a, f, s| Microfacet::new(d, a, Masking::HeightCorrelated, f, s);
        let e = new(
            Distribution::Beckmann,
            Alpha::Isotropic(0.3),
            Fresnel::One,
            MicrofacetSampling::VndfSphericalCap,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("Microfacet: `sampling` = VndfSphericalCap with distribution Beckmann")
        );
        let e =
            new(Distribution::Ggx, Alpha::Isotropic(0.0), Fresnel::One, MicrofacetSampling::Vndf)
                .unwrap_err();
        assert!(e.to_string().contains("`alpha` = 0"), "{e}");
        let e = new(
            Distribution::Ggx,
            Alpha::Isotropic(0.5),
            Fresnel::Dielectric { eta: -1.0 },
            MicrofacetSampling::Vndf,
        )
        .unwrap_err();
        assert!(e.to_string().contains("`fresnel.eta` = -1"), "{e}");
    }
}
