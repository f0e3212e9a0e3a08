//! The integrals of microfacet theory, for any [`MicrofacetDistribution`]: the normalization
//! of D, the projected-area identity of Smith's G1, and the white furnace — the albedo E(θo)
//! of the single-scattering BRDF with F = 1 and its hemispherical average.
//!
//! - **Normalization** (Walter et al. 2007, eq. 4): `∫ D(h) cos θh dωh = 1` over the upper
//!   hemisphere.
//! - **Projected area** (Heitz 2014, eq. 22, the "weak white furnace"):
//!   `∫ G1(wo, h) max(0, wo·h) D(h) dωh = cos θo`.
//!
//! Integrals over the normals are computed in stretched coordinates, where the widths αx, αy
//! become 1 and both kinks of the integrands (wo·h = 0 and h_z = 0) panel edges (see
//! `integrate_normals`).
//! - **White furnace** (Heitz 2014, section 6; Kulla & Conty, "Revisiting Physically Based
//!   Shading at Imageworks", SIGGRAPH 2017 course, "energy compensation"): with F = 1 the
//!   albedo is `E(wo) = ∫ D(h) G2(wi, wo, h) / (4 cos θo) dωi` (f cos θi with the cosines
//!   cancelled), below 1 by the energy single scattering loses to multiple scattering, never
//!   above; its average over the hemisphere is `E_avg = 2 ∫₀¹ E(μ) μ dμ`, μ = cos θo (Kulla &
//!   Conty's E_avg), integrated by Gauss–Legendre in s = √μ.

use brdf::geometry::{Frame, reflect_about_normal, spherical_direction};
use brdf::microfacet::{Alpha, Distribution, Masking, MicrofacetDistribution};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
use brdf::{BrdfError, LobeHint};
use glam::DVec3;
use serde::Serialize;

use rayon::prelude::*;

use crate::integrate::{Domain, Integral, IntegrationConfig, NonFinite, gauss_legendre, integrate};

/// The angular width of the integrands in the stretched coordinates (where GGX and Beckmann
/// are their α = 1 selves): about the e^{−1/2} width of D there.
const STRETCHED_WIDTH: f64 = 0.5;

/// ∫ g(h) dωh over the upper hemisphere, or over its part facing `wo` (wo·h > 0), computed
/// in the stretched coordinates `w = normalize(hx/αx, hy/αy, hz)` of the model's widths:
/// `h = normalize(αx wx, αy wy, wz)`, `dωh = αx αy (hz/wz)³ dωw` (the solid angle of a
/// direction of slopes (sx, sy) is cos³θ dsx dsy, and the map scales the slopes by (αx, αy)).
/// A change of variables, exact for any D; for GGX and Beckmann it turns a lobe of width α, or
/// an anisotropic one of ratio αx/αy, into the α = 1 lobe, which the engine integrates
/// quickly to rounding. The half-space wo·h > 0 stays a half-space, v·w > 0 with
/// v = (αx wo_x, αy wo_y, wo_z): integrated in the frame of v, its edge is the engine's
/// horizon (inner panels end on it exactly) and hz = 0 the lobe's own hemisphere boundary
/// around the normal (an outer break), so both kinks are panel edges.
pub(crate) fn integrate_normals<G: Fn(DVec3) -> f64 + Sync>(
    m: &dyn MicrofacetDistribution,
    facing: Option<DVec3>,
    g: G,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    let (ax, ay) = m.alpha();
    let frame = match facing {
        Some(wo) => Frame::from_axis(DVec3::new(ax * wo.x, ay * wo.y, wo.z).normalize()),
        None => Frame::LOCAL,
    };
    let integrand = |u: DVec3| {
        let w = frame.from_frame(u);
        if w.z <= 0.0 {
            return 0.0;
        }
        let h = DVec3::new(ax * w.x, ay * w.y, w.z).normalize();
        let r = h.z / w.z;
        g(h) * ax * ay * r * r * r
    };
    let hint = LobeHint::round(frame.to_frame(DVec3::Z), STRETCHED_WIDTH);
    integrate(&integrand, Domain::UpperHemisphere, Some(hint), config)
}

