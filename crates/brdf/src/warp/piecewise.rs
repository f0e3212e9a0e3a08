//! Piecewise-constant distributions in one and two dimensions (pbrt-v4's `PiecewiseConstant1D`
//! and `PiecewiseConstant2D`; Pharr, Jakob & Humphreys, *Physically Based Rendering*, 4th ed.,
//! sections A.4.4 and A.5), used to importance-sample tables and environment maps.

use glam::DVec2;

use crate::error::BrdfError;

/// A distribution over `[min, max]` whose density is proportional to a step function with `n`
/// equal steps.
///
/// The density is exact: `pdf(x)` is precisely the density with which `sample` draws `x`.
/// Steps of weight 0 are never drawn; if every step is 0 the distribution is uniform.
///
/// ```
/// use brdf::warp::Piecewise1D;
/// let d = Piecewise1D::new(&[1.0, 3.0], 0.0, 1.0).unwrap();
/// let (x, pdf, i) = d.sample(0.5); // the first quarter of u goes to the first step
/// assert_eq!(i, 1);
/// assert!((pdf - 1.5).abs() < 1e-15);
/// assert!((d.invert(x) - 0.5).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Piecewise1D {
    func: Vec<f64>,
    cdf: Vec<f64>,
    /// The guide table: `guide[k]` is the last index i with `cdf[i] <= k/n`, k = 0..=n.
    guide: Vec<u32>,
    integral: f64,
    min: f64,
    max: f64,
}

