//! The environment samplers through the `verify` crate's chi-square test — the project's check
//! of every sampler (equal-area cells on the sphere, expected counts by adaptive
//! Clenshaw–Curtis, Šidák-corrected p-value) — as a second, independent implementation next to
//! the occlusion crate's own map-aligned test (`crates/occlusion/tests/environment_sampling.rs`).
//!
//! `verify::chi2::chi2_test` takes a distribution through the [`Brdf`] interface (`sample` and
//! `pdf`, Mitsuba's "sample function and pdf"); a light is such a distribution over the whole
//! sphere, whatever `wo`, so a thin adapter is all it takes.
//!
//! A latitude–longitude map's density, p(u, v)/(2π² sin θ), jumps at every pixel edge and grows
//! as 1/sin θ towards the poles (integrably: it is the map's Jacobian). On its own, `verify`'s
//! adaptive engine integrated the expected counts of the first and last bands in cos θ, where
//! that singularity sits on the band's edge, about 30 % too high (row 0 of its 50 bands: 119.7
//! expected per cell for the generated sky map against 91.3 by an exact integration in the
//! map's own coordinates; 88 observed) and rejected a correct sampler (p ≈ 5e-13). The adapter
//! therefore gives the map's pixel edges as its [`Brdf::pdf_grid`]: `verify` then cuts every
//! cell along them and integrates each piece in (θ, φ) with the Jacobian sin θ, where the
//! map's density × sin θ is constant — exact, and a tenth of the time. The edges below the
//! horizon are given too: the chi-square's cells use them (its lower-hemisphere cells are
//! cut like the upper ones), while ∫ pdf over the sphere uses the grid above the horizon only
//! (below it, the adaptive engine).

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use brdf::{Brdf, BrdfSample, IncidentGrid, LobeHint, Rgb};
use glam::{DVec2, DVec3};
use occlusion::Light;
use occlusion::environment::{LatLongMap, Sky, SkyParams, UniformCap, files};
use verify::chi2::{Chi2Config, chi2_test};

/// A light as a distribution of directions over the sphere, for `verify`.
struct AsDistribution {
    light: Light,
    /// A bug put into `pdf`, to see it rejected.
    bug: Bug,
}

/// Bugs for the adapter's `pdf`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bug {
    None,
    /// A map's density without the sin θ Jacobian: p(u,v)/2π².
    NoJacobian,
    /// The sky's density without its sun (which the sampler draws half the time).
    NoSun,
}

impl Brdf for AsDistribution {
    fn name(&self) -> String {
        self.light.name()
    }

    fn eval(&self, wi: DVec3, _wo: DVec3) -> Rgb {
        self.light.radiance(wi)
    }

    fn sample(&self, _wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        let s = self.light.sample(u)?;
        Some(BrdfSample { wi: s.dir, pdf: s.pdf, weight: s.radiance / s.pdf })
    }

    fn pdf(&self, wi: DVec3, _wo: DVec3) -> f64 {
        let p = self.light.pdf(wi);
        match (self.bug, &self.light) {
            (Bug::NoJacobian, _) => p * wi.x.hypot(wi.y),
            (Bug::NoSun, Light::Sky(s)) => {
                p * s.dome_radiance(wi).luminance() / s.radiance(wi).luminance()
            }
            _ => p,
        }
    }

    /// A map's pixel edges (see the module docs), rows θ = πr/H and columns φ = 2πc/W.
    fn pdf_grid(&self, _wo: DVec3) -> Option<IncidentGrid> {
        match &self.light {
            Light::Map(m) => {
                let (w, h) = (m.width(), m.height());
                Some(IncidentGrid {
                    theta: (1..h).map(|r| PI * r as f64 / h as f64).collect(),
                    phi: (1..w).map(|c| TAU * c as f64 / w as f64).collect(),
                })
            }
            _ => None,
        }
    }

    /// The sun, for the integration engine's panels.
    fn lobe(&self, _wo: DVec3) -> Option<LobeHint> {
        match &self.light {
            Light::Sky(s) => Some(LobeHint {
                axis: s.sun_direction(),
                width: s.params().sun_radius.to_radians(),
            }),
            Light::Cap(c) if c.half_angle() < 90.0 => {
                Some(LobeHint { axis: c.axis(), width: c.half_angle().to_radians() })
            }
            _ => None,
        }
    }
}

