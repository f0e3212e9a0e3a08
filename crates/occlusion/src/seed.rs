//! Deterministic seeding: every estimate draws its numbers from a stream keyed by a hash of the
//! user's seed and the estimate's coordinates (pixel, sample count, run), so results do not depend
//! on the number of threads or the order in which work is scheduled.

/// The SplitMix64 finaliser (Steele, Lea & Flood, "Fast Splittable Pseudorandom Number
/// Generators", OOPSLA 2014): a bijective mix of 64 bits with good avalanche.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A key for one estimate: the hash of `seed` followed by the coordinates `parts`.
///
/// ```
/// use occlusion::seed::key;
/// assert_eq!(key(7, &[1, 2]), key(7, &[1, 2]));
/// assert_ne!(key(7, &[1, 2]), key(7, &[2, 1]));
/// ```
pub fn key(seed: u64, parts: &[u64]) -> u64 {
    parts.iter().fold(mix64(seed), |h, &p| mix64(h ^ mix64(p)))
}
