//! `lolnmpc diagnose`: the standard NMPC and LoL-NMPC on one trajectory, the
//! same plant, seed and protocol, side by side: position RMSE; the rotor
//! thrust and body-rate prediction error over the horizon (how well each
//! model predicts the plant it controls); and where along the trajectory the
//! error arises (time windows with the reference speed and acceleration, the
//! commanded rates, how far the true rates lag them, motor saturation).
//!
//! Writes both flight logs, `<label>_seed<n>_prediction.csv` (per node) and
//! `<label>_seed<n>_segments.csv` (per window) into `--out`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::ValueEnum;

mod segments;

use segments::{segments, Segment};

use super::protocol_args::ProtocolArgs;
use super::{ranges, study_inputs, CliError};
use crate::experiment::{
    case_trajectory, fly_model, rate_prediction_rmse, thrust_prediction_rmse, Case, CrashLimits, FlightLog, FlightSpec,
    Perturbation, TrajectorySource, Tuning,
};
use crate::ident::{lol_param_index, px4_mapped_overrides};
use crate::models::lol::{self, Lol};
use crate::models::Model;
use crate::sim::VehicleConfig;
use crate::traj::{read_trajectory, Trajectory};

/// Which low-level parameters lol flies with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LolParams {
    /// The experiments' tuning (the `tuned` configuration, config/tuning/tuned/).
    Identified,
    /// The paper's NMPC values (the codegen defaults: PI, no D, torque gains 1).
    Paper,
    /// PX4's P, I, D of the vehicle file with torque gains from its ESC, thrust law and arms.
    Px4,
}

/// Arguments of `lolnmpc diagnose`.
#[derive(clap::Args, Debug)]
pub struct DiagnoseArgs {
    /// A case name or a trajectory CSV file (as `lolnmpc fly`).
    #[arg(long, default_value = "poly_fig8_3.5g")]
    trajectory: String,
    /// Seed of the plant noise and the initial perturbation (both controllers).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Vehicle file (default: the paper's vehicle, config/vehicle/paper.toml).
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// lol's low-level parameters, applied before `--set-lol`.
    #[arg(long, value_enum, default_value = "identified")]
    lol_params: LolParams,
    /// Tuning overrides for the standard NMPC (as `fly --set`).
    #[arg(long = "set-standard")]
    set_standard: Vec<String>,
    /// Tuning overrides for LoL-NMPC (as `fly --set`).
    #[arg(long = "set-lol")]
    set_lol: Vec<String>,
    /// Length of the time windows (s), in [0.1, 3600].
    #[arg(long, default_value_t = 2.0, value_parser = ranges::diagnose_window)]
    window: f64,
    /// Windows printed: those where lol's RMSE exceeds standard's the most, in [1, 1000].
    #[arg(long, default_value_t = 6, value_parser = ranges::diagnose_worst)]
    worst: usize,
    /// Folder for the logs and tables.
    #[arg(long, default_value = "results/diagnose")]
    out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    protocol: ProtocolArgs,
}

/// Runs `lolnmpc diagnose`.
pub fn run(args: DiagnoseArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let (trajectory, label) = trajectory(&args.trajectory, &vehicle)?;
    let lol_overrides = [lol_param_overrides(args.lol_params, &vehicle)?, args.set_lol.clone()].concat();
    let mut logs = Vec::new();
    for (model, overrides) in [("standard", &args.set_standard), ("lol", &lol_overrides)] {
        let tuning = Tuning::load("tuned", model)?.with_overrides(overrides)?;
        let spec = FlightSpec {
            vehicle: &vehicle,
            faults: &Default::default(),
            trajectory: &trajectory,
            label: label.clone(),
            seed: args.seed,
            perturbation: Perturbation::default(),
            protocol: args.protocol.protocol()?,
            crash: CrashLimits::default(),
        };
        println!("{}", tuning.describe());
        logs.push(fly_model(model, &spec, &tuning.settings()?)?);
    }
    std::fs::create_dir_all(&args.out)?;
    let stem = format!("{label}_seed{}", args.seed);
    for log in &logs {
        log.write_csv(&args.out.join(format!("{stem}_{}.csv", log.controller)))?;
    }
    let (standard, lol) = (&logs[0], &logs[1]);
    println!("\n{label}, seed {}, lol parameters {:?}, plant {}", args.seed, args.lol_params, vehicle_source(&args.vehicle));
    for log in &logs {
        let crash = log.crash.as_ref().map_or(String::new(), |c| format!(", crashed: {c}"));
        println!("  {:<8} position RMSE {:.4} m{crash}", log.controller, position_rmse(log));
    }
    let prediction = prediction_table(standard, lol);
    print!("\n{prediction}");
    write(&args.out.join(format!("{stem}_prediction.csv")), &prediction_csv(standard, lol))?;
    let (ours, theirs) = (segments(lol, args.window), segments(standard, args.window));
    write(&args.out.join(format!("{stem}_segments.csv")), &segments_csv(&theirs, &ours))?;
    print!("\n{}", segments_table(&theirs, &ours, args.worst));
    println!("\nwrote {} (logs, {stem}_prediction.csv, {stem}_segments.csv)", args.out.display());
    Ok(())
}

