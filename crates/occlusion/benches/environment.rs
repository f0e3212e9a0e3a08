//! The cost of environment lighting per sample, on one thread (target: ≤ 100 ns per environment
//! sample): drawing a direction from a 1024 × 512 latitude–longitude map (two binary searches,
//! the sin θ Jacobian), from the 64 × 32 map of `data/envmaps/` and from the analytic sky, and
//! evaluating the map's pdf and radiance (what MIS adds per BRDF sample) — with, as a baseline in
//! the same run, drawing uniform directions on the sphere from the same numbers.
//!
//! `cargo bench -p occlusion --bench environment`; criterion's throughput is in samples/s.

use std::hint::black_box;
use std::path::PathBuf;

use brdf::warp::sample_uniform_sphere;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use occlusion::Light;
use occlusion::environment::{Sky, files};
use rand::{RngExt, SeedableRng};

const BATCH: usize = 4096;

fn bench(c: &mut Criterion) {
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
    let us: Vec<DVec2> = (0..BATCH).map(|_| DVec2::new(rng.random(), rng.random())).collect();
    let big = Light::Map(Sky::default().to_map(1024, 512).expect("the sky tabulates"));
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/envmaps/sky-64x32.hdr");
    let small = Light::Map(files::read_map(&data).expect("the data map reads"));
    let sky = Light::sky();
    let dirs: Vec<DVec3> = us.iter().map(|&u| sample_uniform_sphere(u)).collect();

    let mut g = c.benchmark_group("environment per sample");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("baseline: uniform sphere direction", |b| {
        b.iter(|| us.iter().map(|&u| sample_uniform_sphere(black_box(u)).x).sum::<f64>())
    });
    for (name, light) in [("map 1024×512", &big), ("map 64×32", &small), ("analytic sky", &sky)] {
        g.bench_function(format!("{name}: sample"), |b| {
            b.iter(|| {
                us.iter().map(|&u| light.sample(black_box(u)).map_or(0.0, |s| s.pdf)).sum::<f64>()
            })
        });
    }
    g.bench_function("map 1024×512: pdf", |b| {
        b.iter(|| dirs.iter().map(|&d| big.pdf(black_box(d))).sum::<f64>())
    });
    g.bench_function("map 1024×512: radiance", |b| {
        b.iter(|| dirs.iter().map(|&d| big.radiance(black_box(d)).0[1]).sum::<f64>())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
