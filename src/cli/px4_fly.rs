//! `lolnmpc px4-fly`: one controller flying PX4 v1.13 SITL through the
//! offboard bridge, our plant as PX4's simulator, in lockstep.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use super::exit_status::{ExitStatusError, CRASHED};
use super::output_paths::prepare_dir;
use super::protocol_args::ProtocolArgs;
use super::{study_inputs, CliError};
use crate::controller::NmpcSettings;
use crate::experiment::plots::{plot_flight_error, plot_paths, ErrorSeries, FlownPath};
use crate::experiment::{case_trajectory, percentile, Case, CrashLimits, FlightOutcome, FlightSpec, FlightSummary, Perturbation, TrajectorySource, Tuning};
use crate::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use crate::px4::recording::Recorder;
use crate::px4::cosim::DRILL_TAIL_S;
use crate::px4::{fly_px4, Link, Px4Flight, Px4Links, Px4Process, SimEndpoint, SitlConfig};
use crate::sim::{Faults, VehicleConfig};
use crate::traj::{read_trajectory, Trajectory};

/// Arguments of `lolnmpc px4-fly`.
#[derive(clap::Args, Debug)]
pub struct Px4FlyArgs {
    /// Controller: any generated model (`lolnmpc model list`).
    #[arg(long, default_value = "lol")]
    pub model: String,
    /// A case name (`<cpc|pmm|poly>_<fig8|fig8_slanted|hypotrochoid>_<n>g`) or a trajectory CSV file.
    #[arg(long, default_value = "poly_fig8_2.5g")]
    pub trajectory: String,
    /// Seed of the plant's sensor noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Vehicle file (default: the paper's vehicle); its PX4 gains go into PX4's airframe.
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Controller configuration: `paper`, `tuned` or a folder of configuration files.
    #[arg(long, default_value = "tuned")]
    pub config: String,
    /// PX4 SITL file: home, HIL sensor rates and noise, offboard timings (default config/px4/sitl.toml).
    #[arg(long)]
    pub sitl: Option<PathBuf>,
    /// The PX4 v1.13 SITL binary (`<build>/bin/px4` of `make px4_sitl_default`), started for
    /// this flight with the vehicle's airframe; without it, a PX4 already running is expected
    /// to connect to `--sim-listen` and stream on `--offboard`.
    #[arg(long)]
    pub px4_bin: Option<PathBuf>,
    /// Where PX4 connects as to its simulator.
    #[arg(long, default_value = "tcpin:127.0.0.1:4560")]
    pub sim_listen: String,
    /// PX4's offboard MAVLink link.
    #[arg(long, default_value = "udpin:127.0.0.1:14540")]
    pub offboard: String,
    /// Record the MAVLink traffic of the first `--record-s` seconds of plant time to this file.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Seconds of plant time to record on the offboard link (PX4's HEARTBEAT, ODOMETRY,
    /// COMMAND_ACK, STATUSTEXT and all the bridge sends).
    #[arg(long, default_value_t = 1e9)]
    pub record_s: f64,
    /// Seconds after PX4 arms during which the simulator link is recorded in full.
    #[arg(long, default_value_t = 1.0)]
    pub record_sim_s: f64,
    /// A link-loss drill: this many seconds after arming the bridge's messages stop reaching
    /// PX4, and the run ends 3 s later (PX4's own failsafe flying meanwhile).
    #[arg(long)]
    pub drop_link_after_s: Option<f64>,
    /// Folder for the flight log, its figures and PX4's working folder.
    #[arg(long, default_value = "results/px4-fly")]
    pub out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// The reference of `--trajectory`: a file if one exists there, else a case name.
pub fn resolve_trajectory(name: &str, vehicle: &VehicleConfig) -> Result<(Trajectory, String), CliError> {
    let path = PathBuf::from(name);
    if path.exists() {
        let (trajectory, _) = read_trajectory(&path)?;
        let label = path.file_stem().map_or("trajectory".into(), |s| s.to_string_lossy().into_owned());
        return Ok((trajectory, label));
    }
    let case = Case::parse(name).map_err(|e| format!("--trajectory: no file `{name}` and not a case name: {e}"))?;
    Ok((case_trajectory(&case, &TrajectorySource::generated(), vehicle)?, case.name()))
}

struct FlyPx4<'a, 'b> {
    spec: &'a FlightSpec<'b>,
    settings: &'a NmpcSettings,
    sitl: &'a SitlConfig,
    links: &'a mut Px4Links,
}

impl ModelVisitor for FlyPx4<'_, '_> {
    type Output = Result<Px4Flight, String>;
    fn visit<M: Model>(self) -> Self::Output {
        fly_px4::<M>(self.spec, self.settings, self.sitl, self.links)
    }
}

/// Opens `address` in a thread, giving up after `timeout` (a `tcpin:` open
/// waits for PX4 to connect).
fn open_within(address: &str, timeout: Duration) -> Result<Link, String> {
    let (send, receive) = mpsc::channel();
    let owned = address.to_string();
    std::thread::spawn(move || send.send(Link::open(&owned)));
    receive.recv_timeout(timeout).map_err(|_| format!("{address}: PX4 did not connect within {timeout:?}"))?
}

/// Flies one model on one reference through PX4 (started from `px4_bin` in
/// `workdir` when given); the flight, and PX4's console log when started here.
/// The offboard link is opened into `offboard_slot` if it holds none and left
/// there for the next flight: the crate's UDP link keeps its port bound
/// after it is dropped (its reader thread waits for a message that never
/// comes), so flights one after another in one process share one.
#[allow(clippy::too_many_arguments)]
pub fn fly_through_px4(
    model: &str,
    spec: &FlightSpec,
    settings: &NmpcSettings,
    sitl: &SitlConfig,
    px4_bin: Option<&Path>,
    workdir: &Path,
    addresses: (&str, &str),
    offboard_slot: &mut Option<Link>,
    record: Option<(&Path, f64, f64)>,
    drop_link_after_s: Option<f64>,
) -> Result<(Px4Flight, Option<PathBuf>), CliError> {
    let mut process = px4_bin.map(|bin| Px4Process::start(bin, spec.vehicle, workdir)).transpose()?;
    let simulator = open_within(addresses.0, Duration::from_secs(120))
        .map_err(|e| match &mut process {
            Some(p) => format!("{e} (PX4 exited: {}; see {})", p.exited().unwrap_or_else(|| "no".into()), p.log_path().display()),
            None => e,
        })?;
    let offboard = match offboard_slot.take() {
        Some(link) => {
            // What the previous flight's PX4 sent after its end.
            while link.poll()?.is_some() {}
            link
        }
        None => Link::open(addresses.1)?,
    };
    let recorder = match record {
        Some((path, _, _)) => Some(Recorder::new(std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| format!("--record {}: {e}", path.display()))?))),
        None => None,
    };
    let mut links = Px4Links {
        simulator: SimEndpoint::new(simulator),
        offboard,
        recorder,
        record_until_s: record.map_or(0.0, |(_, s, _)| s),
        record_simulator_s: record.map_or(0.0, |(_, _, s)| s),
        drop_link_after_s,
    };
    let flight = visit_model(model, FlyPx4 { spec, settings, sitl, links: &mut links });
    *offboard_slot = Some(links.offboard);
    let flight = flight.ok_or_else(|| format!("--model: unknown model `{model}`: expected one of {}", MODEL_NAMES.join(", ")))??;
    Ok((flight, process.as_ref().map(|p| p.log_path().to_path_buf())))
}

