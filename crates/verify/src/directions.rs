//! Deterministic sets of directions: spherical Fibonacci points and the pairs the scan checks
//! evaluate.

use std::f64::consts::PI;

use glam::DVec3;

/// The golden angle π(3 − √5).
const GOLDEN_ANGLE: f64 = PI * (3.0 - 2.236_067_977_499_79);

/// Point `i` of `n` of a spherical Fibonacci set (Swinbank & Purser 2006): nearly uniform, equal
/// area per point, over the sphere or (`upper`) the open upper hemisphere.
///
/// ```
/// let w = verify::directions::fibonacci(3, 100, true);
/// assert!(w.z > 0.0 && (w.length() - 1.0).abs() < 1e-15);
/// ```
pub fn fibonacci(i: usize, n: usize, upper: bool) -> DVec3 {
    let f = (i as f64 + 0.5) / n as f64;
    let z = if upper { 1.0 - f } else { 1.0 - 2.0 * f };
    brdf::geometry::direction_from_cos_theta(z, i as f64 * GOLDEN_ANGLE)
}

/// `n` Fibonacci directions of the upper hemisphere.
pub fn hemisphere_set(n: usize) -> Vec<DVec3> {
    (0..n).map(|i| fibonacci(i, n, true)).collect()
}

/// Directions of the upper hemisphere that a grid misses: close to the pole and to the
/// horizon, at several azimuths.
pub fn edge_set() -> Vec<DVec3> {
    let mut v = vec![DVec3::Z];
    for &theta in &[1e-7, 1e-3, 0.05, PI / 2.0 - 0.05, PI / 2.0 - 1e-3, PI / 2.0 - 1e-7] {
        for k in 0..8 {
            v.push(brdf::geometry::spherical_direction(theta, k as f64 * PI / 4.0 + 0.1));
        }
    }
    v
}
