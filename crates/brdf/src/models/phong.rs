//! The normalized Phong lobe BRDF.

use std::f64::consts::{FRAC_1_PI, TAU};

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::batch::{SampleBatch, Uniforms};
use crate::error::{BrdfError, check_colour, check_non_negative};
use crate::geometry::{Frame, reflect_about_normal};
use crate::simd::{LANES, Real, V3, f64x4, load, mask_lanes};
use crate::warp::PhongLobe;
use crate::{Brdf, BrdfSample, LobeHint, Rgb};

/// Which constant C multiplies the Phong lobe `max(R·wi, 0)ⁿ`.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum PhongNormalization {
    /// `C = (n+1)/(2π)`, the course notes' constant: it makes `C ∫ max(R·ω, 0)ⁿ dω = 1`, i.e.
    /// normalizes the lobe as a distribution of directions. With the cosine factor of the
    /// reflection equation the albedo is below 1 (`(n+1)/(n+2)` at normal incidence).
    #[default]
    Lobe,
    /// `C = (n+2)/(2π)`: the albedo `∫ f cos θi dωi` is exactly 1 at normal incidence and below
    /// 1 elsewhere (Lafortune & Willems, "Using the Modified Phong Reflectance Model for
    /// Physically Based Rendering", report CW 197, KU Leuven, 1994).
    Energy,
    /// An explicit constant, to test one's own normalization.
    Constant(f64),
}

impl PhongNormalization {
    /// The constant C for exponent `n`.
    pub fn constant(self, n: f64) -> f64 {
        match self {
            PhongNormalization::Lobe => (n + 1.0) * 0.5 * FRAC_1_PI,
            PhongNormalization::Energy => (n + 2.0) * 0.5 * FRAC_1_PI,
            PhongNormalization::Constant(c) => c,
        }
    }

    /// The constant as a formula, for reports: `(n+1)/(2π)`, `(n+2)/(2π)` or the number.
    pub fn describe(self) -> String {
        match self {
            PhongNormalization::Lobe => "(n+1)/(2π)".into(),
            PhongNormalization::Energy => "(n+2)/(2π)".into(),
            PhongNormalization::Constant(c) => crate::text::num(c),
        }
    }
}

/// The Phong BRDF `f_r(wi, wo) = ks · C · max(R·wi, 0)ⁿ` with R the mirror direction of wo
/// about the normal, and 0 when either direction is below the horizon.
///
/// Sampling draws the cosⁿ lobe around R ([`PhongLobe`]); draws that fall below the horizon
/// return `None`, and [`Brdf::pdf`] is the lobe density restricted to the upper hemisphere, so
/// that it integrates to 1 − P(None).
///
/// The model is reciprocal, since R·wi = (mirror of wo)·wi = wo·(mirror of wi).
///
/// ```
/// use brdf::{Brdf, Phong, PhongNormalization, Rgb};
/// use glam::DVec3;
/// let p = Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
/// // At the mirror direction the lobe is at its peak C = (n+2)/(2π).
/// let f = p.eval(DVec3::Z, DVec3::Z);
/// assert!((f.0[0] - 12.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-14);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    exponent: f64,
    specular: Rgb,
    normalization: PhongNormalization,
    /// ks · C
    scale: Rgb,
    /// ks · C · 2π/(n+1): the sample weight divided by cos θi.
    weight_scale: Rgb,
    lobe: PhongLobe,
}

impl Phong {
    /// The Phong BRDF with exponent `n ≥ 0`, specular colour `ks ≥ 0` and a normalization.
    pub fn new(
        exponent: f64,
        specular: Rgb,
        normalization: PhongNormalization,
    ) -> Result<Self, BrdfError> {
        let n = check_non_negative("Phong", "exponent", exponent)?;
        let ks = check_colour("Phong", "specular", specular)?;
        if let PhongNormalization::Constant(c) = normalization {
            check_non_negative("Phong", "normalization", c)?;
        }
        let c = normalization.constant(n);
        Ok(Phong {
            exponent: n,
            specular: ks,
            normalization,
            scale: ks * c,
            weight_scale: ks * (c * TAU / (n + 1.0)),
            lobe: PhongLobe::new(n),
        })
    }