/// Scales an integral (value, error and cross-check) by `s`.
fn scaled(r: Integral, s: f64) -> Integral {
    Integral {
        value: r.value * s,
        error_estimate: r.error_estimate * s,
        cross_check: r.cross_check.map(|c| c * s),
        ..r
    }
}

/// `∫ D(h) cos θh dωh` over the upper hemisphere.
pub fn ndf_integral(
    m: &dyn MicrofacetDistribution,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    integrate_normals(m, None, |h| m.d(h) * h.z, config)
}

/// `G1(wo) ∫ max(0, wo·h) D(h) dωh / cos θo`, which Smith's Λ makes 1, for `wo_z > 0`.
pub fn projected_area_ratio(
    m: &dyn MicrofacetDistribution,
    wo: DVec3,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    let r = integrate_normals(m, Some(wo), |h| m.g1(wo, h) * wo.dot(h).max(0.0) * m.d(h), config)?;
    Ok(scaled(r, 1.0 / wo.z))
}

/// E(wo) by a second method, as an integral over the microfacet normals (in the stretched
/// coordinates of `integrate_normals`; several times slower than [`furnace_albedo`], the edge
/// wi_z = 0 being a curve no panel follows): `E = ∫ D(h) G2(wi, wo, h) (wo·h) / cos θo dωh` over the normals facing
/// wo whose mirror direction wi = 2 (wo·h) h − wo is above the horizon (dωi = 4 (wo·h) dωh).
/// G2 vanishes as wi reaches the horizon (Λ(wi) → ∞), so that edge is not a jump.
pub fn furnace_albedo_over_normals(
    m: &dyn MicrofacetDistribution,
    wo: DVec3,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    let g2 = m.g2_at(wo);
    let g = |h: DVec3| {
        let c = wo.dot(h);
        let wi = 2.0 * c * h - wo;
        if c <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        m.d(h) * g2(wi, h) * c
    };
    Ok(scaled(integrate_normals(m, Some(wo), g, config)?, 1.0 / wo.z))
}

/// E(wo), the white-furnace albedo with F = 1, for `wo_z > 0`:
/// `∫ D(h) G2(wi, wo, h) / (4 cos θo) dωi` over the incident directions (f cos θi with the
/// cosines cancelled), integrated around the mirror direction, the panels along the lobe's
/// long axis where the distribution knows it ([`MicrofacetDistribution::lobe_elongation`]:
/// Beckmann (0.05, 0.2)'s curve 0.70–0.72 → 0.63–0.66 CPU s, the same E to 6 digits).
pub fn furnace_albedo(
    m: &dyn MicrofacetDistribution,
    wo: DVec3,
    config: &IntegrationConfig,
) -> Result<Integral, NonFinite> {
    let g2 = m.g2_at(wo);
    let g = |wi: DVec3| {
        if wi.z <= 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        m.d(h) * g2(wi, h) / (4.0 * wo.z)
    };
    let (x, y) = m.alpha();
    let width = (2.0 * (0.6 * x.min(y)).atan()).min(std::f64::consts::FRAC_PI_2);
    let elongation = m.lobe_elongation(wo);
    let hint = LobeHint { axis: reflect_about_normal(wo), width, elongation };
    integrate(&g, Domain::UpperHemisphere, Some(hint), config)
}

/// One point of the white-furnace curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FurnacePoint {
    /// θo in degrees.
    pub theta_o_deg: f64,
    /// φo in degrees.
    pub phi_o_deg: f64,
    /// E(θo, φo).
    pub albedo: f64,
    /// Its integration error estimate.
    pub error_estimate: f64,
}

/// The white-furnace curve E(θo) at one azimuth and its hemispherical average.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FurnaceCurve {
    /// φo in degrees.
    pub phi_o_deg: f64,
    /// E at the polar angles the average was integrated at, by increasing θo.
    pub points: Vec<FurnacePoint>,
    /// E_avg = 2 ∫₀¹ E(μ) μ dμ.
    pub average: f64,
    /// The error estimate of the average (the 1-D rule's and the largest E's, combined).
    pub average_error: f64,
    /// The largest E over the points.
    pub max_albedo: f64,
    /// θo (degrees) of the largest E.
    pub argmax_theta_o_deg: f64,
}

