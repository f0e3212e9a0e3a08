//! erfc(x) given e^{−x²}, and Beckmann's Λ from one exponential, by W. J. Cody's rational
//! Chebyshev approximations ("Rational Chebyshev approximations for the error function",
//! Mathematics of Computation 23(107), 1969, 631–637; the double-precision coefficients of his
//! SPECFUN routine CALERF):
//!
//! - |x| ≤ 0.46875: erf x = x A(x²)/B(x²) (degree 4/4);
//! - 0.46875 < x ≤ 4: erfc x = e^{−x²} C(x)/D(x) (degree 8/8);
//! - x > 4: erfc x = e^{−x²} (1/√π − z P(z)/Q(z)) / x, z = 1/x² (degree 5/5).
//!
//! Beyond 0.46875 erfc is e^{−x²} times a rational function, so a caller that needs e^{−x²}
//! anyway (the visible-slope CDF, Λ) pays one exponential for both instead of libm's two or
//! three. Cody computes e^{−x²} in two factors to keep the rounding of x² out of it; here the
//! caller's single `(-x * x).exp()` is used, whose relative error grows as x² ulp.
//!
//! Measured (this code against mpmath at 40 digits, 20,000 points of [−8, 8]): erfc within
//! (4 + 2x²)·0.9 ulp; Λ(a) within 9.3 (1 + a²) ulp on [0.01, 26] (libm's erfc in the textbook
//! form (e^{−a²}/(a√π) − erfc a)/2: 1,019 (1 + a²) ulp, from the cancellation of its two terms
//! for large a, which the form z P/Q below does not have). Tests: `erfc_matches_libm`,
//! `lambda_matches_high_precision_values`.
//!
//! Λ now takes e^{−a²} from the [`exp`] kernel (within 1 ulp of libm's) and runs in lanes;
//! measured again (mpmath at 60 digits, 20,000 evenly spaced points of [0.01, 26]):
//! |error| ≤ 4.8 (1 + a²) ε relative, ε = 2⁻⁵² (1.96, 4.78 and 0.54 on the three intervals).

use super::quantile::estrin7;
use crate::simd::{Real, exp_log::exp};

/// 1/√π.
const FRAC_1_SQRT_PI: f64 = 0.564_189_583_547_756_3;

/// The end of the first interval.
const SMALL: f64 = 0.468_75;

/// x A(x²)/B(x²) ≈ erf x for |x| ≤ 0.46875.
#[inline]
#[allow(clippy::excessive_precision)]
fn erf_small<R: Real>(x: R) -> R {
    const A: [f64; 5] = [
        3.161_123_743_870_565_60,
        1.138_641_541_510_501_56e2,
        3.774_852_376_853_020_21e2,
        3.209_377_589_138_469_47e3,
        1.857_777_061_846_031_53e-1,
    ];
    const B: [f64; 4] = [
        2.360_129_095_234_412_09e1,
        2.440_246_379_344_441_73e2,
        1.282_616_526_077_372_28e3,
        2.844_236_833_439_170_62e3,
    ];
    let (a, b) = (A.map(R::splat), B.map(R::splat));
    let y = x * x;
    let (mut num, mut den) = (a[4] * y, y);
    for i in 0..3 {
        num = (num + a[i]) * y;
        den = (den + b[i]) * y;
    }
    x * (num + a[3]) / (den + b[3])
}

/// C(x)/D(x) = e^{x²} erfc x for 0.46875 < x ≤ 4.
#[inline]
#[allow(clippy::excessive_precision)]
fn scaled_erfc_mid<R: Real>(x: R) -> R {
    const C: [f64; 9] = [
        5.641_884_969_886_700_89e-1,
        8.883_149_794_388_375_94,
        6.611_919_063_714_162_95e1,
        2.986_351_381_974_001_31e2,
        8.819_522_212_417_690_90e2,
        1.712_047_612_634_070_58e3,
        2.051_078_377_826_071_47e3,
        1.230_339_354_797_997_25e3,
        2.153_115_354_744_038_46e-8,
    ];
    const D: [f64; 8] = [
        1.574_492_611_070_983_47e1,
        1.176_939_508_913_124_99e2,
        5.371_811_018_620_098_58e2,
        1.621_389_574_566_690_19e3,
        3.290_799_235_733_459_63e3,
        4.362_619_090_143_247_16e3,
        3.439_367_674_143_721_64e3,
        1.230_339_354_803_749_42e3,
    ];
    // Cody's C₈x⁸ + C₀x⁷ + … + C₇ and x⁸ + D₀x⁷ + … + D₇ in ascending powers, by Estrin's
    // scheme (a shorter dependency chain than Horner's; the terms are all positive, and the
    // accuracy stated above was measured with it).
    let num = [C[7], C[6], C[5], C[4], C[3], C[2], C[1], C[0], C[8]];
    let den = [D[7], D[6], D[5], D[4], D[3], D[2], D[1], D[0], 1.0];
    estrin8(&num, x) / estrin8(&den, x)
}

