//! The environment samplers draw exactly the density they state: ∫ pdf dω = 1 by adaptive
//! cubature, and a chi-square test of 10⁶ draws against the expected counts integrated from
//! `pdf` (the method of Mitsuba 3's `chi2.py`), for the sky with and without its sun, uniform
//! caps and latitude–longitude maps, the generated `data/envmaps` map included. Each check is
//! also run on a deliberately broken sampler (the classic bugs: a forgotten sin θ Jacobian, the
//! cone drawn uniformly in angle, a density that forgets the sun) and must reject it.
//!
//! (The `verify` crate's generic chi-square will replace the helper below once it is merged.)

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use brdf::Rgb;
use brdf::geometry::{Frame, direction_from_cos_theta};
use glam::{DVec2, DVec3};
use occlusion::Light;
use occlusion::environment::{
    LatLongMap, Sky, SkyParams, UniformCap, direction_to_uv, files, uv_to_direction,
};
use rand::{RngExt, SeedableRng};

/// The cells of a chi-square test: rectangles in chart coordinates (a, b).
enum Chart {
    /// a = φ'/2π about `frame`'s axis (uniform `cols` sectors), b = cos θ' between the given
    /// decreasing edges (from 1 to −1); dω = 2π da db.
    Sphere { frame: Frame, z_edges: Vec<f64>, cols: usize },
    /// The map's own (u, v) with `cols × rows` equal cells; dω = 2π² sin(π v) du dv.
    Map { cols: usize, rows: usize },
}

impl Chart {
    /// Equal-area cells about `axis`; with `cap = (cos δ, k)` the first k rows cover [cos δ, 1]
    /// (a disk of radius δ about the axis), the `rows` others the rest of the sphere.
    fn sphere(axis: DVec3, rows: usize, cols: usize, cap: Option<(f64, usize)>) -> Chart {
        let mut z_edges = vec![1.0];
        let top = match cap {
            Some((cos_delta, k)) => {
                for i in 1..=k {
                    z_edges.push(1.0 - (1.0 - cos_delta) * i as f64 / k as f64);
                }
                cos_delta
            }
            None => 1.0,
        };
        for k in 1..=rows {
            z_edges.push(top - (top + 1.0) * k as f64 / rows as f64);
        }
        Chart::Sphere { frame: Frame::from_axis(axis), z_edges, cols }
    }

    fn rows(&self) -> usize {
        match self {
            Chart::Sphere { z_edges, .. } => z_edges.len() - 1,
            Chart::Map { rows, .. } => *rows,
        }
    }

    fn cols(&self) -> usize {
        match self {
            Chart::Sphere { cols, .. } | Chart::Map { cols, .. } => *cols,
        }
    }

    fn cell_of(&self, dir: DVec3) -> usize {
        let cols = self.cols();
        match self {
            Chart::Sphere { frame, z_edges, .. } => {
                let l = frame.to_frame(dir);
                let z = l.z.clamp(-1.0, 1.0);
                let r = z_edges.iter().skip(1).position(|&e| z >= e).unwrap_or(z_edges.len() - 2);
                let phi = brdf::geometry::azimuth(l);
                let c = ((phi / TAU * cols as f64) as usize).min(cols - 1);
                r * cols + c
            }
            Chart::Map { rows, .. } => {
                let uv = direction_to_uv(dir);
                let c = ((uv.x * cols as f64) as usize).min(cols - 1);
                let r = ((uv.y * *rows as f64) as usize).min(rows - 1);
                r * cols + c
            }
        }
    }

    /// The rectangle (a0, a1, b0, b1) of a cell.
    fn rect(&self, i: usize) -> [f64; 4] {
        let cols = self.cols();
        let (r, c) = (i / cols, i % cols);
        let (a0, a1) = (c as f64 / cols as f64, (c + 1) as f64 / cols as f64);
        match self {
            Chart::Sphere { z_edges, .. } => [a0, a1, z_edges[r + 1], z_edges[r]],
            Chart::Map { rows, .. } => {
                [a0, a1, r as f64 / *rows as f64, (r + 1) as f64 / *rows as f64]
            }
        }
    }