    /// The exponent n.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// The specular colour ks.
    pub fn specular(&self) -> Rgb {
        self.specular
    }

    /// The normalization.
    pub fn normalization(&self) -> PhongNormalization {
        self.normalization
    }

    /// The constant C.
    pub fn constant(&self) -> f64 {
        self.normalization.constant(self.exponent)
    }

    /// ks · C, the factor in front of the lobe.
    pub(crate) fn scale(&self) -> Rgb {
        self.scale
    }

    /// [`Brdf::sample`] at four pairs (u0, u1) for `wo` above the horizon, `frame` the frame of
    /// its mirror direction R: lane for lane the scalar result.
    #[inline]
    pub(crate) fn sample_lanes(
        &self,
        wo: DVec3,
        frame: &Frame,
        u0: f64x4,
        u1: f64x4,
    ) -> [Option<BrdfSample>; LANES] {
        let r = frame.n;
        let (lx, ly, lz, pdf) = self.lobe.sample_local_kernel(u0, u1);
        let (x, y, z) = frame.from_frame_lanes(lx, ly, lz);
        let ok = mask_lanes(z.gt(f64x4::splat(0.0)));
        let cos_r = (x * f64x4::splat(r.x) + y * f64x4::splat(r.y)) + z * f64x4::splat(r.z);
        let rim = mask_lanes(cos_r.lt(f64x4::splat(1e-3)));
        let (w, pdf) = (V3::new(x, y, z).lanes(), pdf.to_array());
        std::array::from_fn(|l| {
            let wi = w[l];
            let pdf = if ok[l] && rim[l] { self.pdf(wi, wo) } else { pdf[l] };
            (ok[l] && pdf > 0.0).then(|| BrdfSample { wi, pdf, weight: self.weight_scale * wi.z })
        })
    }

    /// The sampling lobe, a [`PhongLobe`] of the same exponent.
    pub(crate) fn lobe_warp(&self) -> &PhongLobe {
        &self.lobe
    }

    /// The lobe `max(c, 0)ⁿ` with `0⁰ = 0`.
    pub(crate) fn lobe_value(&self, cos_alpha: f64) -> f64 {
        if cos_alpha > 0.0 { cos_alpha.powf(self.exponent) } else { 0.0 }
    }
}

