//! `brdfkit normalize`: the normalization constant of a lobe written as a formula, over a
//! sweep of parameters, compared with a closed form.

use std::process::ExitCode;

use brdf::models::formula::FormulaExpr;
use glam::DVec3;
use verify::integrate::{Domain, IntegrationConfig};
use verify::normalize::{energy_constant, lobe_constant, looks_isotropic};

use super::{CliError, verdict};

const HELP: &str = "\
The lobe g(wi, wo; params) is a formula in the variables of the Formula model (cos_alpha,
cos_theta_i, cos_theta_h, ..., see `brdf::models::formula`) and the parameters of --param.

Without --energy: C = 1 / ∫ g dωi over the domain, for wo at --theta-o.
With --energy: C = 1 / max over wo of ∫_{H²} g cos θi dωi (the albedo of C·g is at most 1).

Examples:
  brdfkit normalize 'max(cos_alpha, 0)^n' --param n=1,10,100 --expect '(n+1)/(2*pi)'
  brdfkit normalize 'max(cos_alpha, 0)^n' --param n=1,10,100 --energy --expect '(n+2)/(2*pi)'
  brdfkit normalize 'max(cos_theta_i, 0)' --domain hemisphere --expect '1/pi'

Exit codes: 0 computed (and every constant matches --expect), 1 a constant differs from
--expect by more than --tolerance, 2 bad usage or input.";

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DomainArg {
    Sphere,
    Hemisphere,
}

/// Normalization constants of a lobe, C = 1/∫ g dω, over a sweep of parameters.
#[derive(Debug, clap::Args)]
#[command(after_long_help = HELP)]
pub struct NormalizeArgs {
    /// The lobe, a formula over the direction variables and the parameters.
    formula: String,
    /// A parameter and its values, `name=v1,v2,...` (repeatable: the sweep is the product).
    #[arg(long = "param", value_name = "NAME=VALUES")]
    params: Vec<String>,
    /// Integrate over the whole sphere or the upper hemisphere.
    #[arg(long, value_enum, default_value_t = DomainArg::Sphere)]
    domain: DomainArg,
    /// Polar angle of wo, degrees (the lobe may depend on wo, e.g. through cos_alpha).
    #[arg(long, default_value_t = 0.0)]
    theta_o: f64,
    /// Azimuth of wo, degrees.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    phi_o: f64,
    /// The energy-normalizing constant instead (largest albedo of C·g equal to 1).
    #[arg(long)]
    energy: bool,
    /// A closed form of the constant, a formula in the parameters, to compare with.
    #[arg(long)]
    expect: Option<String>,
    /// Largest accepted relative difference from --expect.
    #[arg(long, default_value_t = 1e-9)]
    tolerance: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Parses `name=v1,v2`.
fn parse_param(s: &str) -> Result<(String, Vec<f64>), CliError> {
    let (name, values) = s.split_once('=').ok_or_else(|| {
        CliError::Input(format!("--param `{s}`: expected NAME=VALUES, e.g. n=1,10,100"))
    })?;
    let values = values
        .split(',')
        .map(|v| {
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| CliError::Input(format!("--param {name}: `{v}` is not a number")))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(CliError::Input(format!("--param {name} = {v}: must be finite")))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((name.trim().to_string(), values))
}

/// The identifiers of a formula's text (for the parameters a closed form uses).
fn identifiers(text: &str) -> Vec<&str> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|s| !s.is_empty()).collect()
}

