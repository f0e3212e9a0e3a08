//! `brdfkit eval`: the value of a model for one pair of directions.

use std::process::ExitCode;

use super::CliError;
use super::args::{AnglePair, direction_json, direction_text, load_model};

/// Print f_r(wi, wo), f_r·cos θi and the sampling density for one pair of directions.
#[derive(Debug, clap::Args)]
pub struct EvalArgs {
    /// The model: an inline RON spec or a spec/table file.
    model: String,
    /// The incident direction θ,φ (radians unless --degrees).
    #[arg(long, allow_hyphen_values = true)]
    wi: AnglePair,
    /// The outgoing direction θ,φ (radians unless --degrees).
    #[arg(long, allow_hyphen_values = true)]
    wo: AnglePair,
    /// Read angles in degrees.
    #[arg(long)]
    degrees: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(a: EvalArgs) -> Result<ExitCode, CliError> {
    let model = load_model(&a.model)?;
    let wi = a.wi.direction(a.degrees);
    let wo = a.wo.direction(a.degrees);
    let f = model.eval(wi, wo);
    let f_cos = model.eval_cos(wi, wo);
    let pdf = model.pdf(wi, wo);
    if a.json {
        let out = serde_json::json!({
            "model": model.name(),
            "wi": direction_json(wi),
            "wo": direction_json(wo),
            "f": f.to_array(),
            "f_cos": f_cos.to_array(),
            "pdf": pdf,
        });
        println!("{out:#}");
    } else {
        println!("model      {}", model.name());
        println!("wi         {}", direction_text(wi));
        println!("wo         {}", direction_text(wo));
        println!("f_r        {f:.10} sr⁻¹");
        println!("f_r·cosθi  {f_cos:.10} sr⁻¹");
        println!("pdf        {pdf:.10} sr⁻¹ (density of `sample` at wi)");
    }
    Ok(ExitCode::SUCCESS)
}
