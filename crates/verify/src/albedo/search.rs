//! The largest albedo over outgoing directions: a scan dense enough that a gain confined to a
//! small cone of directions cannot hide between its points, every scan point that could be
//! above the ceiling settled by a more accurate integral, and the maximum located by golden
//! sections from the scan's best local maxima.
//!
//! 1. **Scan.** ρ(wo) by [`Effort::SCAN`] at every direction of a fixed set: for an isotropic
//!    model, θo every 0.5° at φo = 0 (181 directions); otherwise a spherical Fibonacci set of
//!    4096 directions with the pole and a ring along the horizon (4289 directions, every
//!    direction of the hemisphere within [`ScanSet::covering`] = 1.6° of one of them; the
//!    test `the_hemisphere_set_covers_every_direction` measures it), folded into the quarter
//!    0 ≤ φo ≤ π/2 for a model whose value is unchanged by the mirrors x → −x and y → −y
//!    ([`Brdf::is_mirror_symmetric`]; 1133 directions, the same covering up to mirror
//!    images). Each estimate is only as
//!    accurate as showing it below the ceiling 1 + tolerance needs (down to 1e-3 of the
//!    albedo where it is far below), carries an error bound, and may take up to four times
//!    its budget while it stands within that bound of the ceiling.
//! 2. **Settle.** Every scan point whose value plus its error reaches the ceiling, highest
//!    first, is integrated again by [`Effort::SETTLE`], then, when that does not show it
//!    below the ceiling, by the engine (cross-checked; at most [`MAX_ENGINE_SETTLES`] points),
//!    until the engine shows one above: a gain. A point left undecided is reported, and the
//!    energy check cannot pass.
//! 3. **Locate.** From the [`LOCAL_MAXIMA`] highest local maxima of the scan (a point no lower
//!    than any of its neighbours) and the [`LOCAL_MAXIMA`] others that stand out most above
//!    their neighbours beyond the error bounds (where the scan disagrees with its neighbours:
//!    the flank of a bump narrower than its spacing), golden sections in θo (alternating with φo for
//!    anisotropic models) over the neighbouring scan points with [`Effort::LOCATE`], moved on
//!    while the best point is at an end of the bracket, until the bracket is below 1e-7 rad or
//!    the two values compared differ by no more than their error bounds or 1e-3 of the
//!    tolerance (or of the maximum's distance below the ceiling, when larger): the
//!    resolution. Their albedos are computed to a tenth of it (at most 1e-4 of the albedo),
//!    no finer: a maximum far below the ceiling is located only as finely as its verdict needs.
//! 4. **Value.** The engine's cross-checked albedo at the best located maximum (and at every
//!    other located maximum that the best one does not clear) is the result; a direction the
//!    engine already settled in step 2 is not integrated again. Its target is a thousandth of
//!    the maximum's relative distance below the ceiling (at most [`VALUE_LOOSEST`], never
//!    tighter than the configured tolerance): a maximum near or above the ceiling is
//!    integrated to the configured tolerance, one far below it only as finely as that.
//!
//! A gain is found when it covers a scan point: any cone of half-angle 1.6° (isotropic
//! models: any band of θo 0.5° wide) holds one, and there the estimate's bound makes the
//! point a gain or sends it to be settled. What the scan cannot see: a gain confined to a
//! smaller cone, and, for a model that declares a symmetry, a gain outside the symmetry's
//! domain that the check of the claim on pairs of directions did not see
//! ([`crate::checks::symmetry`]; [`max_albedo`] itself trusts the claim).

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::sync::{Mutex, OnceLock};

use brdf::Brdf;
use glam::DVec3;
use rayon::prelude::*;

use super::{Albedo, AlbedoNonFinite, Effort, MAX_THETA_O, albedo, albedo_estimate};
use crate::directions::fibonacci;
use crate::integrate::IntegrationConfig;