pub fn run(a: NormalizeArgs) -> Result<ExitCode, CliError> {
    let params: Vec<(String, Vec<f64>)> =
        a.params.iter().map(|p| parse_param(p)).collect::<Result<_, _>>()?;
    let names: Vec<&str> = params.iter().map(|(n, _)| n.as_str()).collect();
    let expr = FormulaExpr::parse(&a.formula, &names)?;
    let expect = match &a.expect {
        Some(text) => {
            let ids = identifiers(text);
            let used: Vec<&str> = names.iter().copied().filter(|n| ids.contains(n)).collect();
            let e = FormulaExpr::parse(text, &used)?;
            if !e.variables().is_empty() {
                return Err(CliError::Input(format!(
                    "--expect `{text}`: a closed form may use the parameters only, not direction variables"
                )));
            }
            Some((e, used))
        }
        None => None,
    };
    if !(0.0..90.0).contains(&a.theta_o) {
        return Err(CliError::Input(format!(
            "--theta-o {}: must be in [0, 90) degrees",
            a.theta_o
        )));
    }
    if a.tolerance.is_nan() || a.tolerance <= 0.0 {
        return Err(CliError::Input("--tolerance must be positive".into()));
    }
    // The sweep: the product of the parameter lists.
    let mut sweep: Vec<Vec<f64>> = vec![Vec::new()];
    for (_, values) in &params {
        sweep = sweep
            .into_iter()
            .flat_map(|s| values.iter().map(move |v| [s.clone(), vec![*v]].concat()))
            .collect();
    }
    let domain = match a.domain {
        DomainArg::Sphere => Domain::Sphere,
        DomainArg::Hemisphere => Domain::UpperHemisphere,
    };
    let wo = brdf::geometry::spherical_direction(a.theta_o.to_radians(), a.phi_o.to_radians());
    let config = IntegrationConfig::default();
    let mut results = Vec::new();
    let mut all_match = true;
    for values in &sweep {
        let bound = expr.bind(values)?;
        let g = |wi: DVec3, wo: DVec3| bound.eval(wi, wo);
        let c = if a.energy {
            let isotropic = expr.is_rotation_invariant() || looks_isotropic(&g);
            energy_constant(&g, isotropic, &config)
        } else {
            lobe_constant(&g, wo, domain, &config)
        }
        .map_err(|e| {
            CliError::Failed(format!("`{}` with {}: {e}", a.formula, bound.describe_params()))
        })?;
        let expected = match &expect {
            Some((e, used)) => {
                let vals: Vec<f64> = used
                    .iter()
                    .map(|u| values[names.iter().position(|n| n == u).unwrap_or(0)])
                    .collect();
                Some(e.eval(DVec3::Z, DVec3::Z, &vals))
            }
            None => None,
        };
        let rel = expected.map(|x| c.relative_difference(x));
        if let Some(r) = rel {
            all_match &= r <= a.tolerance;
        }
        let named: serde_json::Map<String, serde_json::Value> =
            names.iter().zip(values).map(|(n, v)| (n.to_string(), serde_json::json!(v))).collect();
        results.push((named, c, expected, rel));
    }
    if a.json {
        let rows: Vec<_> = results
            .iter()
            .map(|(p, c, e, r)| {
                let mut row = serde_json::json!({
                    "params": p,
                    "integral": c.integral,
                    "constant": c.constant,
                    "error_estimate": c.error_estimate,
                    "expected": e,
                    "relative_difference": r,
                });
                if a.energy {
                    row["argmax_theta_o_deg"] = serde_json::json!(c.theta_o.to_degrees());
                    row["argmax_phi_o_deg"] = serde_json::json!(c.phi_o.to_degrees());
                }
                row
            })
            .collect();
        let out = serde_json::json!({
            "formula": a.formula,
            "domain": if a.energy { "hemisphere (energy)" } else { match a.domain { DomainArg::Sphere => "sphere", DomainArg::Hemisphere => "hemisphere" } },
            "energy": a.energy,
            "results": rows,
        });
        println!("{out:#}");
    } else {
        let what =
            if a.energy { "energy-normalizing C = 1/max ∫ g cos θi" } else { "C = 1/∫ g dω" };
        match &a.expect {
            Some(e) if all_match => {
                println!("PASS  every constant matches {e} to {:.0e}", a.tolerance)
            }
            Some(e) => {
                println!("FAIL  a constant differs from {e} by more than {:.0e}", a.tolerance)
            }
            None => println!("{} constants of `{}`", results.len(), a.formula),
        }
        println!("  {what}");
        println!();
        println!(
            "  {:<20} {:>22} {:>22} {:>9} {:>22} {:>10}",
            "params", "integral", "C", "± rel", "expected", "rel diff"
        );
        for (p, c, e, r) in &results {
            let ps: Vec<String> = p.iter().map(|(k, v)| format!("{k}={v}")).collect();
            println!(
                "  {:<20} {:>22.15e} {:>22.15e} {:>9.1e} {:>22} {:>10}",
                ps.join(" "),
                c.integral,
                c.constant,
                c.relative_error,
                e.map_or("—".into(), |x| format!("{x:.15e}")),
                r.map_or("—".into(), |x| format!("{x:.1e}"))
            );
        }
    }
    Ok(verdict(all_match))
}
