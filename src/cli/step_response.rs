//! `lolnmpc step-response`: from hover, a body-rate step commanded to the
//! simulated plant (PX4 rate loop included), next to what the NMPC models
//! predict for the same command, with the lol model under each of its
//! parameter sets ([`param_sets`]): the paper's, the identified one the
//! experiments fly, and PX4's own rate loop mapped into the model (with and
//! without its D term).
//!
//! The CSV has one row per 10 ms: `t`, the commanded rates `w{x,y,z}_cmd`,
//! the plant's true rates `w{x,y,z}`, the standard model's prediction
//! `w{x,y,z}_standard` (it assumes the rates follow the command instantly,
//! so these equal the command) and, per lol parameter set, its prediction
//! `w{x,y,z}_lol_<set>` (its `Model::step` integrated open loop with
//! `u = [t_c, w_c]` from the measured state at the start of the step). All
//! rates FLU, rad/s. The motor_speed and motor_force models take rotor
//! commands, not rate commands, so they predict nothing here. A PNG of the
//! stepped axis goes next to the CSV.

use std::io::Write;
use std::path::PathBuf;

use clap::ValueEnum;

pub(crate) mod metrics;

use metrics::StepMetrics;

use super::{output_paths, ranges, CliError};
use crate::experiment::plots::{plot_step_response, StepSeries};
use crate::experiment::Tuning;
use crate::ident::{lol_param_index, px4_mapped_overrides, LolPrediction};
use crate::models::lol::{self, Lol};
use crate::models::Model;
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
    /// Output CSV; the figure goes next to it with the extension `.png`.
    #[arg(long, default_value = "step_response.csv")]
    output: PathBuf,
}

/// One lol parameter set the step is predicted with.
pub(crate) struct ParamSet {
    /// Short label (CSV column suffix, figure legend).
    pub(crate) label: &'static str,
    /// Where the values come from.
    pub(crate) source: &'static str,
    /// The full lol parameter vector.
    pub(crate) params: Vec<f64>,
}


/// The lol parameter sets compared on `config`'s plant: the paper's NMPC
/// values (the codegen defaults), the identified ones the experiments fly,
/// and PX4's rate loop of `config` mapped into the model
/// ([`px4_mapped_overrides`]) with and without its D term.
pub(crate) fn param_sets(config: &VehicleConfig) -> Result<Vec<ParamSet>, CliError> {
    let paper = Lol::PARAM_DEFAULTS.to_vec();
    let mut px4 = paper.clone();
    for (name, value) in px4_mapped_overrides(config, &paper)? {
        px4[lol_param_index(name)?] = value;
    }
    let mut px4_no_d = px4.clone();
    for index in [lol::PARAM_KD_X, lol::PARAM_KD_Y, lol::PARAM_KD_Z] {
        px4_no_d[index] = 0.0;
    }
    Ok(vec![
        ParamSet { label: "paper", source: "the paper's NMPC: codegen defaults (PI, no D, torque gains 1)", params: paper },
        ParamSet { label: "identified", source: "the experiments' tuning: config/tuning/tuned/lol.toml (`lolnmpc identify`, `lolnmpc tune`)", params: flown_lol_params()? },
        ParamSet { label: "px4", source: "PX4's P, I, D of the vehicle file, torque gains from its ESC, thrust law and arms", params: px4 },
        ParamSet { label: "px4_no_d", source: "as px4 with kd = 0", params: px4_no_d },
    ])
}

/// Whole number of samples in `seconds`, or an error naming the option.
fn samples(option: &str, seconds: f64) -> Result<usize, CliError> {
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(format!("--{option} {seconds}: expected a duration >= 0 s").into());
    }
    Ok((seconds / SAMPLE_DT).round() as usize)
}

/// One CSV row: time, command in force over the coming interval, and the
/// rates now of the plant, the standard model and the lol model under each
/// parameter set.
struct Row {
    t: f64,
    command: [f64; 3],
    plant: [f64; 3],
    standard: [f64; 3],
    lol: Vec<[f64; 3]>,
}

/// The lol model parameters as the experiments fly them: the codegen
/// defaults with the overrides of the `tuned` configuration (the identified
/// parameters, `config/tuning/tuned/lol.toml`).
fn flown_lol_params() -> Result<Vec<f64>, CliError> {
    let mut params = Lol::PARAM_DEFAULTS.to_vec();
    for (name, value) in Tuning::load("tuned", Lol::NAME)?.params {
        params[lol_param_index(&name)?] = value;
    }
    Ok(params)
}

