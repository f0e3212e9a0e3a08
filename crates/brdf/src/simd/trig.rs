//! Sine and cosine as [`Real`] kernels: polynomials and an exact argument reduction, the same
//! operations for `f64` and for `f64x4` lanes.
//!
//! Accuracy (tested below against `std`'s `sin`/`cos` on 2·10⁶ points each):
//! - [`sin_cos_kernel`] on |t| ≤ π/4: within 1 ulp of `f64::sin`/`f64::cos` at the same `t`.
//! - [`sin_cos_turns`]`(u)` = (sin 2πu, cos 2πu): the reduction to |t| ≤ π/4 is exact
//!   (`4u − k`, k the nearest integer, ties to even), then t = (π/2)·(4u − k) is rounded once, so the result
//!   is within 2 ulp of the exact sin 2πu and cos 2πu (tested against `std` evaluated at 2πu
//!   carried to double-double precision). `(TAU * u).sin_cos()` is itself less accurate near
//!   the zeros, where the rounding of its argument `TAU * u` dominates.
//!
//! The polynomials are fdlibm's minimax fits on |t| ≤ π/4 (Sun Microsystems, `k_sin.c` and
//! `k_cos.c`, as in FreeBSD's libm: sin t = t + t³ (S1 + S2 t² + … + S6 t¹⁰), error below
//! 2⁻⁵⁸ relative; cos t = 1 − t²/2 + t⁴ (C1 + C2 t² + … + C6 t¹⁰), below 2⁻⁵⁸), evaluated by
//! Estrin's scheme; the cosine is summed as `w + ((1 − w) − t²/2) + t⁴ P(t²)` with
//! `w = 1 − t²/2`, which keeps the rounding of the large first terms exact (the device of
//! FreeBSD's `__kernel_cos`).

use super::Real;

/// fdlibm's S1…S6 (`k_sin.c`): sin t = t + t³ Σ S[k] t²ᵏ.
const S: [f64; 6] = [
    f64::from_bits(0xBFC5_5555_5555_5549), // −1.66666666666666324348e−01
    f64::from_bits(0x3F81_1111_1110_F8A6), //  8.33333333332248946124e−03
    f64::from_bits(0xBF2A_01A0_19C1_61D5), // −1.98412698298579493134e−04
    f64::from_bits(0x3EC7_1DE3_57B1_FE7D), //  2.75573137070700676789e−06
    f64::from_bits(0xBE5A_E5E6_8A2B_9CEB), // −2.50507602534068634195e−08
    f64::from_bits(0x3DE5_D93A_5ACF_D57C), //  1.58969099521155010221e−10
];

/// fdlibm's C1…C6 (`k_cos.c`): cos t = 1 − t²/2 + t⁴ Σ C[k] t²ᵏ.
const C: [f64; 6] = [
    f64::from_bits(0x3FA5_5555_5555_554C), //  4.16666666666666019037e−02
    f64::from_bits(0xBF56_C16C_16C1_5177), // −1.38888888888741095749e−03
    f64::from_bits(0x3EFA_01A0_19CB_1590), //  2.48015872894767294178e−05
    f64::from_bits(0xBE92_7E4F_809C_52AD), // −2.75573143513906633035e−07
    f64::from_bits(0x3E21_EE9E_BDB4_B1C4), //  2.08757232129817482790e−09
    f64::from_bits(0xBDA8_FAE9_BE88_38D4), // −1.13596475577881948265e−11
];

/// c[0] + c[1] z + … + c[5] z⁵ by Estrin's scheme: three pairs, then z² and z⁴ — a chain
/// of three multiply–adds where Horner's rule has five, which puts the sine and cosine on the
/// critical path of a draw for less time. The accuracy stated above was measured with this
/// scheme (the terms it sums are below t²/6 of the result).
#[inline(always)]
fn estrin<R: Real>(z: R, c: &[f64; 6]) -> R {
    let k = |i: usize| R::splat(c[i]);
    let z2 = z * z;
    let z4 = z2 * z2;
    let (a0, a1, a2) = (k(0) + k(1) * z, k(2) + k(3) * z, k(4) + k(5) * z);
    (a0 + a1 * z2) + a2 * z4
}

/// (sin t, cos t) for |t| ≤ π/4 (see the module documentation for the accuracy).
#[inline(always)]
pub fn sin_cos_kernel<R: Real>(t: R) -> (R, R) {
    let z = t * t;
    let sin = t + (t * z) * estrin(z, &S);
    let hz = R::splat(0.5) * z;
    let w = R::splat(1.0) - hz;
    let cos = w + (((R::splat(1.0) - w) - hz) + (z * z) * estrin(z, &C));
    (sin, cos)
}