    /// pdf × the Jacobian at chart point (a, b).
    fn density(&self, pdf: &dyn Fn(DVec3) -> f64, a: f64, b: f64) -> f64 {
        match self {
            Chart::Sphere { frame, .. } => {
                TAU * pdf(frame.from_frame(direction_from_cos_theta(b, TAU * a)))
            }
            Chart::Map { .. } => {
                2.0 * PI * PI * (PI * b).sin() * pdf(uv_to_direction(DVec2::new(a, b)))
            }
        }
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1], 4 points.
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
];

fn gauss(f: &dyn Fn(f64, f64) -> f64, r: [f64; 4]) -> f64 {
    let (ha, hb) = (0.5 * (r[1] - r[0]), 0.5 * (r[3] - r[2]));
    let (ma, mb) = (0.5 * (r[0] + r[1]), 0.5 * (r[2] + r[3]));
    let mut s = 0.0;
    for (xa, wa) in GL4 {
        for (xb, wb) in GL4 {
            s += wa * wb * f(ma + ha * xa, mb + hb * xb);
        }
    }
    s * ha * hb
}

/// Adaptive cubature over a rectangle: accept when the 4×4 Gauss rule and the sum over the four
/// quarters agree to `tol`, else recurse (to depth 9: a jump along a curve that cuts a cell is
/// then resolved to 1/512 of the cell).
fn cubature(f: &dyn Fn(f64, f64) -> f64, r: [f64; 4], whole: f64, tol: f64, depth: u32) -> f64 {
    let (ma, mb) = (0.5 * (r[0] + r[1]), 0.5 * (r[2] + r[3]));
    let quarters =
        [[r[0], ma, r[2], mb], [ma, r[1], r[2], mb], [r[0], ma, mb, r[3]], [ma, r[1], mb, r[3]]];
    let parts: Vec<f64> = quarters.iter().map(|q| gauss(f, *q)).collect();
    let sum: f64 = parts.iter().sum();
    if depth >= 9 || (depth >= 1 && (sum - whole).abs() <= tol) {
        return sum;
    }
    quarters.iter().zip(&parts).map(|(q, &w)| cubature(f, *q, w, 0.25 * tol, depth + 1)).sum()
}

/// ∫ pdf over each cell, to an absolute tolerance of 1 % of the count's statistical fluctuation
/// √E per cell (so it tightens with the number of samples): an error δ per cell adds about
/// δ²/E ≤ 10⁻⁴ per cell to the statistic, far below its spread √(2 dof).
fn cell_probabilities(chart: &Chart, pdf: &dyn Fn(DVec3) -> f64, samples: f64) -> Vec<f64> {
    let f = |a: f64, b: f64| chart.density(pdf, a, b);
    (0..chart.rows() * chart.cols())
        .map(|i| {
            let r = chart.rect(i);
            let whole = gauss(&f, r);
            let tol = 1e-2 * (samples * whole.abs()).max(1.0).sqrt() / samples;
            cubature(&f, r, whole, tol, 0)
        })
        .collect()
}

/// The outcome of a chi-square test.
#[derive(Debug)]
#[allow(dead_code)] // `statistic` and `dof` are printed on failure
struct Chi2 {
    /// ∫ pdf over the sphere.
    integral: f64,
    statistic: f64,
    dof: usize,
    /// The Wilson–Hilferty normal deviate of the statistic (≈ N(0, 1) for a correct sampler).
    z: f64,
    /// Draws that returned None or a direction whose cell has probability 0.
    impossible: u64,
}

impl Chi2 {
    /// One-sided α ≈ 1e-4, no impossible draw, and ∫ pdf = 1 within `tol`.
    fn passed(&self, tol: f64) -> bool {
        self.z < 3.72 && self.impossible == 0 && (self.integral - 1.0).abs() < tol
    }
}

/// ∫ pdf tolerance where the cells are aligned with every discontinuity of the pdf: the
/// cubature is then exact for these piecewise-polynomial densities.
const ALIGNED: f64 = 1e-9;
/// ∫ pdf tolerance where a jump along a smooth curve (the horizon) cuts cells: the cubature's
/// own accuracy there (it resolves the jump to 1/512 of a cell).
const CUT: f64 = 1e-4;

const SAMPLES: u64 = 1_000_000;

/// The counts per cell of SAMPLES draws, and the number of draws that gave no direction.
fn histogram(chart: &Chart, sample: &dyn Fn(DVec2) -> Option<DVec3>, seed: u64) -> (Vec<u64>, u64) {
    let mut observed = vec![0u64; chart.rows() * chart.cols()];
    let mut none = 0u64;
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    for _ in 0..SAMPLES {
        match sample(DVec2::new(rng.random(), rng.random())) {
            Some(d) if d.is_finite() => observed[chart.cell_of(d)] += 1,
            _ => none += 1,
        }
    }
    (observed, none)
}

