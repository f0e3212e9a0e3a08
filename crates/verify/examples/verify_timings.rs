//! Wall-clock time of each of the seven general checks on the built-in models and on models
//! written as a user would (no lobe hint: `tests/user_models/`), each next to its built-in
//! counterpart, in the same run — and next to the built-in model with its hints hidden
//! (`HintsHidden`: its own vectorised code and declared symmetries, no `lobe` and no grids), which separates what
//! finding the lobe costs from what the user's scalar code costs; and the anisotropic user GGX
//! once more, declaring its mirror symmetry (`HintsHidden::declaring_mirror`).
//!
//! `cargo run --release -p verify --example verify_timings`

#[path = "../tests/user_models/mod.rs"]
mod user_models;

use std::time::Instant;

use brdf::batch::{DirectionDraws, Directions, RgbBatch, SampleBatch, Uniforms};
use brdf::microfacet::{Alpha, Distribution, Masking};
use brdf::models::{Fresnel, Microfacet, MicrofacetSampling};
use brdf::{Brdf, BrdfSample, Lambertian, Phong, PhongNormalization, Rgb};
use glam::{DVec2, DVec3};
use verify::{CheckConfig, CheckName, run_check};

/// CPU seconds of this process so far (user + system, from `/proc/self/stat`; 0 elsewhere):
/// on a shared machine the wall clock measures the load as much as the work.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // The fields after the command name (which is in parentheses): utime and stime are the
    // 12th and 13th of them, in clock ticks (100 per second on Linux).
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// The built-in GGX the user GGX writes again (F = 1, height-correlated masking, visible
/// normals), with its lobe hint.
fn ggx(alpha: Alpha) -> Microfacet {
    Microfacet::new(
        Distribution::Ggx,
        alpha,
        Masking::HeightCorrelated,
        Fresnel::One,
        MicrofacetSampling::Vndf,
    )
    .unwrap()
}

/// A model with its hints hidden: every method forwarded but `lobe`, `incident_grid` and
/// `pdf_grid`, which say nothing, as a user's model would — and, with `mirror`, declaring its
/// mirror symmetry (one method a user can add; `verify` checks it).
struct HintsHidden(Box<dyn Brdf>, Option<bool>);

impl HintsHidden {
    fn of(m: impl Brdf + 'static) -> Self {
        HintsHidden(Box::new(m), None)
    }

    fn declaring_mirror(m: impl Brdf + 'static) -> Self {
        HintsHidden(Box::new(m), Some(true))
    }
}

impl Brdf for HintsHidden {
    fn name(&self) -> String {
        match self.1 {
            None => format!("{} (hints hidden)", self.0.name()),
            Some(_) => format!("{}, mirror symmetric", self.0.name()),
        }
    }
    fn eval(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.0.eval(wi, wo)
    }
    fn sample(&self, wo: DVec3, u: DVec2) -> Option<BrdfSample> {
        self.0.sample(wo, u)
    }
    fn pdf(&self, wi: DVec3, wo: DVec3) -> f64 {
        self.0.pdf(wi, wo)
    }
    fn is_isotropic(&self) -> bool {
        self.0.is_isotropic()
    }
    fn is_mirror_symmetric(&self) -> bool {
        self.1.unwrap_or_else(|| self.0.is_mirror_symmetric())
    }
    fn eval_cos(&self, wi: DVec3, wo: DVec3) -> Rgb {
        self.0.eval_cos(wi, wo)
    }
    fn eval_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        self.0.eval_many(wo, wi, out)
    }
    fn eval_cos_many(&self, wo: DVec3, wi: &Directions, out: &mut RgbBatch) {
        self.0.eval_cos_many(wo, wi, out)
    }
    fn pdf_many(&self, wo: DVec3, wi: &Directions, out: &mut Vec<f64>) {
        self.0.pdf_many(wo, wi, out)
    }
    fn sample_many(&self, wo: DVec3, u: &Uniforms, out: &mut SampleBatch) {
        self.0.sample_many(wo, u, out)
    }
    fn sample_directions_many(&self, wo: DVec3, u: &Uniforms, out: &mut DirectionDraws) {
        self.0.sample_directions_many(wo, u, out)
    }
}

fn main() {
    let models: Vec<Box<dyn Brdf>> = vec![
        Box::new(Lambertian::new(Rgb::ONE).unwrap()),
        Box::new(Phong::new(100.0, Rgb::ONE, PhongNormalization::Energy).unwrap()),
        Box::new(Phong::new(1000.0, Rgb::ONE, PhongNormalization::Energy).unwrap()),
        Box::new(HintsHidden::of(
            Phong::new(1000.0, Rgb::ONE, PhongNormalization::Energy).unwrap(),
        )),
        Box::new(user_models::UserPhong { exponent: 1000.0 }),
        Box::new(ggx(Alpha::Isotropic(0.3))),
        Box::new(HintsHidden::of(ggx(Alpha::Isotropic(0.3)))),
        Box::new(user_models::UserGgx::isotropic(0.3)),
        Box::new(ggx(Alpha::Isotropic(0.05))),
        Box::new(HintsHidden::of(ggx(Alpha::Isotropic(0.05)))),
        Box::new(user_models::UserGgx::isotropic(0.05)),
        Box::new(ggx(Alpha::Anisotropic(0.1, 0.4))),
        Box::new(HintsHidden::of(ggx(Alpha::Anisotropic(0.1, 0.4)))),
        Box::new(user_models::UserGgx { alpha_x: 0.1, alpha_y: 0.4, isotropic: false }),
        Box::new(HintsHidden::declaring_mirror(user_models::UserGgx {
            alpha_x: 0.1,
            alpha_y: 0.4,
            isotropic: false,
        })),
    ];
    let config = CheckConfig::default();
    for m in &models {
        let start = Instant::now();
        let cpu = cpu_seconds();
        let mut line = String::new();
        let mut passed = true;
        for name in CheckName::ALL {
            let t = Instant::now();
            let r = run_check(m.as_ref(), name, &config);
            passed &= r.passed;
            line += &format!(" {}={:.3}", name.as_str(), t.elapsed().as_secs_f64());
            if !r.passed {
                line += &format!(" [FAIL: {}]", r.summary);
            }
        }
        println!(
            "{:<50} {:.3} s wall, {:.2} s CPU {}\n   {line}",
            m.name(),
            start.elapsed().as_secs_f64(),
            cpu_seconds() - cpu,
            if passed { "PASS" } else { "FAIL" }
        );
    }
}
