//! eval, sample and pdf of the analytic models (targets: Lambertian eval ≤ 3 ns, Phong eval
//! ≤ 15 ns and sample ≤ 40 ns). Each call cycles through 1024 precomputed inputs so nothing is
//! constant-folded; `baseline/exp` (one `f64::exp`) is measured in the same run so that
//! results can be read as ratios on a noisy machine.

use std::hint::black_box;

use brdf::geometry::direction_from_cos_theta;
use brdf::{Brdf, Lambertian, ModifiedPhong, Phong, PhongNormalization, Rgb};
use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec2, DVec3};

const N: usize = 1024;

struct Inputs {
    wi: Vec<DVec3>,
    wo: Vec<DVec3>,
    u: Vec<DVec2>,
}

fn inputs() -> Inputs {
    // A deterministic low-discrepancy sequence (golden-ratio additive recurrences).
    let g = |i: usize, a: f64| (0.5 + i as f64 * a).fract();
    let dir = |i: usize, a: f64, b: f64| {
        direction_from_cos_theta(0.05 + 0.95 * g(i, a), std::f64::consts::TAU * g(i, b))
    };
    Inputs {
        wi: (0..N).map(|i| dir(i, 0.618_033_988_7, 0.754_877_666_2)).collect(),
        wo: (0..N).map(|i| dir(i, 0.569_840_290_9, 0.432_040_125_4)).collect(),
        u: (0..N).map(|i| DVec2::new(g(i, 0.754_877_666_2), g(i, 0.569_840_290_9))).collect(),
    }
}

fn bench_model(c: &mut Criterion, name: &str, m: &dyn Brdf, inp: &Inputs) {
    let mut group = c.benchmark_group(name);
    let mut i = 0;
    group.bench_function("eval", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(m.eval(black_box(inp.wi[i]), black_box(inp.wo[i])))
        })
    });
    group.bench_function("sample", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(m.sample(black_box(inp.wo[i]), black_box(inp.u[i])))
        })
    });
    group.bench_function("pdf", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(m.pdf(black_box(inp.wi[i]), black_box(inp.wo[i])))
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let inp = inputs();
    let mut i = 0;
    c.bench_function("baseline/exp", |b| {
        b.iter(|| {
            i = (i + 1) % N;
            black_box(black_box(inp.u[i].x).exp())
        })
    });
    // Concrete types (static dispatch), as a renderer would call them ...
    let lambert = Lambertian::new(Rgb::splat(0.8)).unwrap();
    let phong = Phong::new(100.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    let modified =
        ModifiedPhong::new(Rgb::splat(0.4), Rgb::splat(0.5), 50.0, PhongNormalization::Energy)
            .unwrap();
    let mut j = 0;
    c.bench_function("lambertian/eval_static", |b| {
        b.iter(|| {
            j = (j + 1) % N;
            black_box(lambert.eval(black_box(inp.wi[j]), black_box(inp.wo[j])))
        })
    });
    c.bench_function("phong/eval_static", |b| {
        b.iter(|| {
            j = (j + 1) % N;
            black_box(phong.eval(black_box(inp.wi[j]), black_box(inp.wo[j])))
        })
    });
    c.bench_function("phong/sample_static", |b| {
        b.iter(|| {
            j = (j + 1) % N;
            black_box(phong.sample(black_box(inp.wo[j]), black_box(inp.u[j])))
        })
    });
    // ... and through `&dyn Brdf`, as the toolkit's integrators do.
    bench_model(c, "lambertian", &lambert, &inp);
    bench_model(c, "phong", &phong, &inp);
    bench_model(c, "modified_phong", &modified, &inp);
}

criterion_group! {
    name = models;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = benches
}
criterion_main!(models);
