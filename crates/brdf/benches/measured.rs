//! Criterion benchmarks of the measured-data readers and models.
//!
//! Targets (issue 5, on the project's 2-core machine): load a MERL file ≤ 0.3 s, evaluate it
//! ≤ 60 ns, load and resample a Cornell file ≤ 1 s. `baseline/exp` (one `f64::exp`) and the
//! analytic Phong model are measured in the same run, so that figures can be read as ratios on
//! a noisy machine. The MERL file is generated (a tabulated modified Phong) into cargo's
//! target directory: none is committed. The Cornell benchmark reads
//! ../shared/measured/cayman.astm and is skipped with a message when it is absent.
//!
//! Run with `cargo bench -p brdf --bench measured`.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use brdf::measured::merl::{Merl, MerlInterpolation};
use brdf::measured::resample::{ResampleConfig, resample};
use brdf::measured::{Measurement, astm};
use brdf::warp::sample_uniform_hemisphere;
use brdf::{Brdf, ModifiedPhong, Phong, PhongNormalization, Rgb};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec2, DVec3};
use rand::{RngExt, SeedableRng};

struct Inputs {
    wi: Vec<DVec3>,
    wo: Vec<DVec3>,
    u: Vec<DVec2>,
}

fn inputs() -> Inputs {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let mut u = || DVec2::new(rng.random(), rng.random());
    let n = 1024;
    let wi = (0..n).map(|_| sample_uniform_hemisphere(u())).collect();
    let wo = (0..n).map(|_| sample_uniform_hemisphere(u())).collect();
    let u = (0..n).map(|_| u()).collect();
    Inputs { wi, wo, u }
}

fn merl_file() -> PathBuf {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/bench-glossy.binary");
    let model = ModifiedPhong::new(
        Rgb::new(0.2, 0.15, 0.1),
        Rgb::splat(0.5),
        60.0,
        PhongNormalization::Energy,
    )
    .unwrap();
    Merl::tabulate(&model).unwrap().write(&path).unwrap();
    path
}

fn benches(c: &mut Criterion) {
    let inp = inputs();
    let n = inp.wi.len();
    let mut k = 0;
    c.bench_function("baseline/exp", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(black_box(inp.wi[k].z).exp())
        })
    });
    let phong = Phong::new(100.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    c.bench_function("baseline/phong_eval", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(phong.eval(black_box(inp.wi[k]), black_box(inp.wo[k])))
        })
    });

    let path = merl_file();
    let mut group = c.benchmark_group("merl");
    group.sample_size(10).measurement_time(Duration::from_secs(8));
    group.bench_function("load (34,992,012 bytes)", |b| {
        b.iter(|| black_box(Merl::load(&path).unwrap()))
    });
    group.finish();

    let merl = Merl::load(&path).unwrap();
    let trilinear = merl.clone().with_interpolation(MerlInterpolation::Trilinear);
    let mut group = c.benchmark_group("merl");
    group.bench_function("eval nearest", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(merl.eval(black_box(inp.wi[k]), black_box(inp.wo[k])))
        })
    });
    // The same formula on pairs that stay within a few bins (the samples of one pixel): the
    // table lookups hit the cache, so this is the cost of the arithmetic alone.
    let near: Vec<(DVec3, DVec3)> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            (
                brdf::geometry::spherical_direction(0.5 + 0.01 * t, 0.3),
                brdf::geometry::spherical_direction(0.6, 3.2 + 0.01 * t),
            )
        })
        .collect();
    group.bench_function("eval nearest, coherent pairs", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(merl.eval(black_box(near[k].0), black_box(near[k].1)))
        })
    });
    group.bench_function("eval trilinear", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(trilinear.eval(black_box(inp.wi[k]), black_box(inp.wo[k])))
        })
    });
    merl.sampling_table();
    group.bench_function("sample", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(merl.sample(black_box(inp.wo[k]), black_box(inp.u[k])))
        })
    });
    group.bench_function("pdf", |b| {
        b.iter(|| {
            k = (k + 1) % n;
            black_box(merl.pdf(black_box(inp.wi[k]), black_box(inp.wo[k])))
        })
    });
    group.finish();
    let mut group = c.benchmark_group("merl");
    group.sample_size(10);
    group.bench_function("build the sampling table (first sample)", |b| {
        b.iter(|| {
            let m = merl.clone().with_interpolation(MerlInterpolation::Nearest);
            black_box(m.sampling_table().is_some())
        })
    });
    group.finish();

    let cornell =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/measured/cayman.astm");
    if !cornell.is_file() {
        eprintln!("SKIPPED: {} is absent; the Cornell benchmarks did not run", cornell.display());
        return;
    }
    let mut group = c.benchmark_group("cornell");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    group.bench_function("load cayman.astm", |b| {
        b.iter(|| black_box(astm::load(&cornell).unwrap()))
    });
    group.bench_function("load + resample cayman.astm (32×32×64, with report)", |b| {
        b.iter(|| {
            let m: Measurement = astm::load(&cornell).unwrap();
            black_box(resample(&m, &ResampleConfig::default()).unwrap())
        })
    });
    group.finish();
}

criterion_group!(measured, benches);
criterion_main!(measured);