/// The lower end of the average's rule in μ = cos θo (θo ≈ 89.994°): below it E is not
/// integrated, and the remainder 4 ∫₀^{√μ} E s³ ds = μ² E(ξ) is below 1e-8 times the largest E.
pub const MIN_COS_THETA_O: f64 = 1e-4;

/// The panels of the average's rule in s = √μ: narrow towards grazing, where E(θo) of a
/// narrow distribution dips and recovers within a few degrees (GGX α = 0.05: 0.89 at 87.4°,
/// 0.998 at 89.98°).
pub const S_PANELS: [f64; 5] = [0.01, 0.05, 0.15, 0.4, 1.0];

/// The white-furnace curve at azimuth `phi_o`: E_avg = 2 ∫₀¹ E(μ) μ dμ = 4 ∫₀¹ E(s²) s³ ds
/// (μ = s², smooth where E(μ) has a √μ-like edge at grazing) by the 8-point Gauss–Legendre
/// rule on each panel of [`S_PANELS`] (from √[`MIN_COS_THETA_O`]), its error estimated by the
/// difference from the 4-point rule; each E to `config`'s tolerance. The points are E on the
/// 48 nodes and at θo = 0.
///
/// ```
/// use brdf::microfacet::{Alpha, Distribution, Masking};
/// let c = verify::furnace::microfacet_furnace(Distribution::Ggx, Alpha::Isotropic(1.0),
///     Masking::HeightCorrelated, 0.0, &Default::default()).unwrap();
/// // At normal incidence, α = 1: E = 1 − ln 2 (derived in the tests).
/// let normal = c.points.first().unwrap();
/// assert!(normal.theta_o_deg == 0.0 && (normal.albedo - (1.0 - std::f64::consts::LN_2)).abs() < 1e-9);
/// assert!(c.max_albedo < 1.0);
/// ```
pub fn furnace_curve(
    m: &dyn MicrofacetDistribution,
    phi_o: f64,
    config: &IntegrationConfig,
) -> Result<FurnaceCurve, NonFinite> {
    curve_with(m, phi_o, config, None)
}

/// The most a node's tolerance is loosened by [`furnace_curve_below`] (relative to E).
pub const MAX_NODE_REL_TOL: f64 = 1e-6;

/// The white-furnace curve of [`furnace_curve`] at the cost its verdict needs: each E to the
/// tolerance its weight in E_avg allows — `config.rel_tol / (4 s³)` for the node at s = √μ
/// (whose share of E_avg = 4 ∫ E s³ ds is its weight times 4 s³), at most
/// [`MAX_NODE_REL_TOL`] and never tighter than `config.rel_tol` — so that the nodes' errors
/// weigh on E_avg about `config.rel_tol` in total, as in [`furnace_curve`]. The grazing nodes
/// (s ≤ 0.15, θo ≥ 88.7°: half the nodes, and of a narrow distribution by far the costliest:
/// GGX α = 0.01, 1.2–1.9 M evaluations each at 1e-8, 0.26–0.44 M at 1e-6) are loosened most.
/// A loosened E not shown at most `ceiling` (E + error ≤ ceiling), and the largest E, are
/// computed again at `config.rel_tol`: the verdict and the figures it prints (E_avg, the
/// largest E) rest on the same accuracy as before. `average_error` is the rule's (8 against 4
/// points) plus the nodes' errors weighted as in both sums, plus the tail's bound.
pub fn furnace_curve_below(
    m: &dyn MicrofacetDistribution,
    phi_o: f64,
    config: &IntegrationConfig,
    ceiling: f64,
) -> Result<FurnaceCurve, NonFinite> {
    curve_with(m, phi_o, config, Some(ceiling))
}

