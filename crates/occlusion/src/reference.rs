//! Reference values for studies: closed forms where the geometry allows one, else a documented
//! high-sample estimate.
//!
//! Closed forms (independently tabulated in `../shared/references/values.json`):
//!
//! - **Nothing above the tangent plane** (every primitive lies on or below it, e.g. any point of
//!   a lone convex object): V = 1 for every direction of the upper hemisphere, so AO = 1 and,
//!   at normal incidence, RO = ∫ (n+1)/(2π) cosⁿθ dω over the hemisphere = 1.
//! - **One sphere above the tangent plane** (radius r, centre at distance d, at angle β from the
//!   normal, entirely above the plane; everything else on or below it): the sphere hides a cone
//!   of half-angle θs, sin θs = r/d, whose projected solid angle is π sin²θs cos β (the
//!   differential-area-to-sphere form factor, Siegel & Howell, *Thermal Radiation Heat Transfer*,
//!   form factor catalogue), so AO = 1 − (r/d)² cos β. When the sphere is on the normal (β = 0)
//!   and ωo is the normal, RO = 1 − ∫_{θ<θs} (n+1)/(2π) cosⁿθ dω = cos^(n+1) θs.
//!
//! Otherwise — other integrands, oblique ωo, a maximum distance, general geometry — the
//! reference is the mean of [`NUMERICAL_RUNS`] independent Owen-scrambled Sobol estimates of
//! 2¹⁶ samples each with the integrand's best estimator (cosine for AO, the lobe for RO, balance-
//! heuristic MIS for a BRDF), reported with its standard error.

use glam::DVec3;

use crate::error::OcclusionError;
use crate::estimator::{Estimator, Heuristic, Integrand, Technique};
use crate::query::Query;
use crate::scene::{Primitive, Scene, ShadingPoint};
use crate::seed;
use crate::sequence::{SOBOL_MAX_SAMPLES, Sequence};

/// The number of Sobol runs of a numerical reference.
pub const NUMERICAL_RUNS: u32 = 64;

/// How a reference value was obtained.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceKind {
    /// A closed form; the string states it.
    ClosedForm(String),
    /// A high-sample estimate with its standard error.
    Numerical {
        /// The estimator used.
        estimator: String,
        /// Samples in total.
        samples: u64,
        /// The standard error of the mean of the runs.
        std_error: f64,
    },
}

/// A reference value of an integral at a shading point.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// The value (mean of the colour channels for a coloured BRDF).
    pub value: f64,
    /// Where it comes from.
    pub kind: ReferenceKind,
}

impl Reference {
    /// One line for people: the value and its provenance.
    pub fn describe(&self) -> String {
        match &self.kind {
            ReferenceKind::ClosedForm(f) => format!("{:.16} (closed form: {f})", self.value),
            ReferenceKind::Numerical { estimator, samples, std_error } => format!(
                "{:.12} ± {std_error:.1e} (numerical: {samples} samples of {estimator})",
                self.value
            ),
        }
    }

    /// True for a closed form.
    pub fn is_exact(&self) -> bool {
        matches!(self.kind, ReferenceKind::ClosedForm(_))
    }
}

/// What lies above the tangent plane of a point.
enum Above {
    Nothing,
    OneSphere { radius: f64, to_center: DVec3 },
    Other,
}

fn above(scene: &Scene, point: &ShadingPoint) -> Above {
    let tol = 0.5 * point.offset;
    let mut found: Vec<Primitive<'_>> =
        scene.primitives().filter(|p| p.max_along(point.position, point.normal) > tol).collect();
    match found.len() {
        0 => Above::Nothing,
        1 => match found.pop() {
            Some(Primitive::Sphere(s)) => {
                let to_center = s.center - point.position;
                if to_center.dot(point.normal) - s.radius > tol {
                    Above::OneSphere { radius: s.radius, to_center }
                } else {
                    Above::Other
                }
            }
            _ => Above::Other,
        },
        _ => Above::Other,
    }
}

