//! `lolnmpc step_response` (being built).

use super::CliError;

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct StepResponseArgs {}

/// Runs the subcommand.
pub fn run(_args: StepResponseArgs) -> Result<(), CliError> {
    Err("this subcommand is being built".into())
}