/// c₀ + c₁ x + … + c₈ x⁸ by Estrin's scheme: the degree-7 part's ([`estrin7`]) plus c₈ x⁸.
#[inline(always)]
fn estrin8<R: Real>(c: &[f64; 9], x: R) -> R {
    let x2 = x * x;
    let x4 = x2 * x2;
    let [c0, c1, c2, c3, c4, c5, c6, c7, c8] = *c;
    estrin7(&[c0, c1, c2, c3, c4, c5, c6, c7], x) + R::splat(c8) * (x4 * x4)
}

/// z P(z)/Q(z), z = 1/x², for x > 4: e^{x²} erfc x = (1/√π − z P/Q)/x.
#[inline]
#[allow(clippy::excessive_precision)]
fn tail_correction<R: Real>(z: R) -> R {
    const P: [f64; 6] = [
        3.053_266_349_612_323_44e-1,
        3.603_448_999_498_044_39e-1,
        1.257_817_261_112_292_46e-1,
        1.608_378_514_874_227_66e-2,
        6.587_491_615_298_378_03e-4,
        1.631_538_713_730_209_78e-2,
    ];
    const Q: [f64; 5] = [
        2.568_520_192_289_822_42,
        1.872_952_849_923_467_25,
        5.279_051_029_514_284_12e-1,
        6.051_834_131_244_131_91e-2,
        2.335_204_976_268_691_85e-3,
    ];
    let (p, q) = (P.map(R::splat), Q.map(R::splat));
    let (mut num, mut den) = (p[5] * z, z);
    for i in 0..4 {
        num = (num + p[i]) * z;
        den = (den + q[i]) * z;
    }
    z * (num + p[4]) / (den + q[4])
}

/// erfc(x), given `e` = e^{−x²} (as the caller computed it), as a [`Real`] kernel: the three
/// intervals of |x| are selections, each rational function evaluated only when some lane lies
/// in its interval (for `f64`, the branch of the scalar code), so a lane is bit for bit the
/// scalar value; NaN for NaN.
#[inline(always)]
pub(super) fn erfc_with_exp<R: Real>(x: R, e: R) -> R {
    let (one, small, four) = (R::splat(1.0), R::splat(SMALL), R::splat(4.0));
    let ax = x.abs();
    let in_small = ax.le(small);
    if R::all(in_small) {
        return one - erf_small(x);
    }
    // Beyond 4 (and NaN, which no interval holds).
    let in_mid = R::and(ax.gt(small), ax.le(four));
    let mut r = if R::all(in_mid) {
        e * scaled_erfc_mid(ax)
    } else {
        let tail = e * (R::splat(FRAC_1_SQRT_PI) - tail_correction(one / (ax * ax))) / ax;
        if R::any(in_mid) { R::select(in_mid, e * scaled_erfc_mid(ax), tail) } else { tail }
    };
    r = R::select(x.lt(R::splat(0.0)), R::splat(2.0) - r, r);
    if R::any(in_small) { R::select(in_small, one - erf_small(x), r) } else { r }
}