/// Flies the step: `lead` samples of hover, `hold` of `step`, `tail` of zero rates.
fn fly(
    config: &VehicleConfig,
    sets: &[ParamSet],
    seed: u64,
    step: [f64; 3],
    (lead, hold, tail): (usize, usize, usize),
) -> Result<Vec<Row>, CliError> {
    let throttle = VehicleState::hover_throttle(config);
    let thrust = ThrottleModel::new(config).thrust(throttle);
    let initial = VehicleState::hover(config, [0.0, 0.0, 10.0].into(), 0.0);
    let mut sim = Simulator::new(config, seed, initial)?;
    let mut lol: Vec<LolPrediction> = Vec::new();
    let mut previous = [0.0; 3];
    let mut rows = Vec::with_capacity(lead + hold + tail + 1);
    for k in 0..=lead + hold + tail {
        let command = if (lead..lead + hold).contains(&k) {
            step
        } else {
            [0.0; 3]
        };
        if k == lead {
            lol = sets
                .iter()
                .map(|set| LolPrediction::new(sim.measurement(), thrust, &set.params))
                .collect::<Result<_, _>>()?;
        }
        let plant: [f64; 3] = sim.true_state().body_rate.into();
        rows.push(Row {
            t: k as f64 * SAMPLE_DT,
            command,
            plant,
            // The standard model's rates follow the command instantly.
            standard: previous,
            // Before the step the predictions have not started: they equal the plant.
            lol: if lol.is_empty() { vec![plant; sets.len()] } else { lol.iter().map(LolPrediction::rates).collect() },
        });
        sim.set_command(throttle, command)?;
        sim.advance(SAMPLE_DT)?;
        for model in &mut lol {
            model.step(command, SAMPLE_DT)?;
        }
        previous = command;
    }
    Ok(rows)
}

fn write_csv(path: &std::path::Path, sets: &[ParamSet], rows: &[Row]) -> Result<(), CliError> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut csv = std::io::BufWriter::new(file);
    write!(csv, "t,wx_cmd,wy_cmd,wz_cmd,wx,wy,wz,wx_standard,wy_standard,wz_standard")?;
    for set in sets {
        write!(csv, ",wx_lol_{0},wy_lol_{0},wz_lol_{0}", set.label)?;
    }
    writeln!(csv)?;
    for row in rows {
        write!(csv, "{:.2}", row.t)?;
        for v in [row.command, row.plant, row.standard].into_iter().chain(row.lol.iter().copied()).flatten() {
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
    let sets = param_sets(config)?;
    let rows = fly(config, &sets, seed, step, counts)?;
    Ok(series_of(&sets, &rows, axis as usize))
}

/// The stepped axis of `rows` as figure series.
fn series_of(sets: &[ParamSet], rows: &[Row], axis: usize) -> StepSeries {
    let pick = |f: fn(&Row) -> [f64; 3]| rows.iter().map(|r| f(r)[axis]).collect();
    StepSeries {
        t: rows.iter().map(|r| r.t).collect(),
        command: pick(|r| r.command),
        plant: pick(|r| r.plant),
        lol: sets
            .iter()
            .enumerate()
            .map(|(i, set)| (set.label.to_string(), rows.iter().map(|r| r.lol[i][axis]).collect()))
            .collect(),
        standard: pick(|r| r.standard),
    }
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
    let sets = param_sets(&config)?;
    let rows = fly(&config, &sets, args.seed, step, (lead, hold, tail))?;
    write_csv(&args.output, &sets, &rows)?;

    let names = ["roll", "pitch", "yaw"];
    let throttle = VehicleState::hover_throttle(&config);
    println!(
        "{} step of {} rad/s for {} s from hover at throttle {throttle:.4} ({source})",
        names[axis],
        args.magnitude,
        hold as f64 * SAMPLE_DT
    );
    // Step figures while the step is held, from the first sample after its
    // onset; prediction error from the onset to the end of the tail.
    let held = &rows[lead + 1..=lead + hold];
    let after = &rows[lead + 1..];
    let onset = rows[lead].t;
    let metrics = |pick: &dyn Fn(&Row) -> f64| {
        let samples: Vec<(f64, f64)> = held.iter().map(|r| (r.t - onset, pick(r))).collect();
        StepMetrics::of(&samples, args.magnitude)
    };
    let rmse = |pick: &dyn Fn(&Row) -> f64| {
        (after.iter().map(|r| (pick(r) - r.plant[axis]).powi(2)).sum::<f64>() / after.len() as f64).sqrt()
    };
    let cell = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    println!();
    println!("| response | rise 10-90 % (s) | overshoot (%) | settling +-{:.0} % (s) | rate prediction RMSE vs plant (rad/s) |", 100.0 * metrics::SETTLING_BAND);
    println!("|---|---|---|---|---|");
    let plant = metrics(&|r| r.plant[axis]);
    println!("| plant (PX4 rate loop) | {} | {:.1} | {} | - |", cell(plant.rise_s), plant.overshoot_pct, cell(plant.settling_s));
    for (i, set) in sets.iter().enumerate() {
        let pick = |r: &Row| r.lol[i][axis];
        let m = metrics(&pick);
        println!("| lol, {} | {} | {:.1} | {} | {:.3} |", set.label, cell(m.rise_s), m.overshoot_pct, cell(m.settling_s), rmse(&pick));
    }
    println!("| standard (rates = command) | 0 | 0.0 | 0 | {:.3} |", rmse(&|r: &Row| r.standard[axis]));
    println!();
    for set in &sets {
        println!("  lol, {}: {}", set.label, set.source);
    }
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
    let figure = args.output.with_extension("png");
    let title = format!("{} step of {} rad/s from hover: plant vs model predictions", names[axis], args.magnitude);
    plot_step_response(&figure, &title, names[axis], &series_of(&sets, &rows, axis))?;
    println!("wrote {} ({} rows), {}", args.output.display(), rows.len(), figure.display());
    Ok(())
}
