//! Lookups: from a pair of directions to their places on the grid, and multilinear
//! interpolation between the surrounding nodes.

use std::f64::consts::TAU;

use glam::DVec3;

use super::grid::{Grid, Location};
use crate::Rgb;
use crate::geometry::{azimuth, wrap_angle};

/// θ of a unit vector in the upper hemisphere: `asin |w_xy|` near the pole and `acos w_z`
/// elsewhere, each where it is well conditioned (|dθ| ≤ 1.4 |d input|), so θ is accurate to a
/// few ulps at the pole and at the horizon alike — at half the cost of `atan2`.
#[inline]
pub(crate) fn polar_angle(w: DVec3) -> f64 {
    if w.z > 0.7 { (w.x * w.x + w.y * w.y).sqrt().asin() } else { w.z.acos() }
}

/// Wraps an `atan2` result, in [−π, π], into [0, 2π) without a division.
#[inline]
fn wrap_atan2(a: f64) -> f64 {
    if a >= 0.0 {
        a
    } else {
        // `a + 2π` rounds up to exactly 2π for tiny negative angles.
        let w = a + TAU;
        if w >= TAU { 0.0 } else { w }
    }
}

/// `Δφ = φi − φo` wrapped into `[0, 2π)`, computed in one `atan2` from the projections of the
/// two directions on the surface plane.
///
/// When a projection vanishes (a direction on the normal), the azimuths of the toolkit's
/// convention are used, `φ = atan2(y, x)`, which is 0 on the normal: for `wo = +z` this gives
/// `Δφ = φi`, the convention the sampler draws with (`φi = φo + Δφ`), so that `pdf` and
/// `sample` agree there too.
#[inline]
pub(crate) fn delta_phi(wi: DVec3, wo: DVec3) -> f64 {
    let cross = wo.x * wi.y - wo.y * wi.x; // |wo_xy| |wi_xy| sin(φi − φo)
    let dot = wo.x * wi.x + wo.y * wi.y; // |wo_xy| |wi_xy| cos(φi − φo)
    if cross == 0.0 && dot == 0.0 {
        wrap_angle(azimuth(wi) - azimuth(wo))
    } else {
        wrap_atan2(cross.atan2(dot))
    }
}

/// Where the outgoing direction falls: `[θo, φo]` (full layout) or `[θo]` (isotropic; the
/// second entry is unused).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Outgoing {
    pub locs: [Location; 2],
}

/// Where the incident direction falls: `[θi, φi]` (full) or `[θi, Δφ]` (isotropic).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Incident {
    pub locs: [Location; 2],
}

const ORIGIN: Location = Location { cell: 0, upper: 0, t: 0.0 };

impl Grid {
    #[inline(always)]
    pub(crate) fn locate_outgoing(&self, wo: DVec3) -> Outgoing {
        if self.layout.is_isotropic() {
            Outgoing { locs: [self.axis(1).locate(polar_angle(wo)), ORIGIN] }
        } else {
            Outgoing {
                locs: [self.axis(2).locate(polar_angle(wo)), self.axis(3).locate(azimuth(wo))],
            }
        }
    }

    #[inline(always)]
    pub(crate) fn locate_incident(&self, wi: DVec3, wo: DVec3) -> Incident {
        let theta = self.axis(0).locate(polar_angle(wi));
        if self.layout.is_isotropic() {
            Incident { locs: [theta, self.axis(2).locate(delta_phi(wi, wo))] }
        } else {
            Incident { locs: [theta, self.axis(1).locate(azimuth(wi))] }
        }
    }

    /// The multilinear interpolation of `data` at the located pair.
    #[inline(always)]
    pub(crate) fn interpolate(&self, data: &[f64], i: &Incident, o: &Outgoing) -> Rgb {
        let locs = if self.layout.is_isotropic() {
            [i.locs[0], o.locs[0], i.locs[1], ORIGIN]
        } else {
            [i.locs[0], i.locs[1], o.locs[0], o.locs[1]]
        };
        let mut offsets = [[0usize; 2]; 4];
        let mut t = [0.0; 4];
        for d in 0..4 {
            let stride = self.stride(d);
            offsets[d] = [locs[d].cell * stride, locs[d].upper * stride];
            t[d] = locs[d].t;
        }
        Rgb(match (self.layout.is_isotropic(), self.channels) {
            (true, 3) => trilinear::<3>(data, 0, &offsets, &t, 0),
            (true, _) => trilinear::<1>(data, 0, &offsets, &t, 0),
            (false, 3) => quadrilinear::<3>(data, &offsets, &t),
            (false, _) => quadrilinear::<1>(data, &offsets, &t),
        })
    }
}

/// Multilinear interpolation is written as nested 1-D interpolations `a + t (b − a)`, the last
/// axis first: between equal values the result is that value exactly, so constant tables are
/// reproduced bit for bit.
#[inline(always)]
fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])]
}

/// The `C` channels (1 or 3) at flat index `k`, as three values.
#[inline(always)]
fn fetch<const C: usize>(data: &[f64], k: usize) -> [f64; 3] {
    if C == 3 {
        let v = &data[k..k + 3];
        [v[0], v[1], v[2]]
    } else {
        [data[k]; 3]
    }
}

