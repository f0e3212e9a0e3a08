//! `brdfkit sample`: draws of a model's importance sampling.

use std::process::ExitCode;

use glam::DVec2;
use rand::{RngExt, SeedableRng};

use super::CliError;
use super::args::{AnglePair, direction_json, direction_text, load_model, positive};

/// Draw incident directions with the model's sampling routine and print them with their
/// densities and weights f_r·cos θi / pdf.
#[derive(Debug, clap::Args)]
pub struct SampleArgs {
    /// The model: an inline RON spec or a spec/table file.
    model: String,
    /// The outgoing direction θ,φ (radians unless --degrees).
    #[arg(long, allow_hyphen_values = true)]
    wo: AnglePair,
    /// How many draws.
    #[arg(long, default_value_t = 8)]
    count: u64,
    /// Seed of the random generator (PCG64): the same seed gives the same draws.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Read angles in degrees.
    #[arg(long)]
    degrees: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(a: SampleArgs) -> Result<ExitCode, CliError> {
    let model = load_model(&a.model)?;
    let wo = a.wo.direction(a.degrees);
    let count = positive("--count", a.count)?;
    let mut rng = rand_pcg::Pcg64::seed_from_u64(a.seed);
    let draws: Vec<_> = (0..count)
        .map(|_| {
            let u = DVec2::new(rng.random(), rng.random());
            (u, model.sample(wo, u))
        })
        .collect();
    if a.json {
        let samples: Vec<_> = draws
            .iter()
            .map(|(u, s)| match s {
                Some(s) => serde_json::json!({
                    "u": [u.x, u.y],
                    "wi": direction_json(s.wi),
                    "pdf": s.pdf,
                    "weight": s.weight.to_array(),
                }),
                None => serde_json::json!({ "u": [u.x, u.y], "wi": null }),
            })
            .collect();
        let out = serde_json::json!({
            "model": model.name(),
            "wo": direction_json(wo),
            "seed": a.seed,
            "samples": samples,
        });
        println!("{out:#}");
    } else {
        println!("model  {}", model.name());
        println!("wo     {}", direction_text(wo));
        let failed = draws.iter().filter(|(_, s)| s.is_none()).count();
        println!("{count} draws (seed {}), {failed} below the horizon", a.seed);
        for (i, (_, s)) in draws.iter().enumerate() {
            match s {
                Some(s) => println!(
                    "{i:5}  wi {}  pdf {:14.6e}  weight {:.6}",
                    direction_text(s.wi),
                    s.pdf,
                    s.weight
                ),
                None => println!("{i:5}  none (the draw fell below the horizon)"),
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
