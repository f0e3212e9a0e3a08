//! Where the uniform numbers of an estimate come from: independent random numbers, jittered
//! strata, or an Owen-scrambled Sobol sequence.
//!
//! An estimate of N samples draws N points of `[0,1)²` per sampling technique. Every estimate has
//! its own 64-bit key (see [`crate::seed`]), so estimates are independent and reproducible.

use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::error::OcclusionError;

/// The largest number of samples of one Sobol estimate (the length of `sobol_burley`'s
/// sequences).
pub const SOBOL_MAX_SAMPLES: u32 = 1 << 16;

/// How the uniform numbers of an estimate are generated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sequence {
    /// Independent uniform numbers (PCG-64 MCG, O'Neill 2014): plain Monte Carlo, error ∝ N^-1/2.
    Random,
    /// Jittered sampling: the unit square is cut into an `a × b` grid with `a · b = N` (`a` the
    /// largest divisor of N not above √N) and one uniform point is drawn in each cell. Unbiased;
    /// its variance falls faster than 1/N for integrands with discontinuities along curves
    /// (≈ N^-3/2 in 2-D, Mitchell 1996). For prime N the grid degenerates to 1 × N strata.
    Stratified,
    /// The Sobol sequence with Burley's hash-based Owen scrambling ("Practical Hash-based Owen
    /// Scrambling", JCGT 9(4), 2020; crate `sobol_burley`), one independent scramble per
    /// estimate: randomized quasi-Monte Carlo, unbiased, error ≈ N^-3/4 for discontinuous
    /// integrands. At most 2¹⁶ samples per estimate.
    Sobol,
}

impl Sequence {
    /// The name used on the command line: `random`, `stratified`, `sobol`.
    pub fn name(self) -> &'static str {
        match self {
            Sequence::Random => "random",
            Sequence::Stratified => "stratified",
            Sequence::Sobol => "sobol",
        }
    }

    /// Checks that `n` samples can be drawn.
    pub fn check_count(self, n: u32) -> Result<(), OcclusionError> {
        if n == 0 {
            return Err(OcclusionError::Config("the number of samples must be at least 1".into()));
        }
        if self == Sequence::Sobol && n > SOBOL_MAX_SAMPLES {
            return Err(OcclusionError::Config(format!(
                "{n} samples: a Sobol estimate has at most {SOBOL_MAX_SAMPLES} (2^16)"
            )));
        }
        Ok(())
    }
}

/// The points of one estimate for one technique: `n` points of `[0,1)²`, drawn in order.
pub(crate) struct Points {
    kind: Sequence,
    rng: Pcg64Mcg,
    /// Sobol scramble seed.
    sobol_seed: u32,
    /// Sobol dimension pair (0 for the first technique, 1 for the second).
    dims: u32,
    /// Strata grid (cols × rows).
    cols: u32,
    rows: u32,
}

impl Points {
    /// The point set for `n` samples of technique number `technique` (0 or 1), keyed by `key`.
    pub(crate) fn new(kind: Sequence, n: u32, key: u64, technique: u32) -> Points {
        let stream =
            crate::seed::mix64(key ^ (technique as u64).wrapping_mul(0xA24B_AED4_963E_E407));
        let (cols, rows) = if kind == Sequence::Stratified { grid(n) } else { (1, n) };
        Points {
            kind,
            rng: Pcg64Mcg::seed_from_u64(stream),
            sobol_seed: (stream >> 32) as u32,
            dims: 2 * technique,
            cols,
            rows,
        }
    }

    /// The `i`-th point (points must be asked for in order 0, 1, 2, ...).
    #[inline]
    pub(crate) fn get(&mut self, i: u32) -> DVec2 {
        match self.kind {
            Sequence::Random => DVec2::new(self.rng.random(), self.rng.random()),
            Sequence::Stratified => {
                let (cx, cy) = (i % self.cols, i / self.cols);
                let jitter = DVec2::new(self.rng.random(), self.rng.random());
                let p = DVec2::new(
                    (cx as f64 + jitter.x) / self.cols as f64,
                    (cy as f64 + jitter.y) / self.rows as f64,
                );
                // (cx + j)/cols can round up to 1 for the last column.
                p.min(DVec2::splat(brdf::warp::ONE_MINUS_EPSILON))
            }
            Sequence::Sobol => DVec2::new(
                sobol_burley::sample(i, self.dims, self.sobol_seed) as f64,
                sobol_burley::sample(i, self.dims + 1, self.sobol_seed) as f64,
            ),
        }
    }
}

/// The strata grid for `n` samples: `a × b = n`, `a` the largest divisor of `n` with a ≤ √n.
fn grid(n: u32) -> (u32, u32) {
    let mut a = (n as f64).sqrt() as u32;
    while a > 1 && !n.is_multiple_of(a) {
        a -= 1;
    }
    let a = a.max(1);
    (n / a, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strata_grids_cover_n_cells() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(16), (4, 4));
        assert_eq!(grid(32), (8, 4));
        assert_eq!(grid(7), (7, 1));
        assert_eq!(grid(12), (4, 3));
    }

    #[test]
    fn stratified_points_fill_every_cell_once() {
        let n = 64;
        let mut p = Points::new(Sequence::Stratified, n, 3, 0);
        let mut seen = vec![0; n as usize];
        for i in 0..n {
            let u = p.get(i);
            assert!(u.x < 1.0 && u.y < 1.0 && u.x >= 0.0 && u.y >= 0.0);
            let cell = (u.y * 8.0) as usize * 8 + (u.x * 8.0) as usize;
            seen[cell] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1), "{seen:?}");
    }

    #[test]
    fn points_are_reproducible_and_keys_independent() {
        for kind in [Sequence::Random, Sequence::Stratified, Sequence::Sobol] {
            let a: Vec<DVec2> = {
                let mut p = Points::new(kind, 16, 42, 0);
                (0..16).map(|i| p.get(i)).collect()
            };
            let b: Vec<DVec2> = {
                let mut p = Points::new(kind, 16, 42, 0);
                (0..16).map(|i| p.get(i)).collect()
            };
            let c: Vec<DVec2> = {
                let mut p = Points::new(kind, 16, 43, 0);
                (0..16).map(|i| p.get(i)).collect()
            };
            assert_eq!(a, b, "{kind:?}");
            assert_ne!(a, c, "{kind:?}");
        }
        assert!(Sequence::Sobol.check_count(1 << 16).is_ok());
        assert!(Sequence::Sobol.check_count((1 << 16) + 1).is_err());
        assert!(Sequence::Random.check_count(0).is_err());
    }
}
