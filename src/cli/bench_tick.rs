//! `lolnmpc bench_tick` (being built).

use super::CliError;

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct BenchTickArgs {}

/// Runs the subcommand.
pub fn run(_args: BenchTickArgs) -> Result<(), CliError> {
    Err("this subcommand is being built".into())
}