impl Brdf for Phong {
    fn name(&self) -> String {
        let ks = if self.specular == Rgb::ONE {
            String::new()
        } else {
            format!(", ks = {}", self.specular)
        };
        format!(
            "Phong(n = {}, C = {}{ks})",
            crate::text::num(self.exponent),
            self.normalization.describe()
        )
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.scale * self.lobe_value(reflect_about_normal(wo).dot(wi))
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let r = reflect_about_normal(wo);
        let (wi, mut pdf) = self.lobe.sample_with_pdf(r, u);
        if wi.z <= 0.0 {
            return None;
        }
        // The density computed while sampling agrees with `pdf(wi)` to n·ε/cos α relative; at the
        // rim of the lobe (rare) recompute it from wi itself so the two stay consistent.
        if r.dot(wi) < 1e-3 {
            pdf = self.pdf(wi, wo);
        }
        if pdf <= 0.0 {
            return None;
        }
        // f cos θi / pdf = ks C cosⁿα cos θi / ((n+1)/(2π) cosⁿα), in closed form.
        Some(BrdfSample { wi, pdf, weight: self.weight_scale * wi.z })
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        self.lobe.pdf(reflect_about_normal(wo), wi)
    }

    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        Some(LobeHint::cosine_power(reflect_about_normal(wo), self.exponent))
    }

    /// Four lanes at a time: the lobe's kernel and the frame of R once per batch; the rare
    /// draws at the rim of the lobe (R·wi < 10⁻³) recompute their density by the scalar
    /// [`Brdf::pdf`], as [`Brdf::sample`] does.
    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        let n = u.len();
        out.resize(n);
        if wo.z <= 0.0 {
            (0..n).for_each(|i| out.set(i, None));
            return;
        }
        let frame = Frame::from_axis(reflect_about_normal(wo));
        for i in (0..n).step_by(LANES) {
            let s = self.sample_lanes(wo, &frame, load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
            for (l, s) in s.into_iter().enumerate().take(n - i) {
                out.set(i + l, s);
            }
        }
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
    fn constants_are_the_closed_forms() {
        let two_pi = 2.0 * std::f64::consts::PI;
        assert_eq!(PhongNormalization::Lobe.constant(10.0), 11.0 / two_pi);
        assert_eq!(PhongNormalization::Energy.constant(10.0), 12.0 / two_pi);
        assert_eq!(PhongNormalization::Constant(0.3).constant(10.0), 0.3);
    }

    #[test]
    fn eval_is_reciprocal_and_zero_below_the_horizon() {
        let p = Phong::new(7.0, Rgb::new(1.0, 0.5, 0.25), PhongNormalization::Energy).unwrap();
        let a = spherical_direction(0.3, 0.2);
        let b = spherical_direction(0.5, 3.0);
        assert_eq!(p.eval(a, b), p.eval(b, a));
        assert!(p.eval(a, b).max_channel() > 0.0);
        assert_eq!(p.eval(DVec3::new(0.6, 0.0, -0.8), b), Rgb::ZERO);
        // Opposite side of the lobe: R·wi < 0.
        let wo = spherical_direction(1.2, 0.0);
        let wi = spherical_direction(1.2, 0.0);
        assert_eq!(p.eval(wi, wo), Rgb::ZERO);
    }

    #[test]
    fn sample_weight_is_f_cos_over_pdf() {
        let p = Phong::new(30.0, Rgb::splat(0.8), PhongNormalization::Constant(3.0)).unwrap();
        let wo = spherical_direction(0.6, 1.0);
        let mut count = 0;
        for i in 0..100 {
            let u = DVec2::new((i as f64 + 0.5) / 100.0, (i as f64 * 0.618_034).fract());
            if let Some(s) = p.sample(wo, u) {
                count += 1;
                let expected = p.eval(s.wi, wo) * s.wi.z / s.pdf;
                assert!((s.weight - expected).max_channel().abs() < 1e-12 * expected.max_channel());
                assert!((s.pdf - p.pdf(s.wi, wo)).abs() < 1e-13 * s.pdf);
            }
        }
        assert!(count > 90);
    }

    #[test]
    fn below_horizon_draws_fail_at_grazing_outgoing_directions() {
        let p = Phong::new(1.0, Rgb::ONE, PhongNormalization::Lobe).unwrap();
        let wo = spherical_direction(1.5, 0.0);
        let failures = (0..1000)
            .filter(|i| {
                let u = DVec2::new((*i as f64 + 0.5) / 1000.0, (*i as f64 * 0.618_034).fract());
                p.sample(wo, u).is_none()
            })
            .count();
        assert!(failures > 100, "{failures}");
    }

    #[test]
    fn invalid_parameters_are_errors() {
        for n in [f64::NAN, -1.0, f64::INFINITY] {
            let e = Phong::new(n, Rgb::ONE, PhongNormalization::Lobe).unwrap_err();
            assert!(e.to_string().starts_with("Phong: `exponent`"), "{e}");
        }
        assert!(Phong::new(1.0, Rgb::splat(-1.0), PhongNormalization::Lobe).is_err());
        assert!(Phong::new(1.0, Rgb::ONE, PhongNormalization::Constant(f64::NAN)).is_err());
    }
}
