//! Finding the lobe of an integrand that gives no hint (tables, formulas, user types).
//!
//! A scan over a spherical Fibonacci point set locates the largest |g|; when it stands well
//! above the mean, a pattern search on the sphere refines its position and bisection along
//! eight great circles measures the angle at which |g| falls to e^{-1/2} of the peak: the
//! narrowest of four of them is the width, and the ellipse through all eight the lobe's
//! elongation ([`brdf::Elongation`]). The result is a [`LobeHint`] the integrators use exactly
//! like a model's own hint.

use std::f64::consts::{PI, TAU};

use brdf::{Elongation, LobeHint};
use glam::DVec3;

use super::Domain;
use super::trap::Trap;
use crate::directions::fibonacci;

/// How hard the discovery looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PeakSearch {
    /// Scan directions over the whole sphere (half of them for a hemisphere).
    pub scan_points: usize,
    /// The compass search stops when its step falls below this (radians).
    pub min_step: f64,
    /// Bisection steps of each half-width.
    pub width_bisections: u32,
}

impl PeakSearch {
    /// The engine's: the axis to 1e-9 rad and the width to 2⁻³⁰ of its bracket.
    pub(crate) const THOROUGH: PeakSearch =
        PeakSearch { scan_points: 2048, min_step: 1e-9, width_bisections: 30 };
    /// The max-albedo scan's, for thousands of cheap integrals whose cells need only the
    /// lobe's place and scale: half the scan directions (6.4° apart on the hemisphere: the
    /// nearest to the axis of a cosⁿ lobe of n = 1000 still sees a sixth of its peak), the
    /// axis to 1e-5 rad, the width to 2⁻¹⁰ of its bracket.
    pub(crate) const CHEAP: PeakSearch =
        PeakSearch { scan_points: 1024, min_step: 1e-5, width_bisections: 10 };
}
/// A peak is a lobe worth splitting around when max |g| exceeds this many times the mean.
const PEAKEDNESS: f64 = 3.0;
/// Half-widths below this (radians) are jumps, not lobes (a cosⁿ lobe this narrow has
/// n ≈ 10¹²).
const MIN_LOBE_WIDTH: f64 = 1e-6;

/// The lobe of `g`, or `None` when `g` is broad (no direction stands out) or zero.
pub(crate) fn discover<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &Trap<'_, F>,
    domain: Domain,
) -> Option<LobeHint> {
    discover_with(g, domain, &PeakSearch::THOROUGH)
}

/// [`discover`] with the given effort.
pub(crate) fn discover_with<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &Trap<'_, F>,
    domain: Domain,
    search: &PeakSearch,
) -> Option<LobeHint> {
    let n = match domain {
        Domain::Sphere => search.scan_points,
        Domain::UpperHemisphere => search.scan_points / 2,
        // Below the horizon BRDFs and their densities are 0: nothing to look for.
        Domain::LowerHemisphere => return None,
    };
    let upper = domain == Domain::UpperHemisphere;
    let (mut best, mut best_v, mut sum) = (DVec3::Z, 0.0f64, 0.0);
    for i in 0..n {
        let w = fibonacci(i, n, upper);
        let v = g.eval(w).abs();
        sum += v;
        if v > best_v {
            best_v = v;
            best = w;
        }
    }
    if g.tripped().is_some() || best_v <= 0.0 || best_v < PEAKEDNESS * sum / n as f64 {
        return None;
    }
    let spacing = (match domain {
        Domain::Sphere => 4.0 * PI,
        Domain::UpperHemisphere | Domain::LowerHemisphere => TAU,
    } / n as f64)
        .sqrt();
    let (axis, peak) = refine(g, best, best_v, spacing, search.min_step, upper);
    let widths: [f64; 8] = std::array::from_fn(|k| {
        half_width(g, axis, peak, k as f64 * PI / 4.0, upper, search.width_bisections)
    });
    // The width is the narrowest of the four along the frame's axes (as the panels were
    // measured with); the ellipse through all eight is the lobe's elongation.
    let width = widths.iter().step_by(2).fold(f64::INFINITY, |m, w| m.min(*w));
    let (psi_long, long, short) = ellipse(&widths);
    if width < MIN_LOBE_WIDTH {
        // |g| falls to e^{-1/2} of its maximum within a micro-radian: the maximum sits on a
        // jump (the edge of the support, a step), not on a lobe. A frame around it would tilt
        // the panels across the jump by the search's last step (measured: a half-plane step
        // through the normal then integrated 2.6e-9 off, its error estimate saying 3e-14),
        // while the local frame and the support splitting follow it.
        return None;
    }
    let f = brdf::geometry::Frame::from_axis(axis);
    let (sin_psi, cos_psi) = psi_long.sin_cos();
    let elongation = (short > 0.0 && long > short).then(|| Elongation {
        direction: cos_psi * f.s + sin_psi * f.t,
        long,
        short,
    });
    Some(LobeHint { elongation, ..LobeHint::round(axis, width.min(std::f64::consts::FRAC_PI_2)) })
}

