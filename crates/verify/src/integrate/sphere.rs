//! Integration over directions in a lobe's own frame, with the panels split where the
//! integrand has kinks.
//!
//! A direction is written `w(α, φ) = cos α a + sin α (cos φ s + sin φ t)` around the unit axis
//! `a`, with `s` the direction of the normal's component orthogonal to `a`; then
//! `dω = sin α dα dφ` and `w·z = cos α cos θa + sin α sin θa cos φ`, θa the axis' polar angle.
//!
//! At each α the upper hemisphere `w·z > 0` is the whole circle when `cos(α + θa) ≥ 0`, nothing
//! when `cos(α − θa) ≤ 0`, and otherwise the arc `|φ| < φ*` with `cos φ* = −cot α cot θa`:
//! for a lobe around R at angle θr from the normal, the horizon starts to clip it at
//! α = π/2 − θr. The inner (φ) panels end exactly at ±φ*, the outer (α) panels break at the
//! values of α where the arc appears or vanishes, at the lobe's own hemisphere boundary α = π/2
//! and at geometric multiples of the lobe width around the peak. Each panel is then smooth.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;

/// Which side of the horizon a pass integrates over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Region {
    /// `w·z > 0`.
    Upper,
    /// `w·z < 0`.
    Lower,
}

/// The |z| [`LobeFrame::direction_in`] gives a direction that rounded to the wrong side of
/// the horizon: 2⁻⁵⁶, the size of the rounding noise in the z of a computed unit direction
/// (a quarter of an ulp of 1).
pub(crate) const HORIZON_Z: f64 = 1.0 / (1u64 << 56) as f64;

/// The frame `(s, t, a)` around a lobe axis `a`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LobeFrame {
    pub(crate) axis: DVec3,
    s: DVec3,
    t: DVec3,
    cos_ta: f64,
    sin_ta: f64,
}

/// How many pairs of peak azimuths [`LobeFrame::phi_breaks_at`] adds at most (an elongated
/// lobe gives one pair: its long axis, both ways).
const MAX_PEAKS: usize = 2;

/// The inner panels' ends at one α, in increasing order.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PhiBreaks {
    at: [f64; 3 + 2 * MAX_PEAKS],
    len: usize,
}

impl PhiBreaks {
    fn push(&mut self, x: f64) {
        self.at[self.len] = x;
        self.len += 1;
    }

    /// The ends.
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.at[..self.len]
    }
}

/// The longest outer panel: longer ones are cut into equal parts.
const MAX_ALPHA_PANEL: f64 = PI / 8.0;

impl LobeFrame {
    pub(crate) fn new(axis: DVec3) -> LobeFrame {
        let a = axis.normalize();
        let cos_ta = a.z.clamp(-1.0, 1.0);
        let perp = DVec3::Z - cos_ta * a;
        let len = perp.length();
        let (s, sin_ta) = if len > 1e-14 {
            (perp / len, len)
        } else {
            (brdf::geometry::Frame::from_axis(a).s, 0.0)
        };
        let t = a.cross(s);
        LobeFrame { axis: a, s, t, cos_ta, sin_ta }
    }

    /// The frame's unit vectors `(s, t, a)`: `s` points from the axis towards the normal (any
    /// unit vector orthogonal to the axis when the axis is ±z: +x for +z, so that the frame of
    /// +z is the local shading frame and φ its azimuth).
    pub(crate) fn basis(&self) -> (DVec3, DVec3, DVec3) {
        (self.s, self.t, self.axis)
    }

    /// `cos α` and `φ ∈ (−π, π]` of a unit direction: the inverse of [`LobeFrame::direction`].
    #[inline]
    pub(crate) fn coordinates(&self, w: DVec3) -> (f64, f64) {
        (w.dot(self.axis).clamp(-1.0, 1.0), w.dot(self.t).atan2(w.dot(self.s)))
    }

    /// The values of α in (0, π) where the horizon arc of [`LobeFrame::phi_breaks`] appears,
    /// vanishes or covers the whole circle: |π/2 − θa|, π/2 + θa and 3π/2 − θa.
    pub(crate) fn horizon_kinks(&self) -> impl Iterator<Item = f64> {
        let ta = self.cos_ta.acos();
        [(FRAC_PI_2 - ta).abs(), FRAC_PI_2 + ta, 1.5 * PI - ta]
            .into_iter()
            .filter(|a| *a > 0.0 && *a < PI)
    }

    /// The α in [0, π] at which the meridian φ of this frame crosses the horizon (where
    /// `cos α cos θa + sin α sin θa cos φ = 0`), or `None` when the axis is ±z (the horizon is
    /// then the circle α = π/2, which no meridian crosses at a single point of interest).
    pub(crate) fn horizon_crossing(&self, phi: f64) -> Option<f64> {
        if self.sin_ta == 0.0 {
            return None;
        }
        let a = self.cos_ta.atan2(-self.sin_ta * phi.cos());
        Some(if a < 0.0 { a + PI } else { a })
    }