/// How many of the scan's highest local maxima are refined (and as many of those that stand
/// out most from their neighbours).
pub const LOCAL_MAXIMA: usize = 3;
/// How many undecided scan points the engine settles at most.
pub const MAX_ENGINE_SETTLES: usize = 16;
/// The loosest relative target of the local search's albedos (see [`max_albedo`]).
const LOCATE_LOOSEST: f64 = 1e-4;
/// The loosest relative tolerance of the final value (step 4).
pub const VALUE_LOOSEST: f64 = 1e-4;
/// Scan points settled at once (in parallel) by the second estimate.
const SETTLE_BATCH: usize = 16;

/// The outgoing directions of a scan and their neighbours.
#[derive(Clone, Debug)]
pub struct ScanSet {
    /// (θo, φo) of each direction.
    pub directions: Vec<(f64, f64)>,
    /// The indices of each direction's neighbours.
    pub neighbours: Vec<Vec<usize>>,
    /// The largest angle from a direction of the domain to the nearest scan direction
    /// (radians): the isotropic line's half step, the hemisphere set's measured covering
    /// radius.
    pub covering: f64,
    /// The step between neighbours (radians), the bracket of the golden sections.
    pub step: f64,
    /// The symmetry the set relies on: the albedo at a direction not in the domain is the
    /// albedo at its image in it.
    pub symmetry: Symmetry,
}

/// The symmetries of a model's albedo that a scan set can rely on: what the model declares
/// ([`Brdf::is_isotropic`], [`Brdf::is_mirror_symmetric`]), checked by the energy check
/// before it is relied on ([`crate::checks::symmetry`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    /// None: the whole hemisphere.
    None,
    /// Mirrors in the xz- and yz-planes: the quarter 0 ≤ φo ≤ π/2.
    Mirror,
    /// Rotations about the normal: the line φo = 0.
    Isotropic,
}

impl Symmetry {
    /// The symmetry a model declares, isotropy first.
    pub fn declared(model: &dyn Brdf) -> Symmetry {
        if model.is_isotropic() {
            Symmetry::Isotropic
        } else if model.is_mirror_symmetric() {
            Symmetry::Mirror
        } else {
            Symmetry::None
        }
    }

    /// Its name in reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Symmetry::None => "none",
            Symmetry::Mirror => "mirror",
            Symmetry::Isotropic => "isotropic",
        }
    }
}