impl Piecewise1D {
    /// The distribution with step weights `func` over `[min, max]`. Weights must be finite and
    /// non-negative.
    pub fn new(func: &[f64], min: f64, max: f64) -> Result<Self, BrdfError> {
        if func.is_empty() {
            return Err(BrdfError::Distribution("no steps".into()));
        }
        if !(min.is_finite() && max.is_finite() && max > min) {
            return Err(BrdfError::Distribution(format!("invalid range [{min}, {max}]")));
        }
        if let Some((i, v)) = func.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0))
        {
            return Err(BrdfError::Distribution(format!(
                "weight {i} is {v}: weights must be finite and non-negative"
            )));
        }
        let n = func.len();
        let dx = (max - min) / n as f64;
        let mut cdf = Vec::with_capacity(n + 1);
        cdf.push(0.0);
        let mut acc = 0.0;
        for &f in func {
            acc += f * dx;
            cdf.push(acc);
        }
        let integral = acc;
        if integral > 0.0 {
            for c in &mut cdf[1..] {
                *c /= integral;
            }
        } else {
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f64 / n as f64;
            }
        }
        cdf[n] = 1.0;
        let guide =
            (0..=n).map(|k| last_at_most(&cdf, k as f64 / n as f64) as u32).collect::<Vec<u32>>();
        Ok(Piecewise1D { func: func.to_vec(), cdf, guide, integral, min, max })
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false: a distribution has at least one step.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// ∫ f over `[min, max]` (the normalisation of the density).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The step weights.
    pub fn func(&self) -> &[f64] {
        &self.func
    }

    /// Draws `x` from `u ∈ [0,1)`: returns `x`, its density and the index of its step.
    #[inline]
    pub fn sample(&self, u: f64) -> (f64, f64, usize) {
        let n = self.func.len();
        // The last step i with cdf[i] <= u; zero-weight steps have cdf[i] == cdf[i+1] and are
        // skipped because the search returns the last of equal entries.
        let i = self.search(u).min(n - 1);
        let width = self.cdf[i + 1] - self.cdf[i];
        let du = if width > 0.0 { ((u - self.cdf[i]) / width).clamp(0.0, 1.0) } else { 0.0 };
        let t = (i as f64 + du) / n as f64;
        let x = (self.min + t * (self.max - self.min)).min(self.max);
        (x, self.step_density(i), i)
    }

    /// The density at `x` (0 outside `[min, max]`).
    #[inline]
    pub fn pdf(&self, x: f64) -> f64 {
        match self.index_of(x) {
            Some(i) => self.step_density(i),
            None => 0.0,
        }
    }

    /// The `u` that [`Piecewise1D::sample`] maps to `x`.
    pub fn invert(&self, x: f64) -> f64 {
        let Some(i) = self.index_of(x) else {
            return if x < self.min { 0.0 } else { 1.0 };
        };
        let n = self.func.len() as f64;
        let t = (x - self.min) / (self.max - self.min) * n - i as f64;
        self.cdf[i] + t.clamp(0.0, 1.0) * (self.cdf[i + 1] - self.cdf[i])
    }

    /// The step that contains `x`, or `None` outside `[min, max]`.
    #[inline]
    pub fn index_of(&self, x: f64) -> Option<usize> {
        if !(x >= self.min && x <= self.max) {
            return None;
        }
        let n = self.func.len();
        let i = ((x - self.min) / (self.max - self.min) * n as f64) as usize;
        Some(i.min(n - 1))
    }

    /// The last index i with `cdf[i] <= u` (0 for none, or for NaN): the inverse of the CDF,
    /// by the method of guide tables (Chen & Asau 1974; Devroye, *Non-Uniform Random Variate
    /// Generation*, 1986, §III.2.4). The guide entries of the buckets on either side of u's
    /// bound the answer (one bucket of margin each way absorbs the rounding of ⌊u·n⌋), and a
    /// binary search finishes inside those bounds: a couple of memory accesses per draw where a
    /// search over the whole CDF of a 1024-wide map row misses the cache about ten times.
    #[inline]
    fn search(&self, u: f64) -> usize {
        // A short CDF stays in the cache: there the plain search, whose fixed trip count the
        // branch predictor learns, is faster than the guided one.
        if self.cdf.len() <= 257 {
            return last_at_most(&self.cdf, u);
        }
        if u.is_nan() || u < 0.0 {
            return 0;
        }
        let n = self.guide.len() - 1;
        let k = ((u * n as f64) as usize).min(n);
        let lo = self.guide[k.saturating_sub(1)] as usize;
        let hi = self.guide[(k + 2).min(n)] as usize;
        lo + last_at_most(&self.cdf[lo..=hi], u)
    }

    #[inline]
    fn step_density(&self, i: usize) -> f64 {
        if self.integral > 0.0 { self.func[i] / self.integral } else { 1.0 / (self.max - self.min) }
    }
}

/// The last index `i` with `cdf[i] <= u` (0 when there is none), for a non-decreasing `cdf`
/// starting at 0: the same index as `cdf.partition_point(|&c| c <= u).saturating_sub(1)`, by a
/// binary search whose steps compile to conditional moves rather than branches (on random `u`
/// the branches of `partition_point` are mispredicted about half the time; this halves the
/// cost of drawing from an environment map).
#[inline]
fn last_at_most(cdf: &[f64], u: f64) -> usize {
    let mut base = 0;
    let mut size = cdf.len();
    while size > 1 {
        let half = size / 2;
        let mid = base + half;
        base = if cdf[mid] <= u { mid } else { base };
        size -= half;
    }
    base
}

/// A distribution over a rectangle whose density is proportional to a step function on an
/// `nx × ny` grid: a marginal distribution over rows (`y`) and one conditional distribution per
/// row (`x`).
///
/// ```
/// use brdf::warp::Piecewise2D;
/// use glam::DVec2;
/// // A 2 × 2 grid on [0,1]²; row 0 is y ∈ [0, ½).
/// let d = Piecewise2D::new(&[1.0, 1.0, 2.0, 4.0], 2, 2, [0.0, 1.0], [0.0, 1.0]).unwrap();
/// let (p, pdf) = d.sample(DVec2::new(0.9, 0.9));
/// assert!(p.x >= 0.5 && p.y >= 0.5);
/// assert!((pdf - d.pdf(p)).abs() < 1e-15);
/// assert!((d.invert(p) - DVec2::new(0.9, 0.9)).length() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Piecewise2D {
    conditional: Vec<Piecewise1D>,
    marginal: Piecewise1D,
}

