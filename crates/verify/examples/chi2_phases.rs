//! Where the `sampling` check's time goes: for each outgoing direction of the check, the
//! chart it chooses and the wall-clock time of the phases of [`Chi2Test`] — ∫ pdf (the
//! engine, as `pdf_normalization` computes it), the histogram (draws and binning), the
//! expected counts and the statistic — and the pdf evaluations the expected counts take
//! (counted in a second, untimed run: the counter's atomic adds would slow the timed one).
//!
//! `cargo run --release -p verify --example chi2_phases -- 'Microfacet(distribution: GGX, alpha: (0.1, 0.4))'`

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use brdf::LobeHint;
use brdf::batch::{DirectionDraws, Uniforms};
use brdf::sampler::{BrdfAt, DirectionSampler};
use glam::{DVec2, DVec3};
use verify::CheckConfig;
use verify::checks::pdf_integral::pdf_integral;
use verify::checks::sampling::chi2_config;
use verify::chi2::Chi2Test;

/// A sampler counting the evaluations of its pdf.
struct Counted<'a> {
    inner: &'a dyn DirectionSampler,
    calls: AtomicU64,
}

impl DirectionSampler for Counted<'_> {
    fn name(&self) -> String {
        self.inner.name()
    }
    fn sample(&self, u: DVec2) -> Option<DVec3> {
        self.inner.sample(u)
    }
    fn pdf(&self, w: DVec3) -> f64 {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.pdf(w)
    }
    fn sample_many(&self, u: &Uniforms, out: &mut DirectionDraws) {
        self.inner.sample_many(u, out)
    }
    fn lobe(&self) -> Option<LobeHint> {
        self.inner.lobe()
    }
}

fn main() {
    let Some(spec) = std::env::args().nth(1) else {
        eprintln!("usage: chi2_phases MODEL (an inline RON spec or a model file)");
        std::process::exit(2);
    };
    let model = match brdf::spec::load_model(&spec) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("chi2_phases: {e}");
            std::process::exit(2);
        }
    };
    let config = CheckConfig::default();
    let c = chi2_config(model.as_ref(), &config);
    let mut total = [0.0; 4];
    println!("{}: {} samples per direction", model.name(), c.samples);
    for (i, wo) in config.outgoing_directions(model.as_ref()).into_iter().enumerate() {
        let at = BrdfAt::new(model.as_ref(), wo);
        let counted = Counted { inner: &at, calls: AtomicU64::new(0) };
        let c = verify::chi2::Chi2Config { seed: c.seed.wrapping_add(i as u64), ..c };
        let t = Instant::now();
        let integral = pdf_integral(model.as_ref(), wo, &config);
        let t_integral = t.elapsed().as_secs_f64();
        let test = match Chi2Test::new(&at, &c) {
            Ok(t) => t.with_pdf_integral(integral),
            Err(e) => {
                eprintln!("chi2_phases: {e}");
                std::process::exit(2);
            }
        };
        let t = Instant::now();
        let h = test.histogram();
        let t_histogram = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let e = test.expected_counts(Some(&h));
        let t_expected = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let o = test.statistic(&h, &e);
        let t_statistic = t.elapsed().as_secs_f64();
        if let Ok(t) = Chi2Test::new(&counted, &c) {
            t.with_pdf_integral(integral).expected_counts(Some(&h));
        }
        let calls = counted.calls.load(Ordering::Relaxed);
        println!(
            "wo {:?}: {} chart, {} cells, p = {:.3}; ∫ pdf {t_integral:.3} s, histogram \
             {t_histogram:.3} s, expected counts {t_expected:.3} s ({calls} pdf evaluations), \
             statistic {t_statistic:.3} s",
            wo.to_array(),
            test.chart().kind().as_str(),
            test.chart().cells(),
            o.p_value,
        );
        for (s, t) in total.iter_mut().zip([t_integral, t_histogram, t_expected, t_statistic]) {
            *s += t;
        }
    }
    println!(
        "total: ∫ pdf {:.3} s, histogram {:.3} s, expected counts {:.3} s, statistic {:.3} s",
        total[0], total[1], total[2], total[3]
    );
}