impl ScanSet {
    /// θo every 0.5° from 0 to [`MAX_THETA_O`] at φo = 0; each point's neighbours are the
    /// points before and after it.
    pub fn isotropic() -> &'static ScanSet {
        static SET: OnceLock<ScanSet> = OnceLock::new();
        SET.get_or_init(|| {
            let step = 0.5f64.to_radians();
            let mut thetas: Vec<f64> =
                (0..).map(|i| i as f64 * step).take_while(|t| *t < MAX_THETA_O).collect();
            thetas.push(MAX_THETA_O);
            let n = thetas.len();
            ScanSet {
                directions: thetas.into_iter().map(|t| (t, 0.0)).collect(),
                neighbours: (0..n)
                    .map(|i| {
                        [i.checked_sub(1), (i + 1 < n).then_some(i + 1)]
                            .into_iter()
                            .flatten()
                            .collect()
                    })
                    .collect(),
                covering: 0.5 * step,
                step,
                symmetry: Symmetry::Isotropic,
            }
        })
    }

    /// A spherical Fibonacci set of 4096 directions of the upper hemisphere, the pole, and a
    /// ring of 192 directions at [`MAX_THETA_O`] (the Fibonacci set leaves its widest gaps
    /// along the horizon); neighbours are the directions within 1.5 steps.
    pub fn hemisphere() -> &'static ScanSet {
        static SET: OnceLock<ScanSet> = OnceLock::new();
        SET.get_or_init(|| {
            let n = 4096;
            const RING: usize = 192;
            let mut dirs: Vec<DVec3> = (0..n).map(|i| fibonacci(i, n, true)).collect();
            dirs.push(DVec3::Z);
            for k in 0..RING {
                let phi = TAU * (k as f64 + 0.5) / RING as f64;
                dirs.push(brdf::geometry::spherical_direction(MAX_THETA_O, phi));
            }
            ScanSet::of_directions(&dirs, Symmetry::None)
        })
    }

    /// The hemisphere set folded into the quarter 0 ≤ φo ≤ π/2 by the mirrors
    /// (x, y, z) → (|x|, |y|, z): every direction of the set in the quarter, and the image of
    /// every direction outside it within [`ScanSet::covering`] of it (about 1150 directions).
    /// A direction of the hemisphere is then within `covering` of a direction of this set or
    /// of a mirror image of one: its image in the quarter is no farther from the image of its
    /// nearest hemisphere point than it is from that point.
    pub fn quarter() -> &'static ScanSet {
        static SET: OnceLock<ScanSet> = OnceLock::new();
        SET.get_or_init(|| {
            let full = ScanSet::hemisphere();
            let fold = |w: DVec3| DVec3::new(w.x.abs(), w.y.abs(), w.z);
            let reach = (2.0 * full.covering).cos();
            let mut dirs: Vec<DVec3> = Vec::new();
            for &(t, p) in &full.directions {
                let w = brdf::geometry::spherical_direction(t, p);
                let image = fold(w);
                if w.dot(image) >= reach && !dirs.iter().any(|d| d.dot(image) > 1.0 - 1e-12) {
                    dirs.push(image);
                }
            }
            ScanSet::of_directions(&dirs, Symmetry::Mirror)
        })
    }

    /// The set for a symmetry: [`ScanSet::isotropic`], [`ScanSet::quarter`] or
    /// [`ScanSet::hemisphere`].
    pub fn for_symmetry(symmetry: Symmetry) -> &'static ScanSet {
        match symmetry {
            Symmetry::Isotropic => ScanSet::isotropic(),
            Symmetry::Mirror => ScanSet::quarter(),
            Symmetry::None => ScanSet::hemisphere(),
        }
    }

    /// A set of the hemisphere's density (the step of 4096 Fibonacci directions) whose
    /// neighbours are the directions within 1.5 steps.
    fn of_directions(dirs: &[DVec3], symmetry: Symmetry) -> ScanSet {
        let step = (TAU / 4096.0).sqrt();
        let reach = (1.5 * step).cos();
        let neighbours = dirs
            .iter()
            .enumerate()
            .map(|(i, a)| (0..dirs.len()).filter(|&j| j != i && a.dot(dirs[j]) >= reach).collect())
            .collect();
        let directions = dirs
            .iter()
            .map(|&w| {
                let (t, p) = brdf::geometry::spherical_angles(w);
                (t.min(MAX_THETA_O), p)
            })
            .collect();
        ScanSet { directions, neighbours, covering: 1.6f64.to_radians(), step, symmetry }
    }
}

/// A scan point's standing against the ceiling.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Standing {
    /// Value + error ≤ ceiling.
    Below,
    /// Value − error > ceiling.
    Above,
    /// Neither.
    Undecided,
}

fn standing(a: &Albedo, ceiling: f64) -> Standing {
    let v = a.max_channel();
    if v + a.error_estimate <= ceiling {
        Standing::Below
    } else if v - a.error_estimate > ceiling {
        Standing::Above
    } else {
        Standing::Undecided
    }
}

/// The result of [`max_albedo`].
#[derive(Clone, Debug, PartialEq)]
pub struct MaxAlbedo {
    /// The largest albedo found, by the engine (cross-checked), with its direction.
    pub at: Albedo,
    /// The scan: one estimate per scan direction, as settled.
    pub scan: Vec<Albedo>,
    /// The scan's covering angle (radians, see [`ScanSet::covering`]).
    pub scan_covering: f64,
    /// The symmetry the scan relied on (its directions cover the domain of that symmetry).
    pub scan_symmetry: Symmetry,
    /// Scan directions the engine showed above the ceiling (the search stops at the first).
    pub gains: usize,
    /// Scan directions neither shown below the ceiling nor above it.
    pub undecided: Vec<Albedo>,
    /// The albedos computed by the engine, the result among them.
    pub engine: Vec<Albedo>,
    /// Albedos computed in total (scan, settling, golden sections, engine).
    pub albedos_computed: usize,
}