impl Piecewise2D {
    /// The distribution with weights `func[iy * nx + ix]` over `x_range × y_range`.
    pub fn new(
        func: &[f64],
        nx: usize,
        ny: usize,
        x_range: [f64; 2],
        y_range: [f64; 2],
    ) -> Result<Self, BrdfError> {
        if nx == 0 || ny == 0 || func.len() != nx * ny {
            return Err(BrdfError::Distribution(format!(
                "{} weights for a {nx} × {ny} grid",
                func.len()
            )));
        }
        let conditional = func
            .chunks_exact(nx)
            .map(|row| Piecewise1D::new(row, x_range[0], x_range[1]))
            .collect::<Result<Vec<_>, _>>()?;
        let row_integrals: Vec<f64> = conditional.iter().map(Piecewise1D::integral).collect();
        let marginal = Piecewise1D::new(&row_integrals, y_range[0], y_range[1])?;
        Ok(Piecewise2D { conditional, marginal })
    }

    /// ∫∫ f over the rectangle.
    pub fn integral(&self) -> f64 {
        self.marginal.integral()
    }

    /// Draws a point from `u ∈ [0,1)²`: returns the point and its density (with respect to
    /// area in the rectangle's coordinates).
    #[inline]
    pub fn sample(&self, u: DVec2) -> (DVec2, f64) {
        let (y, pdf_y, iy) = self.marginal.sample(u.y);
        let (x, pdf_x, _) = self.conditional[iy].sample(u.x);
        (DVec2::new(x, y), pdf_x * pdf_y)
    }

    /// The density at `p` (0 outside the rectangle).
    #[inline]
    pub fn pdf(&self, p: DVec2) -> f64 {
        match self.marginal.index_of(p.y) {
            Some(iy) => self.marginal.pdf(p.y) * self.conditional[iy].pdf(p.x),
            None => 0.0,
        }
    }