/// The ellipse through a lobe's half-widths measured at the azimuths `k·π/4` (k = 0..8) of
/// its axis's frame: the long axis's azimuth, and the long and short half-widths.
///
/// Opposite half-widths are averaged into one radius `r(ψ)` per diameter, and an ellipse of
/// semi-axes `a ≥ b` whose long axis lies at azimuth `ψ₀` has
/// `1/r(ψ)² = A + B cos 2ψ + C sin 2ψ` with `A = (1/a² + 1/b²)/2`,
/// `(B, C) = −R (cos 2ψ₀, sin 2ψ₀)` and `R = (1/b² − 1/a²)/2`: four diameters determine
/// A, B and C (least squares, which here is `A` the mean of the four values, `B` and `C` half
/// the differences of the perpendicular ones). A long half-width beyond π/2 is π/2.
fn ellipse(widths: &[f64; 8]) -> (f64, f64, f64) {
    let y: [f64; 4] = std::array::from_fn(|k| (2.0 / (widths[k] + widths[k + 4])).powi(2));
    let a = 0.25 * y.iter().sum::<f64>();
    let (b, c) = (0.5 * (y[0] - y[2]), 0.5 * (y[1] - y[3]));
    let r = b.hypot(c);
    let long = if a - r > 0.0 { (a - r).sqrt().recip() } else { f64::INFINITY };
    let short = (a + r).sqrt().recip();
    (0.5 * (-c).atan2(-b), long.min(std::f64::consts::FRAC_PI_2), short)
}

/// `axis` rotated by `angle` towards the tangent direction at azimuth `psi`.
fn tilt(axis: DVec3, psi: f64, angle: f64) -> DVec3 {
    let f = brdf::geometry::Frame::from_axis(axis);
    let (sp, cp) = psi.sin_cos();
    let (sa, ca) = angle.sin_cos();
    (ca * axis + sa * (cp * f.s + sp * f.t)).normalize()
}

/// Compass search for the maximum of |g| around `start`, steps halving from `step`.
fn refine<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &Trap<'_, F>,
    start: DVec3,
    start_v: f64,
    step: f64,
    min_step: f64,
    upper: bool,
) -> (DVec3, f64) {
    let (mut best, mut best_v, mut h) = (start, start_v, step);
    while h > min_step {
        let base = best;
        let mut moved = false;
        for k in 0..8 {
            let w = tilt(best, k as f64 * PI / 4.0, h);
            if upper && w.z <= 0.0 {
                continue;
            }
            let v = g.eval(w).abs();
            if v > best_v {
                best_v = v;
                best = w;
                moved = true;
            }
        }
        if !moved {
            h *= 0.5;
            continue;
        }
        // A pattern move (Hooke & Jeeves 1961): on along the round's displacement, doubling
        // it while |g| rises. A lobe elongated along a ridge (a microfacet lobe at grazing
        // incidence is ~50 times longer towards the zenith than across) is otherwise climbed
        // by compass steps no longer than its width: measured 3.5–30 k evaluations from the
        // scan's point to the peak of a user's GGX (0.1, 0.4) at θo = 89.99°.
        let mut stride = best - base;
        loop {
            let w = (best + stride).normalize();
            if upper && w.z <= 0.0 {
                break;
            }
            let v = g.eval(w).abs();
            if v <= best_v {
                break;
            }
            (best, best_v) = (w, v);
            stride *= 2.0;
        }
    }
    (best, best_v)
}

