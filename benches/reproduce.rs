//! The time of `brdfkit reproduce` (target: about a minute on the project's 2-core machine),
//! with `reproduce --quick` as a baseline measured in the same run.
//!
//! `cargo bench --bench reproduce` (ten full runs: several minutes).

use clap::Parser;
use criterion::{Criterion, criterion_group, criterion_main};

fn reproduce(quick: bool) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().to_str().expect("a UTF-8 path").to_string();
    let mut args = vec!["brdfkit", "reproduce", "--out", &out];
    if quick {
        args.push("--quick");
    }
    let cli = brdfkit::cli::Cli::parse_from(args);
    brdfkit::cli::run(cli).expect("reproduce succeeds");
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("reproduce");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(30));
    g.bench_function("quick (baseline)", |b| b.iter(|| reproduce(true)));
    g.measurement_time(std::time::Duration::from_secs(400));
    g.bench_function("full", |b| b.iter(|| reproduce(false)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
