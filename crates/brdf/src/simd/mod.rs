//! Arithmetic written once for one `f64` and for four lanes of `wide::f64x4`, so that a
//! model's scalar call and its batch give the same bits.
//!
//! A kernel is a generic function over [`Real`]; the scalar method of a model calls it with
//! `f64`, the batch method with [`f64x4`]. Both use only operations that IEEE 754 rounds
//! correctly (+, −, ×, ÷, √, comparisons and selections), never a fused multiply–add, so a lane
//! of the batch is bit for bit the scalar value. The few transcendental functions the models
//! need are kernels of the same kind, in [`trig`], each with its accuracy stated and tested
//! against `std`.
//!
//! ```
//! use brdf::simd::{Real, f64x4, trig::sin_cos_turns};
//! let (s, c) = sin_cos_turns(0.125_f64);
//! let (s4, c4) = sin_cos_turns(f64x4::splat(0.125));
//! assert_eq!(s4.to_array()[0].to_bits(), s.to_bits());
//! assert_eq!(c4.to_array()[3].to_bits(), c.to_bits());
//! assert!((s - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-16);
//! ```

pub mod atan;
pub mod exp_log;
pub mod trig;

use std::ops::{Add, Div, Mul, Neg, Sub};

use wide::bytemuck::cast;
pub use wide::f64x4;
use wide::u64x4;

/// 2⁵², whose doubles' ulp is 1: adding it puts an integer of up to 52 bits in the mantissa.
const TWO_52: f64 = 4_503_599_627_370_496.0;

/// The lane count of [`f64x4`].
pub const LANES: usize = 4;

