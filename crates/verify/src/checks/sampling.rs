//! `sampling`: the chi-square test of [`crate::chi2`] at each outgoing direction of the
//! configuration, the significance shared among them by the Šidák correction.

use brdf::Brdf;
use serde::Serialize;

use super::CheckConfig;
use crate::chi2::{Chi2Config, Chi2Outcome, chi2_test};
use crate::report::{CheckName, CheckReport, Figures};

/// The figures of `sampling`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SamplingFigures {
    /// One test per outgoing direction.
    pub tests: Vec<Chi2Outcome>,
    /// The smallest p-value.
    pub min_p_value: f64,
    /// The per-test level after the Šidák correction.
    pub threshold: f64,
    /// The overall level α.
    pub significance: f64,
    /// Samples per test.
    pub samples: u64,
}

/// The chi-square configuration the check uses for `model`.
pub fn chi2_config(model: &dyn Brdf, config: &CheckConfig) -> Chi2Config {
    Chi2Config {
        rows: config.chi2_rows,
        cols: config.chi2_cols,
        samples: config.samples,
        seed: config.seed,
        significance: config.significance,
        tests: config.outgoing_directions(model).len(),
    }
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    let c = chi2_config(model, config);
    let tests: Vec<Chi2Outcome> = config
        .outgoing_directions(model)
        .into_iter()
        .enumerate()
        .map(|(i, wo)| {
            chi2_test(model, wo, &Chi2Config { seed: c.seed.wrapping_add(i as u64), ..c })
        })
        .collect();
    let passed = tests.iter().all(|t| t.passed);
    let worst = tests.iter().min_by(|a, b| a.p_value.total_cmp(&b.p_value));
    let min_p = worst.map_or(1.0, |w| w.p_value);
    let threshold = tests.first().map_or(c.significance, |t| t.threshold);
    let summary = match worst {
        Some(w) if !passed => match &w.reason {
            Some(r) => format!("{r} (wo {})", w.wo),
            None => format!(
                "sample does not follow pdf: χ² = {:.1} with {} dof, p = {:.3e} < {:.2e} at wo {}",
                w.statistic, w.dof, w.p_value, w.threshold, w.wo
            ),
        },
        _ => format!(
            "χ² test passed at {} directions, {} samples each (min p = {min_p:.3})",
            tests.len(),
            c.samples
        ),
    };
    CheckReport {
        name: CheckName::Sampling,
        passed,
        summary,
        figures: Figures::Sampling(SamplingFigures {
            tests,
            min_p_value: min_p,
            threshold,
            significance: c.significance,
            samples: c.samples,
        }),
    }
}