/// Smith's Λ for Beckmann as a function of a = cot θ for α = 1 (Heitz 2014, eq. 83),
/// Λ(a) = (e^{−a²}/(a√π) − erfc a)/2 = e^{−a²} (1/(a√π) − e^{a²} erfc a)/2, and for a > 4
/// e^{−a²} z P(z)/Q(z) / (2a), z = 1/a²: one exponential ([`exp`]); 0 beyond a = 26
/// (Λ < 1e-296); NaN for NaN.
///
/// A [`Real`] kernel: the three intervals are selections, and an interval's rational function
/// is evaluated only when some lane lies in it (for `f64`, the branch of the scalar code), so
/// a lane is bit for bit the scalar value.
#[inline(always)]
pub(in crate::microfacet) fn lambda_of_a<R: Real>(a: R) -> R {
    let (zero, half) = (R::splat(0.0), R::splat(0.5));
    let (small, four, cut) = (R::splat(SMALL), R::splat(4.0), R::splat(26.0));
    if R::all(a.gt(cut)) {
        return zero;
    }
    // 0 − a², not −a · a: a NaN keeps its sign (see `Beckmann::d_lanes`).
    let e = exp(zero - a * a);
    let inv_sqrt_pi = R::splat(FRAC_1_SQRT_PI);
    // Beyond 26: 0; a NaN stays (no interval below holds for it).
    let mut v = R::select(a.gt(cut), zero, a);
    let in_small = a.le(small);
    if R::any(in_small) {
        let l = half * (e * inv_sqrt_pi / a - (R::splat(1.0) - erf_small(a)));
        v = R::select(in_small, l, v);
    }
    let in_mid = R::and(a.gt(small), a.le(four));
    if R::any(in_mid) {
        let l = half * e * (inv_sqrt_pi / a - scaled_erfc_mid(a));
        v = R::select(in_mid, l, v);
    }
    let in_tail = R::and(a.gt(four), a.le(cut));
    if R::any(in_tail) {
        let l = half * e * tail_correction(R::splat(1.0) / (a * a)) / a;
        v = R::select(in_tail, l, v);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simd::f64x4;

    /// Λ in lanes is the scalar Λ bit for bit, lanes of one interval and of mixed ones, the
    /// ends (0, the interval ends, 26, ∞) and NaN included.
    #[test]
    fn lambda_lanes_equal_the_scalar_bit_for_bit() {
        let mut a: Vec<f64> = (0..4000).map(|i| i as f64 * 0.0075).collect();
        a.extend((0..4000).map(|i| (i as f64 * 0.618_034).fract() * 0.5));
        a.extend((0..4000).map(|i| 0.46875 + (i as f64 * 0.618_034).fract() * 3.6));
        a.extend((0..4000).map(|i| 4.0 + (i as f64 * 0.618_034).fract() * 24.0));
        a.extend([0.0, 1e-300, 0.46875, 4.0, 26.0, 26.000001, f64::INFINITY, f64::NAN]);
        a.extend([f64::NAN, 3.0, 27.0, 0.1]);
        for c in a.chunks_exact(4) {
            let v = lambda_of_a(f64x4::new([c[0], c[1], c[2], c[3]])).to_array();
            for l in 0..4 {
                assert_eq!(v[l].to_bits(), lambda_of_a(c[l]).to_bits(), "Λ({})", c[l]);
            }
        }
    }

    /// erfc in lanes is the scalar erfc bit for bit: lanes of one interval and of mixed ones,
    /// both signs, the interval ends, ±∞ and NaN.
    #[test]
    fn erfc_lanes_equal_the_scalar_bit_for_bit() {
        let mut x: Vec<f64> = (0..8000).map(|i| -8.0 + i as f64 * 0.002).collect();
        x.extend((0..4000).map(|i| ((i as f64 * 0.618_034).fract() - 0.5) * 12.0));
        x.extend([0.0, -0.0, 0.46875, -0.46875, 4.0, -4.0, 26.0, f64::INFINITY]);
        x.extend([f64::NEG_INFINITY, f64::NAN, 0.1, 5.0]);
        for c in x.chunks_exact(4) {
            let e: Vec<f64> = c.iter().map(|x| (-x * x).exp()).collect();
            let lanes = f64x4::new([c[0], c[1], c[2], c[3]]);
            let v = erfc_with_exp(lanes, f64x4::new([e[0], e[1], e[2], e[3]])).to_array();
            for l in 0..4 {
                assert_eq!(v[l].to_bits(), erfc_with_exp(c[l], e[l]).to_bits(), "erfc({})", c[l]);
            }
        }
    }

    /// erfc against libm's (correct to about an ulp) over [−8, 8]: within (4 + 2x²) ulp, the
    /// x² coming from the caller's rounded e^{−x²}.
    #[test]
    fn erfc_matches_libm() {
        for i in 1..100_000 {
            let x = -8.0 + 16.0 * i as f64 / 100_000.0;
            let r = erfc_with_exp(x, (-x * x).exp());
            let reference = libm::erfc(x);
            let bound = (4.0 + 2.0 * x * x) * f64::EPSILON * reference;
            assert!((r - reference).abs() <= bound, "erfc({x}) = {r}, libm {reference}");
        }
    }

    /// Λ(a) at values computed with mpmath (40 digits, (e^{−a²}/(a√π) − erfc a)/2), within
    /// 12 (1 + a²) ulp, on each of the three intervals and at their ends.
    #[test]
    #[allow(clippy::excessive_precision)]
    fn lambda_matches_high_precision_values() {
        let cases = [
            (0.1, 2.349_110_474_981_484_648_92),
            (0.47, 0.228_112_349_121_646_370_437_9),
            (1.0, 0.025_127_270_830_006_110_505_68),
            (2.0, 2.445_056_787_378_738_131_682e-4),
            (4.0, 2.277_677_197_765_894_916_39e-10),
            (4.01, 2.087_471_594_278_034_951_56e-10),
            (4.5, 2.320_083_251_116_177_330_462e-12),
            (8.0, 4.318_515_368_348_727_165_611e-32),
            (10.0, 5.170_265_957_331_844_021_387e-48),
            (20.0, 3.364_037_179_547_611_794_458e-179),
            (25.0, 3.314_778_041_635_355_147_653e-277),
        ];
        for (a, l) in cases {
            let ulps = ((lambda_of_a(a) - l) / l).abs() / f64::EPSILON;
            assert!(ulps <= 12.0 * (1.0 + a * a), "Λ({a}) = {}, expected {l}", lambda_of_a(a));
        }
        assert_eq!(lambda_of_a(27.0), 0.0);
        assert_eq!(lambda_of_a(f64::INFINITY), 0.0);
        assert!(lambda_of_a(f64::NAN).is_nan());
    }
}
