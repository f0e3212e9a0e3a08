//! `sampling`: the chi-square test of [`crate::chi2`] at each outgoing direction of the
//! configuration, the significance shared among them by the Šidák correction; the failure bin
//! of each from ∫ pdf over the sphere as `pdf_normalization` computes it ([`super::pdf_integral()`]).

use brdf::Brdf;
use brdf::sampler::BrdfAt;
use serde::Serialize;

use super::CheckConfig;
use super::pdf_integral::{PdfIntegrals, pdf_integral};
use super::{CheckName, CheckReport, Figures};
use crate::chi2::{Chi2Config, Chi2Error, Chi2Outcome, Chi2Test};
use crate::report::Direction;

/// One chi-square test at one outgoing direction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DirectionTest {
    /// The outgoing direction.
    pub wo: Direction,
    /// The test of the sampler at `wo`.
    #[serde(flatten)]
    pub test: Chi2Outcome,
}

/// The figures of `sampling`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SamplingFigures {
    /// One test per outgoing direction.
    pub tests: Vec<DirectionTest>,
    /// The smallest p-value.
    pub min_p_value: f64,
    /// The per-test level after the Šidák correction.
    pub threshold: f64,
    /// The overall level α.
    pub significance: f64,
    /// Samples per test.
    pub samples: u64,
    /// The largest over the tests of the total variation each would have rejected with
    /// probability 0.99 (see [`crate::chi2::Power`]); `None` when no test computed one.
    pub power_total_variation: Option<f64>,
    /// The largest over the tests of the relative lobe-width error each would have rejected
    /// with probability 0.99; `None` when some test has no lobe axis.
    pub power_width_relative_error: Option<f64>,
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
        chart: config.chi2_chart,
    }
}

/// The power figures of a list of tests: the largest total variation and width error any of
/// them would have missed (with probability 0.01), as the text of a summary and as numbers.
pub fn power_summary(tests: &[&Chi2Outcome]) -> (String, Option<f64>, Option<f64>) {
    let tv = tests
        .iter()
        .map(|t| t.power.map(|p| p.total_variation))
        .collect::<Option<Vec<f64>>>()
        .and_then(|v| v.into_iter().reduce(f64::max));
    let width = tests
        .iter()
        .map(|t| t.power.and_then(|p| p.width_relative_error))
        .collect::<Option<Vec<f64>>>()
        .and_then(|v| v.into_iter().reduce(f64::max));
    let text = match (tv, width) {
        (Some(tv), Some(w)) => format!(
            "; rejects with probability 0.99 a total variation ≥ {tv:.2e} over its bins or a \
             lobe width off by ≥ {:.2} %",
            100.0 * w
        ),
        (Some(tv), None) => {
            format!("; rejects with probability 0.99 a total variation ≥ {tv:.2e} over its bins")
        }
        _ => String::new(),
    };
    (text, tv, width)
}

/// The verdict of a list of per-direction tests sharing one Šidák-corrected level: whether all
/// passed, the smallest p-value, the per-test threshold, and the power figures (see
/// [`power_summary`]) — what `sampling` and `vndf_sampling` both report.
#[derive(Clone, Debug, PartialEq)]
pub struct Combined {
    /// Every test passed.
    pub passed: bool,
    /// The smallest p-value (1 with no tests).
    pub min_p_value: f64,
    /// The per-test level after the Šidák correction (`significance` with no tests).
    pub threshold: f64,
    /// The summary's text when every test passed (`passing` with the power figures), or the
    /// worst test's reason with its `wo` (`failing` describes a statistical rejection).
    pub summary: String,
    /// The largest total variation any test would have missed (see [`power_summary`]).
    pub power_total_variation: Option<f64>,
    /// The largest relative lobe-width error any test would have missed.
    pub power_width_relative_error: Option<f64>,
}

/// Combines per-direction tests: `failing` names what a statistical rejection means ("sample
/// does not follow pdf"), `passing` says what passed before the power figures.
pub fn combine(
    tests: &[DirectionTest],
    significance: f64,
    failing: &str,
    passing: &str,
) -> Combined {
    let passed = tests.iter().all(|t| t.test.passed);
    let worst = tests.iter().min_by(|a, b| a.test.p_value.total_cmp(&b.test.p_value));
    let min_p = worst.map_or(1.0, |w| w.test.p_value);
    let threshold = tests.first().map_or(significance, |t| t.test.threshold);
    let outcomes: Vec<&Chi2Outcome> = tests.iter().map(|t| &t.test).collect();
    let (power_text, tv, width) = power_summary(&outcomes);
    let summary = match worst {
        Some(w) if !passed => match &w.test.reason {
            Some(r) => format!("{r} (wo {})", w.wo),
            None => format!(
                "{failing}: χ² = {:.1} with {} dof, p = {:.3e} < {:.2e} at wo {}",
                w.test.statistic, w.test.dof, w.test.p_value, w.test.threshold, w.wo
            ),
        },
        _ => format!("{passing} (min p = {min_p:.3}){power_text}"),
    };
    Combined {
        passed,
        min_p_value: min_p,
        threshold,
        summary,
        power_total_variation: tv,
        power_width_relative_error: width,
    }
}

/// Runs the check.
pub fn check(model: &dyn Brdf, config: &CheckConfig) -> CheckReport {
    check_with(model, config, None)
}

/// Runs the check with the failure bins of its tests taken from integrals already computed (by
/// [`PdfIntegrals::compute`] for the same model and configuration); those missing, or all
/// with `None`, are computed here.
pub fn check_with(
    model: &dyn Brdf,
    config: &CheckConfig,
    integrals: Option<&PdfIntegrals>,
) -> CheckReport {
    let c = chi2_config(model, config);
    let run: Result<Vec<DirectionTest>, _> = config
        .outgoing_directions(model)
        .into_iter()
        .enumerate()
        .map(|(i, wo)| {
            let c = Chi2Config { seed: c.seed.wrapping_add(i as u64), ..c };
            let at = BrdfAt::new(model, wo);
            let total = integrals
                .and_then(|i| i.get(wo))
                .unwrap_or_else(|| pdf_integral(model, wo, config));
            let test = Chi2Test::new(&at, &c)?.with_pdf_integral(total).run();
            Ok::<_, Chi2Error>(DirectionTest { wo: wo.into(), test })
        })
        .collect();
    let tests = match run {
        Ok(t) => t,
        Err(e) => {
            return CheckReport {
                name: CheckName::Sampling,
                passed: false,
                summary: e.to_string(),
                figures: Figures::Sampling(SamplingFigures {
                    tests: Vec::new(),
                    min_p_value: 0.0,
                    threshold: c.significance,
                    significance: c.significance,
                    samples: c.samples,
                    power_total_variation: None,
                    power_width_relative_error: None,
                }),
            };
        }
    };
    let passing =
        format!("χ² test passed at {} directions, {} samples each", tests.len(), c.samples);
    let v = combine(&tests, c.significance, "sample does not follow pdf", &passing);
    CheckReport {
        name: CheckName::Sampling,
        passed: v.passed,
        summary: v.summary,
        figures: Figures::Sampling(SamplingFigures {
            tests,
            min_p_value: v.min_p_value,
            threshold: v.threshold,
            significance: c.significance,
            samples: c.samples,
            power_total_variation: v.power_total_variation,
            power_width_relative_error: v.power_width_relative_error,
        }),
    }
}
