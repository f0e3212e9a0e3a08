//! `brdfkit verify`: every check on one model, the verdict first; or, with `--jsonl`, on many
//! models (a directory, a list), one JSON line each.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use verify::checks::Figures;
use verify::integrate::{CrossCheck, IntegrationConfig};
use verify::{CheckConfig, CheckName, VerifyReport, checks_for};

use super::args::load_model;
use super::batch::{Shard, run_jsonl, single_model};
use super::chi2_images::write_images;
use super::output::{stdout, write_check_lines, write_serialized};
use super::validate::count;
use super::{CliError, chi2, progress, verdict};

const CHECKS_HELP: &str = "\
Checks (all by default, in this order):
  positivity           min f over a dense deterministic set plus random pairs, refined locally
  reciprocity          max |f(a,b) − f(b,a)| / max(f(a,b), f(b,a), floor), refined locally
  energy_conservation  max over wo of the albedo ρ(wo) = ∫ f cos θi dωi ≤ 1 + 1e-6 (searched)
  pdf_normalization    ∫ pdf = 1 − P(sample fails), against a count of failed draws
  sampling             chi-square test of sample against pdf (Šidák over the directions)
  sample_weight        weight = f·cos θi/pdf and pdf(sample.wi) = sample.pdf
  pdf_support          pdf > 0 wherever f·cos θi > 0

Models with microfacets (Microfacet) also get, after these:
  ndf_normalization    ∫ D cos θh dωh = 1 to 1e-9, at the model's α and a grid of α down to 0.01
  masking              G1(wo) ∫ max(0, wo·h) D dωh = cos θo to 1e-9, θo up to 89.9°
  vndf_sampling        chi-square of the visible normals against D_wo(h)
  white_furnace        E(θo) with F = 1 and its average E_avg: a loss is expected, a gain fails
                       (--plot-dir writes the curve as white-furnace.svg, .png and .csv)

