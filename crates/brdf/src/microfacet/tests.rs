//! The distributions against their definitions, by methods that do not use the formulas under
//! test: normalization and the projected-area identity by a midpoint rule, every sampler's
//! density by a finite-difference Jacobian of its map, and the inverses.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DVec2, DVec3};

use super::*;
use crate::geometry::{direction_from_cos_theta, spherical_direction};

fn ndfs() -> Vec<Ndf> {
    let mut v = Vec::new();
    for family in [Distribution::Ggx, Distribution::Beckmann] {
        for (x, y) in [(1.0, 1.0), (0.5, 0.5), (0.3, 0.6), (0.1, 0.1), (0.8, 0.2)] {
            v.push(Ndf::new("test", family, x, y).unwrap());
        }
    }
    v
}

/// ∫ g over the upper hemisphere by the midpoint rule in (θ, φ) with sin θ, the θ nodes
/// graded towards the pole (θ = (π/2) s², s uniform) where narrow distributions live.
fn hemisphere_midpoint(g: impl Fn(DVec3) -> f64, m: usize, k: usize) -> f64 {
    let mut sum = 0.0;
    for i in 0..m {
        let s = (i as f64 + 0.5) / m as f64;
        let theta = 0.5 * PI * s * s;
        let jac = 0.5 * PI * 2.0 * s / m as f64 * theta.sin();
        for j in 0..k {
            let phi = TAU * (j as f64 + 0.5) / k as f64;
            sum += g(spherical_direction(theta, phi)) * jac * TAU / k as f64;
        }
    }
    sum
}

#[test]
fn every_distribution_is_normalized() {
    for n in ndfs() {
        let i = hemisphere_midpoint(|h| n.d(h) * h.z, 800, 400);
        assert!((i - 1.0).abs() < 1e-5, "{}: {i}", n.describe());
    }
}

/// The projected-area identity ∫ G1(wo) max(0, wo·h) D(h) dωh = cos θo checks Λ against D.
#[test]
fn smith_lambda_satisfies_the_projected_area_identity() {
    for n in ndfs() {
        for (t, p) in [(0.0, 0.0), (0.7, 0.3), (1.3, 2.0), (1.5, 4.0)] {
            let wo = spherical_direction(t, p);
            let i = hemisphere_midpoint(|h| wo.dot(h).max(0.0) * n.d(h), 800, 800)
                / (1.0 + n.lambda(wo));
            assert!((i - wo.z).abs() < 2e-5, "{} θo = {t}: {i} vs {}", n.describe(), wo.z);
        }
    }
}

/// The density of a map u → direction, from the area its central differences span.
fn jacobian_density(map: impl Fn(DVec2) -> DVec3, u: DVec2) -> f64 {
    let e = 1e-6;
    let dx = map(u + DVec2::new(e, 0.0)) - map(u - DVec2::new(e, 0.0));
    let dy = map(u + DVec2::new(0.0, e)) - map(u - DVec2::new(0.0, e));
    4.0 * e * e / dx.cross(dy).length()
}

fn interior_points() -> Vec<DVec2> {
    (0..60).map(|i| DVec2::new((i as f64 + 0.5) / 60.0, (i as f64 * 0.618_034).fract())).collect()
}

#[test]
fn ndf_sampling_has_density_d_cos_and_inverts() {
    for n in ndfs() {
        for u in interior_points() {
            if u.x > 0.97 {
                continue; // slopes beyond 6α: the finite difference loses its digits
            }
            let h = n.sample_normal(u);
            let pdf = jacobian_density(|u| n.sample_normal(u), u);
            let expected = n.d(h) * h.z;
            assert!((pdf / expected - 1.0).abs() < 1e-5, "{} {u}: {pdf} {expected}", n.describe());
            let back = n.invert_normal(h);
            let dy = (back.y - u.y).abs();
            assert!((back.x - u.x).abs() < 1e-10 && dy.min(1.0 - dy) < 1e-9, "{u} {back}");
        }
    }
}

