//! The standard normal quantile Φ⁻¹(p) by Wichura's rational approximations, "Algorithm AS 241:
//! The Percentage Points of the Normal Distribution", Applied Statistics 37(3), 1988, 477–484
//! (PPND16, the double-precision version: three rational functions of degree 7, in
//! q = p − ½ for |q| ≤ 0.425 and in r = √(−ln min(p, 1 − p)) beyond). No iteration: the centre
//! costs one division, the tails a logarithm and a square root more.
//!
//! Measured accuracy (this code, against mpmath at 30 digits over 4,000 evenly spaced p and
//! the geometric sequences p = 10^(−k/10) down to 1e-300 and 1 − p down to 1e-16): relative
//! error ≤ 6.5e-16, ≤ 5 ulp; the test `quantile_matches_high_precision_values` checks values
//! of that reference, `quantile_inverts_the_normal_cdf_on_a_dense_grid` the round trip through
//! libm's `erfc` on a dense grid.

use crate::simd::Real;

/// Φ⁻¹(p) for p in (0, 1) (−∞ at 0, +∞ at 1, NaN outside), as a [`Real`] kernel: the centre
/// (|p − ½| ≤ 0.425) in lanes, the tails, which need a logarithm, lane by lane by
/// [`tail_quantile`] and only for the lanes in them, so a lane is bit for bit the scalar value.
#[inline(always)]
pub(super) fn normal_quantile<R: Real>(p: R) -> R {
    let q = p - R::splat(0.5);
    let central = q.abs().le(R::splat(0.425));
    let mut v = R::splat(0.0);
    if R::any(central) {
        let r = R::splat(0.180_625) - q * q;
        v = q * estrin7(&A, r) / estrin7(&B, r);
    }
    if !R::all(central) {
        let tails = p.map(|p| if (p - 0.5).abs() <= 0.425 { 0.0 } else { tail_quantile(p) });
        v = R::select(central, v, tails);
    }
    v
}

// The coefficients as Wichura printed them (20 digits), rounded by the compiler: A/B of the
// centre, C/D of the tails up to r = 5, E/F beyond.
#[allow(clippy::excessive_precision)]
const A: [f64; 8] = [
    3.387_132_872_796_366_608,
    1.331_416_678_917_843_774_5e2,
    1.971_590_950_306_551_442_7e3,
    1.373_169_376_550_946_112_5e4,
    4.592_195_393_154_987_145_7e4,
    6.726_577_092_700_870_085_3e4,
    3.343_057_558_358_812_810_5e4,
    2.509_080_928_730_122_672_7e3,
];
#[allow(clippy::excessive_precision)]
const B: [f64; 8] = [
    1.0,
    4.231_333_070_160_091_125_2e1,
    6.871_870_074_920_579_083e2,
    5.394_196_021_424_751_107_7e3,
    2.121_379_430_158_659_586_7e4,
    3.930_789_580_009_271_061e4,
    2.872_908_573_572_194_267_4e4,
    5.226_495_278_852_854_561e3,
];
#[allow(clippy::excessive_precision)]
const C: [f64; 8] = [
    1.423_437_110_749_683_577_34,
    4.630_337_846_156_545_295_9,
    5.769_497_221_460_691_405_5,
    3.647_848_324_763_204_605_04,
    1.270_458_252_452_368_382_58,
    2.417_807_251_774_506_117_7e-1,
    2.272_384_498_926_918_458_33e-2,
    7.745_450_142_783_414_076_4e-4,
];
#[allow(clippy::excessive_precision)]
const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_758_821_87,
    1.676_384_830_183_803_849_4,
    6.897_673_349_851_000_045_5e-1,
    1.481_039_764_274_800_745_9e-1,
    1.519_866_656_361_645_719_66e-2,
    5.475_938_084_995_344_946e-4,
    1.050_750_071_644_416_843_24e-9,
];
#[allow(clippy::excessive_precision)]
const E: [f64; 8] = [
    6.657_904_643_501_103_777_2,
    5.463_784_911_164_114_369_9,
    1.784_826_539_917_291_335_8,
    2.965_605_718_285_048_912_3e-1,
    2.653_218_952_657_612_309_3e-2,
    1.242_660_947_388_078_438_6e-3,
    2.711_555_568_743_487_578_15e-5,
    2.010_334_399_292_288_132_65e-7,
];
#[allow(clippy::excessive_precision)]
const F: [f64; 8] = [
    1.0,
    5.998_322_065_558_879_376_9e-1,
    1.369_298_809_227_358_053_1e-1,
    1.487_536_129_085_061_485_25e-2,
    7.868_691_311_456_132_591e-4,
    1.846_318_317_510_054_681_8e-5,
    1.421_511_758_316_445_888_7e-7,
    2.044_263_103_389_939_785_64e-15,
];