Many models: `brdfkit verify DIR --jsonl` checks every model file of a directory (sorted by
name), `brdfkit verify models.txt --jsonl` every MODEL of a list (one per line, # comments),
in parallel, and prints one JSON line per model in that order, with \"input\" added to the
report (or {\"input\", \"error\"} for a model that could not be loaded). `--shard I/N` takes
every N-th model from the I-th (I from 0): N processes with 0/N … N-1/N cover the list once.

Exit codes: 0 every check passed, 1 a check failed, 2 bad usage or input (with --jsonl: a
model could not be loaded).
JSON (--json): {\"model\", \"passed\", \"checks\": [{\"name\", \"passed\", \"summary\", …figures…}]}
(see docs/verification.md for the figures of each check).";

/// Run every check on a model: positivity, reciprocity, energy conservation, pdf
/// normalization, chi-square sampling, sample weights, pdf support.
#[derive(Debug, clap::Args)]
#[command(after_long_help = CHECKS_HELP)]
pub struct VerifyArgs {
    /// The model: an inline RON spec or a spec/table file; with --jsonl also directories of
    /// model files, list files (.txt, .list) and several MODELs.
    #[arg(required = true)]
    models: Vec<String>,
    /// Samples per outgoing direction of the chi-square test (at least 25000: 5 per cell of
    /// its 50 × 100 cells; at most 1e10).
    #[arg(long, default_value_t = 1_000_000,
          value_parser = count::<u64>(1, chi2::MAX_SAMPLES, "about 7 CPU-minutes per direction at 40 ns a draw"))]
    samples: u64,
    /// Seed of the random pairs and draws (the same seed gives the same verdicts).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Only these checks (comma-separated names).
    #[arg(long, value_delimiter = ',')]
    checks: Vec<String>,
    /// Write the chi-square histogram, expected counts and difference as PNG images here when
    /// the sampling or vndf_sampling check fails, and the white-furnace curve of a microfacet
    /// model (white-furnace.svg, .png, .csv); one model only.
    #[arg(long)]
    plot_dir: Option<PathBuf>,
    /// When the integration engine computes an integral a second time with the other rule:
    /// auto (only where it can change the answer), always, never.
    #[arg(long, default_value = "auto")]
    cross_check: CrossCheck,
    /// Print the report as JSON.
    #[arg(long, conflicts_with = "jsonl")]
    json: bool,
    /// One compact JSON line per model (the report of --json with "input"), models in parallel.
    #[arg(long)]
    jsonl: bool,
    /// With --jsonl: only the models of shard I of N (`I/N`, I from 0).
    #[arg(long, requires = "jsonl", value_name = "I/N")]
    shard: Option<Shard>,
}

pub fn run(a: VerifyArgs) -> Result<ExitCode, CliError> {
    // The checks asked for; `None`: those that apply to each model (`checks_for`).
    let asked: Option<Vec<CheckName>> = if a.checks.is_empty() {
        None
    } else {
        let parsed = a.checks.iter().map(|c| c.parse::<CheckName>().map_err(CliError::Input));
        Some(parsed.collect::<Result<_, _>>()?)
    };
    let config = CheckConfig { samples: a.samples, seed: a.seed, ..CheckConfig::default() };
    let config = CheckConfig {
        integration: IntegrationConfig { cross_check: a.cross_check, ..config.integration },
        ..config
    };
    if asked.as_ref().is_none_or(|c| c.contains(&CheckName::Sampling)) {
        chi2::check_cells("--samples", a.samples, config.chi2_rows, config.chi2_cols)?;
    }
    let checks_of = |model: &dyn brdf::Brdf| -> Result<Vec<CheckName>, String> {
        let Some(asked) = &asked else { return Ok(checks_for(model)) };
        if let Some(c) = asked.iter().find(|c| c.is_microfacet())
            && model.microfacet().is_none()
        {
            return Err(format!(
                "--checks: `{}` applies to microfacet models only, and {} shows no microfacet \
                 distribution",
                c.as_str(),
                model.name()
            ));
        }
        Ok(asked.clone())
    };
    if a.jsonl {
        if a.plot_dir.is_some() {
            return Err(CliError::Input("--plot-dir is for one model, not with --jsonl".into()));
        }
        return run_jsonl(&a.models, a.shard, |model| {
            let checks = checks_of(model)?;
            let report = verify::verify_model(model, &checks, &config);
            let json = serde_json::to_value(&report).map_err(|e| e.to_string())?;
            Ok((json, report.passed))
        });
    }
    let model = load_model(single_model(&a.models)?)?;
    let checks = checks_of(model.as_ref()).map_err(CliError::Input)?;
    let bar = progress::steps(checks.len() as u64);
    bar.set_message("checks running in parallel");
    let report = verify::verify_model_with(model.as_ref(), &checks, &config, &|r| {
        bar.set_message(format!("{} done", r.name.as_str()));
        bar.inc(1);
    });
    bar.finish_and_clear();
    if let Some(dir) = &a.plot_dir {
        for r in &report.checks {
            let (name, tests) = match &r.figures {
                Figures::Sampling(f) => ("sampling", &f.tests),
                Figures::VndfSampling(f) => ("vndf-sampling", &f.tests),
                Figures::WhiteFurnace(f) => {
                    for p in write_furnace(dir, &report.model, f)? {
                        crate::note!("wrote {}", p.display());
                    }
                    continue;
                }
                _ => continue,
            };
            for (i, t) in tests.iter().enumerate().filter(|(_, t)| !t.test.passed) {
                for p in write_images(dir, &format!("{name}-{i}"), &t.test)? {
                    crate::note!("wrote {}", p.display());
                }
            }
        }
    }
    let mut out = stdout();
    if a.json {
        write_serialized(&mut out, &report)?;
    } else {
        print_report(&mut out, &report)?;
    }
    out.flush()?;
    Ok(verdict(report.passed))
}

fn print_report(out: &mut impl Write, r: &VerifyReport) -> Result<(), CliError> {
    let failed = r.checks.iter().filter(|c| !c.passed).count();
    if r.passed {
        writeln!(out, "PASS  {}  ({} checks)", r.model, r.checks.len())?;
    } else {
        writeln!(out, "FAIL  {}  ({failed} of {} checks failed)", r.model, r.checks.len())?;
    }
    writeln!(out)?;
    write_check_lines(out, &r.checks)?;
    Ok(())
}

/// The white-furnace curve as a plot (E(θo) per azimuth against the bound 1) and a CSV.
fn write_furnace(
    dir: &std::path::Path,
    model: &str,
    f: &verify::checks::white_furnace::WhiteFurnaceFigures,
) -> Result<Vec<PathBuf>, CliError> {
    use crate::plot::{LineChart, Series, render};
    std::fs::create_dir_all(dir).map_err(|e| brdf::BrdfError::io(dir, e))?;
    let mut chart = LineChart::new(
        "white furnace: single-scattering albedo with F = 1",
        "θo (degrees)",
        "E(θo) = ∫ D G2 / (4 cos θo) dωi",
    )
    .note(model.to_string());
    let mut csv = String::from("phi_o_deg,theta_o_deg,albedo,error_estimate\n");
    for c in &f.curves {
        let pts = c.points.iter().map(|p| (p.theta_o_deg, p.albedo)).collect();
        chart = chart.series(Series::new(format!("E(θo), φo = {:.0}°", c.phi_o_deg), pts));
        chart = chart.note(format!(
            "φo = {:.0}°: E_avg = {:.6} ± {:.1e} (1 − E_avg = {:.2} % lost to multiple scattering)",
            c.phi_o_deg,
            c.average,
            c.average_error,
            100.0 * (1.0 - c.average)
        ));
        for p in &c.points {
            csv.push_str(&format!(
                "{},{},{},{}\n",
                p.phi_o_deg, p.theta_o_deg, p.albedo, p.error_estimate
            ));
        }
    }
    chart = chart.series(Series::guide("energy bound E = 1", vec![(0.0, 1.0), (90.0, 1.0)]));
    let (svg, png) = (dir.join("white-furnace.svg"), dir.join("white-furnace.png"));
    render(&svg, (900, 560), &chart)?;
    render(&png, (900, 560), &chart)?;
    let path = dir.join("white-furnace.csv");
    brdf::io::write_atomic(&path, |w| w.write_all(csv.as_bytes()))?;
    Ok(vec![svg, png, path])
}
