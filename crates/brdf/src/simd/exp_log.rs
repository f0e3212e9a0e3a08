//! `ln_1p`, `exp_m1` and `exp` as [`Real`] kernels: the two transcendental functions of the
//! cosⁿ lobe sampler (`cos α = 1 + expm1(ln(1 − u)/(n+1))`), and the exponential of
//! Beckmann's D and Λ.
//!
//! Accuracy (tested below against `std` on 10⁶ points of each range): [`ln_1p`] within 1 ulp
//! of `f64::ln_1p` on (−1, 1] and beyond; [`exp_m1`] within 2 ulp of `f64::exp_m1` on
//! [−40, 40] and near 0 (the 2 ulp just above ln 2/2, where the last step 2(eʳ − 1) + 1
//! magnifies the error of eʳ − 1 by 1.4; within 1 ulp for x ≤ 0, the sampler's range);
//! [`exp`] within 1 ulp of `f64::exp` on [−745, 0] and [0, 700] (subnormal results counted in
//! the subnormal spacing 2⁻¹⁰⁷⁴; see its documentation for the figures measured).
//!
//! Methods (the classical ones, as in Sun's fdlibm and Tang's papers):
//! - ln(1 + x): w = 1 + x rounded, w = m·2ᵏ with m ∈ [√½, √2), f = m − 1 (exact),
//!   s = f/(2 + f), ln m = f − (f²/2 − s(f²/2 + R)) with R = Σ 2s²ʲ/(2j+1) (j = 1…11), plus
//!   k ln 2 in two parts and the correction (x − (w − 1))/w for the rounding of w.
//! - eˣ − 1: k = round(x/ln 2), r = x − k ln 2 (ln 2 in two parts, |r| ≤ ln 2/2), eʳ − 1 by
//!   its Taylor series to r¹⁴ (the first omitted term is below 2⁻⁵⁶ relative), then
//!   2ᵏ(eʳ − 1) + (2ᵏ − 1), both terms exact, rounded once.
//! - eˣ: the same reduction (k = round(x/ln 2), r = x − k ln 2 in two parts and the rounding
//!   error c of r), eʳ = 1 + (r + r² Σ rⁿ⁻²/n!) to r¹³ (the first omitted term, r¹⁴/14!, is
//!   below 2⁻⁵⁷ for |r| ≤ ln 2/2; the sum by Estrin's scheme), times (1 + c) to first order,
//!   then scaled by 2ᵏ in two
//!   exact-range steps 2^⌊k/2⌉ · 2^(k − ⌊k/2⌉) (k reaches −1075 where eˣ is subnormal and
//!   1024 just below the overflow, outside [`Real::pow2i`]'s [−1022, 1023]): the first product
//!   is exact, the second rounds once, to a subnormal or 0 below 2⁻¹⁰²² and to ∞ above.
//!   Where every lane's k is in [−1022, 1023] one factor 2ᵏ does it, with the same rounding.

use super::Real;

/// ln 2 split so that k·LN2_HI is exact for |k| < 2¹¹ (fdlibm's constants).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// 2/(2j+1) for j = 1…11: ln m = 2 atanh s = 2s + s Σ LN[j−1] s²ʲ.
const LN: [f64; 11] = {
    let mut c = [0.0; 11];
    let mut j = 0;
    while j < 11 {
        c[j] = 2.0 / (2 * j + 3) as f64;
        j += 1;
    }
    c
};

/// 1/n! for n = 2…14: eʳ − 1 = r + r² Σ EXP[n−2] rⁿ⁻².
const EXP: [f64; 13] = {
    let mut c = [0.0; 13];
    let mut fact = 1.0;
    let mut n = 2;
    while n <= 14 {
        fact *= n as f64;
        c[n - 2] = 1.0 / fact;
        n += 1;
    }
    c
};

/// ln(1 + x) for x ∈ (−1, 2¹⁰⁰⁰] (see the module documentation for the accuracy).
///
/// ```
/// use brdf::simd::exp_log::ln_1p;
/// assert_eq!(ln_1p(0.0_f64), 0.0);
/// assert!((ln_1p(-0.5_f64) + std::f64::consts::LN_2).abs() < 1e-16);
/// ```
#[inline(always)]
pub fn ln_1p<R: Real>(x: R) -> R {
    let one = R::splat(1.0);
    let w = one + x;
    // The part of x lost in rounding 1 + x, relative to w: ln(w + d) = ln w + d/w + O(d²).
    let correction = (x - (w - one)) / w;
    let (m, k) = w.split_exponent();
    let f = m - one;
    let s = f / (R::splat(2.0) + f);
    let z = s * s;
    let mut p = R::splat(LN[10]);
    for &c in LN[..10].iter().rev() {
        p = p * z + R::splat(c);
    }
    let r = z * p;
    let hfsq = R::splat(0.5) * f * f;
    let ln_m_lo = hfsq - (s * (hfsq + r) + (k * R::splat(LN2_LO) + correction));
    let v = k * R::splat(LN2_HI) - (ln_m_lo - f);
    // Below 2⁻⁵⁴ the rounding of 1 + x loses x entirely: ln(1 + x) = x to within its ulp.
    R::select(x.abs().lt(R::splat(f64::EPSILON * 0.25)), x, v)
}