#[test]
fn visible_normal_samplers_have_density_d_wo_and_invert() {
    for n in ndfs() {
        let samplers: &[VisibleNormalSampler] = match n {
            Ndf::Ggx(_) => &[VisibleNormalSampler::Heitz2018, VisibleNormalSampler::SphericalCap],
            Ndf::Beckmann(_) => &[VisibleNormalSampler::HeitzDeon2014],
        };
        for &s in samplers {
            assert!(n.supports(s));
            for (t, p) in [(0.0, 0.0), (0.6, 0.4), (1.2, 2.5), (1.55, 5.0)] {
                let wo = spherical_direction(t, p);
                for u in interior_points() {
                    if !(0.02..0.98).contains(&u.x) || !(0.02..0.98).contains(&u.y) {
                        continue;
                    }
                    let h = n.sample_visible_normal(s, wo, u);
                    assert!(h.z > 0.0 && wo.dot(h) > 0.0, "{} {s:?} {u}", n.describe());
                    let pdf = jacobian_density(|u| n.sample_visible_normal(s, wo, u), u);
                    let expected = n.visible_normal_pdf(wo, h);
                    assert!(
                        (pdf / expected - 1.0).abs() < 1e-4,
                        "{} {s:?} θo = {t} {u}: {pdf} vs {expected}",
                        n.describe()
                    );
                    let back = n.invert_visible_normal(s, wo, h);
                    let (dx, dy) = ((back.x - u.x).abs(), (back.y - u.y).abs());
                    assert!(
                        dx.min(1.0 - dx) < 1e-8 && dy.min(1.0 - dy) < 1e-8,
                        "{} {s:?} θo = {t}: {u} -> {back}",
                        n.describe()
                    );
                }
            }
        }
    }
    let ggx = Ndf::new("test", Distribution::Ggx, 0.5, 0.5).unwrap();
    assert!(!ggx.supports(VisibleNormalSampler::HeitzDeon2014));
    let beckmann = Ndf::new("test", Distribution::Beckmann, 0.5, 0.5).unwrap();
    assert!(!beckmann.supports(VisibleNormalSampler::SphericalCap));
}

