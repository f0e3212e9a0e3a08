//! Batches for [`Brdf::eval_many`], [`Brdf::pdf_many`] and [`Brdf::sample_many`]: directions,
//! colours, uniform numbers and draws as structure-of-arrays (one `Vec<f64>` per component), so
//! that a model can load four lanes of one component at a time ([`crate::simd`]).
//!
//! Every batch method gives, at index `i`, exactly the bits of the scalar call on element `i`.
//!
//! ```
//! use brdf::batch::{Directions, RgbBatch};
//! use brdf::{Brdf, Lambertian, Rgb};
//! use glam::DVec3;
//! let m = Lambertian::new(Rgb::splat(0.5)).unwrap();
//! let wi = Directions::from_iter([DVec3::Z, DVec3::new(0.6, 0.0, 0.8), -DVec3::Z]);
//! let mut f = RgbBatch::default();
//! m.eval_many(DVec3::Z, &wi, &mut f);
//! assert_eq!(f.get(1), m.eval(wi.get(1), DVec3::Z));
//! assert_eq!(f.get(2), Rgb::ZERO);
//! ```

use glam::{DVec2, DVec3};

use crate::simd::{LANES, V3, f64x4, load, store, store_mask};
use crate::{Brdf, BrdfSample, Rgb};

/// Directions (or any 3-vectors) as three component arrays of equal length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Directions {
    /// The x components.
    pub x: Vec<f64>,
    /// The y components.
    pub y: Vec<f64>,
    /// The z components.
    pub z: Vec<f64>,
}

impl Directions {
    /// An empty batch with room for `n` directions.
    pub fn with_capacity(n: usize) -> Self {
        Directions { x: Vec::with_capacity(n), y: Vec::with_capacity(n), z: Vec::with_capacity(n) }
    }

    /// The number of directions.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Direction `i`.
    #[inline]
    pub fn get(&self, i: usize) -> DVec3 {
        DVec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets direction `i`.
    #[inline]
    pub fn set(&mut self, i: usize, w: DVec3) {
        (self.x[i], self.y[i], self.z[i]) = (w.x, w.y, w.z);
    }

    /// Appends a direction.
    #[inline]
    pub fn push(&mut self, w: DVec3) {
        self.x.push(w.x);
        self.y.push(w.y);
        self.z.push(w.z);
    }

    /// Removes every direction (keeping the allocations).
    pub fn clear(&mut self) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
    }

    /// Resizes to `n` directions, new ones zero.
    pub fn resize(&mut self, n: usize) {
        self.x.resize(n, 0.0);
        self.y.resize(n, 0.0);
        self.z.resize(n, 0.0);
    }

    /// The directions one by one.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = DVec3> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }
}

impl FromIterator<DVec3> for Directions {
    fn from_iter<I: IntoIterator<Item = DVec3>>(it: I) -> Self {
        let mut d = Directions::default();
        for w in it {
            d.push(w);
        }
        d
    }
}

/// Pairs of uniform numbers `u ∈ [0,1)²` for [`Brdf::sample_many`], as two arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Uniforms {
    /// The first numbers, `u.x`.
    pub u0: Vec<f64>,
    /// The second numbers, `u.y`.
    pub u1: Vec<f64>,
}

impl Uniforms {
    /// The number of pairs.
    pub fn len(&self) -> usize {
        self.u0.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.u0.is_empty()
    }

    /// Pair `i`.
    #[inline]
    pub fn get(&self, i: usize) -> DVec2 {
        DVec2::new(self.u0[i], self.u1[i])
    }

    /// Appends a pair.
    #[inline]
    pub fn push(&mut self, u: DVec2) {
        self.u0.push(u.x);
        self.u1.push(u.y);
    }

    /// Removes every pair (keeping the allocations).
    pub fn clear(&mut self) {
        self.u0.clear();
        self.u1.clear();
    }
}

