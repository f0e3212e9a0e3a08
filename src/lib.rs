//! The `brdfkit` command line as a library: its subcommands ([`cli`]) and its plots
//! ([`plot`]). The binary in `main.rs` only parses the arguments and maps errors to exit codes.

pub mod cli;
pub mod plot;