fn chi2(
    chart: &Chart,
    sample: &dyn Fn(DVec2) -> Option<DVec3>,
    pdf: &dyn Fn(DVec3) -> f64,
    seed: u64,
) -> Chi2 {
    chi2_of(chart, &histogram(chart, sample, seed), pdf)
}

/// The test of a histogram against `pdf`.
fn chi2_of(chart: &Chart, (observed, none): &(Vec<u64>, u64), pdf: &dyn Fn(DVec3) -> f64) -> Chi2 {
    let none = *none;
    let n = SAMPLES as f64;
    let probs = cell_probabilities(chart, pdf, n);
    let integral: f64 = probs.iter().sum();
    let mut impossible = none;
    let mut bins: Vec<(f64, f64)> = Vec::new();
    let (mut pooled_e, mut pooled_o) = (0.0, 0.0);
    for (p, &o) in probs.iter().zip(observed.iter()) {
        let e = p * n;
        if e <= 0.0 {
            impossible += o;
        } else if e < 5.0 {
            pooled_e += e;
            pooled_o += o as f64;
        } else {
            bins.push((o as f64, e));
        }
    }
    if pooled_e > 0.0 {
        bins.push((pooled_o, pooled_e));
    }
    let statistic: f64 = bins.iter().map(|(o, e)| (o - e).powi(2) / e).sum();
    let k = (bins.len() - 1) as f64;
    let z = ((statistic / k).cbrt() - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    let r = Chi2 { integral, statistic, dof: bins.len() - 1, z, impossible };
    eprintln!(
        "χ² = {statistic:.1}, dof = {}, z = {z:+.2}, ∫ pdf − 1 = {:+.1e}",
        r.dof,
        integral - 1.0
    );
    r
}

fn light_chi2(light: &Light, chart: &Chart, seed: u64) -> Chi2 {
    chi2(chart, &|u| light.sample(u).map(|s| s.dir), &|d| light.pdf(d), seed)
}

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data")
}

/// A map with a wide dynamic range, a bright spot near the pole and black pixels.
fn contrasted_map() -> LatLongMap {
    let (w, h) = (48, 24);
    let pixels = (0..w * h)
        .map(|i| {
            let (c, r) = (i % w, i / w);
            if r == 1 && c == 7 {
                [500.0, 300.0, 100.0]
            } else if (c + r) % 5 == 0 {
                [0.0; 3]
            } else {
                [(c % 7) as f32 * 0.3, 0.1 * r as f32, 1.0]
            }
        })
        .collect();
    LatLongMap::new(w, h, pixels, "contrasted").unwrap()
}

#[test]
fn map_samplers_pass_the_chi_square_test_and_a_missing_jacobian_fails() {
    let maps =
        [contrasted_map(), files::read_map(&data_dir().join("envmaps/sky-64x32.hdr")).unwrap()];
    for (k, map) in maps.iter().enumerate() {
        let light = Light::Map(map.clone());
        // Cells aligned with the map's pixels (2 × 2 per pixel), and equal-area cells in
        // (cos θ, φ) that cut across them.
        let aligned = Chart::Map { cols: 2 * map.width(), rows: 2 * map.height() };
        let draws = histogram(&aligned, &|u| light.sample(u).map(|s| s.dir), 10 + k as u64);
        let r = chi2_of(&aligned, &draws, &|d| light.pdf(d));
        assert!(r.passed(ALIGNED), "{}: {r:?}", map.name());
        // The density, not only the sampler: the same draws against a pdf without the sin θ
        // Jacobian (p(u,v)/2π² instead of p(u,v)/(2π² sin θ)).
        let broken = chi2_of(&aligned, &draws, &|d| light.pdf(d) * d.x.hypot(d.y));
        assert!(
            !broken.passed(CUT),
            "{}: the missing Jacobian went unnoticed: {broken:?}",
            map.name()
        );
        assert!((broken.integral - 1.0).abs() > 0.1, "{broken:?}");
    }
    // Cells that cut across the pixels (equal-area in cos θ, 3 × 3 per 4 × 4 pixels of a
    // 16 × 8 map): the pdf jumps inside them and the cubature must find the edges. Its ∫ pdf is
    // then good to the cubature's 1e-3 only (the aligned test above checks it to 1e-9), so the
    // verdict here is the chi-square's alone.
    let coarse = LatLongMap::tabulate(16, 8, 2, "coarse", |d| {
        Rgb::new(1.0 + d.x, 0.2 + d.z * d.z, 0.5 + 0.5 * d.y).map(|c| c.max(0.0))
    })
    .unwrap();
    let r = light_chi2(&Light::Map(coarse), &Chart::sphere(DVec3::Z, 6, 12, None), 3);
    assert!(r.passed(f64::INFINITY), "{r:?}");
}

