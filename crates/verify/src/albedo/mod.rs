//! The directional albedo ρ(wo) = ∫_{H²} f_r(wi, wo) cos θi dωi per channel, and the search for
//! its maximum over outgoing directions.

use std::f64::consts::FRAC_PI_2;
use std::sync::atomic::{AtomicBool, Ordering};

use brdf::Brdf;
use brdf::geometry::spherical_direction;
use glam::DVec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::integrate::{Domain, IntegrationConfig, NonFinite, integrate, integrate_on_grid_or};

mod estimate;
mod search;

pub use estimate::{ANISOTROPIC_SECTORS, Effort, albedo_estimate};
use search::golden_max;
pub use search::{
    LOCAL_MAXIMA, MAX_ENGINE_SETTLES, MaxAlbedo, ScanSet, Symmetry, max_albedo, max_albedo_on,
};

/// ρ(wo) for one outgoing direction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Albedo {
    /// θo in radians.
    pub theta_o: f64,
    /// φo in radians.
    pub phi_o: f64,
    /// ρ per channel.
    pub channels: [f64; 3],
    /// The largest error estimate over channels.
    pub error_estimate: f64,
    /// Integrand evaluations.
    pub evaluations: u64,
    /// True when every channel's integral converged.
    pub converged: bool,
}

impl Albedo {
    /// The largest channel.
    pub fn max_channel(&self) -> f64 {
        self.channels.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// A non-finite integrand met while computing an albedo: the direction of incidence and the
/// outgoing direction.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "f_r·cos θi is {} at wi = {}, wo = {}",
    .value,
    crate::report::Direction::from(*wi),
    crate::report::Direction::from(*wo)
)]
pub struct AlbedoNonFinite {
    /// Incident direction.
    pub wi: DVec3,
    /// Outgoing direction.
    pub wo: DVec3,
    /// The value.
    pub value: f64,
}

/// ρ(θo, φo) per channel.
///
/// Channel 0 is integrated first while every evaluation compares the other channels with it;
/// a channel equal to an earlier one at every point the engine looked at has, the engine being
/// deterministic, the same integral, and is not integrated again (grey models cost one
/// integral, not three).
///
/// ```
/// use brdf::{Phong, PhongNormalization, Rgb};
/// let m = Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
/// let a = verify::albedo::albedo(&m, 0.0, 0.0, &Default::default()).unwrap();
/// assert!((a.channels[0] - 1.0).abs() < 1e-10); // (n+2)/(2π): ρ(0) = 1
/// ```
pub fn albedo(
    model: &dyn Brdf,
    theta_o: f64,
    phi_o: f64,
    config: &IntegrationConfig,
) -> Result<Albedo, AlbedoNonFinite> {
    let wo = spherical_direction(theta_o, phi_o);
    let hint = model.lobe(wo);
    let mut channels = [0.0; 3];
    let mut done = [false; 3];
    let (mut error, mut evaluations, mut converged) = (0.0f64, 0, true);
    for c in 0..3 {
        if done[c] {
            continue;
        }
        let differs = [AtomicBool::new(false), AtomicBool::new(false), AtomicBool::new(false)];
        let g = |wi: DVec3| {
            let v = model.eval_cos(wi, wo);
            if !v.is_finite() {
                return f64::NAN;
            }
            for k in c + 1..3 {
                if v[k] != v[c] && !differs[k].load(Ordering::Relaxed) {
                    differs[k].store(true, Ordering::Relaxed);
                }
            }
            v[c]
        };
        // A grid only for a model without a lobe: cells between lines that ignore a lobe are
        // not smooth (see `Brdf::incident_grid`).
        let grid = model.incident_grid(wo).filter(|_| hint.is_none());
        let r = integrate_on_grid_or(&g, Domain::UpperHemisphere, grid.as_ref(), config, || {
            integrate(&g, Domain::UpperHemisphere, hint, config)
        })
        .map_err(|e: NonFinite| AlbedoNonFinite {
            wi: e.direction,
            wo,
            value: e.value,
        })?;
        channels[c] = r.value;
        done[c] = true;
        error = error.max(r.error_estimate);
        evaluations += r.evaluations;
        converged &= r.converged;
        for k in c + 1..3 {
            if !done[k] && !differs[k].load(Ordering::Relaxed) {
                channels[k] = r.value;
                done[k] = true;
            }
        }
    }
    Ok(Albedo { theta_o, phi_o, channels, error_estimate: error, evaluations, converged })
}