/// Trilinear interpolation over the axes `first`, `first + 1`, `first + 2` from the flat index
/// `base` (the offsets of the axes before `first` already added in).
#[inline(always)]
fn trilinear<const C: usize>(
    data: &[f64],
    base: usize,
    offsets: &[[usize; 2]; 4],
    t: &[f64; 4],
    first: usize,
) -> [f64; 3] {
    let (x, y, z) = (first, first + 1, first + 2);
    let mut plane = [[0.0; 3]; 4];
    for (k, value) in plane.iter_mut().enumerate() {
        let row = base + offsets[x][k >> 1] + offsets[y][k & 1];
        *value = lerp(
            fetch::<C>(data, row + offsets[z][0]),
            fetch::<C>(data, row + offsets[z][1]),
            t[z],
        );
    }
    lerp(lerp(plane[0], plane[1], t[y]), lerp(plane[2], plane[3], t[y]), t[x])
}

#[inline(always)]
fn quadrilinear<const C: usize>(data: &[f64], offsets: &[[usize; 2]; 4], t: &[f64; 4]) -> [f64; 3] {
    let lo = trilinear::<C>(data, offsets[0][0], offsets, t, 1);
    let hi = trilinear::<C>(data, offsets[0][1], offsets, t, 1);
    lerp(lo, hi, t[0])
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;
    use crate::geometry::spherical_direction;
    use crate::models::table::grid::Layout;

    #[test]
    fn delta_phi_is_the_wrapped_difference_of_azimuths() {
        for (pi, po) in [(0.3, 0.1), (0.1, 0.3), (3.0, 5.0), (6.2, 0.1), (1.0, 1.0)] {
            let d = delta_phi(spherical_direction(0.7, pi), spherical_direction(0.4, po));
            assert!((d - wrap_angle(pi - po)).abs() < 1e-14, "{pi} {po}: {d}");
            assert!((0.0..TAU).contains(&d));
        }
        // On the normal, the azimuth convention φ(+z) = 0.
        assert_eq!(delta_phi(spherical_direction(0.4, 2.0), DVec3::Z), 2.0);
        assert!((delta_phi(DVec3::Z, spherical_direction(0.4, 2.0)) - (TAU - 2.0)).abs() < 1e-15);
    }

    #[test]
    fn polar_angle_is_exact_at_the_pole_and_the_horizon() {
        assert_eq!(polar_angle(DVec3::Z), 0.0);
        assert_eq!(polar_angle(DVec3::X), FRAC_PI_2);
        assert!((polar_angle(spherical_direction(1e-9, 1.0)) - 1e-9).abs() < 1e-24);
        assert!((polar_angle(spherical_direction(PI / 3.0, 4.0)) - PI / 3.0).abs() < 1e-15);
        // Both branches agree with atan2 to a few ulps, on either side of the switch.
        for k in 0..=2000 {
            let theta = FRAC_PI_2 * k as f64 / 2000.0;
            let w = spherical_direction(theta, 0.7 * k as f64);
            let exact = (w.x.hypot(w.y)).atan2(w.z);
            assert!((polar_angle(w) - exact).abs() < 4.0 * f64::EPSILON, "θ = {theta}");
        }
        assert!(wrap_atan2(-1e-300) < TAU && wrap_atan2(-1e-300) >= 0.0);
        assert_eq!(wrap_atan2(-PI), PI);
    }

    #[test]
    fn interpolation_is_linear_along_each_axis() {
        // f = 1 + 2 a + 3 b + 5 c on node indices: multilinear interpolation reproduces any
        // function that is linear in each coordinate, so it must be exact here.
        let layout = Layout::Isotropic { theta_i: 3, theta_o: 4, delta_phi: 5 };
        let grid = Grid::new(layout, 1).unwrap();
        let mut data = vec![0.0; grid.len];
        for a in 0..3 {
            for b in 0..4 {
                for c in 0..5 {
                    data[grid.offset(&[a, b, c])] =
                        1.0 + 2.0 * a as f64 + 3.0 * b as f64 + 5.0 * c as f64;
                }
            }
        }
        let (ti, to, dp) = (0.3, 0.9, 0.2);
        let th_i = FRAC_PI_2 / 2.0 * (1.0 + ti);
        let th_o = FRAC_PI_2 / 3.0 * (2.0 + to);
        let d = TAU / 5.0 * (3.0 + dp);
        let wo = spherical_direction(th_o, 0.4);
        let wi = spherical_direction(th_i, 0.4 + d);
        let i = grid.locate_incident(wi, wo);
        let o = grid.locate_outgoing(wo);
        let f = grid.interpolate(&data, &i, &o);
        let expect = 1.0 + 2.0 * (1.0 + ti) + 3.0 * (2.0 + to) + 5.0 * (3.0 + dp);
        assert!((f.0[0] - expect).abs() < 1e-12, "{f:?} vs {expect}");
        assert_eq!(f.0[0], f.0[2]);
    }
}
