//! `lolnmpc model` (being built).

use super::CliError;

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct ModelArgs {}

/// Runs the subcommand.
pub fn run(_args: ModelArgs) -> Result<(), CliError> {
    Err("this subcommand is being built".into())
}
