//! The symmetry a model declares, checked before the energy scan relies on it.
//!
//! A model that declares itself isotropic ([`Brdf::is_isotropic`]) has its albedo scanned
//! along φo = 0 only, one that declares the mirrors x → −x and y → −y
//! ([`Brdf::is_mirror_symmetric`]) over the quarter 0 ≤ φo ≤ π/2 only
//! ([`ScanSet::for_symmetry`]). Before that, this module checks f(T wi, T wo) = f(wi, wo)
//! at every direction wo of the hemisphere's scan set ([`ScanSet::hemisphere`], 4289
//! directions, each direction of the hemisphere within 1.6° of one), T the transformation
//! that takes wo into the scanned domain (the mirrors (x, y) → (|x|, |y|), or the rotation
//! about the normal to φ = 0), each wo with the incident directions of the pointwise checks
//! (a Fibonacci set of [`INCIDENT`] and rings about the lobe), to the tolerance and floor of
//! `reciprocity` (two values of f that are equal in exact arithmetic and computed through
//! different roundings). A gain that a symmetric scan would miss covers a cone of outgoing
//! directions of 1.6° outside the domain, so one of these wo, at which f differs from f at
//! its image.
//!
//! What it cannot see: an asymmetry confined, at every scan direction, to incident
//! directions between those points (a lobe narrower than the Fibonacci set's spacing, about
//! 18°, away from the lobe the model declares).

use brdf::batch::{Directions, RgbBatch};
use brdf::{Brdf, Rgb};
use glam::{DMat3, DVec3};
use rayon::prelude::*;
use serde::Serialize;

use super::model_scale;
use super::reciprocity::{difference, floor_of};
use super::scan::incident_set;
use crate::albedo::{ScanSet, Symmetry};
use crate::directions::hemisphere_set;
use crate::report::{NonFiniteValue, Pair};
use crate::tolerance::{Scale, Tolerances};

/// Incident directions of the Fibonacci set per outgoing direction, with the 61 of the rings
/// about the lobe: 4289 × 125 pairs, 0.05–0.1 CPU s on the scalar Oren–Nayar and on a
/// table (128: twice that, for the isotropic models' claim a tenth of their `verify`).
pub const INCIDENT: usize = 64;

/// The figures of the check of a declared symmetry.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SymmetryFigures {
    /// What the model declares (`none`, `mirror`, `isotropic`).
    pub declared: Symmetry,
    /// Whether the claim held at every pair (always true for `none`).
    pub holds: bool,
    /// Pairs compared (each with its transformed pair).
    pub pairs_evaluated: usize,
    /// The largest relative difference between f(wi, wo) and f(T wi, T wo) (over channels).
    pub max_relative_difference: f64,
    /// Where: the pair, and its image by T.
    pub worst: Option<(Pair, Pair)>,
    /// f at the pair and at its image.
    pub values: Option<([f64; 3], [f64; 3])>,
    /// The claim holds when `max_relative_difference ≤ tolerance` (reciprocity's).
    pub tolerance: f64,
    /// The first non-finite value met, if any (the claim is then not shown).
    pub non_finite: Option<NonFiniteValue>,
}

/// The property, for this check and any test of a model's claim: f(wi, wo) and
/// f(T wi, T wo) finite and equal to reciprocity's relative tolerance. `Some` says what is
/// wrong.
pub fn violation(f: Rgb, f_image: Rgb, scale: &Scale, tol: &Tolerances) -> Option<String> {
    if !f.is_finite() || !f_image.is_finite() {
        return Some(format!("f = {f:?}, f at the image = {f_image:?}: not finite"));
    }
    let d = difference(f, f_image, floor_of(scale, tol));
    (d > tol.reciprocity).then(|| {
        format!("f = {f:?} but f at the image = {f_image:?} (relative difference {d:.3e})")
    })
}

/// The transformation that maps `wo` into the domain the scan of `symmetry` covers: the
/// mirrors (x, y) → (|x|, |y|), or the rotation about the normal to φ = 0.
fn into_domain(symmetry: Symmetry, wo: DVec3) -> DMat3 {
    match symmetry {
        Symmetry::None => DMat3::IDENTITY,
        Symmetry::Mirror => DMat3::from_diagonal(DVec3::new(wo.x.signum(), wo.y.signum(), 1.0)),
        Symmetry::Isotropic => DMat3::from_rotation_z(-wo.y.atan2(wo.x)),
    }
}

/// One compared pair: (wi, wo, T, f, f at the image).
type Compared = (DVec3, DVec3, DMat3, Rgb, Rgb);

/// Checks the symmetry `model` declares (see the module documentation).
pub fn check(model: &dyn Brdf, tol: &Tolerances) -> SymmetryFigures {
    let declared = Symmetry::declared(model);
    let mut figures = SymmetryFigures {
        declared,
        holds: true,
        pairs_evaluated: 0,
        max_relative_difference: 0.0,
        worst: None,
        values: None,
        tolerance: tol.reciprocity,
        non_finite: None,
    };
    if declared == Symmetry::None {
        return figures;
    }
    let set = ScanSet::hemisphere();
    let base = hemisphere_set(INCIDENT);
    let scale = model_scale(model);
    let floor = floor_of(&scale, tol);
    // Per scan direction: the compared pair with the largest difference (a non-finite one
    // first), and how many pairs were compared.
    let per_wo: Vec<(Option<Compared>, f64, usize)> = set
        .directions
        .par_iter()
        .map(|&(t, p)| {
            let wo = brdf::geometry::spherical_direction(t, p);
            let wis = incident_set(model, wo, &base);
            let mut dirs = Directions::with_capacity(wis.len());
            wis.iter().for_each(|&w| dirs.push(w));
            let (mut f, mut g) = (RgbBatch::default(), RgbBatch::default());
            model.eval_many(wo, &dirs, &mut f);
            let m = into_domain(declared, wo);
            let mut images = Directions::with_capacity(wis.len());
            wis.iter().for_each(|&w| images.push(m * w));
            model.eval_many(m * wo, &images, &mut g);
            let mut worst: (Option<Compared>, f64) = (None, -1.0);
            for (i, &wi) in wis.iter().enumerate() {
                let (a, b) = (f.get(i), g.get(i));
                let d = if a.is_finite() && b.is_finite() {
                    difference(a, b, floor)
                } else {
                    f64::INFINITY
                };
                if d > worst.1 {
                    worst = (Some((wi, wo, m, a, b)), d);
                }
            }
            (worst.0, worst.1, wis.len())
        })
        .collect();
    figures.pairs_evaluated = per_wo.iter().map(|w| w.2).sum();
    let Some((Some((wi, wo, m, a, b)), d, _)) =
        per_wo.into_iter().max_by(|x, y| x.1.total_cmp(&y.1))
    else {
        return figures;
    };
    if !a.is_finite() || !b.is_finite() {
        let (wi, wo, v) = if a.is_finite() { (m * wi, m * wo, b) } else { (wi, wo, a) };
        let value = v.0.into_iter().find(|x| !x.is_finite()).unwrap_or(f64::NAN);
        figures.non_finite = Some(NonFiniteValue::new("eval", wi, wo, value));
        figures.holds = false;
        figures.max_relative_difference = f64::NAN;
    } else {
        figures.holds = violation(a, b, &scale, tol).is_none();
        figures.max_relative_difference = d;
    }
    figures.worst = Some((Pair::new(wi, wo), Pair::new(m * wi, m * wo)));
    figures.values = Some((a.0, b.0));
    figures
}