fn trajectory(name: &str, vehicle: &VehicleConfig) -> Result<(Trajectory, String), CliError> {
    let path = PathBuf::from(name);
    if path.exists() {
        let (trajectory, _) = read_trajectory(&path)?;
        let label = path.file_stem().map_or("trajectory".into(), |s| s.to_string_lossy().into_owned());
        return Ok((trajectory, label));
    }
    let case = Case::parse(name).map_err(|e| format!("--trajectory: no file `{name}` and not a case name: {e}"))?;
    Ok((case_trajectory(&case, &TrajectorySource::generated(), vehicle)?, case.name()))
}

fn vehicle_source(path: &Option<PathBuf>) -> String {
    path.as_ref().map_or("config/vehicle/paper.toml (shipped)".to_string(), |p| p.display().to_string())
}

/// `p.<name>=<value>` overrides that put lol's low-level parameters on the set `choice`.
fn lol_param_overrides(choice: LolParams, vehicle: &VehicleConfig) -> Result<Vec<String>, CliError> {
    let as_set = |pairs: Vec<(&str, f64)>| pairs.into_iter().map(|(n, v)| format!("p.{n}={v:e}")).collect();
    Ok(match choice {
        LolParams::Identified => Vec::new(),
        LolParams::Paper => as_set(
            Lol::PARAM_NAMES
                .iter()
                .zip(Lol::PARAM_DEFAULTS)
                .enumerate()
                .filter(|(index, _)| LOW_LEVEL.contains(index))
                .map(|(_, (name, value))| (*name, *value))
                .collect(),
        ),
        LolParams::Px4 => {
            let mut params = Lol::PARAM_DEFAULTS.to_vec();
            for (name, value) in &Tuning::load("tuned", Lol::NAME)?.params {
                params[lol_param_index(name)?] = *value;
            }
            as_set(px4_mapped_overrides(vehicle, &params)?)
        }
    })
}

/// lol's low-level parameters (rate loop, mixer, motors).
const LOW_LEVEL: [usize; 14] = [
    lol::PARAM_KP_X,
    lol::PARAM_KP_Y,
    lol::PARAM_KP_Z,
    lol::PARAM_KI_X,
    lol::PARAM_KI_Y,
    lol::PARAM_KI_Z,
    lol::PARAM_KD_X,
    lol::PARAM_KD_Y,
    lol::PARAM_KD_Z,
    lol::PARAM_TORQUE_GAIN_X,
    lol::PARAM_TORQUE_GAIN_Y,
    lol::PARAM_TORQUE_GAIN_Z,
    lol::PARAM_K_MOT,
    lol::PARAM_F_MAX,
];

fn position_rmse(log: &FlightLog) -> f64 {
    let n = log.ticks.len().max(1) as f64;
    (log.ticks.iter().map(|t| (t.position - t.reference_position).norm_squared()).sum::<f64>() / n).sqrt()
}

fn prediction_csv(standard: &FlightLog, lol: &FlightLog) -> String {
    let (fs, fl) = (thrust_prediction_rmse(standard), thrust_prediction_rmse(lol));
    let (ws, wl) = (rate_prediction_rmse(standard), rate_prediction_rmse(lol));
    let mut out = String::from("node,tau_s,thrust_rmse_standard_n,thrust_rmse_lol_n,rate_rmse_standard_rad_s,rate_rmse_lol_rad_s\n");
    for (k, tau) in lol.node_times.iter().enumerate() {
        let _ = writeln!(out, "{k},{tau},{},{},{},{}", fs[k], fl[k], ws[k], wl[k]);
    }
    out
}