/// Φ⁻¹(p) for |p − ½| > 0.425 (and p = 0, 1 or NaN): Wichura's two rational functions in
/// r = √(−ln min(p, 1 − p)).
#[inline(never)]
fn tail_quantile(p: f64) -> f64 {
    let q = p - 0.5;
    // 1 − p is exact for p ≥ ½ (Sterbenz).
    let tail = if q < 0.0 { p } else { 1.0 - p };
    if tail.is_nan() || tail <= 0.0 {
        // p = 0 or 1 (±∞), or NaN.
        return if tail == 0.0 { f64::INFINITY.copysign(q) } else { f64::NAN };
    }
    let r = (-tail.ln()).sqrt();
    let v = if r <= 5.0 {
        estrin7(&C, r - 1.6) / estrin7(&D, r - 1.6)
    } else {
        estrin7(&E, r - 5.0) / estrin7(&F, r - 5.0)
    };
    if q < 0.0 { -v } else { v }
}

/// c₀ + c₁ x + … + c₇ x⁷ by Estrin's scheme (pairs, then x², then x⁴: a chain of three
/// multiply–adds where Horner's rule has seven; the coefficients are positive or the terms
/// small, so the order of the sum does not matter to the accuracy stated above, which was
/// measured with this scheme). A [`Real`] kernel: Beckmann's Λ and the quantile's centre run it
/// in lanes.
#[inline(always)]
pub(super) fn estrin7<R: Real>(c: &[f64; 8], x: R) -> R {
    let x2 = x * x;
    let x4 = x2 * x2;
    let c = c.map(R::splat);
    let a0 = c[0] + c[1] * x;
    let a1 = c[2] + c[3] * x;
    let a2 = c[4] + c[5] * x;
    let a3 = c[6] + c[7] * x;
    (a0 + a1 * x2) + (a2 + a3 * x2) * x4
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ⁻¹ at points computed with mpmath (30 digits: `findroot(ncdf(x) − p)`), to 6.5e-16
    /// relative (the measured bound; a coefficient mistyped in its 17th digit already breaks
    /// it).
    #[test]
    #[allow(clippy::excessive_precision)]
    fn quantile_matches_high_precision_values() {
        let cases = [
            (1e-300, -37.047_096_299_361_199_236_547_04),
            (1e-20, -9.262_340_089_798_407_579_572_095),
            (1e-5, -4.264_890_793_922_824_610_233_749),
            (0.01, -2.326_347_874_040_841_093_075_096),
            (0.1, -1.281_551_565_544_600_435_334_517),
            (0.3, -0.524_400_512_708_040_815_969_454_4),
            (0.7, 0.524_400_512_708_040_656_313_629_2),
            (0.975, 1.959_963_984_540_053_855_604_431),
            (0.999_999, 4.753_424_308_817_087_765_688_097),
        ];
        for (p, x) in cases {
            let q = normal_quantile(p);
            assert!(((q - x) / x).abs() <= 6.5e-16, "Φ⁻¹({p}) = {q}, expected {x}");
        }
        assert_eq!(normal_quantile(0.5), 0.0);
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert_eq!(normal_quantile(1.0), f64::INFINITY);
    }

    /// Φ⁻¹ in lanes is the scalar Φ⁻¹ bit for bit: lanes all in the centre, all in a tail and
    /// mixed, the interval ends, 0, 1 and NaN.
    #[test]
    fn quantile_lanes_equal_the_scalar_bit_for_bit() {
        let mut p: Vec<f64> = (0..8000).map(|i| (i as f64 + 0.5) / 8000.0).collect();
        p.extend((0..4000).map(|i| (i as f64 * 0.618_034).fract()));
        p.extend([0.075, 0.925, 0.5, 1e-300, 0.0, 1.0, f64::NAN, 1.0 - 1e-16]);
        for c in p.chunks_exact(4) {
            let v = normal_quantile(crate::simd::f64x4::new([c[0], c[1], c[2], c[3]])).to_array();
            for l in 0..4 {
                assert_eq!(v[l].to_bits(), normal_quantile(c[l]).to_bits(), "Φ⁻¹({})", c[l]);
            }
        }
    }

    /// Φ(Φ⁻¹(p)) = p with Φ(x) = erfc(−x/√2)/2 (libm, about an ulp), over p on a dense grid
    /// and deep in both tails: the error of the round trip divided by the density φ(x) is the
    /// quantile's error plus erfc's rounding over φ, both far below 2e-15 (1 + |x|).
    #[test]
    fn quantile_inverts_the_normal_cdf_on_a_dense_grid() {
        let cdf = |x: f64| 0.5 * libm::erfc(-x * std::f64::consts::FRAC_1_SQRT_2);
        let density = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mut ps: Vec<f64> = (0..100_000).map(|i| (i as f64 + 0.5) / 100_000.0).collect();
        ps.extend((1..300).map(|k| 10f64.powi(-k)));
        ps.extend((1..16).map(|k| 1.0 - 10f64.powi(-k)));
        for p in ps {
            let x = normal_quantile(p);
            let error = (cdf(x) - p).abs() / density(x);
            assert!(error <= 2e-15 * (1.0 + x.abs()), "p = {p}: x = {x}, Δx ≈ {error:e}");
        }
        // A wrong tail coefficient is seen: x scaled by 1 + 1e-13 fails the same bound.
        let (p, x) = (1e-5, normal_quantile(1e-5) * (1.0 + 1e-13));
        assert!((cdf(x) - p).abs() / density(x) > 2e-15 * (1.0 + x.abs()));
    }
}
