//! `brdfkit`: define, verify and use BRDFs from the command line.
//!
//! Exit codes: 0 success, 1 a verdict failed, 2 bad usage or bad input (one line on stderr
//! naming the problem).

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = brdfkit::cli::Cli::parse();
    match brdfkit::cli::run(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("brdfkit: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
