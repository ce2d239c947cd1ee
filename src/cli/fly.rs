//! `lolnmpc fly`: one controller on one trajectory in the simulator.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use super::exit_status::{ExitStatusError, CRASHED, NEVER_SOLVED};
use super::output_paths::prepare_dir;
use super::protocol_args::ProtocolArgs;
use super::{study_inputs, CliError};
use crate::experiment::plots::{plot_flight_error, plot_paths, ErrorSeries, FlownPath};
use crate::experiment::{
    case_trajectory, fly_model_reporting, Case, CrashLimits, CONTROL_DT, FlightOutcome, FlightSpec, FlightSummary, Perturbation, Scenario,
    TrajectorySource, Tuning,
};
use crate::traj::read_trajectory;

/// Arguments of `lolnmpc fly`.
#[derive(clap::Args, Debug)]
pub struct FlyArgs {
    /// Controller: any generated model (`lolnmpc model list`).
    #[arg(long, default_value = "lol")]
    pub model: String,
    /// A case name (`<cpc|pmm|poly>_<fig8|fig8_slanted|hypotrochoid>_<n>g`, generated
    /// by lolnmpc) or a trajectory CSV file (native or one of the paper's formats).
    #[arg(long, default_value = "poly_fig8_2.5g")]
    pub trajectory: String,
    /// Seed of the plant noise and the initial perturbation.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Vehicle file (default: the paper's vehicle, config/vehicle/paper.toml).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Controller configuration: `paper`, `tuned` (`config/tuning/<config>/<model>.toml`)
    /// or a folder of configuration files.
    #[arg(long, default_value = "tuned")]
    pub config: String,
    /// Overrides on top of the configuration: `w.<residual>=<weight>`, `we.<residual>=<weight>` (weights in [0, 1e6]),
    /// `p.<param>=<value>` (within the parameter's physical range, e.g. mass in [0.01, 100] kg;
    /// docs/tuning.md lists them), `relax=<node|off>`.
    #[arg(long = "set")]
    pub overrides: Vec<String>,
    /// Fault scenario (`lolnmpc robustness --list` describes them): nominal,
    /// mass_plus_20, mass_minus_10, motor_85, cog_offset_2cm, gusts_5ms,
    /// latency_30ms, dropouts_100ms, rpm_lost, integrator_unpublished, nan_estimate, sensing_noise, px4_mavlink.
    #[arg(long, default_value = "nominal")]
    pub scenario: String,
    /// Folder for the flight log (CSV) and its figures (`<log>_path.png`, `<log>_error.png`).
    #[arg(long, default_value = "results/fly")]
    pub out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc fly`.
pub fn run(args: FlyArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let path = PathBuf::from(&args.trajectory);
    let (trajectory, label) = if path.exists() {
        let (trajectory, _) = read_trajectory(&path)?;
        let label = path.file_stem().map_or("trajectory".into(), |s| s.to_string_lossy().into_owned());
        (trajectory, label)
    } else {
        let case = Case::parse(&args.trajectory)
            .map_err(|e| format!("--trajectory: no file `{}` and not a case name: {e}", args.trajectory))?;
        (case_trajectory(&case, &TrajectorySource::generated(), &vehicle)?, case.name())
    };
    let tuning = Tuning::load(&args.config, &args.model)?.with_overrides(&args.overrides)?;
    let scenario = Scenario::from_name(&args.scenario).map_err(|e| format!("--scenario: {e}"))?;
    let (plant, faults) = scenario.plant(&vehicle, args.seed);
    let protocol = args.protocol.protocol()?;
    prepare_dir("--out", &args.out)?;
    let spec = FlightSpec {
        vehicle: &plant,
        faults: &faults,
        trajectory: &trajectory,
        label: label.clone(),
        seed: args.seed,
        perturbation: Perturbation::default(),
        protocol,
        crash: CrashLimits::default(),
    };
    let bar = flight_progress_bar();
    let flown = fly_model_reporting(&args.model, &spec, &tuning.settings()?, &mut |done, total| {
        show_progress(&bar, &label, done, total)
    });
    bar.finish_and_clear();
    let log = flown?;
    let summary = FlightSummary::of(&log);
    let stem = format!("{}_{}{}_seed{}", label, args.model, scenario.file_suffix(), args.seed);
    let log_path = args.out.join(format!("{stem}.csv"));
    log.write_csv(&log_path)?;
    let reference: Vec<[f64; 3]> = trajectory.samples().iter().map(|x| [x.p.x, x.p.y, x.p.z]).collect();
    let flown: Vec<[f64; 3]> = log.ticks.iter().map(|t| [t.position.x, t.position.y, t.position.z]).collect();
    let path_png = args.out.join(format!("{stem}_path.png"));
    let title = format!("{label}: {} seed {}, flown vs reference", args.model, args.seed);
    plot_paths(&path_png, &title, &reference, &[FlownPath { label: &args.model, points: &flown }])?;
    let error_png = args.out.join(format!("{stem}_error.png"));
    let title = format!("{label}: {} seed {}, tracking error and thrust", args.model, args.seed);
    plot_flight_error(&error_png, &title, &ErrorSeries::of(&log))?;
    println!("{}", tuning.describe());
    println!("trajectory {label}: {:.2} s", log.reference_duration);
    println!("scenario        {scenario}: {}", scenario.description());
    println!("protocol        {protocol}");
    println!("outcome         {}", summary.outcome);
    if summary.outcome.has_tracking_result() {
        println!("rmse position   {:.4} m", summary.rmse_position_m);
    } else {
        println!("rmse position   none (no tracking result)");
    }
    println!("max speed       {:.2} m/s", summary.max_speed_m_s);
    println!("crashed         {}", summary.crash.as_deref().unwrap_or("no"));
    println!(
        "tick time (us)  median {:.0}  p99 {:.0}  max {:.0}",
        summary.tick_time.median_us, summary.tick_time.p99_us, summary.tick_time.max_us
    );
    println!(
        "  linearise {:.0}  assemble {:.0}  solve {:.0} (medians)",
        summary.linearise_time.median_us, summary.assemble_time.median_us, summary.solve_time.median_us
    );
    println!(
        "fallback ticks  {} of {} ({} trajectory + {} hover before it; throttle clipped {}, motor saturated {})",
        summary.fallback_ticks,
        log.stats.ticks,
        summary.ticks,
        log.stats.ticks.saturating_sub(summary.ticks as u64),
        summary.throttle_clipped_ticks,
        summary.saturated_ticks
    );
    println!(
        "solver failures {}; open-loop estimate ticks {}; predicted estimate ticks {}; invariant violations {}{}",
        summary.solver_failures,
        summary.open_loop_estimate_ticks,
        summary.predicted_estimate_ticks,
        summary.invariant_violations,
        summary.first_violation.as_deref().map_or(String::new(), |v| format!(" (first: {v})"))
    );
    println!(
        "thrust prediction rmse (N): node 1 {:.3}, last node {:.3}",
        summary.thrust_prediction_rmse.get(1).copied().unwrap_or(0.0),
        summary.thrust_prediction_rmse.last().copied().unwrap_or(0.0)
    );
    println!("flight log      {}", log_path.display());
    println!("figures         {}, {}", path_png.display(), error_png.display());
    if let Some(first) = &summary.first_violation {
        return Err(format!("{} ticks broke the command invariants, first {first}", summary.invariant_violations).into());
    }
    let crash = summary.crash.as_deref().unwrap_or("no crash");
    let (status, message) = match summary.outcome {
        FlightOutcome::Tracked => return Ok(()),
        FlightOutcome::NeverSolved => (
            NEVER_SOLVED,
            format!("{}: {} of {} ticks fell back ({crash}); no tracking result", summary.outcome, summary.fallback_ticks, log.stats.ticks),
        ),
        FlightOutcome::Crashed => (CRASHED, format!("{}: {crash} at t = {:.2} s", summary.outcome, log.ticks.last().map_or(0.0, |t| t.t))),
        FlightOutcome::CrashedBeforeStart => (CRASHED, format!("{}: {crash}; no tracking result", summary.outcome)),
    };
    Err(ExitStatusError { status, message }.into())
}

/// A progress bar on stderr (drawn only where stderr is a terminal): long
/// flights (up to an hour of trajectory) show how far they are.
fn flight_progress_bar() -> ProgressBar {
    let bar = ProgressBar::new(0);
    if let Ok(style) = ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {msg} ({eta} left)") {
        bar.set_style(style);
    }
    bar
}

/// Moves `bar` once per simulated second of the flight `label`.
fn show_progress(bar: &ProgressBar, label: &str, done: usize, total: usize) {
    if done % TICKS_PER_PROGRESS_UPDATE == 0 || done == total {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(format!("{label}: {:.0} of {:.0} s flown", done as f64 * CONTROL_DT, total as f64 * CONTROL_DT));
    }
}

/// Control ticks between two progress updates (1 s of flight at 100 Hz).
const TICKS_PER_PROGRESS_UPDATE: usize = 100;
