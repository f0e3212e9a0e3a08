//! [`Rgb`]: one value per colour channel, in linear RGB.

use std::fmt;
use std::ops::{Add, AddAssign, Div, Index, Mul, MulAssign, Sub};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::text::num;

/// A linear-RGB triple of `f64`, the value type of every BRDF evaluation.
///
/// In a spec file it is written either as one number (`0.8`, the same in every channel) or as
/// three (`(0.8, 0.5, 0.2)` or `[0.8, 0.5, 0.2]`).
///
/// ```
/// use brdf::Rgb;
/// let c = Rgb::new(0.2, 0.4, 0.6) * 0.5;
/// assert_eq!(c, Rgb::new(0.1, 0.2, 0.3));
/// assert_eq!(c.max_channel(), 0.3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Rgb(pub [f64; 3]);

impl Rgb {
    /// Black.
    pub const ZERO: Rgb = Rgb([0.0; 3]);
    /// White (1 in every channel).
    pub const ONE: Rgb = Rgb([1.0; 3]);

    /// The triple `(r, g, b)`.
    #[inline]
    pub const fn new(r: f64, g: f64, b: f64) -> Self {
        Rgb([r, g, b])
    }

    /// The same value in every channel.
    #[inline]
    pub const fn splat(v: f64) -> Self {
        Rgb([v; 3])
    }

    /// The largest channel.
    #[inline]
    pub fn max_channel(self) -> f64 {
        self.0[0].max(self.0[1]).max(self.0[2])
    }

    /// The smallest channel.
    #[inline]
    pub fn min_channel(self) -> f64 {
        self.0[0].min(self.0[1]).min(self.0[2])
    }

    /// The mean of the three channels.
    #[inline]
    pub fn mean(self) -> f64 {
        (self.0[0] + self.0[1] + self.0[2]) / 3.0
    }

    /// Relative luminance with the Rec. 709 / sRGB primaries (Y = 0.2126 R + 0.7152 G + 0.0722 B).
    #[inline]
    pub fn luminance(self) -> f64 {
        0.2126 * self.0[0] + 0.7152 * self.0[1] + 0.0722 * self.0[2]
    }

    /// True when every channel is finite (neither NaN nor infinite).
    #[inline]
    pub fn is_finite(self) -> bool {
        self.0.iter().all(|c| c.is_finite())
    }

    /// True when every channel is exactly zero.
    #[inline]
    pub fn is_black(self) -> bool {
        self.0.iter().all(|&c| c == 0.0)
    }

    /// Applies `f` to each channel.
    #[inline]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Rgb([f(self.0[0]), f(self.0[1]), f(self.0[2])])
    }

    /// The channels as an array.
    #[inline]
    pub const fn to_array(self) -> [f64; 3] {
        self.0
    }
}

impl fmt::Display for Rgb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b] = self.0;
        match f.precision() {
            Some(p) => write!(f, "({r:.p$}, {g:.p$}, {b:.p$})"),
            None => write!(f, "({}, {}, {})", num(r), num(g), num(b)),
        }
    }
}

impl From<f64> for Rgb {
    #[inline]
    fn from(v: f64) -> Self {
        Rgb::splat(v)
    }
}

impl From<[f64; 3]> for Rgb {
    #[inline]
    fn from(c: [f64; 3]) -> Self {
        Rgb(c)
    }
}

impl Index<usize> for Rgb {
    type Output = f64;
    #[inline]
    fn index(&self, i: usize) -> &f64 {
        &self.0[i]
    }
}

impl Add for Rgb {
    type Output = Rgb;
    #[inline]
    fn add(self, o: Rgb) -> Rgb {
        Rgb([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl AddAssign for Rgb {
    #[inline]
    fn add_assign(&mut self, o: Rgb) {
        *self = *self + o;
    }
}

impl Sub for Rgb {
    type Output = Rgb;
    #[inline]
    fn sub(self, o: Rgb) -> Rgb {
        Rgb([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl Mul for Rgb {
    type Output = Rgb;
    #[inline]
    fn mul(self, o: Rgb) -> Rgb {
        Rgb([self.0[0] * o.0[0], self.0[1] * o.0[1], self.0[2] * o.0[2]])
    }
}

impl Mul<f64> for Rgb {
    type Output = Rgb;
    #[inline]
    fn mul(self, s: f64) -> Rgb {
        self.map(|c| c * s)
    }
}

impl Mul<Rgb> for f64 {
    type Output = Rgb;
    #[inline]
    fn mul(self, c: Rgb) -> Rgb {
        c * self
    }
}

impl MulAssign<f64> for Rgb {
    #[inline]
    fn mul_assign(&mut self, s: f64) {
        *self = *self * s;
    }
}

impl Div<f64> for Rgb {
    type Output = Rgb;
    #[inline]
    fn div(self, s: f64) -> Rgb {
        self.map(|c| c / s)
    }
}

impl Serialize for Rgb {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            Grey(f64),
            Channels([f64; 3]),
            Tuple((f64, f64, f64)),
        }
        const EXPECTED: &str = "a number or three numbers (r, g, b)";
        match Repr::deserialize(d)
            .map_err(|_| serde::de::Error::custom(format!("expected a colour: {EXPECTED}")))?
        {
            Repr::Grey(v) => Ok(Rgb::splat(v)),
            Repr::Channels(c) => Ok(Rgb(c)),
            Repr::Tuple((r, g, b)) => Ok(Rgb([r, g, b])),
        }
    }
}
