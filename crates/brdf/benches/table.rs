//! Criterion benchmarks of the tabulated model: eval, sample and pdf at realistic resolutions,
//! next to the analytic Phong model they were tabulated from (the baseline of the same run).
//!
//! Targets (issue 2, on the project's 2-core machine): table eval ≤ 80 ns, sample ≤ 150 ns.
//! Run with `cargo bench -p brdf --bench table`.

use std::hint::black_box;

use brdf::models::table::{Layout, Table};
use brdf::warp::sample_uniform_hemisphere;
use brdf::{Brdf, Phong, PhongNormalization, Rgb};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};

/// 1024 random pairs of directions and uniform numbers, cycled through by every benchmark so
/// that branch prediction and caches see varied inputs.
struct Inputs {
    wi: Vec<DVec3>,
    wo: Vec<DVec3>,
    u: Vec<DVec2>,
}

impl Inputs {
    fn new() -> Inputs {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(2024);
        let mut u = || DVec2::new(rng.random(), rng.random());
        let n = 1024;
        let wi = (0..n).map(|_| sample_uniform_hemisphere(u())).collect();
        let wo = (0..n).map(|_| sample_uniform_hemisphere(u())).collect();
        let u = (0..n).map(|_| u()).collect();
        Inputs { wi, wo, u }
    }
}

fn bench_model(c: &mut Criterion, label: &str, model: &dyn Brdf, inputs: &Inputs) {
    let n = inputs.wi.len();
    let mut group = c.benchmark_group(label);
    let mut k = 0;
    group.bench_function("eval", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(model.eval(black_box(inputs.wi[k]), black_box(inputs.wo[k])))
        })
    });
    group.bench_function("sample", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(model.sample(black_box(inputs.wo[k]), black_box(inputs.u[k])))
        })
    });
    group.bench_function("pdf", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(model.pdf(black_box(inputs.wi[k]), black_box(inputs.wo[k])))
        })
    });
    group.finish();
}

fn tables(c: &mut Criterion) {
    let inputs = Inputs::new();
    let phong = Phong::new(10.0, Rgb::ONE, PhongNormalization::Lobe).unwrap();
    bench_model(c, "phong10 (baseline)", &phong, &inputs);
    let iso =
        Table::tabulate(&phong, Layout::Isotropic { theta_i: 32, theta_o: 32, delta_phi: 64 })
            .unwrap();
    bench_model(c, "table isotropic 32x32x64", &iso, &inputs);
    let full =
        Table::tabulate(&phong, Layout::Full { theta_i: 16, phi_i: 32, theta_o: 16, phi_o: 32 })
            .unwrap();
    bench_model(c, "table full 16x32x16x32", &full, &inputs);
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2))
        .warm_up_time(std::time::Duration::from_millis(500));
    targets = tables
}
criterion_main!(benches);