/// [`furnace_curve`] (`ceiling: None`) or [`furnace_curve_below`].
fn curve_with(
    m: &dyn MicrofacetDistribution,
    phi_o: f64,
    config: &IntegrationConfig,
    ceiling: Option<f64>,
) -> Result<FurnaceCurve, NonFinite> {
    debug_assert_eq!(S_PANELS[0], MIN_COS_THETA_O.sqrt());
    let (fine, coarse) = (gauss_legendre(8), gauss_legendre(4));
    // (s, weight of the fine rule, weight of the coarse rule)
    let mut nodes: Vec<(f64, f64, f64)> = vec![(1.0, 0.0, 0.0)];
    for p in S_PANELS.windows(2) {
        let (c, h) = (0.5 * (p[0] + p[1]), 0.5 * (p[1] - p[0]));
        nodes.extend(fine.iter().map(|&(x, w)| (c + h * x, h * w, 0.0)));
        nodes.extend(coarse.iter().map(|&(x, w)| (c + h * x, 0.0, h * w)));
    }
    let full = config.rel_tol;
    let node_tol = |s: f64| match ceiling {
        None => full,
        Some(_) => (full / (4.0 * s * s * s)).clamp(full, MAX_NODE_REL_TOL.max(full)),
    };
    let at = |s: f64, tol: f64| -> Result<FurnacePoint, NonFinite> {
        let theta = (s * s).acos();
        let r = furnace_albedo(m, spherical_direction(theta, phi_o), &config.with_rel_tol(tol))?;
        Ok(FurnacePoint {
            theta_o_deg: theta.to_degrees(),
            phi_o_deg: phi_o.to_degrees(),
            albedo: r.value,
            error_estimate: r.error_estimate,
        })
    };
    let values: Vec<Result<FurnacePoint, NonFinite>> = nodes
        .par_iter()
        .map(|&(s, _, _)| {
            let tol = node_tol(s);
            let p = at(s, tol)?;
            match ceiling {
                Some(c) if tol > full && p.albedo + p.error_estimate > c => at(s, full),
                _ => Ok(p),
            }
        })
        .collect();
    let mut values: Vec<FurnacePoint> = values.into_iter().collect::<Result<_, _>>()?;
    // The largest E is a figure: at the full tolerance.
    if let Some((i, &(s, _, _))) = nodes
        .iter()
        .enumerate()
        .max_by(|a, b| values[a.0].albedo.total_cmp(&values[b.0].albedo))
        .filter(|(_, n)| node_tol(n.0) > full)
    {
        values[i] = at(s, full)?;
    }
    let (mut fine_avg, mut coarse_avg, mut propagated) = (0.0, 0.0, 0.0);
    for (&(s, wf, wc), p) in nodes.iter().zip(&values) {
        let g = 4.0 * p.albedo * s * s * s;
        fine_avg += wf * g;
        coarse_avg += wc * g;
        propagated += (wf + wc) * 4.0 * s * s * s * p.error_estimate;
    }
    let mut points = values;
    points.sort_by(|a, b| a.theta_o_deg.total_cmp(&b.theta_o_deg));
    points.dedup_by(|a, b| a.theta_o_deg == b.theta_o_deg);
    let max = points.iter().copied().max_by(|a, b| a.albedo.total_cmp(&b.albedo));
    let max_albedo = max.map_or(f64::NAN, |p| p.albedo);
    // The remainder below s_min, counted as E at the most grazing node, with an error of its
    // whole bound.
    let tail = MIN_COS_THETA_O * MIN_COS_THETA_O;
    let e_min = points.last().map_or(0.0, |p| p.albedo);
    // Every E to the same tolerance: the largest node error bounds each; loosened nodes:
    // their errors as they weigh on the sums.
    let nodes_error = match ceiling {
        None => points.iter().map(|p| p.error_estimate).fold(0.0, f64::max),
        Some(_) => propagated,
    };
    Ok(FurnaceCurve {
        phi_o_deg: phi_o.to_degrees(),
        average: fine_avg + tail * e_min,
        average_error: (fine_avg - coarse_avg).abs() + nodes_error + tail * max_albedo.abs(),
        max_albedo,
        argmax_theta_o_deg: max.map_or(f64::NAN, |p| p.theta_o_deg),
        points,
    })
}

/// The white-furnace curve of the built-in microfacet model with the given distribution,
/// widths and masking (F = 1): E(θo) and E_avg, for tables and claims.
pub fn microfacet_furnace(
    distribution: Distribution,
    alpha: Alpha,
    masking: Masking,
    phi_o: f64,
    config: &IntegrationConfig,
) -> Result<FurnaceCurve, BrdfError> {
    let m = Microfacet::new(distribution, alpha, masking, Fresnel::One, MicrofacetSampling::Vndf)?;
    furnace_curve(&m, phi_o, config).map_err(|e| BrdfError::Distribution(e.to_string()))
}
