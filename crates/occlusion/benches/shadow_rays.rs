//! Shadow rays per second, on every core (rayon), for the built-in analytic scene and for two
//! procedural meshes of 51 200 triangles — a torus with rays leaving its own surface (the AO
//! case) and a height field with rays leaving the ground (grazing rays that skim the surface, a
//! hard case) — with a baseline that only draws the directions.
//!
//! `cargo bench -p occlusion --bench shadow_rays`; the throughput criterion prints is in rays/s.

use std::hint::black_box;

use brdf::warp::sample_cosine_hemisphere;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use occlusion::Scene;
use occlusion::mesh::TriangleMesh;
use occlusion::shapes::Ray;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

const RAYS: usize = 1 << 18;

/// Rays leaving random points of the ground z = h(x, y) in cosine-distributed directions.
fn ground_rays(height: impl Fn(f64, f64) -> f64) -> Vec<Ray> {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    (0..RAYS)
        .map(|_| {
            let (x, y) = (rng.random::<f64>() * 6.0 - 3.0, rng.random::<f64>() * 6.0 - 3.0);
            let dir = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
            Ray::new(DVec3::new(x, y, height(x, y) + 1e-3), dir)
        })
        .collect()
}

/// A 160 × 160 height field over [−4, 4]² (51 200 triangles): rolling hills.
fn terrain_height(x: f64, y: f64) -> f64 {
    0.35 * (1.3 * x).sin() * (0.9 * y).cos() + 0.15 * (2.7 * x + 1.1 * y).sin()
}

fn terrain() -> TriangleMesh {
    let n = 160;
    let p = |i: usize, j: usize| {
        let (x, y) = (-4.0 + 8.0 * i as f64 / n as f64, -4.0 + 8.0 * j as f64 / n as f64);
        DVec3::new(x, y, terrain_height(x, y))
    };
    let mut tris = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for j in 0..n {
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    TriangleMesh::new(&tris).expect("the terrain is a valid mesh")
}

/// A 320 × 80 torus (R = 1, r = 0.35; 51 200 triangles) and rays leaving the centroids of its
/// triangles, in order, in cosine-distributed directions about the outward normal.
fn torus_and_rays() -> (TriangleMesh, Vec<Ray>) {
    let (nu, nv) = (320, 80);
    let p = |i: usize, j: usize| {
        let u = std::f64::consts::TAU * i as f64 / nu as f64;
        let v = std::f64::consts::TAU * j as f64 / nv as f64;
        DVec3::new(
            (1.0 + 0.35 * v.cos()) * u.cos(),
            (1.0 + 0.35 * v.cos()) * u.sin(),
            0.35 * v.sin(),
        )
    };
    let mut tris = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            tris.push([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            tris.push([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
    let rays = (0..RAYS)
        .map(|k| {
            // In surface order, as a renderer's neighbouring pixels would shoot them.
            let t = &tris[k * tris.len() / RAYS];
            let c = (t[0] + t[1] + t[2]) / 3.0;
            let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
            let outward = c - DVec3::new(c.x, c.y, 0.0).normalize();
            let n = if n.dot(outward) < 0.0 { -n } else { n };
            let local = sample_cosine_hemisphere(DVec2::new(rng.random(), rng.random()));
            Ray::new(c + 1e-4 * n, brdf::geometry::Frame::from_axis(n).from_frame(local))
        })
        .collect();
    (TriangleMesh::new(&tris).expect("the torus is a valid mesh"), rays)
}

fn count_parallel(rays: &[Ray], occluded: impl Fn(&Ray) -> bool + Sync) -> usize {
    rays.par_chunks(4096).map(|c| c.iter().filter(|r| occluded(r)).count()).sum()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("shadow_rays");
    g.throughput(Throughput::Elements(RAYS as u64));
    g.sample_size(20);

    let scene = Scene::builtin("sphere-over-plane").expect("built-in scene");
    let rays = ground_rays(|_, _| 0.0);
    g.bench_function("analytic sphere-over-plane", |b| {
        b.iter(|| black_box(count_parallel(&rays, |r| scene.occluded(r))))
    });

    let (torus, torus_rays) = torus_and_rays();
    assert!(torus.len() >= 50_000);
    g.bench_function("mesh torus 51200 triangles, rays from its surface", |b| {
        b.iter(|| black_box(count_parallel(&torus_rays, |r| torus.hits(r))))
    });

    let mesh = terrain();
    assert!(mesh.len() >= 50_000);
    let mesh_rays = ground_rays(terrain_height);
    g.bench_function("mesh terrain 51200 triangles, rays from the ground", |b| {
        b.iter(|| black_box(count_parallel(&mesh_rays, |r| mesh.hits(r))))
    });

    // Baseline: drawing the same number of cosine-distributed directions, no ray cast.
    g.bench_function("baseline: draw directions only", |b| {
        b.iter(|| {
            let n: f64 = (0..RAYS as u64)
                .into_par_iter()
                .map(|i| {
                    let u = DVec2::new((i as f64 + 0.5) / RAYS as f64, (i as f64 * 0.618).fract());
                    sample_cosine_hemisphere(u).z
                })
                .sum();
            black_box(n)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
