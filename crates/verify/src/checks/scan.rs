//! The set of (wi, wo) pairs the pointwise checks evaluate, and a local search around the
//! worst pair.

use std::f64::consts::PI;

use brdf::Brdf;
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

use crate::directions::{edge_set, hemisphere_set};

/// Deterministic outgoing directions: a Fibonacci set and the near-pole / near-horizon set.
pub(crate) fn outgoing_set() -> Vec<DVec3> {
    let mut v = hemisphere_set(40);
    v.extend(edge_set());
    v
}

/// Incident directions for one `wo`: a Fibonacci set, the edge set, and rings around the lobe
/// axis (when the model gives one) at multiples of its width.
pub(crate) fn incident_set(model: &dyn Brdf, wo: DVec3, base: &[DVec3]) -> Vec<DVec3> {
    let mut v = base.to_vec();
    if let Some(h) = model.lobe(wo) {
        let f = brdf::geometry::Frame::from_axis(h.axis);
        v.push(h.axis);
        for k in [0.1, 0.3, 1.0, 2.0, 4.0] {
            let a = (k * h.width).min(PI);
            for j in 0..12 {
                let phi = j as f64 * PI / 6.0 + 0.05;
                let (sa, ca) = a.sin_cos();
                v.push(f.from_frame(DVec3::new(sa * phi.cos(), sa * phi.sin(), ca)));
            }
        }
    }
    v.retain(|w| w.z > 0.0);
    v
}

/// A uniformly random direction of the upper hemisphere.
pub(crate) fn random_hemisphere(rng: &mut impl rand::Rng) -> DVec3 {
    brdf::warp::sample_uniform_hemisphere(DVec2::new(rng.random(), rng.random()))
}

/// Applies `visit` to every scan pair (in parallel, one `wo` per task) and collects its
/// results; the random pairs come from `seed`.
pub(crate) fn scan_pairs<T: Send>(
    model: &dyn Brdf,
    random_pairs: usize,
    seed: u64,
    visit: impl Fn(DVec3, DVec3) -> Option<T> + Sync,
) -> (Vec<T>, usize) {
    let base = hemisphere_set(400);
    let wos = outgoing_set();
    let mut found: Vec<T> = wos
        .par_iter()
        .flat_map_iter(|&wo| {
            let wis = incident_set(model, wo, &base);
            wis.into_iter().filter_map(|wi| visit(wi, wo)).collect::<Vec<_>>()
        })
        .collect();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let randoms: Vec<(DVec3, DVec3)> = (0..random_pairs)
        .map(|_| (random_hemisphere(&mut rng), random_hemisphere(&mut rng)))
        .collect();
    found.extend(randoms.par_iter().filter_map(|&(wi, wo)| visit(wi, wo)).collect::<Vec<_>>());
    let evaluated =
        wos.iter().map(|&wo| incident_set(model, wo, &base).len()).sum::<usize>() + random_pairs;
    (found, evaluated)
}

/// `w` tilted by `angle` towards azimuth `psi` of its own tangent plane.
pub(crate) fn tilt(w: DVec3, psi: f64, angle: f64) -> DVec3 {
    let f = brdf::geometry::Frame::from_axis(w);
    let (sp, cp) = psi.sin_cos();
    let (sa, ca) = angle.sin_cos();
    (ca * w + sa * (cp * f.s + sp * f.t)).normalize()
}

/// Compass search that maximizes `score(wi, wo)` from a start pair, moving either direction
/// by steps that halve from `step` down to 1e-9 rad, staying in the upper hemisphere.
pub(crate) fn refine_pair(
    start: (DVec3, DVec3),
    start_score: f64,
    step: f64,
    score: impl Fn(DVec3, DVec3) -> f64,
) -> ((DVec3, DVec3), f64) {
    let (mut best, mut best_s, mut h) = (start, start_score, step);
    let mut iterations = 0;
    while h > 1e-9 && iterations < 2000 {
        iterations += 1;
        let mut moved = false;
        for k in 0..16 {
            let psi = (k % 8) as f64 * PI / 4.0;
            let cand =
                if k < 8 { (tilt(best.0, psi, h), best.1) } else { (best.0, tilt(best.1, psi, h)) };
            if cand.0.z <= 0.0 || cand.1.z <= 0.0 {
                continue;
            }
            let s = score(cand.0, cand.1);
            if s > best_s {
                best_s = s;
                best = cand;
                moved = true;
            }
        }
        if !moved {
            h *= 0.5;
        }
    }
    (best, best_s)
}
