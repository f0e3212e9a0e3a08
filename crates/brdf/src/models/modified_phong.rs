//! The modified Phong BRDF: a Lambertian plus a normalized Phong lobe.

use std::f64::consts::FRAC_1_PI;

use glam::{DVec2, DVec3};

use crate::batch::{SampleBatch, Uniforms};
use crate::error::{BrdfError, check_colour};
use crate::geometry::{Frame, reflect_about_normal};
use crate::simd::{LANES, f64x4, load};
use crate::warp::{
    cosine_hemisphere, cosine_hemisphere_pdf, sample_cosine_hemisphere, sample_discrete,
};
use crate::{Brdf, BrdfSample, LobeHint, Phong, PhongNormalization, Rgb};

/// The physically plausible "modified Phong" BRDF of Lafortune & Willems (1994):
/// `f_r = kd/π + ks · C · max(R·wi, 0)ⁿ`. With the `Energy` normalization it conserves energy
/// when `kd + ks ≤ 1` in every channel.
///
/// Sampling picks the diffuse lobe with probability `p_d = mean(kd)/(mean(kd) + mean(ks))` and
/// the Phong lobe otherwise ([`crate::warp::sample_discrete`], reusing `u.x`); the density is the
/// mixture `p_d cos θi/π + (1 − p_d) pdf_Phong` of the two warps' densities, and the weight is
/// `f_r cos θi` divided by that mixture density.
///
/// ```
/// use brdf::{Brdf, ModifiedPhong, PhongNormalization, Rgb};
/// use glam::{DVec2, DVec3};
/// let m = ModifiedPhong::new(Rgb::splat(0.5), Rgb::splat(0.5), 20.0, PhongNormalization::Energy).unwrap();
/// let s = m.sample(DVec3::Z, DVec2::new(0.1, 0.3)).unwrap();
/// assert!((s.pdf - m.pdf(s.wi, DVec3::Z)).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModifiedPhong {
    diffuse: Rgb,
    specular: Phong,
    /// Probability of sampling the diffuse lobe.
    p_diffuse: f64,
}

impl ModifiedPhong {
    /// kd/π + ks C max(R·wi, 0)ⁿ.
    pub fn new(
        diffuse: Rgb,
        specular: Rgb,
        exponent: f64,
        normalization: PhongNormalization,
    ) -> Result<Self, BrdfError> {
        let kd = check_colour("ModifiedPhong", "diffuse", diffuse)?;
        let ks = check_colour("ModifiedPhong", "specular", specular)?;
        let phong = Phong::new(exponent, ks, normalization).map_err(|e| match e {
            BrdfError::InvalidParameter { field, value, requirement, .. } => {
                BrdfError::InvalidParameter { model: "ModifiedPhong", field, value, requirement }
            }
            other => other,
        })?;
        let (d, s) = (kd.mean(), ks.mean());
        let p_diffuse = if d + s > 0.0 { d / (d + s) } else { 1.0 };
        Ok(ModifiedPhong { diffuse: kd, specular: phong, p_diffuse })
    }

    /// The diffuse colour kd.
    pub fn diffuse(&self) -> Rgb {
        self.diffuse
    }

    /// The specular part, a [`Phong`] BRDF.
    pub fn specular(&self) -> &Phong {
        &self.specular
    }

    /// The draw `wi` (above the horizon) with its value and mixture density: one power of R·wi
    /// serves both.
    #[inline]
    fn weigh(&self, wo: DVec3, wi: DVec3) -> Option<BrdfSample> {
        let p = self.p_diffuse;
        let lobe = self.specular.lobe_value(reflect_about_normal(wo).dot(wi));
        let f = self.diffuse * FRAC_1_PI + self.specular.scale() * lobe;
        let pdf_lobe = self.specular.lobe_warp().pdf_of_power(lobe);
        let pdf = p * cosine_hemisphere_pdf(wi) + (1.0 - p) * pdf_lobe;
        BrdfSample::from_eval(wi, pdf, f * wi.z)
    }

    /// The probability with which [`Brdf::sample`] picks the diffuse lobe.
    pub fn diffuse_probability(&self) -> f64 {
        self.p_diffuse
    }
}