/// (sin 2πu, cos 2πu) for finite `u` with |u| < 2⁵⁰ (azimuths from uniform numbers; see the
/// module documentation for the accuracy).
///
/// ```
/// use brdf::simd::trig::sin_cos_turns;
/// let (s, c) = sin_cos_turns(0.25_f64);
/// assert_eq!((s, c), (1.0, 0.0));
/// ```
#[inline(always)]
pub fn sin_cos_turns<R: Real>(u: R) -> (R, R) {
    let four_u = R::splat(4.0) * u;
    let k = four_u.round_nearest();
    let t = R::splat(std::f64::consts::FRAC_PI_2) * (four_u - k);
    // The quadrant k mod 4, as q ∈ {−2, −1, 0, 1, 2}.
    let q = k - R::splat(4.0) * (k * R::splat(0.25)).round_nearest();
    let (s, c) = sin_cos_kernel(t);
    let (one, two) = (R::splat(1.0), R::splat(2.0));
    let odd = R::or(R::eq(q, one), R::eq(q, -one));
    let half_turn = R::eq(q.abs(), two);
    let (s1, c1) = (R::select(odd, c, s), R::select(odd, s, c));
    // Quadrant 1 negates the cosine, 3 (q = −1) the sine, 2 both.
    let neg_s = R::or(half_turn, R::eq(q, -one));
    let neg_c = R::or(half_turn, R::eq(q, one));
    (R::select(neg_s, -s1, s1), R::select(neg_c, -c1, c1))
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // lanes against scalars, index by index
mod tests {
    use super::*;
    use crate::simd::f64x4;
    use std::f64::consts::{FRAC_PI_4, TAU};

    /// |a − b| in units of the spacing of doubles at b.
    pub(crate) fn ulps(a: f64, b: f64) -> f64 {
        let spacing = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / spacing
    }

    /// A deterministic sequence in [0, 1) (the golden-ratio Weyl sequence).
    fn weyl(i: u64) -> f64 {
        (i as f64 * 0.618_033_988_749_894_9 + 0.1).fract()
    }

    #[test]
    fn kernel_is_within_one_ulp_of_std() {
        let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
        for i in 0..2_000_000u64 {
            let t = (2.0 * weyl(i) - 1.0) * FRAC_PI_4;
            let (s, c) = sin_cos_kernel(t);
            worst.0 = worst.0.max(ulps(s, t.sin()));
            worst.1 = worst.1.max(ulps(c, t.cos()));
            worst.2 = worst.2.max(t.abs());
        }
        for t in [0.0, -0.0, 1e-300, 1e-8, FRAC_PI_4, -FRAC_PI_4] {
            let (s, c) = sin_cos_kernel(t);
            assert!(ulps(s, t.sin()) <= 1.0 && ulps(c, t.cos()) <= 1.0, "{t}");
        }
        assert!(worst.0 <= 1.0 && worst.1 <= 1.0, "{worst:?}");
    }

    /// sin 2πu and cos 2πu to about half an ulp: `std` at 2πu written as hi + lo, with
    /// hi = fl(2π·u) and lo its rounding error (fused multiply–add, plus 2π − fl(2π) times u),
    /// corrected to first order.
    fn reference_turns(u: f64) -> (f64, f64) {
        const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;
        let hi = TAU * u;
        let lo = TAU.mul_add(u, -hi) + TAU_LO * u;
        let (s, c) = hi.sin_cos();
        (s + lo * c, c - lo * s)
    }

    #[test]
    fn turns_are_within_two_ulp_of_the_exact_value_and_exact_at_the_quadrants() {
        let (mut ws, mut wc) = (0.0_f64, 0.0_f64);
        for i in 0..2_000_000u64 {
            let u = weyl(i);
            let (s, c) = sin_cos_turns(u);
            let (rs, rc) = reference_turns(u);
            ws = ws.max(ulps(s, rs));
            wc = wc.max(ulps(c, rc));
        }
        assert!(ws <= 2.0 && wc <= 2.0, "{ws} {wc}");
        assert_eq!(sin_cos_turns(0.0), (0.0, 1.0));
        assert_eq!(sin_cos_turns(0.25), (1.0, 0.0));
        assert_eq!(sin_cos_turns(0.5), (-0.0, -1.0));
        assert_eq!(sin_cos_turns(0.75), (-1.0, -0.0));
    }

    #[test]
    fn lanes_equal_the_scalar_bit_for_bit() {
        for i in 0..10_000u64 {
            let u = [weyl(4 * i), weyl(4 * i + 1), weyl(4 * i + 2), -weyl(4 * i + 3) * 3.0];
            let (s4, c4) = sin_cos_turns(f64x4::new(u));
            let (k4, l4) = sin_cos_kernel(f64x4::new(u.map(|x| x * FRAC_PI_4)));
            for l in 0..4 {
                let (s, c) = sin_cos_turns(u[l]);
                assert_eq!(s4.to_array()[l].to_bits(), s.to_bits());
                assert_eq!(c4.to_array()[l].to_bits(), c.to_bits());
                let (k, m) = sin_cos_kernel(u[l] * FRAC_PI_4);
                assert_eq!(k4.to_array()[l].to_bits(), k.to_bits());
                assert_eq!(l4.to_array()[l].to_bits(), m.to_bits());
            }
        }
    }
}