/// The closed form of `integrand` at `point`, when there is one (see the module docs).
pub fn closed_form(
    scene: &Scene,
    point: &ShadingPoint,
    integrand: &Integrand,
    max_distance: Option<f64>,
) -> Option<Reference> {
    if max_distance.is_some() {
        return None;
    }
    let normal_incidence = point.wo == point.normal;
    let exact =
        |value: f64, form: String| Reference { value, kind: ReferenceKind::ClosedForm(form) };
    match (above(scene, point), integrand) {
        (Above::Nothing, Integrand::Ambient) => {
            Some(exact(1.0, "V = 1 above the tangent plane: AO = 1".into()))
        }
        (Above::Nothing, Integrand::Reflection { .. }) if normal_incidence => Some(exact(
            1.0,
            "V = 1 above the tangent plane, ωo = n: RO = ∫_H² (n+1)/(2π) cosⁿθ dω = 1".into(),
        )),
        (Above::OneSphere { radius, to_center }, Integrand::Ambient) => {
            let d = to_center.length();
            let cos_beta = to_center.dot(point.normal) / d;
            Some(exact(
                1.0 - (radius / d).powi(2) * cos_beta,
                format!("1 − (r/d)² cos β, r = {radius}, d = {d}, cos β = {cos_beta}"),
            ))
        }
        (Above::OneSphere { radius, to_center }, Integrand::Reflection { exponent })
            if normal_incidence && to_center.normalize().dot(point.normal) >= 1.0 - 1e-15 =>
        {
            let d = to_center.length();
            let sin_s = radius / d;
            let cos_s = (1.0 - sin_s * sin_s).sqrt();
            Some(exact(
                cos_s.powf(exponent + 1.0),
                format!("cos^(n+1) θs, sin θs = r/h = {sin_s}, n = {exponent}"),
            ))
        }
        _ => None,
    }
}

/// The best estimator of an integrand, used for numerical references.
pub fn reference_estimator(integrand: &Integrand) -> Estimator {
    let t = match integrand {
        Integrand::Brdf(_) => Technique::Mis(Heuristic::Balance),
        other => other.matched_technique(),
    };
    Estimator::new(t, Sequence::Sobol)
}

/// The reference value at `point`: the closed form if there is one, else the mean of
/// [`NUMERICAL_RUNS`] Sobol runs of 2¹⁶ samples (keyed by `seed`, independent of any study's
/// keys).
pub fn reference(
    scene: &Scene,
    point: &ShadingPoint,
    integrand: &Integrand,
    max_distance: Option<f64>,
    seed: u64,
) -> Result<Reference, OcclusionError> {
    if let Some(r) = closed_form(scene, point, integrand, max_distance) {
        return Ok(r);
    }
    let estimator = reference_estimator(integrand);
    let query = Query::new(integrand.clone(), estimator)?.with_max_distance(max_distance)?;
    let runs: Vec<f64> = (0..NUMERICAL_RUNS)
        .map(|r| {
            let key = seed::key(seed, &[0x5EF_E2E1CE, r as u64]);
            query.estimate(scene, point, SOBOL_MAX_SAMPLES, key).map(|v| v.mean())
        })
        .collect::<Result<_, _>>()?;
    let m = runs.len() as f64;
    let mean = runs.iter().sum::<f64>() / m;
    let var = runs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0);
    Ok(Reference {
        value: mean,
        kind: ReferenceKind::Numerical {
            estimator: estimator.to_string(),
            samples: NUMERICAL_RUNS as u64 * SOBOL_MAX_SAMPLES as u64,
            std_error: (var / m).sqrt(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The values of ../shared/references/values.json, written here as the closed forms'
    /// published values (the test below checks the code against them).
    #[test]
    fn closed_forms_match_the_independent_reference_values() {
        let s = Scene::builtin("sphere-over-plane").unwrap();
        let under = s.point("under_sphere").unwrap();
        let ao = closed_form(&s, under, &Integrand::Ambient, None).unwrap();
        assert_eq!(ao.value, 0.75);
        for (n, expected) in
            [(1.0, 0.7499999999999999), (10.0, 0.2055118878121274), (100.0, 4.904489411790079e-07)]
        {
            let ro = closed_form(&s, under, &Integrand::reflection(n).unwrap(), None).unwrap();
            assert!(
                (ro.value - expected).abs() <= 1e-15 * expected.max(1e-300) + 1e-22,
                "n = {n}: {}",
                ro.value
            );
        }
        let beside = s.point("beside").unwrap();
        let ao = closed_form(&s, beside, &Integrand::Ambient, None).unwrap();
        assert!((ao.value - 0.872).abs() < 1e-15, "{}", ao.value);
        // Off the axis RO has no closed form here.
        assert!(closed_form(&s, beside, &Integrand::reflection(10.0).unwrap(), None).is_none());
        let top = s.point("top").unwrap();
        assert_eq!(closed_form(&s, top, &Integrand::Ambient, None).unwrap().value, 1.0);
        // A maximum distance voids the closed forms.
        assert!(closed_form(&s, under, &Integrand::Ambient, Some(5.0)).is_none());

        let lone = Scene::builtin("lone-sphere").unwrap();
        for p in lone.points() {
            assert_eq!(closed_form(&lone, p, &Integrand::Ambient, None).unwrap().value, 1.0);
        }
        // An oblique view has no closed RO.
        let side = lone.point("side").unwrap();
        assert!(closed_form(&lone, side, &Integrand::reflection(10.0).unwrap(), None).is_none());
        // A wall is not a sphere: no closed form from this module.
        let wall = Scene::builtin("wall").unwrap();
        assert!(
            closed_form(&wall, wall.point("foot").unwrap(), &Integrand::Ambient, None).is_none()
        );
    }
}
