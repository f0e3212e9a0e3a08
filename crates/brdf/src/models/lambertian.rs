//! The Lambertian (ideal diffuse) BRDF.

use std::f64::consts::FRAC_1_PI;

use glam::{DVec2, DVec3};

use crate::batch::{Directions, RgbBatch, SampleBatch, Uniforms};
use crate::error::{BrdfError, check_colour};
use crate::simd::{LANES, Real, f64x4, load, store, store_mask};
use crate::warp::{cosine_hemisphere, cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::{Brdf, BrdfSample, Rgb};

/// The Lambertian BRDF `f_r = albedo / π`, sampled with density `cos θi / π`.
///
/// Its directional albedo is `albedo` for every outgoing direction: the normalization constant
/// `1/π` solves `C ∫_{H²} cos θ dω = 1` (the course notes' first derivation; the notes fold the
/// cosine into "f_r" and write `f_r = cos θ/π`, which is this model's `f_r · cos θi`).
///
/// ```
/// use brdf::{Brdf, Lambertian, Rgb};
/// use glam::DVec3;
/// let white = Lambertian::new(Rgb::ONE).unwrap();
/// let f = white.eval(DVec3::Z, DVec3::new(0.6, 0.0, 0.8));
/// assert!((f.0[0] - 1.0 / std::f64::consts::PI).abs() < 1e-16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lambertian {
    albedo: Rgb,
}

impl Lambertian {
    /// A Lambertian surface of the given albedo (each channel finite and ≥ 0; values above 1
    /// are accepted and reported as energy gain by the verifier).
    pub fn new(albedo: Rgb) -> Result<Self, BrdfError> {
        Ok(Lambertian { albedo: check_colour("Lambertian", "albedo", albedo)? })
    }

    /// The albedo.
    pub fn albedo(&self) -> Rgb {
        self.albedo
    }
}

impl Brdf for Lambertian {
    fn name(&self) -> String {
        format!("Lambertian(albedo = {})", self.albedo)
    }

    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        if wi.z > 0.0 && wo.z > 0.0 { self.albedo * FRAC_1_PI } else { Rgb::ZERO }
    }

    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = sample_cosine_hemisphere(u);
        if wi.z <= 0.0 {
            return None;
        }
        // f cos θi / pdf = (albedo/π) cos θi / (cos θi/π) = albedo, exactly.
        Some(BrdfSample { wi, pdf: cosine_hemisphere_pdf(wi), weight: self.albedo })
    }

    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        if wo.z > 0.0 && wi.z > 0.0 { cosine_hemisphere_pdf(wi) } else { 0.0 }
    }

    fn is_isotropic(&self) -> bool {
        true
    }

    /// Its value depends on φi − φo only through cos(φi − φo) (or wi·wo).
    fn is_mirror_symmetric(&self) -> bool {
        true
    }

    fn albedo_estimate(&self, _wo: DVec3) -> Option<f64> {
        Some(self.albedo.mean())
    }

    fn eval_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        self.eval_lanes(wo, wi, out, false);
    }

    fn eval_cos_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        self.eval_lanes(wo, wi, out, true);
    }

    fn pdf_many(&self, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) {
        out.resize(wi.len(), 0.0);
        if wo.z <= 0.0 {
            out.fill(0.0);
            return;
        }
        let zero = f64x4::splat(0.0);
        for i in (0..wi.len()).step_by(LANES) {
            let z = load(&wi.z, i, 0.0);
            // cosine_hemisphere_pdf(wi) where wi.z > 0, i.e. z · 1/π.
            store(out, i, Real::select(z.gt(zero), z * f64x4::splat(FRAC_1_PI), zero));
        }
    }

    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        let n = u.len();
        out.resize(n);
        if wo.z <= 0.0 {
            (0..n).for_each(|i| out.set(i, None));
            return;
        }
        let zero = f64x4::splat(0.0);
        let [ar, ag, ab] = self.albedo.0;
        for i in (0..n).step_by(LANES) {
            let (x, y, z) = cosine_hemisphere(load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
            let ok = z.gt(zero);
            let keep = |v: f64x4| Real::select(ok, v, zero);
            store(&mut out.wi.x, i, keep(x));
            store(&mut out.wi.y, i, keep(y));
            store(&mut out.wi.z, i, keep(z));
            store(&mut out.pdf, i, keep(z.max0() * f64x4::splat(FRAC_1_PI)));
            store(&mut out.weight.r, i, keep(f64x4::splat(ar)));
            store(&mut out.weight.g, i, keep(f64x4::splat(ag)));
            store(&mut out.weight.b, i, keep(f64x4::splat(ab)));
            store_mask(&mut out.valid, i, ok);
        }
    }
}

impl Lambertian {
    /// `eval` (or `eval_cos`) four lanes at a time: albedo/π where both directions are above
    /// the horizon (times max(cos θi, 0) for `eval_cos`), 0 elsewhere.
    fn eval_lanes(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch, cosine: bool) {
        out.resize(wi.len());
        let zero = f64x4::splat(0.0);
        let up = if wo.z > 0.0 { f64x4::splat(1.0) } else { zero };
        let f = self.albedo * FRAC_1_PI;
        for i in (0..wi.len()).step_by(LANES) {
            let z = load(&wi.z, i, 0.0);
            let ok = <f64x4 as Real>::and(z.gt(zero), up.gt(zero));
            let channel = |c: f64| {
                let v = if cosine { f64x4::splat(c) * z.max0() } else { f64x4::splat(c) };
                Real::select(ok, v, zero)
            };
            store(&mut out.r, i, channel(f.0[0]));
            store(&mut out.g, i, channel(f.0[1]));
            store(&mut out.b, i, channel(f.0[2]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spherical_direction;

    #[test]
    fn eval_is_albedo_over_pi_above_and_zero_below() {
        let m = Lambertian::new(Rgb::new(0.2, 0.5, 0.9)).unwrap();
        let wo = spherical_direction(0.4, 1.0);
        let f = m.eval(spherical_direction(1.1, 3.0), wo);
        assert_eq!(f, Rgb::new(0.2, 0.5, 0.9) * FRAC_1_PI);
        assert_eq!(m.eval(DVec3::new(0.0, 0.6, -0.8), wo), Rgb::ZERO);
        assert_eq!(m.eval(wo, DVec3::new(0.0, 0.6, -0.8)), Rgb::ZERO);
        assert!(m.sample(-DVec3::Z, DVec2::splat(0.5)).is_none());
        assert_eq!(m.pdf(wo, -DVec3::Z), 0.0);
    }

    #[test]
    fn invalid_albedo_is_an_error_naming_the_channel() {
        let e = Lambertian::new(Rgb::new(0.5, f64::NAN, 0.5)).unwrap_err();
        assert_eq!(e.to_string(), "Lambertian: `albedo[1]` = NaN: must be finite and non-negative");
        assert!(Lambertian::new(Rgb::splat(-0.1)).is_err());
        assert!(Lambertian::new(Rgb::splat(f64::INFINITY)).is_err());
    }
}