/// A real number type the kernels are written over: `f64` (one lane) or [`f64x4`] (four).
///
/// Every operation is the correctly rounded IEEE 754 one, lane by lane, so a kernel gives the
/// same bits for each lane as for the scalar argument. `Mask` is the result of a comparison
/// (`bool` for `f64`, an all-ones/all-zeros lane mask for `f64x4`).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A comparison's result per lane.
    type Mask: Copy;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// √x (correctly rounded; NaN below 0).
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// ⌊x⌋.
    fn floor(self) -> Self;
    /// `self > o` (false when either is NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `self >= o`.
    fn ge(self, o: Self) -> Self::Mask;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::Mask;
    /// The sign bit is set (negative numbers, −0, negative NaNs).
    fn sign_negative(self) -> Self::Mask;
    /// A mask that holds (`true`) or does not in every lane.
    fn mask(b: bool) -> Self::Mask;
    /// The mask holds in some lane.
    fn any(m: Self::Mask) -> bool;
    /// The mask holds in every lane.
    fn all(m: Self::Mask) -> bool;
    /// Both masks.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Either mask.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// The mask's complement.
    fn not(m: Self::Mask) -> Self::Mask;
    /// Per lane, `a` where `m` holds and `b` elsewhere.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// 2ᵏ for an integer-valued `k` in [−1022, 1023] (built from the exponent bits).
    fn pow2i(k: Self) -> Self;
    /// (m, k) with `self = m · 2ᵏ`, m ∈ [√½, √2) and k integer-valued, for a positive normal
    /// `self` (from the exponent bits).
    fn split_exponent(self) -> (Self, Self);
    /// The nearest integer (ties to even) for |x| < 2⁵¹, by adding and subtracting 1.5·2⁵²:
    /// two correctly rounded additions, so the same for `f64` and lanes, and no `floor` call
    /// (SSE2 has no rounding instruction).
    #[inline(always)]
    fn round_nearest(self) -> Self {
        let magic = Self::splat(6_755_399_441_055_744.0);
        (self + magic) - magic
    }
    /// `f` applied to each lane (for the few functions without a kernel: the result is the
    /// scalar function's, lane by lane).
    fn map(self, f: impl Fn(f64) -> f64) -> Self;
    /// `f` applied to each pair of lanes of `self` and `o` (as [`Real::map`], for `powf`).
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self;
    /// `x` where `x > 0`, else 0 (NaN gives 0, as `f64::max(x, 0.0)` does).
    #[inline(always)]
    fn max0(self) -> Self {
        Self::select(self.gt(Self::splat(0.0)), self, Self::splat(0.0))
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        f64::floor(self)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn sign_negative(self) -> bool {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn mask(b: bool) -> bool {
        b
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a & b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn not(m: bool) -> bool {
        !m
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        f(self, o)
    }
    #[inline(always)]
    fn pow2i(k: Self) -> Self {
        f64::from_bits(((k as i64 + 1023) as u64) << 52)
    }
    #[inline(always)]
    fn split_exponent(self) -> (Self, Self) {
        let bits = self.to_bits();
        let e = ((bits >> 52) & 0x7ff) as i64 - 1023;
        // m ∈ [1, 2) from the mantissa; above √2 halve it (and count one more power).
        let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
        if m >= std::f64::consts::SQRT_2 { (0.5 * m, (e + 1) as f64) } else { (m, e as f64) }
    }
}

impl Real for f64x4 {
    type Mask = f64x4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        f64x4::splat(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64x4::abs(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        f64x4::floor(self)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> f64x4 {
        self.simd_gt(o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> f64x4 {
        self.simd_ge(o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> f64x4 {
        self.simd_lt(o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> f64x4 {
        self.simd_le(o)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> f64x4 {
        self.simd_eq(o)
    }
    #[inline(always)]
    fn sign_negative(self) -> f64x4 {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn mask(b: bool) -> f64x4 {
        f64x4::splat(f64::from_bits(if b { u64::MAX } else { 0 }))
    }
    #[inline(always)]
    fn any(m: f64x4) -> bool {
        m.to_bitmask() != 0
    }
    #[inline(always)]
    fn all(m: f64x4) -> bool {
        m.to_bitmask() == 0b1111
    }
    #[inline(always)]
    fn and(a: f64x4, b: f64x4) -> f64x4 {
        a & b
    }
    #[inline(always)]
    fn or(a: f64x4, b: f64x4) -> f64x4 {
        a | b
    }
    #[inline(always)]
    fn not(m: f64x4) -> f64x4 {
        !m
    }
    #[inline(always)]
    fn select(m: f64x4, a: Self, b: Self) -> Self {
        m.select(a, b)
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        f64x4::new(self.to_array().map(f))
    }
    #[inline(always)]
    fn map2(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.to_array(), o.to_array());
        f64x4::new([f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2]), f(a[3], b[3])])
    }
    /// The scalar's bits, by integer operations on the lanes: `k + 1023` is placed in the low
    /// mantissa bits of `k + 1023 + 2⁵²` (exact for an integer-valued k in range) and shifted
    /// into the exponent field.
    #[inline(always)]
    fn pow2i(k: Self) -> Self {
        let biased: u64x4 = cast(k + f64x4::splat(1023.0 + TWO_52));
        cast(biased << 52)
    }
    /// The scalar's bits, by integer operations on the lanes: the exponent field read as the
    /// low mantissa bits of a double of exponent 52 (`2⁵² + e` exactly), the mantissa given the
    /// exponent of 1.
    #[inline(always)]
    fn split_exponent(self) -> (Self, Self) {
        let bits: u64x4 = cast(self);
        let field = (bits >> 52) & u64x4::splat(0x7ff);
        let e = cast::<u64x4, f64x4>(field | u64x4::splat(TWO_52.to_bits()))
            - f64x4::splat(TWO_52 + 1023.0);
        let m: f64x4 = cast(
            (bits & u64x4::splat(0x000f_ffff_ffff_ffff)) | u64x4::splat(0x3ff0_0000_0000_0000),
        );
        let high = m.simd_ge(f64x4::splat(std::f64::consts::SQRT_2));
        (high.select(f64x4::splat(0.5) * m, m), high.select(e + f64x4::splat(1.0), e))
    }
}

/// A 3-vector of [`Real`]s: one direction (`f64`) or four (`f64x4`), for kernels written once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<R> {
    /// x.
    pub x: R,
    /// y.
    pub y: R,
    /// z.
    pub z: R,
}

impl<R: Real> V3<R> {
    /// (x, y, z).
    #[inline(always)]
    pub fn new(x: R, y: R, z: R) -> Self {
        V3 { x, y, z }
    }
    /// The dot product, summed x, y, z in that order (as glam's `dot`).
    #[inline(always)]
    pub fn dot(self, o: Self) -> R {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// `k · self − o`.
    #[inline(always)]
    pub fn scale_sub(self, k: R, o: Self) -> Self {
        V3::new(k * self.x - o.x, k * self.y - o.y, k * self.z - o.z)
    }

    /// The vector scaled by 2³⁰⁰ (exactly: a power of two), lane by lane, until its squared
    /// length is at least [`SHORT_SQUARED`] (at most four times: a subnormal vector reaches
    /// 2⁻¹⁷⁴), for quantities homogeneous of degree 0 in it (its direction, D at its
    /// direction) computed through powers of its length that would underflow: the half
    /// vector m = wi + wo of two directions that graze the horizon on opposite sides is as
    /// short as their z. A lane whose vector is not that short keeps its bits.
    #[inline(always)]
    pub fn unshrunk(self) -> Self {
        let mut m = self;
        for _ in 0..4 {
            let short = m.dot(m).lt(R::splat(SHORT_SQUARED));
            if !R::any(short) {
                break;
            }
            let k = R::select(short, R::splat(TWO_POW_300), R::splat(1.0));
            m = V3::new(m.x * k, m.y * k, m.z * k);
        }
        m
    }

    /// The unit vector m/‖m‖ as glam's `normalize` computes it (m times 1/√(m·m)), of
    /// [`V3::unshrunk`]: a vector so short that m·m underflows has a direction too.
    #[inline(always)]
    pub fn normalized(self) -> Self {
        let m = self.unshrunk();
        let inv = R::splat(1.0) / m.dot(m).sqrt();
        V3::new(m.x * inv, m.y * inv, m.z * inv)
    }
}

/// The squared length below which [`V3::unshrunk`] scales a vector: (m·m)² still clears the
/// smallest normal `f64` above it.
pub const SHORT_SQUARED: f64 = 1e-120;

/// 2³⁰⁰, the exact scale of [`V3::unshrunk`].
const TWO_POW_300: f64 = 2.037_035_976_334_486e90;

impl<R: Real> std::ops::Add for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl V3<f64> {
    /// From a `DVec3`.
    #[inline(always)]
    pub fn of(w: glam::DVec3) -> Self {
        V3 { x: w.x, y: w.y, z: w.z }
    }
    /// From a `DVec3` passed in memory, `z` read on its own (through `black_box`): callers
    /// store a `DVec3` argument as 16 + 8 bytes, and a 16-byte load of (y, z), which the
    /// compiler otherwise picks, cannot be forwarded from those two stores (a stall of
    /// about 15 ns on this machine, more than GGX's whole `eval`).
    #[inline(always)]
    pub fn of_split(w: glam::DVec3) -> Self {
        V3 { x: w.x, y: w.y, z: std::hint::black_box(w.z) }
    }
    /// As a `DVec3`.
    #[inline(always)]
    pub fn vec(self) -> glam::DVec3 {
        glam::DVec3::new(self.x, self.y, self.z)
    }
}

impl V3<f64x4> {
    /// The four directions, lane by lane.
    #[inline(always)]
    pub fn lanes(self) -> [glam::DVec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|l| glam::DVec3::new(x[l], y[l], z[l]))
    }

    /// Four lanes of `d` from index `i` (past the end: `pad` in every component).
    #[inline(always)]
    pub fn load(d: &crate::batch::Directions, i: usize, pad: f64) -> Self {
        V3 { x: load(&d.x, i, pad), y: load(&d.y, i, pad), z: load(&d.z, i, pad) }
    }
    /// Four lanes of `w`.
    #[inline(always)]
    pub fn splat(w: glam::DVec3) -> Self {
        V3 { x: f64x4::splat(w.x), y: f64x4::splat(w.y), z: f64x4::splat(w.z) }
    }
}

/// Four lanes from `s[i..i + 4]`, the lanes past the end of `s` filled with `pad`.
#[inline(always)]
pub fn load(s: &[f64], i: usize, pad: f64) -> f64x4 {
    match s.get(i..i + LANES) {
        Some(c) => f64x4::new([c[0], c[1], c[2], c[3]]),
        None => {
            let mut a = [pad; LANES];
            for (k, v) in s[i..].iter().enumerate() {
                a[k] = *v;
            }
            f64x4::new(a)
        }
    }
}

/// Stores the lanes of `v` into `s[i..]`, as many as fit.
#[inline(always)]
pub fn store(s: &mut [f64], i: usize, v: f64x4) {
    let a = v.to_array();
    match s.get_mut(i..i + LANES) {
        Some(c) => c.copy_from_slice(&a),
        None => {
            let n = s.len() - i;
            s[i..].copy_from_slice(&a[..n]);
        }
    }
}

/// Stores the lanes of the mask `m` as booleans into `s[i..]`, as many as fit: four at once
/// where they all fit (a copy of variable length is a call to `memmove` per four lanes).
#[inline(always)]
pub fn store_mask(s: &mut [bool], i: usize, m: f64x4) {
    let a = mask_lanes(m);
    match s.get_mut(i..i + LANES) {
        Some(c) => c.copy_from_slice(&a),
        None => {
            let n = s.len() - i;
            s[i..].copy_from_slice(&a[..n]);
        }
    }
}

/// The lanes of a mask as booleans.
#[inline(always)]
pub fn mask_lanes(m: f64x4) -> [bool; LANES] {
    let bits = m.to_bitmask();
    [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0, bits & 8 != 0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes' exponent arithmetic is the scalar's bit for bit: 2ᵏ for every k of the
    /// range, and the split of doubles of every kind (normal, subnormal, zero, negative, ∞,
    /// NaN, from a sweep of bit patterns), where the scalar's contract (positive normal)
    /// holds and where it does not.
    #[test]
    fn exponent_lanes_are_the_scalar_bits() {
        let ks: Vec<f64> = (-1023..=1024).map(f64::from).collect();
        for c in ks.chunks(LANES) {
            let k = f64x4::new([c[0], c[1 % c.len()], c[2 % c.len()], c[3 % c.len()]]);
            let lanes = <f64x4 as Real>::pow2i(k).to_array();
            for (l, &kl) in k.to_array().iter().enumerate() {
                assert_eq!(lanes[l].to_bits(), f64::pow2i(kl).to_bits(), "2^{kl}");
                if (-1022.0..=1023.0).contains(&kl) {
                    assert_eq!(lanes[l], 2f64.powi(kl as i32), "2^{kl}");
                }
            }
        }
        let mut state = 0x243f_6a88_85a3_08d3u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            state
        };
        let special = [
            0.0,
            -0.0,
            1.0,
            2f64.sqrt(),
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            -3.5,
        ];
        let xs: Vec<f64> =
            special.into_iter().chain((0..40_000).map(|_| f64::from_bits(next()))).collect();
        for c in xs.chunks(LANES) {
            let at = |i: usize| c[i % c.len()];
            let x = f64x4::new([at(0), at(1), at(2), at(3)]);
            let (m, e) = x.split_exponent();
            for (l, &xl) in x.to_array().iter().enumerate() {
                let (ms, es) = xl.split_exponent();
                assert_eq!(
                    (m.to_array()[l].to_bits(), e.to_array()[l].to_bits()),
                    (ms.to_bits(), es.to_bits()),
                    "{xl:e}"
                );
                if xl.is_normal() && xl > 0.0 {
                    // In two exact steps: 2^1024 itself overflows.
                    let (a, b) = (es as i32 / 2, es as i32 - es as i32 / 2);
                    assert_eq!(ms * 2f64.powi(a) * 2f64.powi(b), xl, "{xl:e} = {ms} · 2^{es}");
                }
            }
        }
    }
}