impl FromIterator<DVec2> for Uniforms {
    fn from_iter<I: IntoIterator<Item = DVec2>>(it: I) -> Self {
        let mut u = Uniforms::default();
        for p in it {
            u.push(p);
        }
        u
    }
}

/// Colours as three channel arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RgbBatch {
    /// The red channel.
    pub r: Vec<f64>,
    /// The green channel.
    pub g: Vec<f64>,
    /// The blue channel.
    pub b: Vec<f64>,
}

impl RgbBatch {
    /// The number of colours.
    pub fn len(&self) -> usize {
        self.r.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.r.is_empty()
    }

    /// Colour `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Rgb {
        Rgb::new(self.r[i], self.g[i], self.b[i])
    }

    /// Sets colour `i`.
    #[inline]
    pub fn set(&mut self, i: usize, c: Rgb) {
        (self.r[i], self.g[i], self.b[i]) = (c.0[0], c.0[1], c.0[2]);
    }

    /// Resizes to `n` colours, new ones black.
    pub fn resize(&mut self, n: usize) {
        self.r.resize(n, 0.0);
        self.g.resize(n, 0.0);
        self.b.resize(n, 0.0);
    }

    /// Channel `c` (0 red, 1 green, 2 blue).
    pub fn channel(&self, c: usize) -> &[f64] {
        match c {
            0 => &self.r,
            1 => &self.g,
            _ => &self.b,
        }
    }
}

/// The draws of [`Brdf::sample_many`]: where `valid[i]` is false the scalar call returned
/// `None`, and the direction, density and weight at `i` are zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SampleBatch {
    /// The incident directions.
    pub wi: Directions,
    /// Their solid-angle densities.
    pub pdf: Vec<f64>,
    /// The weights f_r · cos θi / pdf.
    pub weight: RgbBatch,
    /// Whether draw `i` succeeded.
    pub valid: Vec<bool>,
}

impl SampleBatch {
    /// The number of draws (successful or not).
    pub fn len(&self) -> usize {
        self.pdf.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.pdf.is_empty()
    }

    /// Resizes to `n` draws (new ones failed).
    pub fn resize(&mut self, n: usize) {
        self.wi.resize(n);
        self.pdf.resize(n, 0.0);
        self.weight.resize(n);
        self.valid.resize(n, false);
    }

    /// Draw `i` as the scalar call returns it.
    #[inline]
    pub fn get(&self, i: usize) -> Option<BrdfSample> {
        self.valid[i].then(|| BrdfSample {
            wi: self.wi.get(i),
            pdf: self.pdf[i],
            weight: self.weight.get(i),
        })
    }

    /// Sets draw `i` from a scalar result.
    #[inline]
    pub fn set(&mut self, i: usize, s: Option<BrdfSample>) {
        match s {
            Some(s) => {
                self.wi.set(i, s.wi);
                self.pdf[i] = s.pdf;
                self.weight.set(i, s.weight);
                self.valid[i] = true;
            }
            None => {
                self.wi.set(i, DVec3::ZERO);
                self.pdf[i] = 0.0;
                self.weight.set(i, Rgb::ZERO);
                self.valid[i] = false;
            }
        }
    }
}

/// The draws of [`DirectionSampler::sample_many`](crate::sampler::DirectionSampler::sample_many):
/// where `valid[i]` is false the scalar call returned `None` and the direction at `i` is zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DirectionDraws {
    /// The drawn directions.
    pub w: Directions,
    /// Whether draw `i` succeeded.
    pub valid: Vec<bool>,
}

impl DirectionDraws {
    /// The number of draws (successful or not).
    pub fn len(&self) -> usize {
        self.valid.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.valid.is_empty()
    }

    /// Resizes to `n` draws (new ones failed).
    pub fn resize(&mut self, n: usize) {
        self.w.resize(n);
        self.valid.resize(n, false);
    }

    /// Draw `i` as the scalar call returns it.
    #[inline]
    pub fn get(&self, i: usize) -> Option<DVec3> {
        self.valid[i].then(|| self.w.get(i))
    }

