//! `lolnmpc tune-lookahead`: the tilt look-ahead's calibration on its own
//! (docs/tuning.md; `lolnmpc tune` ends with the same step): reads a
//! controller's configuration file, flies the look-ahead grid on the safety
//! references and writes the file back with the chosen `tilt_lookahead` and a
//! provenance line.

use std::path::PathBuf;

use super::protocol_args::ProtocolArgs;
use super::{output_paths, study_inputs, CliError};
use crate::experiment::{
    calibrate_tilt_lookahead, config_dir, render_config_file, FlightProtocol, LookaheadCalibration, Tuning,
    LOOKAHEAD_GRID_S, RECOVERED_ERROR_M, RECOVERY_S,
};
use crate::sim::VehicleConfig;

/// Start of the provenance line this step writes (a line of an earlier run is replaced).
const HEADER_PREFIX: &str = "Tilt look-ahead:";

/// Arguments of `lolnmpc tune-lookahead`.
#[derive(clap::Args, Debug)]
pub struct TuneLookaheadArgs {
    /// Controller: any generated model.
    #[arg(long)]
    pub model: String,
    /// The configuration to calibrate (`config/tuning/<config>/<model>.toml`, or a folder).
    #[arg(long, default_value = "tuned")]
    pub config: String,
    /// Seed of every calibration flight.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// The configuration file to write (default: the one read).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc tune-lookahead`.
pub fn run(args: TuneLookaheadArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let out = args.out.clone().unwrap_or_else(|| config_dir(&args.config).join(format!("{}.toml", args.model)));
    output_paths::check_file("--out", &out)?;
    let tuning = Tuning::load(&args.config, &args.model).map_err(|e| format!("--config / --model: {e}"))?;
    let command = std::iter::once("lolnmpc".to_string()).chain(std::env::args().skip(1)).collect::<Vec<_>>().join(" ");
    let (tuning, line, table) = calibrated(tuning, &vehicle, args.protocol.protocol()?, args.seed, &command)?;
    let mut header: Vec<String> = tuning.header.iter().filter(|l| !l.starts_with(HEADER_PREFIX)).cloned().collect();
    header.push(line);
    std::fs::write(&out, render_config_file(&header, &args.model, &tuning.to_file(header.clone())))?;
    print!("{table}");
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// `tuning` with its calibrated look-ahead, the provenance line for its file's
/// header (naming `command`), and the calibration's table (Markdown). An error
/// when no candidate of the grid passes.
pub fn calibrated(
    tuning: Tuning,
    vehicle: &VehicleConfig,
    protocol: FlightProtocol,
    seed: u64,
    command: &str,
) -> Result<(Tuning, String, String), CliError> {
    let calibration = calibrate_tilt_lookahead(&tuning, vehicle, protocol, seed, &|lookahead, flights| {
        let failed = flights.iter().filter(|f| f.failure.is_some()).count();
        eprintln!("tilt look-ahead {lookahead} s: {failed} of {} safety flights fail", flights.len());
    })?;
    let table = calibration_table(&tuning.model, &calibration);
    let Some(chosen) = calibration.chosen_s else {
        return Err(format!(
            "{}: no tilt look-ahead of the grid {LOOKAHEAD_GRID_S:?} s keeps every safety flight within its tilt bound and back on track; the configuration is left unchanged\n{table}",
            tuning.model
        )
        .into());
    };
    let chosen_flights: Vec<_> = calibration.flights.iter().filter(|f| f.lookahead_s == chosen).collect();
    let peaks: Vec<String> = chosen_flights.iter().map(|f| format!("{} {:.1}", f.reference, f.peak_tilt_deg)).collect();
    let line = format!(
        "{HEADER_PREFIX} {chosen} s, the smallest of {LOOKAHEAD_GRID_S:?} s keeping the {} safety references (infeasible stops below 90 deg, an inverted push within 10 deg of its own tilt) within their bounds and within {RECOVERED_ERROR_M} m of the track {RECOVERY_S} s after the stretch (peak tilts, deg: {}); flight seed {seed} (`{command}`).",
        chosen_flights.len(),
        peaks.join(", ")
    );
    let tuned = tuning.with_overrides(&[format!("p.tilt_lookahead={chosen}")])?;
    Ok((tuned, line, table))
}

/// The calibration's flights as a Markdown table.
fn calibration_table(model: &str, calibration: &LookaheadCalibration) -> String {
    let mut text = format!(
        "# Tilt look-ahead of {model}\n\n| look-ahead (s) | safety reference | peak tilt (deg) | margin to the tilt bound (deg) | error after the stretch (m) | result |\n|---:|---|---:|---:|---:|---|\n"
    );
    for f in &calibration.flights {
        text.push_str(&format!(
            "| {} | {} | {:.1} | {:.1} | {:.3} | {} |\n",
            f.lookahead_s,
            f.reference,
            f.peak_tilt_deg,
            -f.excess_deg,
            f.recovered_error_m,
            f.failure.as_deref().unwrap_or("passes")
        ));
    }
    match calibration.chosen_s {
        Some(chosen) => text.push_str(&format!("\nChosen: {chosen} s.\n")),
        None => text.push_str("\nNo candidate passes.\n"),
    }
    text
}
