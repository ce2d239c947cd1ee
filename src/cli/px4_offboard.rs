//! `lolnmpc px4-offboard`: flies a PX4 v1.13 vehicle with the NMPC over a
//! MAVLink link in real time (a wall-clock 100 Hz loop, `px4::realtime`):
//! a real vehicle, or PX4 SITL running in real time with `lolnmpc sim --px4
//! --real-time` as its simulator. It arms only with `--arm`.

use std::path::PathBuf;

use super::protocol_args::ProtocolArgs;
use super::px4_fly::resolve_trajectory;
use super::CliError;
use crate::controller::NmpcSettings;
use crate::experiment::{CrashLimits, FlightSpec, Perturbation, Tuning};
use crate::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use crate::px4::realtime::{fly_realtime, RealTimeOptions, RealTimeRun};
use crate::px4::{Link, SitlConfig};
use crate::sim::{Faults, VehicleConfig};

/// Arguments of `lolnmpc px4-offboard`.
#[derive(clap::Args, Debug)]
pub struct Px4OffboardArgs {
    /// PX4's MAVLink link: `udpin:0.0.0.0:14540` (PX4 SITL's offboard port), `udpout:HOST:PORT`
    /// or `serial:/dev/ttyACM0:921600`.
    #[arg(long)]
    pub connect: String,
    /// Controller: any generated model (`lolnmpc model list`).
    #[arg(long, default_value = "lol")]
    pub model: String,
    /// A case name or a trajectory CSV file; PX4's local origin is its start point.
    #[arg(long)]
    pub trajectory: String,
    /// The vehicle file (required: the thrust curve, PX4's gains and the hover throttle come from it).
    #[arg(long)]
    pub vehicle: PathBuf,
    /// Controller configuration: `paper`, `tuned` or a folder of configuration files.
    #[arg(long, default_value = "tuned")]
    pub config: String,
    /// Bridge timings (the `[offboard]` section of a SITL file; default config/px4/sitl.toml).
    #[arg(long)]
    pub sitl: Option<PathBuf>,
    /// Arm the vehicle and fly. Without it the link, PX4's state and the setpoint stream are
    /// checked and the bridge stops before asking for OFFBOARD.
    #[arg(long)]
    pub arm: bool,
    /// Give up when the vehicle is not flying this long after the start (s), in [1, 600].
    #[arg(long, default_value_t = 60.0)]
    pub flying_within_s: f64,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

struct FlyRealTime<'a, 'b> {
    spec: &'a FlightSpec<'b>,
    settings: &'a NmpcSettings,
    options: RealTimeOptions,
    link: &'a mut Link,
}

impl ModelVisitor for FlyRealTime<'_, '_> {
    type Output = Result<RealTimeRun, String>;
    fn visit<M: Model>(self) -> Self::Output {
        fly_realtime::<M>(self.spec, self.settings, self.options, self.link)
    }
}

/// Runs `lolnmpc px4-offboard`.
pub fn run(args: Px4OffboardArgs) -> Result<(), CliError> {
    let vehicle = VehicleConfig::from_file(&args.vehicle).map_err(|e| format!("--vehicle: {e}"))?;
    let sitl = match &args.sitl {
        Some(path) => SitlConfig::from_file(path)?,
        None => SitlConfig::shipped(),
    };
    if !(args.flying_within_s.is_finite() && (1.0..=600.0).contains(&args.flying_within_s)) {
        return Err(format!("--flying-within-s: found {}, expected a time in [1, 600] s", args.flying_within_s).into());
    }
    let (trajectory, label) = resolve_trajectory(&args.trajectory, &vehicle)?;
    let tuning = Tuning::load(&args.config, &args.model)?;
    let settings = tuning.settings()?;
    let protocol = args.protocol.protocol()?;
    let faults = Faults::default();
    let spec = FlightSpec {
        vehicle: &vehicle,
        faults: &faults,
        trajectory: &trajectory,
        label: label.clone(),
        seed: 0,
        perturbation: Perturbation { position_std_m: 0.0, yaw_std_rad: 0.0 },
        protocol,
        crash: CrashLimits::default(),
    };
    let mut link = Link::open(&args.connect).map_err(|e| format!("--connect: {e}"))?;
    let options = RealTimeOptions { offboard: sitl.offboard, arm: args.arm, flying_within_s: args.flying_within_s };
    eprintln!("px4-offboard: {} on {label} over {}{}", args.model, args.connect, if args.arm { ", arming" } else { ", not arming (no --arm)" });
    let run = visit_model(&args.model, FlyRealTime { spec: &spec, settings: &settings, options, link: &mut link })
        .ok_or_else(|| format!("--model: unknown model `{}`: expected one of {}", args.model, MODEL_NAMES.join(", ")))??;
    println!("{}", tuning.describe());
    println!("trajectory      {label}: {:.2} s", trajectory.duration());
    println!("bridge          {:?} after {} controller ticks{}", run.phase, run.ticks_flown, if run.completed { " (the whole trajectory)" } else { "" });
    println!("missed ticks    {}", run.missed_ticks);
    for (t, event) in &run.events {
        println!("bridge event    {t:.2} s: {event}");
    }
    if run.completed {
        Ok(())
    } else {
        let cause = run.events.last().map_or_else(|| "no event".to_string(), |(t, e)| format!("{t:.2} s: {e}"));
        Err(format!("the trajectory was not flown to its end: {cause}").into())
    }
}