    /// Sets draw `i` from a scalar result.
    #[inline]
    pub fn set(&mut self, i: usize, w: Option<DVec3>) {
        self.valid[i] = w.is_some();
        self.w.set(i, w.unwrap_or(DVec3::ZERO));
    }

    /// Copies the directions and validity of a [`SampleBatch`] (resized to its length).
    pub fn copy_from(&mut self, s: &SampleBatch) {
        self.w.x.clone_from(&s.wi.x);
        self.w.y.clone_from(&s.wi.y);
        self.w.z.clone_from(&s.wi.z);
        self.valid.clone_from(&s.valid);
    }
}

/// The default [`Brdf::eval_many`]: one scalar call per direction.
pub fn eval_each<M: Brdf + ?Sized>(m: &M, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
    out.resize(wi.len());
    for i in 0..wi.len() {
        out.set(i, m.eval(wi.get(i), wo));
    }
}

/// The default [`Brdf::eval_cos_many`]: one scalar call per direction.
pub fn eval_cos_each<M: Brdf + ?Sized>(m: &M, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
    out.resize(wi.len());
    for i in 0..wi.len() {
        out.set(i, m.eval_cos(wi.get(i), wo));
    }
}

/// The default [`Brdf::pdf_many`]: one scalar call per direction.
pub fn pdf_each<M: Brdf + ?Sized>(m: &M, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) {
    out.resize(wi.len(), 0.0);
    for (i, p) in out.iter_mut().enumerate() {
        *p = m.pdf(wi.get(i), wo);
    }
}

/// The default [`Brdf::sample_many`]: one scalar call per pair of uniform numbers.
pub fn sample_each<M: Brdf + ?Sized>(m: &M, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
    out.resize(u.len());
    for i in 0..u.len() {
        out.set(i, m.sample(wo, u.get(i)));
    }
}

/// [`Brdf::sample_many`] four lanes at a time through a model's draw kernel: `draw(u0, u1)`
/// gives four draws (wi, pdf, weight, valid) for lanes of `u`, and each is stored as the
/// scalar call returns it (zero where not valid). The lanes past the end of `u` draw from
/// `u = (0.5, 0.5)` and are dropped.
#[inline(always)]
pub(crate) fn sample_by_lanes(
    u: &Uniforms,
    out: &mut SampleBatch,
    mut draw: impl FnMut(f64x4, f64x4) -> (V3<f64x4>, f64x4, [f64x4; 3], f64x4),
) {
    let n = u.len();
    out.resize(n);
    for i in (0..n).step_by(LANES) {
        let (wi, pdf, weight, valid) = draw(load(&u.u0, i, 0.5), load(&u.u1, i, 0.5));
        let keep = |v: f64x4| valid.select(v, f64x4::splat(0.0));
        store(&mut out.wi.x, i, keep(wi.x));
        store(&mut out.wi.y, i, keep(wi.y));
        store(&mut out.wi.z, i, keep(wi.z));
        store(&mut out.pdf, i, keep(pdf));
        store(&mut out.weight.r, i, keep(weight[0]));
        store(&mut out.weight.g, i, keep(weight[1]));
        store(&mut out.weight.b, i, keep(weight[2]));
        store_mask(&mut out.valid, i, valid);
    }
}

/// [`Brdf::pdf_many`] four lanes at a time through a model's density kernel `pdf(wi)`.
#[inline(always)]
pub(crate) fn pdf_by_lanes(wi: &Directions, out: &mut Vec<f64>, pdf: impl Fn(V3<f64x4>) -> f64x4) {
    out.resize(wi.len(), 0.0);
    for i in (0..wi.len()).step_by(LANES) {
        store(out, i, pdf(V3::load(wi, i, 0.0)));
    }
}

