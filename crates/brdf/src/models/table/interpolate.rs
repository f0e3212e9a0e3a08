//! Lookups: from a pair of directions to their places on the grid, and multilinear
//! interpolation between the surrounding nodes.

use glam::DVec3;

use super::grid::{Grid, Location};
use crate::Rgb;
use crate::geometry::{azimuth, wrap_angle};

/// θ of a unit vector, `atan2(|w_xy|, w_z)`: accurate at the pole and at the horizon.
#[inline]
pub(crate) fn polar_angle(w: DVec3) -> f64 {
    (w.x * w.x + w.y * w.y).sqrt().atan2(w.z)
}

/// `Δφ = φi − φo` wrapped into `[0, 2π)`, computed in one `atan2` from the projections of the
/// two directions on the surface plane (0 when either is the normal).
#[inline]
pub(crate) fn delta_phi(wi: DVec3, wo: DVec3) -> f64 {
    let cross = wo.x * wi.y - wo.y * wi.x; // |wo_xy| |wi_xy| sin(φi − φo)
    let dot = wo.x * wi.x + wo.y * wi.y; // |wo_xy| |wi_xy| cos(φi − φo)
    wrap_angle(cross.atan2(dot))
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
    #[inline]
    pub(crate) fn locate_outgoing(&self, wo: DVec3) -> Outgoing {
        if self.layout.is_isotropic() {
            Outgoing { locs: [self.axes[1].locate(polar_angle(wo)), ORIGIN] }
        } else {
            Outgoing {
                locs: [self.axes[2].locate(polar_angle(wo)), self.axes[3].locate(azimuth(wo))],
            }
        }
    }

    #[inline]
    pub(crate) fn locate_incident(&self, wi: DVec3, wo: DVec3) -> Incident {
        let theta = self.axes[0].locate(polar_angle(wi));
        if self.layout.is_isotropic() {
            Incident { locs: [theta, self.axes[2].locate(delta_phi(wi, wo))] }
        } else {
            Incident { locs: [theta, self.axes[1].locate(azimuth(wi))] }
        }
    }

    /// The multilinear interpolation of `data` at the located pair.
    #[inline]
    pub(crate) fn interpolate(&self, data: &[f64], i: &Incident, o: &Outgoing) -> Rgb {
        if self.layout.is_isotropic() {
            self.multilinear::<3>(data, [i.locs[0], o.locs[0], i.locs[1]])
        } else {
            self.multilinear::<4>(data, [i.locs[0], i.locs[1], o.locs[0], o.locs[1]])
        }
    }

    /// Multilinear interpolation over `D` axes as nested 1-D interpolations `a + t (b − a)`:
    /// the 2^D corner values are gathered, then halved along one axis at a time. Between equal
    /// corner values the result is that value exactly, so constant tables are reproduced
    /// bit for bit.
    #[inline]
    fn multilinear<const D: usize>(&self, data: &[f64], locs: [Location; D]) -> Rgb {
        let corners = 1usize << D;
        let mut v = [[0.0f64; 3]; 16];
        for (corner, value) in v.iter_mut().enumerate().take(corners) {
            let mut offset = 0;
            for (d, loc) in locs.iter().enumerate() {
                let node = if (corner >> d) & 1 == 1 { loc.upper } else { loc.cell };
                offset += node * self.strides[d];
            }
            *value = if self.channels == 3 {
                [data[offset], data[offset + 1], data[offset + 2]]
            } else {
                [data[offset]; 3]
            };
        }
        for d in (0..D).rev() {
            let half = 1usize << d;
            let t = locs[d].t;
            let (lo, hi) = v.split_at_mut(half);
            for (a, b) in lo.iter_mut().zip(hi.iter()) {
                for c in 0..3 {
                    a[c] += t * (b[c] - a[c]);
                }
            }
        }
        Rgb(v[0])
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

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
        assert_eq!(delta_phi(DVec3::Z, spherical_direction(0.4, 2.0)), 0.0);
    }

    #[test]
    fn polar_angle_is_exact_at_the_pole_and_the_horizon() {
        assert_eq!(polar_angle(DVec3::Z), 0.0);
        assert_eq!(polar_angle(DVec3::X), FRAC_PI_2);
        assert!((polar_angle(spherical_direction(1e-9, 1.0)) - 1e-9).abs() < 1e-24);
        assert!((polar_angle(spherical_direction(PI / 3.0, 4.0)) - PI / 3.0).abs() < 1e-15);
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