/// eˣ − 1 for x ∈ [−700, 700] (see the module documentation for the accuracy).
///
/// ```
/// use brdf::simd::exp_log::exp_m1;
/// assert_eq!(exp_m1(0.0_f64), 0.0);
/// assert!((exp_m1(1.0_f64) - (std::f64::consts::E - 1.0)).abs() < 4e-16);
/// ```
#[inline(always)]
pub fn exp_m1<R: Real>(x: R) -> R {
    let one = R::splat(1.0);
    let k = (x * R::splat(std::f64::consts::LOG2_E)).round_nearest();
    let hi = x - k * R::splat(LN2_HI);
    let r = hi - k * R::splat(LN2_LO);
    // The rounding error of r, carried to first order: e^(r + c) − 1 ≈ (eʳ − 1) + c·eʳ.
    let c = (hi - r) - k * R::splat(LN2_LO);
    let mut p = R::splat(EXP[12]);
    for &c in EXP[..12].iter().rev() {
        p = p * r + R::splat(c);
    }
    let em1 = r + (r * r) * p;
    let em1 = em1 + c * (em1 + one);
    let scale = R::pow2i(k);
    let v = scale * em1 + (scale - one);
    R::select(k.eq(R::splat(0.0)), em1, v)
}

/// The arguments beyond which eˣ is 0 (e⁻⁷⁴⁶ < 2⁻¹⁰⁷⁵, half the least subnormal) and ∞
/// (e⁷¹⁰ > 2¹⁰²⁴): [`exp`] clamps its argument to them, so that k stays in the range of its
/// two scale factors and the result rounds to 0 or ∞ by itself.
const EXP_MIN: f64 = -746.0;
const EXP_MAX: f64 = 710.0;