    /// `w(α, φ)` from `cos α`, `sin α` and φ.
    #[inline]
    pub(crate) fn direction(&self, cos_a: f64, sin_a: f64, phi: f64) -> DVec3 {
        let (sp, cp) = phi.sin_cos();
        self.direction_at(cos_a, sin_a, sp, cp)
    }

    /// [`LobeFrame::direction`] from `sin φ` and `cos φ` (for rules whose rows share their
    /// azimuths: the same bits).
    #[inline]
    pub(crate) fn direction_at(&self, cos_a: f64, sin_a: f64, sin_p: f64, cos_p: f64) -> DVec3 {
        cos_a * self.axis + sin_a * (cos_p * self.s + sin_p * self.t)
    }

    /// [`LobeFrame::direction`] on the side of the horizon of `region`: a direction whose z
    /// rounds to the other side (or to 0), as happens at the ends of the horizon arcs, gets
    /// z = ±[`HORIZON_Z`] — the limit from inside the region, which is the value an integral
    /// over the region needs (see `line::inside`).
    ///
    /// Without it, where a circle about the axis is nearly tangent to the horizon the arcs'
    /// ends (`phi_breaks`) and the computed directions disagree on the side by rounding, the
    /// integrand jumps inside a panel within 10⁻¹² of its end, and the adaptive rules bisect
    /// to their maximum depth there: 7449 evaluations instead of 337 for one chi-square cell
    /// of Beckmann (0.05, 0.2) at θo = 60°.
    #[inline]
    pub(crate) fn direction_in(&self, region: Region, cos_a: f64, sin_a: f64, phi: f64) -> DVec3 {
        let mut w = self.direction(cos_a, sin_a, phi);
        match region {
            Region::Upper if w.z <= 0.0 => w.z = HORIZON_Z,
            Region::Lower if w.z >= 0.0 => w.z = -HORIZON_Z,
            _ => {}
        }
        w
    }

    /// The inner panels at this α: `[lo, mid, hi]` of the arc of the region, or `None` when
    /// the region is empty there.
    #[inline]
    pub(crate) fn phi_breaks(&self, region: Region, cos_a: f64, sin_a: f64) -> Option<[f64; 3]> {
        let c = cos_a * self.cos_ta;
        let s = sin_a * self.sin_ta;
        let (full, empty) = match region {
            Region::Upper => (c - s >= 0.0, c + s <= 0.0),
            Region::Lower => (c + s <= 0.0, c - s >= 0.0),
        };
        if full {
            return Some([-PI, 0.0, PI]);
        }
        if empty {
            return None;
        }
        let phi_star = (-c / s).clamp(-1.0, 1.0).acos();
        match region {
            Region::Upper => Some([-phi_star, 0.0, phi_star]),
            Region::Lower => Some([phi_star, PI, 2.0 * PI - phi_star]),
        }
    }

    /// [`LobeFrame::phi_breaks`] with the azimuths `peaks` (φ of this frame, taken modulo 2π)
    /// added where they fall inside the arc: the inner panels of an elongated lobe then end on
    /// its long axis, where the integrand peaks on every circle about the axis (a peak inside a
    /// panel that no node of a rule falls near is missed by both rules together).
    pub(crate) fn phi_breaks_at(
        &self,
        region: Region,
        cos_a: f64,
        sin_a: f64,
        peaks: &[f64],
    ) -> Option<PhiBreaks> {
        let [lo, mid, hi] = self.phi_breaks(region, cos_a, sin_a)?;
        let mut b = PhiBreaks { at: [0.0; 3 + 2 * MAX_PEAKS], len: 0 };
        for x in [lo, mid, hi] {
            b.push(x);
        }
        for &p in peaks.iter().take(2 * MAX_PEAKS) {
            for k in [-1.0, 0.0, 1.0] {
                let x = p + k * 2.0 * PI;
                let clear = b.as_slice().iter().all(|&y| (x - y).abs() > 1e-9);
                if x > lo && x < hi && clear && b.len < b.at.len() {
                    b.push(x);
                }
            }
        }
        b.at[..b.len].sort_by(f64::total_cmp);
        Some(b)
    }