    /// The `u` that [`Piecewise2D::sample`] maps to `p`.
    pub fn invert(&self, p: DVec2) -> DVec2 {
        let uy = self.marginal.invert(p.y);
        let iy = self.marginal.index_of(p.y).unwrap_or(if uy <= 0.0 {
            0
        } else {
            self.conditional.len() - 1
        });
        DVec2::new(self.conditional[iy].invert(p.x), uy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::warp::test_points::unit_square_points;

    #[test]
    fn one_d_density_matches_the_step_function() {
        let d = Piecewise1D::new(&[0.0, 1.0, 0.0, 3.0], 2.0, 6.0).unwrap();
        assert_eq!(d.integral(), 4.0);
        assert_eq!(d.pdf(2.5), 0.0);
        assert_eq!(d.pdf(3.5), 0.25);
        assert_eq!(d.pdf(5.5), 0.75);
        assert_eq!(d.pdf(7.0), 0.0);
        for k in 0..1000 {
            let u = k as f64 / 1000.0;
            let (x, pdf, i) = d.sample(u);
            assert!(i == 1 || i == 3, "zero-weight step {i} drawn at u = {u}");
            assert_eq!(pdf, d.pdf(x));
            assert!((d.invert(x) - u).abs() < 1e-12, "u = {u}");
        }
        let (x, _, i) = d.sample(crate::warp::ONE_MINUS_EPSILON);
        assert!(x <= 6.0 && i == 3);
    }

    #[test]
    fn the_branchless_search_finds_what_partition_point_finds() {
        let cdf = [0.0, 0.0, 0.25, 0.25, 0.25, 0.5, 0.9, 1.0, 1.0];
        for k in 0..=1100 {
            let u = k as f64 / 1000.0 - 0.05;
            for len in 1..=cdf.len() {
                let c = &cdf[..len];
                assert_eq!(
                    last_at_most(c, u),
                    c.partition_point(|&x| x <= u).saturating_sub(1),
                    "u = {u}, len = {len}"
                );
            }
        }
        assert_eq!(last_at_most(&cdf, f64::NAN), 0);
    }

    #[test]
    fn the_guided_search_finds_what_partition_point_finds() {
        // Smooth, peaky (one step holding almost everything), with zero-weight runs at both
        // ends and inside.
        let peaky: Vec<f64> =
            (0..200).map(|i| if i == 77 { 1e9 } else { (i % 3) as f64 }).collect();
        let zeros: Vec<f64> =
            (0..64)
                .map(|i| {
                    if !(5..=60).contains(&i) || (20..30).contains(&i) {
                        0.0
                    } else {
                        1.0 + i as f64
                    }
                })
                .collect();
        let smooth: Vec<f64> = (0..1024).map(|i| 1.0 + (i as f64 * 0.01).sin().abs()).collect();
        for func in [peaky, zeros, smooth, vec![1.0], vec![0.0, 0.0, 3.0]] {
            let d = Piecewise1D::new(&func, 0.0, 1.0).unwrap();
            let mut us: Vec<f64> = (0..5000).map(|k| k as f64 / 5000.0).collect();
            us.extend(d.cdf.iter().copied()); // exactly on the breakpoints
            us.extend(d.cdf.iter().map(|c| c - f64::EPSILON * 0.5));
            us.extend([crate::warp::ONE_MINUS_EPSILON, 1.0, 1.5, -0.25, f64::NAN]);
            for u in us {
                assert_eq!(
                    d.search(u),
                    d.cdf.partition_point(|&x| x <= u).saturating_sub(1),
                    "u = {u}, {} steps",
                    func.len()
                );
            }
        }
    }

    #[test]
    fn all_zero_weights_give_a_uniform_distribution() {
        let d = Piecewise1D::new(&[0.0; 5], 0.0, 1.0).unwrap();
        let (x, pdf, _) = d.sample(0.3);
        assert!((x - 0.3).abs() < 1e-15);
        assert_eq!(pdf, 1.0);
    }

    #[test]
    fn bad_weights_are_errors() {
        assert!(Piecewise1D::new(&[], 0.0, 1.0).is_err());
        assert!(Piecewise1D::new(&[1.0, -1.0], 0.0, 1.0).is_err());
        assert!(Piecewise1D::new(&[1.0, f64::NAN], 0.0, 1.0).is_err());
        assert!(Piecewise1D::new(&[1.0], 1.0, 1.0).is_err());
        assert!(Piecewise2D::new(&[1.0; 5], 2, 2, [0.0, 1.0], [0.0, 1.0]).is_err());
    }

    #[test]
    fn two_d_samples_invert_and_match_the_pdf() {
        let func: Vec<f64> = (0..12).map(|i| ((i * 7) % 5) as f64).collect();
        let d = Piecewise2D::new(&func, 4, 3, [0.0, 2.0], [-1.0, 1.0]).unwrap();
        let total: f64 = func.iter().sum::<f64>() * (2.0 / 4.0) * (2.0 / 3.0);
        assert!((d.integral() - total).abs() < 1e-14);
        for u in unit_square_points() {
            let (p, pdf) = d.sample(u);
            assert!(pdf > 0.0, "{u:?} -> {p:?}");
            assert_eq!(pdf, d.pdf(p));
            let ix = ((p.x / 0.5) as usize).min(3);
            let iy = (((p.y + 1.0) / (2.0 / 3.0)) as usize).min(2);
            assert!((pdf - func[iy * 4 + ix] / total).abs() < 1e-14);
            let back = d.invert(p);
            assert!((back - u).length() < 1e-9, "{u:?} -> {p:?} -> {back:?}");
        }
    }
}
