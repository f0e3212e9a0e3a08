//! The subcommands, one module each, and what they share: argument parsing and errors.

pub mod args;
mod eval;
mod sample;
mod tabulate;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Define, verify and use BRDFs.
///
/// MODEL arguments are an inline RON spec, e.g. 'Phong(exponent: 100, normalization: Energy)',
/// or the path of a spec or table file (see data/models/).
#[derive(Debug, Parser)]
#[command(name = "brdfkit", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    Eval(eval::EvalArgs),
    Sample(sample::SampleArgs),
    Tabulate(tabulate::TabulateArgs),
}

/// Runs one command line.
pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Eval(a) => eval::run(a),
        Command::Sample(a) => sample::run(a),
        Command::Tabulate(a) => tabulate::run(a),
    }
}

/// An error that ends the program: bad input (exit code 2) or a failed step.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad usage or bad input: exit code 2.
    #[error("{0}")]
    Input(String),
    /// A model could not be built or loaded: exit code 2.
    #[error(transparent)]
    Brdf(#[from] brdf::BrdfError),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        2
    }
}
