//! `lolnmpc step-response`: from hover, a body-rate step commanded to the
//! simulated plant (PX4 rate loop included), next to what the NMPC models
//! predict for the same command.
//!
//! The CSV has one row per 10 ms: `t`, the commanded rates `w{x,y,z}_cmd`,
//! the plant's true rates `w{x,y,z}`, the standard model's prediction
//! `w{x,y,z}_standard` (it assumes the rates follow the command instantly,
//! so these equal the command) and the lol model's prediction `w{x,y,z}_lol`
//! (its `Model::step` integrated open loop with `u = [t_c, w_c]` from the
//! measured state at the start of the step, with the parameters the
//! experiments fly: `Tuning::paper("lol")`, i.e. the identified
//! `config/tuning/lol.toml`). All rates FLU, rad/s. The
//! motor_speed and motor_force models take rotor commands, not rate
//! commands, so they predict nothing here.

use std::io::Write;
use std::path::PathBuf;

use clap::ValueEnum;

pub(crate) mod metrics;

use metrics::StepMetrics;

use super::{output_paths, ranges, CliError};
use crate::experiment::plots::StepSeries;
use crate::experiment::Tuning;
use crate::ident::{lol_param_index, LolPrediction};
use crate::models::{lol::Lol, Model};
use crate::sim::{Simulator, ThrottleModel, VehicleConfig, VehicleState};

/// Sample interval of the CSV and of the model integration (s).
const SAMPLE_DT: f64 = 0.01;

/// A body axis (FLU).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Axis {
    /// x, forward.
    Roll,
    /// y, left.
    Pitch,
    /// z, up.
    Yaw,
}

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct StepResponseArgs {
    /// Vehicle file (default: the shipped paper vehicle, config/vehicle/paper.toml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Axis of the step (FLU).
    #[arg(long, value_enum, default_value = "roll")]
    axis: Axis,
    /// Step size (rad/s, FLU sign), in [-20, 20], not 0.
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true, value_parser = ranges::step_magnitude)]
    magnitude: f64,
    /// How long the step is held (s), in [0.01, 60].
    #[arg(long, default_value_t = 0.5, value_parser = ranges::step_phase)]
    duration: f64,
    /// Hover before the step (s), in [0, 60].
    #[arg(long, default_value_t = 0.1, value_parser = ranges::step_phase)]
    lead: f64,
    /// Zero-rate command after the step (s), in [0, 60].
    #[arg(long, default_value_t = 0.5, value_parser = ranges::step_phase)]
    tail: f64,
    /// Seed of the sensing noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output CSV.
    #[arg(long, default_value = "step_response.csv")]
    output: PathBuf,
}

/// Whole number of samples in `seconds`, or an error naming the option.
fn samples(option: &str, seconds: f64) -> Result<usize, CliError> {
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(format!("--{option} {seconds}: expected a duration >= 0 s").into());
    }
    Ok((seconds / SAMPLE_DT).round() as usize)
}

/// One CSV row: time, command in force over the coming interval, and the
/// rates now of the plant, the standard model and the lol model.
struct Row {
    t: f64,
    command: [f64; 3],
    plant: [f64; 3],
    standard: [f64; 3],
    lol: [f64; 3],
}

/// The lol model parameters as the experiments fly them: the codegen
/// defaults with the overrides of [`Tuning::paper`] (the identified
/// `config/tuning/lol.toml`).
fn flown_lol_params() -> Result<Vec<f64>, CliError> {
    let mut params = Lol::PARAM_DEFAULTS.to_vec();
    for (name, value) in Tuning::paper(Lol::NAME).params {
        params[lol_param_index(&name)?] = value;
    }
    Ok(params)
}

/// Flies the step: `lead` samples of hover, `hold` of `step`, `tail` of zero rates.
fn fly(
    config: &VehicleConfig,
    lol_params: &[f64],
    seed: u64,
    step: [f64; 3],
    (lead, hold, tail): (usize, usize, usize),
) -> Result<Vec<Row>, CliError> {
    let throttle = VehicleState::hover_throttle(config);
    let thrust = ThrottleModel::new(config).thrust(throttle);
    let initial = VehicleState::hover(config, [0.0, 0.0, 10.0].into(), 0.0);
    let mut sim = Simulator::new(config, seed, initial)?;
    let mut lol: Option<LolPrediction> = None;
    let mut previous = [0.0; 3];
    let mut rows = Vec::with_capacity(lead + hold + tail + 1);
    for k in 0..=lead + hold + tail {
        let command = if (lead..lead + hold).contains(&k) {
            step
        } else {
            [0.0; 3]
        };
        if k == lead {
            lol = Some(LolPrediction::new(sim.measurement(), thrust, lol_params)?);
        }
        let plant: [f64; 3] = sim.true_state().body_rate.into();
        rows.push(Row {
            t: k as f64 * SAMPLE_DT,
            command,
            plant,
            // The standard model's rates follow the command instantly.
            standard: previous,
            // Before the step the prediction has not started: it equals the plant.
            lol: lol.as_ref().map_or(plant, LolPrediction::rates),
        });
        sim.set_command(throttle, command)?;
        sim.advance(SAMPLE_DT)?;
        if let Some(model) = lol.as_mut() {
            model.step(command, SAMPLE_DT)?;
        }
        previous = command;
    }
    Ok(rows)
}