/// The angle from `axis` along azimuth `psi` at which |g| first falls below e^{-1/2}·peak.
fn half_width<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &Trap<'_, F>,
    axis: DVec3,
    peak: f64,
    psi: f64,
    upper: bool,
    bisections: u32,
) -> f64 {
    let level = peak * (-0.5f64).exp();
    let below = |a: f64| {
        let w = tilt(axis, psi, a);
        (upper && w.z <= 0.0) || g.eval(w).abs() < level
    };
    let mut hi = 1e-7;
    while hi < PI && !below(hi) {
        hi *= 2.0;
    }
    if hi >= PI {
        return PI;
    }
    let mut lo = 0.5 * hi;
    for _ in 0..bisections {
        let m = 0.5 * (lo + hi);
        if below(m) { hi = m } else { lo = m }
    }
    hi
}

/// The lobe of `g` found with the given effort, and the evaluations spent; a non-finite value
/// met on the way is an error.
pub(crate) fn find_lobe<F: Fn(DVec3) -> f64 + ?Sized>(
    g: &F,
    domain: Domain,
    search: &PeakSearch,
) -> Result<(Option<LobeHint>, u64), super::NonFinite> {
    let trap = Trap::new(g);
    let found = discover_with(&trap, domain, search);
    match trap.tripped() {
        Some(bad) => Err(bad),
        None => Ok((found, trap.evaluations())),
    }
}

#[cfg(test)]
mod tests {
    use brdf::geometry::{Frame, spherical_direction};

    use super::*;

    /// A ridge: a lobe 50 times longer than wide (a microfacet lobe at grazing incidence is
    /// so), its long axis 20° off the frame's, is found at its peak with its narrow width and
    /// its ellipse, and
    /// the pattern moves climb it in a fraction of the compass search's evaluations (measured:
    /// 17,162 evaluations without them, 3,888 with). Along the ridge g is flat (1e-6 rad from
    /// the peak it falls by 5e-11), hence the axis to 1e-6 rad.
    #[test]
    fn a_ridge_is_climbed_along_its_length() {
        let axis = spherical_direction(1.2, 0.3);
        let f = Frame::from_axis(axis);
        let (s20, c20) = 20f64.to_radians().sin_cos();
        let (long, across) = (c20 * f.s + s20 * f.t, -s20 * f.s + c20 * f.t);
        let (narrow, wide) = (0.002, 0.1);
        let g = |w: DVec3| {
            let (x, y) = (w.dot(across), w.dot(long));
            if w.dot(axis) <= 0.0 {
                0.0
            } else {
                (-0.5 * (x * x / (narrow * narrow) + y * y / (wide * wide))).exp()
            }
        };
        let (found, evaluations) =
            find_lobe(&g, Domain::UpperHemisphere, &PeakSearch::THOROUGH).unwrap();
        let found = found.expect("a lobe");
        let off = found.axis.dot(axis).min(1.0).acos();
        eprintln!("axis off by {off:.2e} rad, width {}, {evaluations} evaluations", found.width);
        assert!(off < 1e-6, "axis off by {off:e} rad");
        assert!((found.width / narrow - 1.0).abs() < 0.1, "width {}", found.width);
        assert!(evaluations < 6_000, "{evaluations} evaluations");
        // Its ellipse: the long axis along the ridge, the widths within a tenth.
        let e = found.elongation.expect("an elongated lobe");
        let along = e.direction.dot(long).abs();
        eprintln!("elongation {e:?}, |cos| to the ridge {along}");
        assert!(along > 0.999, "long axis {:?} vs {long}", e.direction);
        assert!((e.long / wide - 1.0).abs() < 0.1 && (e.short / narrow - 1.0).abs() < 0.1, "{e:?}");
    }

    /// The ellipse through eight half-widths of an elliptical lobe is that ellipse, at any
    /// orientation; a round lobe's is round.
    #[test]
    fn the_ellipse_through_the_half_widths() {
        for (a, b, psi0) in
            [(0.1, 0.02, 0.35), (0.4, 0.1, -1.2), (0.05, 0.05, 0.0), (0.3, 0.1, 1.5)]
        {
            let widths: [f64; 8] = std::array::from_fn(|k| {
                let d = k as f64 * PI / 4.0 - psi0;
                1.0 / ((d.cos() / a).powi(2) + (d.sin() / b).powi(2)).sqrt()
            });
            let (psi, long, short) = ellipse(&widths);
            assert!(
                (long / a - 1.0).abs() < 1e-12 && (short / b - 1.0).abs() < 1e-12,
                "{a} {b}: {long} {short}"
            );
            if a != b {
                // The long axis's direction, up to a half turn.
                let d = (psi - psi0).rem_euclid(PI);
                assert!(d.min(PI - d) < 1e-12, "{psi} vs {psi0}");
            }
        }
    }
}