#[test]
fn sky_samplers_pass_the_chi_square_test_and_a_density_without_the_sun_fails() {
    // The default sky: cells about the sun, the first row its disk (0.5°), so that no cell
    // holds part of the disk; the horizon cuts across the cells.
    let sky = Sky::default();
    let light = Light::Sky(sky.clone());
    let chart = Chart::sphere(sky.sun_direction(), 30, 60, Some((sky.sun_cos_radius(), 3)));
    let draws = histogram(&chart, &|u| light.sample(u).map(|s| s.dir), 1);
    let r = chi2_of(&chart, &draws, &|d| light.pdf(d));
    assert!(r.passed(CUT), "{r:?}");
    // A smooth sky (no sun), a large sun low on the horizon (its disk crosses it), and a
    // black ground.
    for params in [
        SkyParams { sun_irradiance: Rgb::ZERO, ..SkyParams::default() },
        SkyParams { sun_radius: 12.0, sun_elevation: 5.0, ..SkyParams::default() },
        SkyParams { ground: Rgb::ZERO, sun_elevation: 80.0, ..SkyParams::default() },
    ] {
        let sky = Sky::new(params).unwrap();
        let chart = Chart::sphere(sky.sun_direction(), 30, 60, Some((sky.sun_cos_radius(), 3)));
        let r = light_chi2(&Light::Sky(sky), &chart, 2);
        assert!(r.passed(CUT), "{params:?}: {r:?}");
    }
    // A density that forgets the sun (the sampler draws it half the time).
    let pdf_without_sun = |d: DVec3| {
        let base = if d.z > 0.0 {
            let p = sky.params();
            (p.horizon + (p.zenith - p.horizon) * d.z).luminance()
        } else {
            sky.params().ground.luminance()
        };
        let with_sun = sky.pdf(d);
        if d.dot(sky.sun_direction()) >= sky.sun_cos_radius() {
            with_sun * base / sky.radiance(d).luminance()
        } else {
            with_sun
        }
    };
    let broken = chi2_of(&chart, &draws, &pdf_without_sun);
    assert!(!broken.passed(CUT), "{broken:?}");
}

#[test]
fn cap_samplers_pass_the_chi_square_test_and_a_cone_uniform_in_angle_fails() {
    for (axis, half) in [(DVec3::Z, 90.0), (DVec3::new(1.0, 2.0, -0.5), 20.0), (DVec3::X, 180.0)] {
        let cap = UniformCap::new(Rgb::ONE, axis, half).unwrap();
        let cos_max = if half == 90.0 { 0.0 } else { half.to_radians().cos() };
        let chart =
            Chart::sphere(axis.normalize(), 20, 40, (half < 180.0).then_some((cos_max, 10)));
        let r = light_chi2(&Light::Cap(cap.clone()), &chart, 4);
        assert!(r.passed(ALIGNED), "{half}°: {r:?}");
    }
    // The classic bug: α uniform in [0, α_max] instead of cos α uniform, with the cone's pdf.
    let cap = UniformCap::new(Rgb::ONE, DVec3::Z, 40.0).unwrap();
    let alpha_max = 40f64.to_radians();
    let chart = Chart::sphere(DVec3::Z, 20, 40, Some((alpha_max.cos(), 10)));
    let broken = chi2(
        &chart,
        &|u: DVec2| Some(brdf::geometry::spherical_direction(u.x * alpha_max, TAU * u.y)),
        &|d| cap.pdf(d),
        5,
    );
    assert!(!broken.passed(CUT), "{broken:?}");
    assert!((broken.integral - 1.0).abs() < ALIGNED, "the pdf itself is right: {broken:?}");
}