fn write_csv(path: &std::path::Path, rows: &[Row]) -> Result<(), CliError> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut csv = std::io::BufWriter::new(file);
    writeln!(
        csv,
        "t,wx_cmd,wy_cmd,wz_cmd,wx,wy,wz,wx_standard,wy_standard,wz_standard,wx_lol,wy_lol,wz_lol"
    )?;
    for row in rows {
        write!(csv, "{:.2}", row.t)?;
        for v in [row.command, row.plant, row.standard, row.lol].concat() {
            write!(csv, ",{v:.6}")?;
        }
        writeln!(csv)?;
    }
    csv.flush()?;
    Ok(())
}

/// The response on `axis` to a step of `magnitude` (rad/s) held for `hold`
/// seconds after `lead` seconds of hover and followed by `tail` seconds of
/// zero rates, as the series of the paper's Fig. 7 (`lolnmpc paper`).
pub(crate) fn step_series(
    config: &VehicleConfig,
    seed: u64,
    axis: Axis,
    magnitude: f64,
    (lead, hold, tail): (f64, f64, f64),
) -> Result<StepSeries, CliError> {
    let mut step = [0.0; 3];
    step[axis as usize] = magnitude;
    let counts = (samples("lead", lead)?, samples("duration", hold)?, samples("tail", tail)?);
    let rows = fly(config, &flown_lol_params()?, seed, step, counts)?;
    let pick = |f: fn(&Row) -> [f64; 3]| rows.iter().map(|r| f(r)[axis as usize]).collect();
    Ok(StepSeries {
        t: rows.iter().map(|r| r.t).collect(),
        command: pick(|r| r.command),
        plant: pick(|r| r.plant),
        lol: pick(|r| r.lol),
        standard: pick(|r| r.standard),
    })
}

/// Runs the subcommand.
pub fn run(args: StepResponseArgs) -> Result<(), CliError> {
    let (config, source) = match &args.config {
        Some(path) => (VehicleConfig::from_file(path)?, path.display().to_string()),
        None => (
            VehicleConfig::paper(),
            "shipped config/vehicle/paper.toml".to_string(),
        ),
    };
    if !(args.magnitude.is_finite() && args.magnitude != 0.0) {
        let found = args.magnitude;
        return Err(
            format!("--magnitude {found}: expected a finite, non-zero rate (rad/s)").into(),
        );
    }
    let lead = samples("lead", args.lead)?;
    let hold = samples("duration", args.duration)?;
    let tail = samples("tail", args.tail)?;
    if hold == 0 {
        let found = args.duration;
        return Err(format!("--duration {found}: expected at least {SAMPLE_DT} s").into());
    }
    output_paths::check_file("--output", &args.output)?;
    let axis = args.axis as usize;
    let mut step = [0.0; 3];
    step[axis] = args.magnitude;
    let rows = fly(&config, &flown_lol_params()?, args.seed, step, (lead, hold, tail))?;
    write_csv(&args.output, &rows)?;

    // While the step is held, from the first sample after its onset.
    let held = &rows[lead + 1..=lead + hold];
    let onset = rows[lead].t;
    let series = |pick: fn(&Row) -> [f64; 3]| -> Vec<(f64, f64)> {
        held.iter().map(|r| (r.t - onset, pick(r)[axis])).collect()
    };
    let names = ["roll", "pitch", "yaw"];
    let throttle = VehicleState::hover_throttle(&config);
    println!(
        "{} step of {} rad/s for {} s from hover at throttle {throttle:.4} ({source})",
        names[axis],
        args.magnitude,
        hold as f64 * SAMPLE_DT
    );
    let plant = StepMetrics::of(&series(|r| r.plant), args.magnitude);
    let lol = StepMetrics::of(&series(|r| r.lol), args.magnitude);
    println!("  plant    {}: {}", names[axis], plant.describe());
    println!("  lol      {}: {} (identified parameters, config/tuning/lol.toml)", names[axis], lol.describe());
    println!("  standard {}: follows the command instantly", names[axis]);
    for other in (0..3).filter(|&i| i != axis) {
        let peak = held
            .iter()
            .map(|r| r.plant[other].abs())
            .fold(0.0, f64::max);
        println!(
            "  plant    {}: peak |w| {peak:.3} rad/s (commanded 0)",
            names[other]
        );
    }
    println!("wrote {} ({} rows)", args.output.display(), rows.len());
    Ok(())
}