/// The batch of visible normals is the scalar draw bit for bit, for every distribution and
/// sampler, at the pole, mid-hemisphere and grazing `wo`, over uniforms that mix lanes that
/// stop at different iterations of Beckmann's slope inversion (the ends of [0, 1), values
/// near the cut-off); and through a model's [`VisibleNormals`] sampler, below the horizon too.
#[test]
fn visible_normal_batches_are_the_scalar_draws() {
    let mut u: crate::batch::Uniforms = (0..1023)
        .map(|i| {
            let i = i as f64;
            DVec2::new((0.5 + i * 0.754_877_666_246_692_7).fract(), (i * 0.569_840_29).fract())
        })
        .collect();
    for p in [(0.0, 0.0), (1e-300, 0.5), (1.0 - f64::EPSILON / 2.0, 0.3), (0.999_999, 1e-12)] {
        u.push(DVec2::new(p.0, p.1));
    }
    let mut out = crate::batch::Directions::default();
    let mut compared = 0;
    for n in ndfs() {
        let samplers: &[VisibleNormalSampler] = match n {
            Ndf::Ggx(_) => &[VisibleNormalSampler::Heitz2018, VisibleNormalSampler::SphericalCap],
            Ndf::Beckmann(_) => &[VisibleNormalSampler::HeitzDeon2014],
        };
        for &s in samplers {
            for (t, p) in [(0.0, 0.0), (0.6, 0.4), (1.2, 2.5), (FRAC_PI_2 - 1e-6, 5.0)] {
                let wo = spherical_direction(t, p);
                n.sample_visible_normals_many(s, wo, &u, &mut out);
                assert_eq!(out.len(), u.len());
                for i in 0..u.len() {
                    let scalar = n.sample_visible_normal(s, wo, u.get(i)).to_array();
                    let batch = out.get(i).to_array();
                    assert_eq!(
                        batch.map(f64::to_bits),
                        scalar.map(f64::to_bits),
                        "{} {s:?} θo = {t}, u = {}",
                        n.describe(),
                        u.get(i)
                    );
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, 15 * 4 * 1027);
    let model = crate::models::Microfacet::new(
        Distribution::Beckmann,
        Alpha::Anisotropic(0.05, 0.2),
        Masking::HeightCorrelated,
        crate::models::Fresnel::One,
        crate::models::MicrofacetSampling::Vndf,
    )
    .unwrap();
    let mut draws = crate::batch::DirectionDraws::default();
    for wo in [spherical_direction(0.7, 1.1), spherical_direction(1.9, 0.0)] {
        let sampler = VisibleNormals { microfacets: &model, wo };
        sampler.sample_many(&u, &mut draws);
        for i in 0..u.len() {
            let scalar = sampler.sample(u.get(i)).map(|h| h.to_array().map(f64::to_bits));
            assert_eq!(draws.get(i).map(|h| h.to_array().map(f64::to_bits)), scalar, "wo {wo}");
        }
    }
}

/// Closed forms at hand-computable points.
#[test]
fn closed_forms_at_simple_points() {
    // GGX, α = 1: D = 1/(π (x² + y² + z²)²) = 1/π on the whole hemisphere.
    let g = Ndf::new("test", Distribution::Ggx, 1.0, 1.0).unwrap();
    let h = direction_from_cos_theta(0.3, 1.0);
    assert!((g.d(h) - 1.0 / PI).abs() < 1e-15);
    // Λ_GGX at 45° with α = 1: (−1 + √2)/2.
    let w = spherical_direction(PI / 4.0, 0.0);
    assert!((g.lambda(w) - (2f64.sqrt() - 1.0) / 2.0).abs() < 1e-15);
    // Beckmann at a = 1 (45°, α = 1): (erf 1 − 1)/2 + e⁻¹/(2√π) = 0.0251272708300061…
    // (mpmath, 30 digits), with erf(1) = 0.8427007929497149.
    let b = Ndf::new("test", Distribution::Beckmann, 1.0, 1.0).unwrap();
    let expected = (0.842_700_792_949_714_9 - 1.0) / 2.0 + (-1f64).exp() / (2.0 * PI.sqrt());
    assert!((b.lambda(w) - expected).abs() < 1e-15, "{} vs {expected}", b.lambda(w));
    // Anisotropic widths act along x and y: Λ along x sees αx only.
    let a = Ndf::new("test", Distribution::Ggx, 0.2, 0.8).unwrap();
    let iso = Ndf::new("test", Distribution::Ggx, 0.2, 0.2).unwrap();
    assert_eq!(a.lambda(w), iso.lambda(w));
    assert_eq!(a.lambda(DVec3::Z), 0.0);
    assert_eq!(a.lambda(DVec3::new(1.0, 0.0, 0.0)), f64::INFINITY);
}

#[test]
fn invalid_widths_name_the_field() {
    let e = Ndf::new("Microfacet", Distribution::Ggx, f64::NAN, f64::NAN).unwrap_err();
    assert_eq!(e.to_string(), "Microfacet: `alpha` = NaN: must be finite and > 0");
    let e = Ndf::new("Microfacet", Distribution::Ggx, 0.3, -0.1).unwrap_err();
    assert!(e.to_string().starts_with("Microfacet: `alpha.1` = -0.1"), "{e}");
    assert!(Ndf::new("Microfacet", Distribution::Beckmann, 0.0, 0.0).is_err());
    assert!(Ndf::new("Microfacet", Distribution::Beckmann, f64::INFINITY, 1.0).is_err());
}