    /// The outer panels over α for a region: its range, the kinks where the horizon arc appears
    /// or vanishes, and the peak panels of a lobe of the given width (when there is a lobe).
    pub(crate) fn alpha_breaks(&self, region: Region, lobe_width: Option<f64>) -> Vec<f64> {
        let ta = self.cos_ta.acos();
        let (lo, hi) = match region {
            Region::Upper => ((ta - FRAC_PI_2).max(0.0), (ta + FRAC_PI_2).min(PI)),
            Region::Lower => ((FRAC_PI_2 - ta).max(0.0), (1.5 * PI - ta).min(PI)),
        };
        if hi <= lo {
            return Vec::new();
        }
        let mut b = vec![lo, hi];
        for k in [FRAC_PI_2 - ta, ta - FRAC_PI_2, FRAC_PI_2 + ta, 1.5 * PI - ta] {
            b.push(k);
        }
        if let Some(w) = lobe_width {
            b.push(FRAC_PI_2);
            let mut x = w.max(1e-9);
            while x < PI {
                b.push(x);
                x *= 2.0;
            }
        }
        b.retain(|x| x.is_finite() && *x >= lo && *x <= hi);
        b.sort_by(f64::total_cmp);
        b.dedup_by(|x, y| (*x - *y).abs() <= 1e-15 * PI);
        let mut out = Vec::with_capacity(b.len() * 2);
        for w in b.windows(2) {
            let parts = ((w[1] - w[0]) / MAX_ALPHA_PANEL).ceil().max(1.0) as usize;
            for i in 0..parts {
                out.push(w[0] + (w[1] - w[0]) * i as f64 / parts as f64);
            }
        }
        out.push(*b.last().unwrap_or(&hi));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use brdf::geometry::spherical_direction;

    #[test]
    fn frame_is_orthonormal_and_the_height_formula_holds() {
        for axis in [DVec3::Z, -DVec3::Z, spherical_direction(1.2, 0.7), DVec3::X] {
            let f = LobeFrame::new(axis);
            for (a, b) in [(f.s, f.t), (f.t, f.axis), (f.axis, f.s)] {
                assert!(a.dot(b).abs() < 1e-15);
            }
            for (alpha, phi) in [(0.3, 0.1), (1.4, -2.0), (2.9, 3.0)] {
                let (sa, ca) = f64::sin_cos(alpha);
                let w = f.direction(ca, sa, phi);
                let z = ca * f.cos_ta + sa * f.sin_ta * phi.cos();
                assert!((w.z - z).abs() < 1e-15 && (w.length() - 1.0).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn the_horizon_arc_ends_where_the_direction_crosses_the_horizon() {
        let f = LobeFrame::new(spherical_direction(1.3, 0.4));
        let alpha: f64 = 0.6; // > π/2 − 1.3: the horizon clips the circle
        let (sa, ca) = alpha.sin_cos();
        let [lo, _, hi] = f.phi_breaks(Region::Upper, ca, sa).unwrap();
        assert!(f.direction(ca, sa, hi).z.abs() < 1e-14);
        assert!(f.direction(ca, sa, lo).z.abs() < 1e-14);
        assert!(f.direction(ca, sa, 0.0).z > 0.0);
        let [l2, _, h2] = f.phi_breaks(Region::Lower, ca, sa).unwrap();
        assert!((l2 - hi).abs() < 1e-15 && (h2 - (2.0 * PI + lo)).abs() < 1e-14);
        let b = f.alpha_breaks(Region::Upper, Some(0.1));
        assert!(b.iter().any(|x| (x - (FRAC_PI_2 - 1.3)).abs() < 1e-15), "{b:?}");
        assert!(b.windows(2).all(|w| w[0] < w[1] && w[1] - w[0] <= MAX_ALPHA_PANEL + 1e-15));
    }

    /// At the ends of the horizon arcs a computed direction's z is rounding noise, on either
    /// side; `direction_in` puts it on its region's side, and changes nothing else.
    #[test]
    fn directions_in_a_region_stay_on_its_side_of_the_horizon() {
        let f = LobeFrame::new(spherical_direction(85f64.to_radians(), 0.3));
        let (mut wrong, mut ends) = (0, 0);
        for i in 1..2000 {
            let alpha = PI * i as f64 / 2000.0;
            let (sa, ca) = alpha.sin_cos();
            for region in [Region::Upper, Region::Lower] {
                let Some([lo, mid, hi]) = f.phi_breaks(region, ca, sa) else { continue };
                for phi in [lo, hi, mid] {
                    let raw = f.direction(ca, sa, phi);
                    let w = f.direction_in(region, ca, sa, phi);
                    let on_side = match region {
                        Region::Upper => raw.z > 0.0,
                        Region::Lower => raw.z < 0.0,
                    };
                    if phi != mid {
                        ends += 1;
                        wrong += usize::from(!on_side);
                    }
                    if on_side {
                        assert_eq!(w, raw);
                    } else {
                        assert!(raw.z.abs() < 1e-15, "{raw}");
                        assert_eq!((w.x, w.y, w.z.abs()), (raw.x, raw.y, HORIZON_Z));
                    }
                    match region {
                        Region::Upper => assert!(w.z > 0.0),
                        Region::Lower => assert!(w.z < 0.0),
                    }
                }
            }
        }
        // The arcs' ends fall on the wrong side about half the time.
        assert!(wrong * 5 > ends && wrong * 5 < 4 * ends, "{wrong} of {ends}");
    }
}
