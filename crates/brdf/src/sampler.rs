//! [`DirectionSampler`]: a distribution of unit directions with an exact density — the one
//! interface a sampler test needs, whatever draws the directions (a BRDF at a fixed `wo`
//! through [`BrdfAt`], a light, a microfacet model's visible normals).
//!
//! It is to a chi-square test what Mitsuba 3's `(domain, sample_func, pdf_func)` triple is to
//! its `chi2.py`: the test takes any sampler, not only BSDFs.
//!
//! ```
//! use brdf::sampler::{BrdfAt, DirectionSampler};
//! use brdf::{Lambertian, Rgb};
//! use glam::{DVec2, DVec3};
//! let model = Lambertian::new(Rgb::ONE).unwrap();
//! let at = BrdfAt::new(&model, DVec3::Z);
//! let w = at.sample(DVec2::new(0.3, 0.7)).unwrap();
//! // Cosine-weighted: the density is cos θ / π.
//! assert!((at.pdf(w) - w.z / std::f64::consts::PI).abs() < 1e-15);
//! ```

use glam::{DVec2, DVec3};

use crate::batch::{DirectionDraws, Directions, Uniforms};
use crate::{Brdf, IncidentGrid, LobeHint};

/// Unit directions drawn from explicit uniform numbers `u ∈ [0,1)²`, with the solid-angle
/// density of the draws.
///
/// The contract is the one [`Brdf::sample`] and [`Brdf::pdf`] keep for a fixed `wo`:
/// `pdf(w)` is exactly the density with which `sample` returns `w`, draws that fail
/// (`None`) included, so ∫_{S²} pdf dω = 1 − P(None). The domain is the whole sphere; a
/// sampler of the upper hemisphere simply has pdf 0 below it.
pub trait DirectionSampler: Send + Sync {
    /// A short description, for reports (e.g. `Phong(n = 100) at θo = 30°, φo = 0°`).
    fn name(&self) -> String;

    /// Draws a unit direction, or `None` when the draw fails.
    fn sample(&self, u: DVec2) -> Option<DVec3>;

    /// The solid-angle density of [`DirectionSampler::sample`] at the unit direction `w`.
    fn pdf(&self, w: DVec3) -> f64;

    /// [`DirectionSampler::sample`] at every pair of `u`, into `out` (resized): draw `i` is bit
    /// for bit `sample(u.get(i))`. The default loops over the scalar call; samplers with a
    /// vectorised draw (a [`BrdfAt`] over [`Brdf::sample_many`], an environment map) override it.
    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        out.resize(u.len());
        for i in 0..u.len() {
            out.set(i, self.sample(u.get(i)));
        }
    }

    /// [`DirectionSampler::pdf`] at every direction of `w`, into `out` (resized): element `i`
    /// is bit for bit `pdf(w.get(i))`. The default loops over the scalar call; a [`BrdfAt`]
    /// uses the model's [`Brdf::pdf_many`].
    fn pdf_many(&self, w: &Directions, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..w.len()).map(|i| self.pdf(w.get(i))));
    }

    /// Where the density concentrates, when it has one lobe (tests refine their cells there).
    /// `None` (the default) means "no hint".
    fn lobe(&self) -> Option<LobeHint> {
        None
    }

    /// The lines of constant θ and φ (local frame) between which the density is smooth
    /// (tables, environment maps). `None` (the default) means "no such structure is known".
    fn grid(&self) -> Option<IncidentGrid> {
        None
    }
}

/// A [`Brdf`] seen as the sampler of incident directions for one outgoing direction `wo`:
/// `sample(u)` is `model.sample(wo, u)`'s `wi`, `pdf(w)` is `model.pdf(w, wo)`, and the hints
/// are the model's [`Brdf::lobe`] and [`Brdf::pdf_grid`] at `wo`.
#[derive(Clone, Copy)]
pub struct BrdfAt<'a, B: Brdf + ?Sized> {
    /// The model.
    pub model: &'a B,
    /// The fixed outgoing direction (unit).
    pub wo: DVec3,
}

impl<'a, B: Brdf + ?Sized> BrdfAt<'a, B> {
    /// The sampler of `model` at the outgoing direction `wo`.
    pub fn new(model: &'a B, wo: DVec3) -> Self {
        BrdfAt { model, wo }
    }
}

impl<B: Brdf + ?Sized> DirectionSampler for BrdfAt<'_, B> {
    fn name(&self) -> String {
        let (theta, phi) = crate::geometry::spherical_angles(self.wo);
        format!(
            "{} at θo = {:.4}°, φo = {:.4}°",
            self.model.name(),
            theta.to_degrees(),
            phi.to_degrees()
        )
    }

    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.model.sample(self.wo, u).map(|s| s.wi)
    }

    fn pdf(&self, w: DVec3) -> f64 {
        self.model.pdf(w, self.wo)
    }

    fn pdf_many(&self, w: &Directions, out: &mut Vec<f64>) {
        self.model.pdf_many(self.wo, w, out);
    }

    /// The model's [`Brdf::sample_directions_many`] (the directions and validity of its
    /// [`Brdf::sample_many`]).
    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        self.model.sample_directions_many(self.wo, u, out);
    }

    fn lobe(&self) -> Option<LobeHint> {
        self.model.lobe(self.wo)
    }

    fn grid(&self) -> Option<IncidentGrid> {
        self.model.pdf_grid(self.wo)
    }
}

