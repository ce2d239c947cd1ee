//! What the study commands (`paper`, `robustness`, `ablation`, `fly`, `tune`,
//! `diagnose`) read the same way: the vehicle file option and the case list.

use std::path::PathBuf;

use super::{ranges, CliError};
use crate::experiment::Case;
use crate::sim::VehicleConfig;

/// The vehicle of `--vehicle`: the file where one is given, else the paper's.
pub fn vehicle(path: &Option<PathBuf>) -> Result<VehicleConfig, CliError> {
    Ok(match path {
        Some(path) => VehicleConfig::from_file(path).map_err(|e| format!("--vehicle: {e}"))?,
        None => VehicleConfig::paper(),
    })
}

/// The cases of `--cases`: `default` where none is given, else each name
/// parsed once (a name given twice or not a case is an error naming `--cases`).
pub fn cases(names: &[String], default: impl FnOnce() -> Result<Vec<Case>, String>) -> Result<Vec<Case>, CliError> {
    if names.is_empty() {
        return Ok(default()?);
    }
    let parse = |name: &String| Case::parse(name).map_err(|e| format!("--cases: {e}"));
    Ok(ranges::unique("--cases", names)?.iter().map(parse).collect::<Result<_, _>>()?)
}