fn check(light: Light, bug: Bug) -> verify::chi2::Chi2Outcome {
    let d = AsDistribution { light, bug };
    let config = Chi2Config { tests: 6, ..Chi2Config::default() };
    let r = chi2_test(&d, DVec3::Z, &config);
    if !r.passed && bug == Bug::None {
        // The cells that weigh most in the statistic, for a person to look at.
        let mut worst: Vec<(f64, usize)> = (r.observed.iter().zip(&r.expected))
            .enumerate()
            .map(|(i, (o, e))| ((o - e).powi(2) / e.max(1e-300), i))
            .collect();
        worst.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (c, i) in worst.iter().take(5) {
            eprintln!(
                "  cell {i} (row {}, col {}): observed {}, expected {:.2}, (O − E)²/E = {c:.1}",
                i / r.cols,
                i % r.cols,
                r.observed[*i],
                r.expected[*i]
            );
        }
    }
    eprintln!(
        "{}{}: p = {:.3e}, χ² = {:.1}, dof = {}, ∫pdf = {:.9}, passed = {}{}",
        d.name(),
        match bug {
            Bug::None => "",
            Bug::NoJacobian => " (pdf without sin θ)",
            Bug::NoSun => " (pdf without the sun)",
        },
        r.p_value,
        r.statistic,
        r.dof,
        r.pdf_integral,
        r.passed,
        r.reason.as_deref().map(|m| format!(" ({m})")).unwrap_or_default()
    );
    r
}

/// The map with its first and last rows black.
fn without_poles(m: &LatLongMap) -> LatLongMap {
    let (w, h) = (m.width(), m.height());
    let pixels = (m.pixels().iter().enumerate())
        .map(|(i, p)| if i < w || i >= w * (h - 1) { [0.0; 3] } else { *p })
        .collect();
    LatLongMap::new(w, h, pixels, &format!("{} without its polar rows", m.origin())).unwrap()
}

fn data_map() -> LatLongMap {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/envmaps/sky-64x32.hdr");
    files::read_map(&p).expect("the data map reads")
}

/// The light passes the test (one test per light, so that each stays short).
fn passes(light: Light) {
    let name = light.name();
    let r = check(light, Bug::None);
    assert!(r.passed, "{name}: p = {}", r.p_value);
}

#[test]
fn the_data_map_sampler_passes_verify_s_chi_square_test() {
    // Lit polar rows (the density's 1/sin θ singularity), and black ones (rows the sampler
    // must never draw).
    passes(Light::Map(data_map()));
    passes(Light::Map(without_poles(&data_map())));
}

#[test]
fn the_sky_sampler_passes_verify_s_chi_square_test() {
    passes(Light::sky());
}

#[test]
fn the_smooth_sky_sampler_passes_verify_s_chi_square_test() {
    let smooth = SkyParams { sun_irradiance: Rgb::ZERO, ..SkyParams::default() };
    passes(Light::Sky(Sky::new(smooth).unwrap()));
}

#[test]
fn a_big_sun_s_sampler_passes_verify_s_chi_square_test() {
    let big_sun = SkyParams { sun_radius: 8.0, ..SkyParams::default() };
    passes(Light::Sky(Sky::new(big_sun).unwrap()));
}

#[test]
fn cap_samplers_pass_verify_s_chi_square_test() {
    passes(Light::Cap(UniformCap::new(Rgb::ONE, DVec3::new(1.0, 0.5, 0.2), 25.0).unwrap()));
    passes(Light::Cap(UniformCap::new(Rgb::ONE, DVec3::Z, 90.0).unwrap()));
}

#[test]
fn verify_s_chi_square_rejects_a_map_pdf_without_its_jacobian() {
    let r = check(Light::Map(data_map()), Bug::NoJacobian);
    assert!(!r.passed, "{r:?}");
}

#[test]
fn verify_s_chi_square_rejects_a_sky_pdf_without_its_sun() {
    let r = check(Light::sky(), Bug::NoSun);
    assert!(!r.passed, "{r:?}");
}