/// Golden-section search for the maximum of `f` on [a, b]; returns the best point evaluated
/// (the ends included).
///
/// `f` returns a value and the error bound of that value. The search stops when the bracket is
/// narrower than `tol`, or when the two interior values differ by no more than the sum of
/// their error bounds or `resolution`: the comparison that decides which side to keep is then
/// below what the integrals resolve (non-smooth integrands such as nearest-bin measured data,
/// whose integrals stop at their evaluation budget) or what the caller needs, and further
/// steps would choose at random. It also stops when both interior values are below an end of
/// the first bracket by more than that: the maximum is then at that end.
pub(crate) fn golden_max<E>(
    f: &mut impl FnMut(f64) -> Result<(f64, f64), E>,
    a: f64,
    b: f64,
    tol: f64,
    resolution: f64,
) -> Result<(f64, f64), E> {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (a, b);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let ((mut fc, mut ec), (mut fd, mut ed)) = (f(c)?, f(d)?);
    let ((fa, _), (fb, _)) = (f(a)?, f(b)?);
    let mut best = [(a, fa), (b, fb), (c, fc), (d, fd)]
        .into_iter()
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap_or((a, fa));
    let ends = fa.max(fb);
    while b - a > tol && (fc - fd).abs() > (ec + ed).max(resolution) {
        // Both interior values clearly below an end: the maximum of a unimodal function is
        // there, and it has been evaluated.
        if ends > fc.max(fd) + ec.max(ed) + resolution {
            break;
        }
        if fc >= fd {
            b = d;
            (d, fd, ed) = (c, fc, ec);
            c = b - INV_PHI * (b - a);
            (fc, ec) = f(c)?;
            if fc > best.1 {
                best = (c, fc);
            }
        } else {
            a = c;
            (c, fc, ec) = (d, fd, ed);
            d = a + INV_PHI * (b - a);
            (fd, ed) = f(d)?;
            if fd > best.1 {
                best = (d, fd);
            }
        }
    }
    Ok(best)
}

/// Estimates by one effort, remembered by direction: the golden sections evaluate the ends of
/// their brackets, and alternating searches come back to points already computed.
struct Cached<'a> {
    model: &'a dyn Brdf,
    effort: Effort,
    ceiling: f64,
    memo: Mutex<HashMap<(u64, u64), Albedo>>,
    computed: std::sync::atomic::AtomicUsize,
}

impl Cached<'_> {
    fn get(&self, theta: f64, phi: f64) -> Result<Albedo, AlbedoNonFinite> {
        let key = (theta.to_bits(), phi.to_bits());
        if let Some(a) = self.memo.lock().map_or(None, |m| m.get(&key).copied()) {
            return Ok(a);
        }
        let a = albedo_estimate(self.model, theta, phi, &self.effort, self.ceiling)?;
        self.computed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if let Ok(mut m) = self.memo.lock() {
            m.insert(key, a);
        }
        Ok(a)
    }
}

/// Golden sections of `f` over [x − step, x + step] ∩ [lo, hi], the bracket moved on while the
/// best point is at its end inside [lo, hi] (at most eight times): a hill climb whose start may
/// be a few steps from the top, as from a scan whose values are coarse far below the ceiling.
fn climb<E>(
    f: &mut impl FnMut(f64) -> Result<(f64, f64), E>,
    mut x: f64,
    step: f64,
    (lo, hi): (f64, f64),
    resolution: f64,
) -> Result<f64, E> {
    for _ in 0..8 {
        let (a, b) = ((x - step).max(lo), (x + step).min(hi));
        let best = golden_max(f, a, b, 1e-7, resolution)?.0;
        let at_end = (best == a && a > lo) || (best == b && b < hi);
        x = best;
        if !at_end {
            break;
        }
    }
    Ok(x)
}