/// [`Brdf::eval_many`] four lanes at a time through a model's value kernel `eval(wi)`.
#[inline(always)]
pub(crate) fn eval_by_lanes(
    wi: &Directions,
    out: &mut RgbBatch,
    eval: impl Fn(V3<f64x4>) -> [f64x4; 3],
) {
    out.resize(wi.len());
    for i in (0..wi.len()).step_by(LANES) {
        let [r, g, b] = eval(V3::load(wi, i, 0.0));
        store(&mut out.r, i, r);
        store(&mut out.g, i, g);
        store(&mut out.b, i, b);
    }
}

/// The scalar and batch methods of [`Brdf`](crate::Brdf) for a model whose `eval`, `pdf` and
/// `sample` are lane kernels (inherent `eval_lanes(wi, wo) -> [R; 3]`, `pdf_lanes(wi, wo) ->
/// R` and `sample_lanes(wo, u0, u1) -> (wi, pdf, weight, valid)`, generic over
/// [`Real`](crate::simd::Real)): the scalar call is the kernel's f64 lane, and the batches
/// run it four lanes at a time through [`eval_by_lanes`] (`eval_many`, and `eval_cos_many`
/// with the cosine), [`pdf_by_lanes`] and
/// [`sample_by_lanes`], bit for bit the scalar calls. Invoked inside `impl Brdf for …`.
macro_rules! brdf_by_lane_kernels {
    () => {
        fn eval(&self, wi: glam::DVec3, wo: glam::DVec3) -> $crate::Rgb {
            $crate::Rgb(self.eval_lanes($crate::simd::V3::of(wi), $crate::simd::V3::of(wo)))
        }

        fn sample(&self, wo: glam::DVec3, u: glam::DVec2) -> Option<$crate::BrdfSample> {
            let (wi, pdf, weight, valid) = self.sample_lanes($crate::simd::V3::of(wo), u.x, u.y);
            valid.then(|| $crate::BrdfSample { wi: wi.vec(), pdf, weight: $crate::Rgb(weight) })
        }

        fn pdf(&self, wi: glam::DVec3, wo: glam::DVec3) -> f64 {
            self.pdf_lanes($crate::simd::V3::of(wi), $crate::simd::V3::of(wo))
        }

        /// Four lanes at a time (the kernel of the scalar call).
        fn eval_many(
            &self,
            wo: glam::DVec3,
            wi: &$crate::batch::Directions,
            out: &mut $crate::batch::RgbBatch,
        ) {
            let wo = $crate::simd::V3::splat(wo);
            $crate::batch::eval_by_lanes(wi, out, |wi| self.eval_lanes(wi, wo));
        }

        /// Four lanes at a time: the value kernel times max(cos θi, 0), as the default
        /// [`Brdf::eval_cos`](crate::Brdf::eval_cos) multiplies them.
        fn eval_cos_many(
            &self,
            wo: glam::DVec3,
            wi: &$crate::batch::Directions,
            out: &mut $crate::batch::RgbBatch,
        ) {
            let wo = $crate::simd::V3::splat(wo);
            $crate::batch::eval_by_lanes(wi, out, |wi| {
                let cos = $crate::simd::Real::max0(wi.z);
                self.eval_lanes(wi, wo).map(|f| f * cos)
            });
        }

        /// Four lanes at a time.
        fn pdf_many(&self, wo: glam::DVec3, wi: &$crate::batch::Directions, out: &mut Vec<f64>) {
            let wo = $crate::simd::V3::splat(wo);
            $crate::batch::pdf_by_lanes(wi, out, |wi| self.pdf_lanes(wi, wo));
        }

        /// Four lanes at a time.
        fn sample_many(
            &self,
            wo: glam::DVec3,
            u: &$crate::batch::Uniforms,
            out: &mut $crate::batch::SampleBatch,
        ) {
            let wo = $crate::simd::V3::splat(wo);
            $crate::batch::sample_by_lanes(u, out, |u0, u1| self.sample_lanes(wo, u0, u1));
        }
    };
}
pub(crate) use brdf_by_lane_kernels;
