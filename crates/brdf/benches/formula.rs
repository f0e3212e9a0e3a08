//! Cost of one formula evaluation, next to the hand-written Phong model as the baseline of the
//! same run (the machine is shared: compare ratios, not absolute times).
//!
//! Each benchmark evaluates 1024 precomputed direction pairs; criterion reports the time per
//! 1024 evaluations and the throughput in evaluations per second.

use std::hint::black_box;

use brdf::models::formula::{Formula, FormulaExpr};
use brdf::{Brdf, Phong, PhongNormalization, Rgb};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec2, DVec3};

const PAIRS: usize = 1024;

/// Direction pairs of the upper hemisphere, spread by a low-discrepancy sequence.
fn pairs() -> Vec<(DVec3, DVec3)> {
    let dir = |a: f64, b: f64| {
        brdf::geometry::direction_from_cos_theta(0.02 + 0.98 * a, std::f64::consts::TAU * b)
    };
    (0..PAIRS)
        .map(|k| {
            let k = k as f64;
            let f = |x: f64| x.fract();
            (
                dir(f(k * 0.754_877_666), f(k * 0.569_840_291)),
                dir(f(k * 0.438_579_6 + 0.3), f(k * 0.293_781_3 + 0.7)),
            )
        })
        .collect()
}

const PHONG: &str = "(n+2)/(2*pi) * max(cos_alpha, 0)^n";
const BLINN: &str = "(n+2)*(n+4)/(8*pi*(2^(-n/2) + n)) * cos_theta_h^n";
const ANGULAR: &str = "exp(-(theta_i - theta_o)^2 / s) * (1 + cos(phi_i - phi_o)) / (2*pi)";

fn bench_eval(c: &mut Criterion) {
    let pairs = pairs();
    let mut g = c.benchmark_group("formula_eval");
    g.throughput(Throughput::Elements(PAIRS as u64));

    let phong = Phong::new(10.0, Rgb::ONE, PhongNormalization::Energy).unwrap();
    g.bench_function("baseline_phong_model", |b| {
        b.iter(|| {
            pairs.iter().map(|&(wi, wo)| phong.eval(black_box(wi), black_box(wo)).0[0]).sum::<f64>()
        })
    });

    let model = Formula::new(PHONG, &[("n", 10.0)]).unwrap();
    g.bench_function("phong_formula_brdf", |b| {
        b.iter(|| {
            pairs.iter().map(|&(wi, wo)| model.eval(black_box(wi), black_box(wo)).0[0]).sum::<f64>()
        })
    });

    let expr = FormulaExpr::parse(PHONG, &["n"]).unwrap();
    let params = [10.0];
    g.bench_function("phong_expr_unbound", |b| {
        b.iter(|| {
            pairs
                .iter()
                .map(|&(wi, wo)| expr.eval(black_box(wi), black_box(wo), &params))
                .sum::<f64>()
        })
    });

    let bound = expr.bind(&params).unwrap();
    g.bench_function("phong_expr_bound", |b| {
        b.iter(|| {
            pairs.iter().map(|&(wi, wo)| bound.eval(black_box(wi), black_box(wo))).sum::<f64>()
        })
    });

    let blinn = FormulaExpr::parse(BLINN, &["n"]).unwrap().bind(&[40.0]).unwrap();
    g.bench_function("blinn_phong_bound", |b| {
        b.iter(|| {
            pairs.iter().map(|&(wi, wo)| blinn.eval(black_box(wi), black_box(wo))).sum::<f64>()
        })
    });

    let angular = FormulaExpr::parse(ANGULAR, &["s"]).unwrap().bind(&[0.1]).unwrap();
    g.bench_function("angles_and_azimuths_bound", |b| {
        b.iter(|| {
            pairs.iter().map(|&(wi, wo)| angular.eval(black_box(wi), black_box(wo))).sum::<f64>()
        })
    });
    g.finish();
}

fn bench_sample_and_parse(c: &mut Criterion) {
    let pairs = pairs();
    let model = Formula::new(PHONG, &[("n", 10.0)]).unwrap();
    let mut g = c.benchmark_group("formula_sample");
    g.throughput(Throughput::Elements(PAIRS as u64));
    g.bench_function("phong_formula_sample", |b| {
        b.iter(|| {
            pairs
                .iter()
                .enumerate()
                .filter_map(|(k, &(_, wo))| {
                    let u =
                        DVec2::new((k as f64 * 0.618_034).fract(), (k as f64 + 0.5) / PAIRS as f64);
                    model.sample(black_box(wo), black_box(u))
                })
                .map(|s| s.weight.0[0])
                .sum::<f64>()
        })
    });
    g.finish();

    c.bench_function("formula_parse_phong", |b| {
        b.iter(|| FormulaExpr::parse(black_box(PHONG), &["n"]).unwrap())
    });
}

criterion_group!(benches, bench_eval, bench_sample_and_parse);
criterion_main!(benches);