/// The local search from one scan point (see the module documentation, step 3).
fn locate(
    cache: &Cached<'_>,
    set: &ScanSet,
    start: (f64, f64),
    isotropic: bool,
    resolution: f64,
) -> Result<Albedo, AlbedoNonFinite> {
    let (mut t, mut p) = start;
    let mut best = cache.get(t, p)?;
    let step = set.step;
    for _ in 0..if isotropic { 1 } else { 2 } {
        let mut along_theta = |x: f64| {
            let a = cache.get(x, p)?;
            if a.max_channel() > best.max_channel() {
                best = a;
            }
            Ok((a.max_channel(), a.error_estimate))
        };
        t = climb(&mut along_theta, t, step, (0.0, MAX_THETA_O), resolution)?;
        if !isotropic {
            let reach = (step / t.sin().max(1e-9)).min(PI);
            let mut along_phi = |y: f64| {
                let a = cache.get(t, y.rem_euclid(TAU))?;
                if a.max_channel() > best.max_channel() {
                    best = a;
                }
                Ok((a.max_channel(), a.error_estimate))
            };
            p = climb(&mut along_phi, p, reach, (f64::NEG_INFINITY, f64::INFINITY), resolution)?
                .rem_euclid(TAU);
        }
    }
    Ok(best)
}

/// The largest albedo over outgoing directions and channels, with the evidence that nothing
/// above `ceiling` was missed (see the module documentation). `config` is the engine's
/// configuration of the final, cross-checked albedos.
pub fn max_albedo(
    model: &dyn Brdf,
    config: &IntegrationConfig,
    ceiling: f64,
) -> Result<MaxAlbedo, AlbedoNonFinite> {
    max_albedo_on(model, ScanSet::for_symmetry(Symmetry::declared(model)), config, ceiling)
}