/// What a link-loss drill did, in place of a tracking outcome (the run ends
/// [`DRILL_TAIL_S`] after the drop, so it is no tracking result): when the
/// bridge's messages stopped, how the flight ended and what PX4 did meanwhile.
fn drill_outcome(after_s: f64, flight: &Px4Flight, last_tick_t: Option<f64>) -> String {
    let dropped_at = flight.armed_at_s + after_s;
    let crash = flight.log.crash.as_ref().map_or(String::new(), |c| format!("; the vehicle crashed: {c}"));
    let px4: Vec<String> =
        flight.events.iter().filter(|(t, _)| *t >= dropped_at).map(|(t, e)| format!("{:.2} s after the drop: {e}", t - dropped_at)).collect();
    format!(
        "outcome         link-loss drill (not scored): the bridge's messages stopped reaching PX4 at {dropped_at:.2} s of plant time          ({after_s} s after arming) and the run ended {DRILL_TAIL_S} s later{}{crash}; {}",
        last_tick_t.map_or(String::new(), |t| format!(", {t:.2} s into the trajectory")),
        if px4.is_empty() { "the bridge saw no change from PX4 (its failsafe is PX4's to report)".to_string() } else { px4.join("; ") }
    )
}

/// Runs `lolnmpc px4-fly`.
pub fn run(args: Px4FlyArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let sitl = match &args.sitl {
        Some(path) => SitlConfig::from_file(path)?,
        None => SitlConfig::shipped(),
    };
    let (trajectory, label) = resolve_trajectory(&args.trajectory, &vehicle)?;
    let tuning = Tuning::load(&args.config, &args.model)?;
    let protocol = args.protocol.protocol()?;
    prepare_dir("--out", &args.out)?;
    let faults = Faults::default();
    let spec = FlightSpec {
        vehicle: &vehicle,
        faults: &faults,
        trajectory: &trajectory,
        label: label.clone(),
        seed: args.seed,
        perturbation: Perturbation { position_std_m: 0.0, yaw_std_rad: 0.0 },
        protocol,
        crash: CrashLimits::default(),
    };
    let stem = format!("{label}_{}_px4_seed{}", args.model, args.seed);
    let workdir = args.out.join(format!("{stem}_px4"));
    let (flight, px4_log) = fly_through_px4(
        &args.model,
        &spec,
        &tuning.settings()?,
        &sitl,
        args.px4_bin.as_deref(),
        &workdir,
        (&args.sim_listen, &args.offboard),
        &mut None,
        args.record.as_deref().map(|p| (p, args.record_s, args.record_sim_s)),
        args.drop_link_after_s,
    )?;
    let log = &flight.log;
    let summary = FlightSummary::of(log);
    let log_path = args.out.join(format!("{stem}.csv"));
    log.write_csv(&log_path)?;
    let reference: Vec<[f64; 3]> = trajectory.samples().iter().map(|x| [x.p.x, x.p.y, x.p.z]).collect();
    let flown: Vec<[f64; 3]> = log.ticks.iter().map(|t| [t.position.x, t.position.y, t.position.z]).collect();
    let path_png = args.out.join(format!("{stem}_path.png"));
    plot_paths(&path_png, &format!("{label}: {} through PX4 SITL, flown vs reference", args.model), &reference, &[FlownPath { label: &args.model, points: &flown }])?;
    let error_png = args.out.join(format!("{stem}_error.png"));
    plot_flight_error(&error_png, &format!("{label}: {} through PX4 SITL, tracking error and thrust", args.model), &ErrorSeries::of(log))?;
    println!("{}", tuning.describe());
    println!("trajectory {label}: {:.2} s, through PX4 v1.13 SITL (EKF2, rate controller, mixer)", log.reference_duration);
    println!("protocol        {protocol}");
    println!("armed in OFFBOARD at t = {:.2} s of plant time", flight.armed_at_s);
    match args.drop_link_after_s {
        Some(after) => println!("{}", drill_outcome(after, &flight, log.ticks.last().map(|t| t.t))),
        None => {
            println!("outcome         {}", summary.outcome);
            if summary.outcome.has_tracking_result() {
                println!("rmse position   {:.4} m", summary.rmse_position_m);
            }
        }
    }
    println!("max speed       {:.2} m/s", summary.max_speed_m_s);
    println!("crashed         {}", summary.crash.as_deref().unwrap_or("no"));
    println!("missed ticks    {}", flight.missed_ticks);
    let mut ages = flight.state_ages_s.clone();
    ages.sort_by(f64::total_cmp);
    if !ages.is_empty() {
        let ms = |q: f64| 1e3 * percentile(&ages, q);
        println!("state age (ms)  median {:.1}  p95 {:.1}  max {:.1} (PX4's ODOMETRY sample to the tick)", ms(0.5), ms(0.95), ms(1.0));
    }
    println!("tick time (us)  median {:.0}  p99 {:.0}  max {:.0}", summary.tick_time.median_us, summary.tick_time.p99_us, summary.tick_time.max_us);
    for (t, event) in &flight.events {
        println!("bridge event    {t:.2} s: {event}");
    }
    println!("flight log      {}", log_path.display());
    println!("figures         {}, {}", path_png.display(), error_png.display());
    if let Some(px4_log) = px4_log {
        println!("PX4 console     {}", px4_log.display());
    }
    match summary.outcome {
        FlightOutcome::Tracked => Ok(()),
        _ if args.drop_link_after_s.is_some() => Ok(()),
        outcome => Err(ExitStatusError { status: CRASHED, message: format!("{outcome}: {}", summary.crash.as_deref().unwrap_or("no tracking result")) }.into()),
    }
}