macro_rules! forward_sampler {
    ($($ptr:ty),*) => {$(
        impl<T: DirectionSampler + ?Sized> DirectionSampler for $ptr {
            fn name(&self) -> String { (**self).name() }
            fn sample(&self, u: DVec2) -> Option<DVec3> { (**self).sample(u) }
            fn pdf(&self, w: DVec3) -> f64 { (**self).pdf(w) }
            fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) { (**self).sample_many(u, out) }
            fn pdf_many(&self, w: &Directions, out: &mut Vec<f64>) { (**self).pdf_many(w, out) }
            fn lobe(&self) -> Option<LobeHint> { (**self).lobe() }
            fn grid(&self) -> Option<IncidentGrid> { (**self).grid() }
        }
    )*};
}

forward_sampler!(&T, Box<T>, std::sync::Arc<T>);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Phong, PhongNormalization, Rgb};

    /// A sampler that only has the scalar call: the default `sample_many` is that call per
    /// pair, failures included.
    #[test]
    fn the_default_batch_loops_over_the_scalar_draw() {
        struct Half;
        impl DirectionSampler for Half {
            fn name(&self) -> String {
                "half".into()
            }
            fn sample(&self, u: DVec2) -> Option<DVec3> {
                (u.x < 0.5).then(|| DVec3::new(u.x, u.y, 1.0).normalize())
            }
            fn pdf(&self, _: DVec3) -> f64 {
                0.0
            }
        }
        let us: Uniforms = (0..9).map(|i| DVec2::new(i as f64 / 9.0, 0.25)).collect();
        let mut many = DirectionDraws::default();
        many.resize(20); // longer than needed: resized down
        Half.sample_many(&us, &mut many);
        assert_eq!(many.len(), 9);
        for i in 0..9 {
            assert_eq!(many.get(i), Half.sample(us.get(i)), "draw {i}");
        }
        assert_eq!(many.valid.iter().filter(|v| !**v).count(), 4);
        let w: Directions = (0..7).map(|i| DVec3::new(0.1 * i as f64, 0.0, 1.0)).collect();
        let mut pdfs = vec![1.0; 3];
        Half.pdf_many(&w, &mut pdfs);
        assert_eq!(pdfs, vec![0.0; 7]);
    }

    #[test]
    fn brdf_at_forwards_sample_pdf_and_hints() {
        let model = Phong::new(20.0, Rgb::ONE, PhongNormalization::Lobe).unwrap();
        let wo = crate::geometry::spherical_direction(0.4, 1.0);
        let at = BrdfAt::new(&model, wo);
        let u = DVec2::new(0.2, 0.9);
        let s = model.sample(wo, u).unwrap();
        assert_eq!(at.sample(u), Some(s.wi));
        assert_eq!(at.pdf(s.wi), model.pdf(s.wi, wo));
        assert_eq!(at.lobe(), model.lobe(wo));
        assert_eq!(at.grid(), model.pdf_grid(wo));
        let us: Uniforms =
            (0..37).map(|i| DVec2::new(i as f64 / 37.0, 0.9 - i as f64 / 41.0)).collect();
        let mut many = DirectionDraws::default();
        at.sample_many(&us, &mut many);
        assert_eq!(many.len(), 37);
        for i in 0..37 {
            assert_eq!(many.get(i), at.sample(us.get(i)), "draw {i}");
        }
        // The batch of densities: the model's `pdf_many`, element by element its `pdf`.
        let w: Directions = (0..37).filter_map(|i| many.get(i)).collect();
        let mut pdfs = Vec::new();
        at.pdf_many(&w, &mut pdfs);
        assert_eq!(pdfs.len(), w.len());
        for (i, p) in pdfs.iter().enumerate() {
            assert_eq!(p.to_bits(), model.pdf(w.get(i), wo).to_bits(), "pdf {i}");
        }
        let boxed: Box<dyn DirectionSampler> = Box::new(at);
        boxed.pdf_many(&w, &mut pdfs);
        assert_eq!(pdfs[3].to_bits(), model.pdf(w.get(3), wo).to_bits());
        boxed.sample_many(&us, &mut many);
        assert_eq!(many.get(5), at.sample(us.get(5)));
        assert_eq!(boxed.pdf(s.wi), model.pdf(s.wi, wo));
        assert!(boxed.name().contains("θo = 22.9183°"), "{}", boxed.name());
    }
}