impl Brdf for ModifiedPhong {
    fn name(&self) -> String {
        format!(
            "ModifiedPhong(kd = {}, ks = {}, n = {}, C = {})",
            self.diffuse,
            self.specular.specular(),
            crate::text::num(self.specular.exponent()),
            self.specular.normalization().describe()
        )
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.diffuse * FRAC_1_PI + self.specular.eval(wi, wo)
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let p = self.p_diffuse;
        let lobe = sample_discrete(&[p, 1.0 - p], u.x)?;
        let u = DVec2::new(lobe.remapped, u.y);
        let wi = match lobe.index {
            0 => sample_cosine_hemisphere(u),
            _ => self.specular.sample(wo, u)?.wi,
        };
        if wi.z <= 0.0 {
            return None;
        }
        self.weigh(wo, wi)
    }

    /// Four lanes at a time: the lobe of each lane chosen by [`sample_discrete`] as `sample`
    /// chooses it, both lobes' samplers run on every lane's remapped u.x (the cosine kernel, the
    /// Phong lanes) and each lane keeps the one it chose; the value and mixture density, one
    /// power each, are per lane.
    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        let n = u.len();
        out.resize(n);
        if wo.z <= 0.0 {
            (0..n).for_each(|i| out.set(i, None));
            return;
        }
        let frame = Frame::from_axis(reflect_about_normal(wo));
        let p = self.p_diffuse;
        for i in (0..n).step_by(LANES) {
            let (u0, u1) = (load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
            let picks = u0.to_array().map(|u| sample_discrete(&[p, 1.0 - p], u));
            let remapped = f64x4::new(picks.map(|d| d.map_or(0.5, |d| d.remapped)));
            let (dx, dy, dz) = cosine_hemisphere(remapped, u1);
            let specular = self.specular.sample_lanes(wo, &frame, remapped, u1);
            let (dx, dy, dz) = (dx.to_array(), dy.to_array(), dz.to_array());
            for (l, spec) in specular.into_iter().enumerate().take(n - i) {
                let wi = match picks[l] {
                    None => None,
                    Some(d) if d.index == 0 => Some(DVec3::new(dx[l], dy[l], dz[l])),
                    Some(_) => spec.map(|s| s.wi),
                };
                let s = wi.filter(|wi| wi.z > 0.0).and_then(|wi| self.weigh(wo, wi));
                out.set(i + l, s);
            }
        }
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let p = self.p_diffuse;
        p * cosine_hemisphere_pdf(wi) + (1.0 - p) * self.specular.pdf(wi, wo)
    }

    fn lobe(&self, wo: DVec3) -> Option<LobeHint> {
        if self.specular.specular().is_black() { None } else { self.specular.lobe(wo) }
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
    fn eval_is_the_sum_of_the_two_lobes() {
        let m =
            ModifiedPhong::new(Rgb::splat(0.3), Rgb::splat(0.6), 12.0, PhongNormalization::Energy)
                .unwrap();
        let (wi, wo) = (spherical_direction(0.3, 0.1), spherical_direction(0.35, 3.3));
        let phong = Phong::new(12.0, Rgb::splat(0.6), PhongNormalization::Energy).unwrap();
        let expected = Rgb::splat(0.3 / std::f64::consts::PI) + phong.eval(wi, wo);
        assert!((m.eval(wi, wo) - expected).max_channel().abs() < 1e-15);
        assert!((m.diffuse_probability() - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn pure_diffuse_and_pure_specular_limits() {
        let d = ModifiedPhong::new(Rgb::ONE, Rgb::ZERO, 5.0, PhongNormalization::Energy).unwrap();
        assert_eq!(d.diffuse_probability(), 1.0);
        assert!(d.lobe(DVec3::Z).is_none());
        let s = ModifiedPhong::new(Rgb::ZERO, Rgb::ONE, 5.0, PhongNormalization::Energy).unwrap();
        assert_eq!(s.diffuse_probability(), 0.0);
        let wo = spherical_direction(0.2, 0.0);
        let smp = s.sample(wo, DVec2::new(0.3, 0.5)).unwrap();
        assert!((smp.pdf - s.specular().pdf(smp.wi, wo)).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_modified_phong_model() {
        let e =
            ModifiedPhong::new(Rgb::ONE, Rgb::ONE, -2.0, PhongNormalization::Energy).unwrap_err();
        assert!(e.to_string().starts_with("ModifiedPhong: `exponent`"), "{e}");
    }
}
