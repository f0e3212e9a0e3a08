//! The checks: each takes a model and a [`CheckConfig`] and returns a [`CheckReport`] — the
//! verdict, its figures and the worst case found. [`verify_model`] runs them all.
//!
//! Seven checks apply to every model ([`CheckName::ALL`]); four more to models that show their
//! microfacets through [`Brdf::microfacet`] ([`CheckName::MICROFACET`]: `ndf_normalization`,
//! `masking`, `vndf_sampling`, `white_furnace`). [`checks_for`] gives the list for a model.

pub mod energy;
pub mod grazing;
pub mod masking;
pub mod ndf_normalization;
pub mod pdf_integral;
pub mod pdf_normalization;
pub mod pdf_support;
pub mod positivity;
pub mod reciprocity;
pub mod sample_weight;
pub mod sampling;
mod scan;
pub mod symmetry;
mod verdict;
pub mod vndf_sampling;
pub mod white_furnace;

use brdf::Brdf;
use glam::DVec3;
use rayon::prelude::*;

use crate::integrate::IntegrationConfig;
use crate::tolerance::{Scale, Tolerances};

pub use pdf_integral::{PdfIntegrals, pdf_integral};
pub use verdict::{CheckName, CheckReport, Figures, NotApplicable, VerifyReport};

/// Tolerances and effort of the checks. The defaults are the ones `brdfkit verify` uses.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckConfig {
    /// The integration engine's settings (energy conservation, pdf normalization).
    pub integration: IntegrationConfig,
    /// Seed of the random directions and draws (PCG64): the same seed gives the same verdicts.
    pub seed: u64,
    /// Random (wi, wo) pairs added to the deterministic scan of the pointwise checks.
    pub random_pairs: usize,
    /// The tolerances (the same as the property tests').
    pub tolerances: Tolerances,
    /// Draws per outgoing direction in `sample_weight`.
    pub weight_draws: usize,
    /// Draws per outgoing direction to count failed samples in `pdf_normalization`.
    pub failure_draws: usize,
    /// Samples per outgoing direction of the chi-square test.
    pub samples: u64,
    /// Overall significance level of the statistical tests (before the Šidák correction).
    pub significance: f64,
    /// Outgoing polar angles (degrees) of the chi-square and pdf-normalization tests.
    pub theta_o_deg: Vec<f64>,
    /// Cells of the chi-square test: rows in cos θ over [−1, 1].
    pub chi2_rows: usize,
    /// Cells of the chi-square test: columns in φ over [0, 2π).
    pub chi2_cols: usize,
    /// `ndf_normalization` and `masking`: |∫ − 1| + error estimate ≤ tolerance.
    pub microfacet_tolerance: f64,
    /// Samples per outgoing direction of `vndf_sampling`.
    pub vndf_samples: u64,
    /// The chi-square test's chart; `None` chooses it from the model's hints.
    pub chi2_chart: Option<crate::chi2::ChartKind>,
}

impl Default for CheckConfig {
    fn default() -> Self {
        CheckConfig {
            // The energy tolerance is 1e-6: 1e-10 leaves four orders of magnitude for the
            // integration error, and keeps tables (kinks everywhere) affordable.
            integration: IntegrationConfig::default().with_rel_tol(1e-10),
            seed: 1,
            random_pairs: 20_000,
            tolerances: Tolerances::default(),
            weight_draws: 4096,
            failure_draws: 1 << 18,
            samples: 1_000_000,
            significance: 0.01,
            theta_o_deg: vec![0.0, 30.0, 60.0, 85.0],
            chi2_rows: 50,
            chi2_cols: 100,
            microfacet_tolerance: 1e-9,
            vndf_samples: 250_000,
            chi2_chart: None,
        }
    }
}

impl CheckConfig {
    /// The integration settings of the microfacet integrals: the relative tolerance a hundred
    /// times below `microfacet_tolerance`.
    pub fn microfacet_integration(&self) -> IntegrationConfig {
        self.integration
            .with_rel_tol((0.01 * self.microfacet_tolerance).min(self.integration.rel_tol))
    }

    /// The outgoing directions of the per-direction tests: each θo at φo = 0, and at a second
    /// azimuth when the model is not isotropic.
    /// The pole (θo = 0) is one direction whatever its azimuth: it is listed once.
    pub fn outgoing_directions(&self, model: &dyn Brdf) -> Vec<DVec3> {
        let phis: &[f64] = if model.is_isotropic() { &[0.0] } else { &[0.0, 1.1] };
        let mut out = Vec::new();
        for &t in &self.theta_o_deg {
            for &p in phis {
                let wo = brdf::geometry::spherical_direction(t.to_radians(), p);
                if !out.contains(&wo) {
                    out.push(wo);
                }
            }
        }
        out
    }
}

/// Runs one check.
pub fn run_check(model: &dyn Brdf, name: CheckName, config: &CheckConfig) -> CheckReport {
    run_check_with(model, name, config, None)
}