fn prediction_table(standard: &FlightLog, lol: &FlightLog) -> String {
    let (fs, fl) = (thrust_prediction_rmse(standard), thrust_prediction_rmse(lol));
    let (ws, wl) = (rate_prediction_rmse(standard), rate_prediction_rmse(lol));
    let mut out = String::from("prediction error over the horizon (RMSE over ticks and rotors / axes, plant's true values)\n\n");
    out.push_str("| node | tau (s) | thrust standard (N) | thrust lol (N) | rates standard (rad/s) | rates lol (rad/s) |\n|---|---|---|---|---|---|\n");
    for (k, tau) in lol.node_times.iter().enumerate() {
        let _ = writeln!(out, "| {k} | {tau:.2} | {:.3} | {:.3} | {:.3} | {:.3} |", fs[k], fl[k], ws[k], wl[k]);
    }
    out
}

const SEGMENT_COLUMNS: &str = "t0_s,t1_s,ref_speed_m_s,ref_peak_accel_m_s2,rmse_standard_m,rmse_lol_m,\
cmd_rate_standard_rad_s,cmd_rate_lol_rad_s,rate_lag_standard_rad_s,rate_lag_lol_rad_s,saturated_standard,saturated_lol";

fn segments_csv(standard: &[Segment], lol: &[Segment]) -> String {
    let mut out = format!("{SEGMENT_COLUMNS}\n");
    for (s, l) in standard.iter().zip(lol) {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            l.t.0, l.t.1, l.speed_m_s, l.peak_accel_m_s2, s.rmse_m, l.rmse_m, s.command_rate_rad_s, l.command_rate_rad_s,
            s.rate_lag_rad_s, l.rate_lag_rad_s, s.saturated, l.saturated
        );
    }
    out
}

/// The `worst` windows by lol's RMSE minus standard's, in time order, and
/// the correlation over all windows of that difference with each quantity.
fn segments_table(standard: &[Segment], lol: &[Segment], worst: usize) -> String {
    let pairs: Vec<(&Segment, &Segment)> = standard.iter().zip(lol).collect();
    let mut order: Vec<usize> = (0..pairs.len()).collect();
    order.sort_by(|&a, &b| {
        let d = |i: usize| pairs[i].1.rmse_m - pairs[i].0.rmse_m;
        d(b).total_cmp(&d(a))
    });
    let mut shown: Vec<usize> = order.into_iter().take(worst).collect();
    shown.sort();
    let mut out = format!("windows where lol loses most ({} of {}; standard / lol)\n\n", shown.len(), pairs.len());
    out.push_str("| t (s) | ref speed (m/s) | ref peak accel (m/s2) | RMSE (m) | cmd rate RMS (rad/s) | rate lag RMS (rad/s) | saturated |\n|---|---|---|---|---|---|---|\n");
    for i in shown {
        let (s, l) = pairs[i];
        let _ = writeln!(
            out,
            "| {:.1}-{:.1} | {:.1} | {:.1} | {:.3} / {:.3} | {:.2} / {:.2} | {:.2} / {:.2} | {:.0} % / {:.0} % |",
            l.t.0, l.t.1, l.speed_m_s, l.peak_accel_m_s2, s.rmse_m, l.rmse_m, s.command_rate_rad_s, l.command_rate_rad_s,
            s.rate_lag_rad_s, l.rate_lag_rad_s, 100.0 * s.saturated, 100.0 * l.saturated
        );
    }
    let gap: Vec<f64> = pairs.iter().map(|(s, l)| l.rmse_m - s.rmse_m).collect();
    let columns: [(&str, Vec<f64>); 4] = [
        ("reference speed", pairs.iter().map(|(_, l)| l.speed_m_s).collect()),
        ("reference peak acceleration", pairs.iter().map(|(_, l)| l.peak_accel_m_s2).collect()),
        ("lol's commanded rate", pairs.iter().map(|(_, l)| l.command_rate_rad_s).collect()),
        ("lol's rate lag", pairs.iter().map(|(_, l)| l.rate_lag_rad_s).collect()),
    ];
    out.push_str("\ncorrelation over windows of (lol RMSE - standard RMSE) with:");
    for (name, values) in columns {
        let _ = write!(out, " {name} {:.2};", correlation(&gap, &values));
    }
    out.push('\n');
    out
}

/// Pearson correlation; 0 where either side is constant.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()) as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
    let (ma, mb) = (mean(a), mean(b));
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma).powi(2);
        bb += (y - mb).powi(2);
    }
    if aa > 0.0 && bb > 0.0 { ab / (aa * bb).sqrt() } else { 0.0 }
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()).into())
}
