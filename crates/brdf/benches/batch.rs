//! Batch throughput next to the scalar calls, one criterion group per figure of
//! `docs/performance.md`: `sample/<model>` (draws per second, scalar `sample` in a loop against
//! `sample_many`), `eval/<model>` (`eval_cos` against `eval_cos_many`), on one thread, with
//! wo = (1, 1, 1)/√3 as in the Mitsuba 3 peer script (`../shared/peers/
//! mitsuba_sample_throughput.py`). Batches of 4096 pairs, so the buffers stay in cache;
//! `baseline/exp` (one `f64::exp`) is measured in the same run so that figures can be read as
//! ratios on a noisy machine.
//!
//! `cargo bench -p brdf --bench batch -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use brdf::batch::{Directions, RgbBatch, SampleBatch, Uniforms};
use brdf::spec::ModelSpec;
use brdf::{Brdf, Rgb};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec2, DVec3};

const N: usize = 4096;

fn uniforms() -> Uniforms {
    let g = |i: usize, a: f64| (0.5 + i as f64 * a).fract();
    (0..N).map(|i| DVec2::new(g(i, 0.754_877_666_2), g(i, 0.569_840_290_9))).collect()
}

/// The models of the figures: the spec strings of `docs/performance.md`.
pub const MODELS: [(&str, &str); 6] = [
    ("lambertian", "Lambertian(albedo: 0.8)"),
    ("phong100", "Phong(exponent: 100, normalization: Energy)"),
    ("modified_phong", "ModifiedPhong(diffuse: 0.5, specular: 0.4, exponent: 50)"),
    ("ggx", "Microfacet(distribution: GGX, alpha: 0.3)"),
    (
        "ggx_aniso_schlick",
        "Microfacet(distribution: GGX, alpha: (0.2, 0.5), fresnel: Schlick(f0: 0.04))",
    ),
    ("beckmann_aniso", "Microfacet(distribution: Beckmann, alpha: (0.05, 0.2))"),
];

fn benches(c: &mut Criterion) {
    let wo = DVec3::splat(1.0).normalize();
    let u = uniforms();
    let mut baseline = c.benchmark_group("baseline");
    let mut x = 0.5_f64;
    baseline.bench_function("exp", |b| {
        b.iter(|| {
            x = (x + 0.618_033_988_7).fract();
            black_box(black_box(x).exp())
        })
    });
    baseline.finish();
    for (name, spec) in MODELS {
        let m = ModelSpec::parse(spec).unwrap().build().unwrap();
        let mut out = SampleBatch::default();
        m.sample_many(wo, &u, &mut out);
        let wi: Directions = (0..N).filter_map(|i| out.get(i)).map(|s| s.wi).collect();
        let mut g = c.benchmark_group(format!("sample/{name}"));
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function("scalar", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..N {
                    if let Some(s) = m.sample(black_box(wo), u.get(i)) {
                        acc += s.pdf;
                    }
                }
                black_box(acc)
            })
        });
        g.bench_function("batch", |b| {
            b.iter(|| {
                m.sample_many(black_box(wo), &u, &mut out);
                black_box(out.pdf[N - 1])
            })
        });
        g.finish();
        let mut g = c.benchmark_group(format!("eval_cos/{name}"));
        g.throughput(Throughput::Elements(wi.len() as u64));
        let mut f = RgbBatch::default();
        g.bench_function("scalar", |b| {
            b.iter(|| {
                let mut acc = Rgb::ZERO;
                for w in wi.iter() {
                    acc += m.eval_cos(w, black_box(wo));
                }
                black_box(acc)
            })
        });
        g.bench_function("batch", |b| {
            b.iter(|| {
                m.eval_cos_many(black_box(wo), &wi, &mut f);
                black_box(f.r[0])
            })
        });
        g.finish();
    }
}

criterion_group!(batch, benches);
criterion_main!(batch);