/// Runs one check, with the pdf integrals of `pdf_normalization` and `sampling` when they are
/// already computed (for this model and configuration).
fn run_check_with(
    model: &dyn Brdf,
    name: CheckName,
    config: &CheckConfig,
    integrals: Option<&PdfIntegrals>,
) -> CheckReport {
    match name {
        CheckName::Positivity => positivity::check(model, config),
        CheckName::Reciprocity => reciprocity::check(model, config),
        CheckName::EnergyConservation => energy::check(model, config),
        CheckName::PdfNormalization => pdf_normalization::check_with(model, config, integrals),
        CheckName::Sampling => sampling::check_with(model, config, integrals),
        CheckName::SampleWeight => sample_weight::check(model, config),
        CheckName::PdfSupport => pdf_support::check(model, config),
        CheckName::NdfNormalization => ndf_normalization::check(model, config),
        CheckName::Masking => masking::check(model, config),
        CheckName::VndfSampling => vndf_sampling::check(model, config),
        CheckName::WhiteFurnace => white_furnace::check(model, config),
    }
}

/// The checks that apply to `model`: [`CheckName::ALL`], and [`CheckName::MICROFACET`] when it
/// shows its microfacets.
pub fn checks_for(model: &dyn Brdf) -> Vec<CheckName> {
    let mut v = CheckName::ALL.to_vec();
    if model.microfacet().is_some() {
        v.extend(CheckName::MICROFACET);
    }
    v
}

/// The report of a microfacet check run on a model without microfacets: a failure saying so.
pub(crate) fn not_microfacet(name: CheckName, model: &dyn Brdf) -> CheckReport {
    let reason = format!(
        "{} shows no microfacet distribution (Brdf::microfacet is None): `{}` applies to \
         microfacet models only",
        model.name(),
        name.as_str()
    );
    CheckReport {
        name,
        passed: false,
        summary: reason.clone(),
        figures: Figures::NotApplicable(NotApplicable { reason }),
    }
}

/// Runs the given checks (all of [`CheckName::ALL`] for a full verdict).
///
/// ```
/// use verify::{verify_model, CheckConfig, CheckName};
/// let model = brdf::Lambertian::new(brdf::Rgb::splat(0.8)).unwrap();
/// let config = CheckConfig { samples: 100_000, ..CheckConfig::default() };
/// let report = verify_model(&model, &[CheckName::Reciprocity, CheckName::EnergyConservation], &config);
/// assert!(report.passed, "{report:#?}");
/// ```
pub fn verify_model(model: &dyn Brdf, checks: &[CheckName], config: &CheckConfig) -> VerifyReport {
    verify_model_with(model, checks, config, &|_| {})
}

/// [`verify_model`], calling `done` with each check's report as it finishes (in any order; a
/// progress bar's tick). The checks run concurrently (rayon), each as it would alone — the
/// reports are those of [`run_check`], in the order of `checks` — except that the ∫ pdf of
/// `pdf_normalization` and `sampling` ([`pdf_integral()`]) is computed once for both, while the
/// other checks run.
pub fn verify_model_with(
    model: &dyn Brdf,
    checks: &[CheckName],
    config: &CheckConfig,
    done: &(dyn Fn(&CheckReport) + Sync),
) -> VerifyReport {
    let needs = |c: CheckName| matches!(c, CheckName::PdfNormalization | CheckName::Sampling);
    let run =
        |indices: Vec<usize>, integrals: Option<&PdfIntegrals>| -> Vec<(usize, CheckReport)> {
            indices
                .into_par_iter()
                .map(|i| {
                    let r = run_check_with(model, checks[i], config, integrals);
                    done(&r);
                    (i, r)
                })
                .collect()
        };
    let (with, without): (Vec<usize>, Vec<usize>) =
        (0..checks.len()).partition(|&i| needs(checks[i]));
    let (mut reports, integrals) = rayon::join(
        || run(without, None),
        || (!with.is_empty()).then(|| PdfIntegrals::compute(model, config)),
    );
    reports.extend(run(with, integrals.as_ref()));
    reports.sort_by_key(|(i, _)| *i);
    let reports: Vec<CheckReport> = reports.into_iter().map(|(_, r)| r).collect();
    VerifyReport { model: model.name(), passed: reports.iter().all(|r| r.passed), checks: reports }
}

/// The scale of `model` the tolerances are relative to: its largest |f| and f·cos θi over the
/// deterministic scan of pairs (the pointwise checks' and the property tests' alike).
pub fn model_scale(model: &dyn Brdf) -> Scale {
    let (seen, _) = scan::scan_pairs(model, 0, 0, |wi, wo| {
        let f = model.eval(wi, wo);
        let largest = |v: brdf::Rgb| {
            v.0.iter().fold(0.0f64, |m, x| if x.is_finite() { m.max(x.abs()) } else { m })
        };
        Some((largest(f), largest(model.eval_cos(wi, wo))))
    });
    let (f_max, f_cos_max) =
        seen.iter().fold((0.0f64, 0.0f64), |(a, b), &(f, fc)| (a.max(f), b.max(fc)));
    Scale { f_max, f_cos_max }
}

/// `x ≤ bound`, false for a NaN `x`: a figure that is not a number never passes.
pub(crate) fn at_most(x: f64, bound: f64) -> bool {
    x <= bound
}