/// [`max_albedo`] from a given scan set: the set of the symmetry the model declares, trusted
/// ([`max_albedo`]), or the one a check of that claim leaves ([`crate::checks::symmetry`]).
pub fn max_albedo_on(
    model: &dyn Brdf,
    set: &ScanSet,
    config: &IntegrationConfig,
    ceiling: f64,
) -> Result<MaxAlbedo, AlbedoNonFinite> {
    let isotropic = set.symmetry == Symmetry::Isotropic;
    let scan_effort = Effort { coarse_tol: if isotropic { 1e-2 } else { 5e-2 }, ..Effort::SCAN };
    let mut scan: Vec<Albedo> = set
        .directions
        .par_iter()
        .map(|&(t, p)| albedo_estimate(model, t, p, &scan_effort, ceiling))
        .collect::<Result<_, _>>()?;
    let mut computed = scan.len();
    let mut engine: Vec<Albedo> = Vec::new();
    // Step 2: every point not shown below the ceiling, highest first, by a second estimate
    // and then the engine, until the engine confirms a gain.
    let upper = |a: &Albedo| a.max_channel() + a.error_estimate;
    let mut open: Vec<usize> =
        (0..scan.len()).filter(|&i| standing(&scan[i], ceiling) != Standing::Below).collect();
    open.sort_by(|&i, &j| upper(&scan[j]).total_cmp(&upper(&scan[i])));
    let mut gains = 0;
    let mut engine_settles = 0;
    'settle: for batch in open.chunks(SETTLE_BATCH) {
        let settled: Vec<Albedo> = batch
            .par_iter()
            .map(|&i| {
                albedo_estimate(model, scan[i].theta_o, scan[i].phi_o, &Effort::SETTLE, ceiling)
            })
            .collect::<Result<_, _>>()?;
        computed += settled.len();
        for (&i, a) in batch.iter().zip(settled) {
            // The second estimate replaces the first when it is the tighter one.
            if a.error_estimate <= scan[i].error_estimate {
                scan[i] = a;
            }
            if standing(&scan[i], ceiling) == Standing::Below
                || engine_settles >= MAX_ENGINE_SETTLES
            {
                continue;
            }
            let e = albedo(model, scan[i].theta_o, scan[i].phi_o, config)?;
            engine_settles += 1;
            engine.push(e);
            scan[i] = e;
            if standing(&e, ceiling) == Standing::Above {
                gains = 1;
                break 'settle;
            }
        }
    }
    let undecided: Vec<Albedo> = if gains > 0 {
        Vec::new()
    } else {
        scan.iter().copied().filter(|a| standing(a, ceiling) != Standing::Below).collect()
    };
    // Step 3: the highest local maxima, and those that stand out most from their neighbours
    // beyond the error bounds (a narrow bump the scan saw only at its flank).
    let local_max = |i: usize| {
        set.neighbours[i].iter().all(|&j| scan[j].max_channel() <= scan[i].max_channel())
    };
    let prominence = |i: usize| {
        let (top, err) =
            set.neighbours[i].iter().fold((f64::NEG_INFINITY, 0.0f64), |(t, e), &j| {
                (t.max(scan[j].max_channel()), e.max(scan[j].error_estimate))
            });
        scan[i].max_channel() - top - (scan[i].error_estimate + err)
    };
    let mut maxima: Vec<usize> = (0..scan.len()).filter(|&i| local_max(i)).collect();
    maxima.sort_by(|&i, &j| scan[j].max_channel().total_cmp(&scan[i].max_channel()));
    let mut standing_out: Vec<(usize, f64)> = maxima
        .iter()
        .skip(LOCAL_MAXIMA)
        .map(|&i| (i, prominence(i)))
        .filter(|&(_, p)| p > 0.0)
        .collect();
    standing_out.sort_by(|a, b| b.1.total_cmp(&a.1));
    maxima.truncate(LOCAL_MAXIMA);
    maxima.extend(standing_out.iter().take(LOCAL_MAXIMA).map(|&(i, _)| i));
    // The golden sections resolve a thousandth of the tolerance, or of the distance from the
    // best scan point to the ceiling when that is larger: a maximum far below the ceiling is
    // located less finely.
    let best_scan = scan.iter().map(|a| a.max_channel()).fold(f64::NEG_INFINITY, f64::max);
    let resolution = 1e-3 * (ceiling - 1.0).abs().max(ceiling - best_scan).max(1e-9);
    // Their albedos need only resolve that: a tenth of it (relative to the best scan value,
    // between LOCATE's 1e-10 and LOCATE_LOOSEST), so that two values compared differ by
    // more than their error bounds wherever they differ by more than the resolution. The
    // reported maximum is the engine's, at the point located.
    let rel_tol = (0.1 * resolution / best_scan.abs().max(f64::MIN_POSITIVE))
        .clamp(Effort::LOCATE.rel_tol, LOCATE_LOOSEST);
    let cache = Cached {
        model,
        effort: Effort { rel_tol, ..Effort::LOCATE },
        ceiling: f64::INFINITY,
        memo: Mutex::new(HashMap::new()),
        computed: Default::default(),
    };
    let located: Vec<Albedo> = maxima
        .par_iter()
        .map(|&i| locate(&cache, set, set.directions[i], isotropic, resolution))
        .collect::<Result<_, _>>()?;
    computed += cache.computed.load(std::sync::atomic::Ordering::Relaxed);
    // Step 4: the engine at the best located maximum, and at every other one whose estimate
    // is not shown below the ceiling.
    let best = located
        .iter()
        .copied()
        .max_by(|a, b| a.max_channel().total_cmp(&b.max_channel()))
        .ok_or(AlbedoNonFinite { wi: DVec3::Z, wo: DVec3::Z, value: f64::NAN })?;
    // The engine is deterministic: a direction it settled in step 2 is not integrated again.
    // Its target is a thousandth of the best estimate's distance below the ceiling (relative
    // to the estimate), never looser than VALUE_LOOSEST nor tighter than `config`'s: the
    // verdict is as safe, and a maximum far below the ceiling (a measured material's 0.3–0.5)
    // is not integrated to 1e-11 through kinks that make the engine spend its whole budget.
    let margin = ceiling - (best.max_channel() + best.error_estimate);
    let value_tol = (1e-3 * margin / best.max_channel().abs().max(f64::MIN_POSITIVE))
        .clamp(config.rel_tol, VALUE_LOOSEST.max(config.rel_tol));
    let value_config = config.with_rel_tol(if margin > 0.0 { value_tol } else { config.rel_tol });
    let by_engine = |a: &Albedo, engine: &mut Vec<Albedo>| {
        let same = |e: &Albedo| e.theta_o == a.theta_o && e.phi_o == a.phi_o;
        if !engine.iter().any(same) {
            engine.push(albedo(model, a.theta_o, a.phi_o, &value_config)?);
        }
        Ok::<(), AlbedoNonFinite>(())
    };
    by_engine(&best, &mut engine)?;
    for a in &located {
        if a != &best && standing(a, ceiling) != Standing::Below {
            by_engine(a, &mut engine)?;
        }
    }
    computed += engine.len();
    let at = engine
        .iter()
        .copied()
        .max_by(|a, b| a.max_channel().total_cmp(&b.max_channel()))
        .unwrap_or(best);
    Ok(MaxAlbedo {
        at,
        scan,
        scan_covering: set.covering,
        scan_symmetry: set.symmetry,
        gains,
        undecided,
        engine,
        albedos_computed: computed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every direction of the upper hemisphere (a finer Fibonacci set, rotated, and the
    /// horizon ring) lies within `covering` of a direction of the hemisphere set, its image in
    /// the quarter within `covering` of one of the quarter set, and the isotropic line's
    /// points are 0.5° apart.
    #[test]
    fn the_hemisphere_set_covers_every_direction() {
        // The largest angle from a probe (a finer Fibonacci set, rotated, and the horizon
        // ring), mapped by `fold`, to the nearest direction of `set`.
        let covering = |set: &ScanSet, fold: fn(DVec3) -> DVec3| {
            let dirs: Vec<DVec3> = set
                .directions
                .iter()
                .map(|&(t, p)| brdf::geometry::spherical_direction(t, p))
                .collect();
            let m = 40_000;
            let probes = (0..m).map(|i| {
                let w = fibonacci(i, m, true);
                DVec3::new(w.x * 0.8 - w.y * 0.6, w.x * 0.6 + w.y * 0.8, w.z)
            });
            let horizon = (0..720)
                .map(|k| brdf::geometry::spherical_direction(MAX_THETA_O, k as f64 * TAU / 720.0));
            let worst = probes
                .chain(horizon)
                .map(fold)
                .map(|w| dirs.iter().map(|d| d.dot(w)).fold(-1.0f64, f64::max).min(1.0).acos())
                .fold(0.0f64, f64::max);
            (dirs, worst)
        };
        let set = ScanSet::hemisphere();
        let (_, worst) = covering(set, |w| w);
        eprintln!("measured covering {}°", worst.to_degrees());
        assert!(
            worst <= set.covering,
            "covering {}° > {}°",
            worst.to_degrees(),
            set.covering.to_degrees()
        );
        assert!(set.neighbours.iter().all(|n| n.len() >= 4), "every point has neighbours");
        // The quarter: every direction's image in 0 ≤ φ ≤ π/2 within the same covering.
        let quarter = ScanSet::quarter();
        let (images, worst) = covering(quarter, |w| DVec3::new(w.x.abs(), w.y.abs(), w.z));
        assert!(images.iter().all(|w| w.x >= 0.0 && w.y >= 0.0), "all in the quarter");
        eprintln!("quarter: {} directions, covering {}°", images.len(), worst.to_degrees());
        assert!(worst <= quarter.covering, "quarter covering {}°", worst.to_degrees());
        assert!(images.len() < set.directions.len() * 3 / 10, "{} directions", images.len());
        assert!(quarter.neighbours.iter().all(|n| n.len() >= 2), "every point has neighbours");
        let line = ScanSet::isotropic();
        assert!(line.directions.windows(2).all(|w| w[1].0 - w[0].0 <= 0.5f64.to_radians() + 1e-15));
        assert_eq!(line.directions.last().map(|d| d.0), Some(MAX_THETA_O));
    }
}