/// The largest polar angle the albedo is computed at: ρ is defined for wo above the horizon.
pub const MAX_THETA_O: f64 = FRAC_PI_2 * (1.0 - 1e-4);

/// ρ on a grid of polar angles θo ∈ [0, MAX_THETA_O] at azimuth `phi_o`, in parallel.
pub fn albedo_curve(
    model: &dyn Brdf,
    thetas: &[f64],
    phi_o: f64,
    config: &IntegrationConfig,
) -> Result<Vec<Albedo>, AlbedoNonFinite> {
    thetas.par_iter().map(|&t| albedo(model, t, phi_o, config)).collect()
}

/// The maximum of `key(f(θo, φo))` over the upper hemisphere of outgoing directions.
///
/// A scan over θo (19 angles from 0 to [`MAX_THETA_O`]; times 12 azimuths when not
/// `isotropic`) finds the best grid point; golden-section searches in θo (alternating with φo
/// when not isotropic) over the neighbouring grid cells refine it to 1e-7 rad, or until two
/// values compared differ by less than the sum of their `error` bounds. The grid points
/// and every point evaluated compete, so a maximum at θo = 0 is found exactly. Returns the best
/// value with its (θo, φo), the scan and the number of evaluations of `f`.
pub fn search_max<T: Clone + Send, E: Send>(
    f: &(dyn Fn(f64, f64) -> Result<T, E> + Sync),
    key: fn(&T) -> f64,
    error: fn(&T) -> f64,
    isotropic: bool,
) -> Result<Searched<T>, E> {
    let n_theta = 19;
    let thetas: Vec<f64> =
        (0..n_theta).map(|i| MAX_THETA_O * i as f64 / (n_theta - 1) as f64).collect();
    let phis: Vec<f64> = if isotropic {
        vec![0.0]
    } else {
        (0..12).map(|j| std::f64::consts::TAU * j as f64 / 12.0).collect()
    };
    let grid: Vec<(f64, f64)> =
        phis.iter().flat_map(|&p| thetas.iter().map(move |&t| (t, p))).collect();
    let scan: Vec<(f64, f64, T)> =
        grid.par_iter().map(|&(t, p)| f(t, p).map(|v| (t, p, v))).collect::<Result<_, _>>()?;
    let mut evaluations = scan.len();
    let mut best = scan
        .iter()
        .max_by(|a, b| key(&a.2).total_cmp(&key(&b.2)))
        .cloned()
        .expect("the scan grid is not empty");
    let dt = thetas[1] - thetas[0];
    let dp = std::f64::consts::TAU / 12.0;
    let (mut t, mut p) = (best.0, best.1);
    for _ in 0..if isotropic { 1 } else { 3 } {
        let mut ft = |x: f64| {
            evaluations += 1;
            let v = f(x, p)?;
            let k = (key(&v), error(&v));
            if k.0 > key(&best.2) {
                best = (x, p, v);
            }
            Ok(k)
        };
        t = golden_max(&mut ft, (t - dt).max(0.0), (t + dt).min(MAX_THETA_O), 1e-7, 0.0)?.0;
        if !isotropic {
            let mut fp = |y: f64| {
                evaluations += 1;
                let v = f(t, y)?;
                let k = (key(&v), error(&v));
                if k.0 > key(&best.2) {
                    best = (t, y.rem_euclid(std::f64::consts::TAU), v);
                }
                Ok(k)
            };
            p = golden_max(&mut fp, p - dp, p + dp, 1e-7, 0.0)?.0.rem_euclid(std::f64::consts::TAU);
        }
    }
    Ok(Searched { theta_o: best.0, phi_o: best.1, best: best.2, scan, evaluations })
}

/// The result of [`search_max`].
#[derive(Clone, Debug, PartialEq)]
pub struct Searched<T> {
    /// θo of the maximum.
    pub theta_o: f64,
    /// φo of the maximum.
    pub phi_o: f64,
    /// The value there.
    pub best: T,
    /// The scan: (θo, φo, value).
    pub scan: Vec<(f64, f64, T)>,
    /// Evaluations of the function.
    pub evaluations: usize,
}
