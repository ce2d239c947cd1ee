//! `lolnmpc traj` (being built).

use super::CliError;

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct TrajArgs {}

/// Runs the subcommand.
pub fn run(_args: TrajArgs) -> Result<(), CliError> {
    Err("this subcommand is being built".into())
}