/// eˣ for every `x`: 0 below −745.14, subnormal down to there, ∞ above 709.79, NaN for NaN
/// (the method in the module documentation: Tang's reduction, "Table-driven implementation of
/// the exponential function in IEEE floating-point arithmetic", ACM TOMS 15(2), 1989, without
/// the table, as in Sun's fdlibm).
///
/// Measured (`exp_is_within_one_ulp_of_std`, against `f64::exp`, 10⁶ points of each of
/// [−745, 0] and [0, 700] and of [−1, 1]): at most 1 ulp in each (the neighbour of `std`'s value),
/// subnormal results in units of 2⁻¹⁰⁷⁴.
///
/// ```
/// use brdf::simd::exp_log::exp;
/// assert_eq!(exp(0.0_f64), 1.0);
/// assert!((exp(1.0_f64) - std::f64::consts::E).abs() <= 4.5e-16);
/// assert_eq!(exp(-800.0_f64), 0.0);
/// assert_eq!(exp(f64::NEG_INFINITY), 0.0);
/// assert_eq!(exp(710.0_f64), f64::INFINITY);
/// assert!(exp(f64::NAN).is_nan());
/// ```
#[inline(always)]
pub fn exp<R: Real>(x: R) -> R {
    let one = R::splat(1.0);
    // Clamped (NaN kept: both comparisons are false).
    let x = R::select(x.lt(R::splat(EXP_MIN)), R::splat(EXP_MIN), x);
    let x = R::select(x.gt(R::splat(EXP_MAX)), R::splat(EXP_MAX), x);
    let k = (x * R::splat(std::f64::consts::LOG2_E)).round_nearest();
    let hi = x - k * R::splat(LN2_HI);
    let r = hi - k * R::splat(LN2_LO);
    // The rounding error of r: e^(r + c) ≈ eʳ (1 + c).
    let c = (hi - r) - k * R::splat(LN2_LO);
    // Σ rⁿ⁻²/n! (n = 2…13) by Estrin's scheme: a dependency chain of about six operations
    // where Horner's rule has 22 (the scalar D and Λ wait on it); the terms fall by a factor
    // of 10 or more each, so the order of the sum does not matter to the accuracy above.
    let e = EXP.map(R::splat);
    let r2 = r * r;
    let r4 = r2 * r2;
    let pair = |i: usize| e[i] + e[i + 1] * r;
    let (b0, b1, b2) = (pair(0) + pair(2) * r2, pair(4) + pair(6) * r2, pair(8) + pair(10) * r2);
    let p = (b0 + b1 * r4) + b2 * (r4 * r4);
    let em1 = r + r2 * p;
    let er = one + (em1 + c * (em1 + one));
    // Where every lane's 2ᵏ is normal, one factor: er · 2ᵏ rounded once, which is also what
    // the two steps below give (their first product is exact), so the shortcut changes no bit
    // (and shortens the scalar D's and Λ's chain of dependent operations).
    let in_range = R::and(k.ge(R::splat(-1022.0)), k.le(R::splat(1023.0)));
    if R::all(in_range) {
        return er * R::pow2i(k);
    }
    // k in two halves, each within [−538, 512].
    let k1 = (k * R::splat(0.5)).round_nearest();
    (er * R::pow2i(k1)) * R::pow2i(k - k1)
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // lanes against scalars, index by index
mod tests {
    use super::*;
    use crate::simd::f64x4;

    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let spacing = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / spacing
    }

    fn weyl(i: u64) -> f64 {
        (i as f64 * 0.618_033_988_749_894_9 + 0.1).fract()
    }

    #[test]
    fn ln_1p_is_within_one_ulp_of_std() {
        let mut worst = (0.0_f64, 0.0);
        let mut check = |x: f64| {
            let e = ulps(ln_1p(x), x.ln_1p());
            if e > worst.0 {
                worst = (e, x);
            }
        };
        for i in 0..1_000_000u64 {
            let u = weyl(i);
            check(-u); // the sampler's argument, −u ∈ (−1, 0]
            check(u); // (0, 1)
            check(-u * 1e-9);
            check(u * 1e-300);
        }
        for x in [0.0, -0.0, -0.5, -1.0 + 1e-16, 1.0, 1e-17, -1e-17, 1e300, f64::MIN_POSITIVE] {
            check(x);
        }
        assert!(worst.0 <= 1.0, "{worst:?}");
    }

    #[test]
    fn exp_m1_is_within_two_ulp_of_std_and_one_for_negative_arguments() {
        let (mut worst, mut worst_negative) = ((0.0_f64, 0.0), (0.0_f64, 0.0));
        let mut check = |x: f64| {
            let e = ulps(exp_m1(x), x.exp_m1());
            if e > worst.0 {
                worst = (e, x);
            }
            if x <= 0.0 && e > worst_negative.0 {
                worst_negative = (e, x);
            }
        };
        for i in 0..1_000_000u64 {
            let u = weyl(i);
            check(-40.0 * u);
            check(40.0 * u);
            check(-u * 1e-6);
            check(u * 0.7 - 0.35);
        }
        for x in [0.0, -0.0, 1e-300, -1e-300, 0.346, -0.347, 0.35, -700.0, 700.0] {
            check(x);
        }
        assert!(worst.0 <= 2.0, "{worst:?}");
        assert!(worst_negative.0 <= 1.0, "{worst_negative:?}");
    }

    #[test]
    fn exp_is_within_one_ulp_of_std() {
        let mut worst = [(0.0_f64, 0.0); 3];
        let mut check = |range: usize, x: f64| {
            let (v, reference) = (exp(x), x.exp());
            assert!(v.is_finite() && v >= 0.0, "exp({x}) = {v}");
            let e = ulps(v, reference);
            if e > worst[range].0 {
                worst[range] = (e, x);
            }
        };
        for i in 0..1_000_000u64 {
            let u = weyl(i);
            check(0, -745.0 * u);
            check(1, 700.0 * u);
            check(2, 2.0 * u - 1.0);
        }
        for x in [0.0, -0.0, 1e-300, -1e-300, -708.4, -708.39, -709.0, -744.4, -745.0, 700.0] {
            check(0, x);
        }
        println!("exp against std, worst (ulp, x): {worst:?}");
        for w in worst {
            assert!(w.0 <= 1.0, "{worst:?}");
        }
        // The ends: 0, the least subnormal, the largest finite values and ∞, NaN.
        assert_eq!(exp(-745.2_f64), 0.0);
        assert_eq!(exp(-1e300_f64), 0.0);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(-745.1_f64), f64::from_bits(1));
        assert_eq!(exp(709.7_f64), 709.7_f64.exp());
        assert_eq!(exp(709.8_f64), f64::INFINITY);
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert!(exp(f64::NAN).is_nan());
    }

    #[test]
    fn lanes_equal_the_scalar_bit_for_bit() {
        for i in 0..10_000u64 {
            let x = [0, 1, 2, 3].map(|l| -weyl(4 * i + l) * 10f64.powi(l as i32 - 2));
            let (a, b) = (ln_1p(f64x4::new(x)).to_array(), exp_m1(f64x4::new(x)).to_array());
            // exp over its whole range, the ends and NaN included.
            let y = [0, 1, 2, 3].map(|l| 1500.0 * weyl(4 * i + l) - 760.0);
            let c = exp(f64x4::new(y)).to_array();
            for l in 0..4 {
                assert_eq!(a[l].to_bits(), ln_1p(x[l]).to_bits());
                assert_eq!(b[l].to_bits(), exp_m1(x[l]).to_bits());
                assert_eq!(c[l].to_bits(), exp(y[l]).to_bits());
            }
        }
    }

    #[test]
    fn exp_lanes_keep_nan_and_the_ends() {
        let x = [f64::NAN, f64::NEG_INFINITY, f64::INFINITY, -745.1];
        let v = exp(f64x4::new(x)).to_array();
        for l in 0..4 {
            assert_eq!(v[l].to_bits(), exp(x[l]).to_bits());
        }
        assert!(v[0].is_nan());
    }
}
