//! `lolnmpc step-response`: from hover, a body-rate step commanded to the
//! simulated plant (PX4 rate loop included), next to what the NMPC models
//! predict for the same command.
//!
//! The CSV has one row per 10 ms: `t`, the commanded rates `w{x,y,z}_cmd`,
//! the plant's true rates `w{x,y,z}`, the standard model's prediction
//! `w{x,y,z}_standard` (it assumes the rates follow the command instantly,
//! so these equal the command) and the lol model's prediction `w{x,y,z}_lol`
//! (its `Model::step` integrated open loop with `u = [t_c, w_c]` from the
//! measured state at the start of the step). All rates FLU, rad/s. The
//! motor_speed and motor_force models take rotor commands, not rate
//! commands, so they predict nothing here.

use std::io::Write;
use std::path::PathBuf;

use clap::ValueEnum;

use super::CliError;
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
    /// Step size (rad/s, FLU sign).
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    magnitude: f64,
    /// How long the step is held (s).
    #[arg(long, default_value_t = 0.5)]
    duration: f64,
    /// Hover before the step (s).
    #[arg(long, default_value_t = 0.1)]
    lead: f64,
    /// Zero-rate command after the step (s).
    #[arg(long, default_value_t = 0.5)]
    tail: f64,
    /// Seed of the sensing noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output CSV.
    #[arg(long, default_value = "step_response.csv")]
    output: PathBuf,
}

/// Rise time (10 % to 90 %) and overshoot of one response to a step of size `target`.
struct StepMetrics {
    rise_s: Option<f64>,
    overshoot_pct: f64,
}

impl StepMetrics {
    /// From samples `(t, y)` taken while the step is held (t from the step onset).
    fn of(samples: &[(f64, f64)], target: f64) -> Self {
        let crossing = |level: f64| {
            samples
                .iter()
                .find(|(_, y)| y / target >= level)
                .map(|(t, _)| *t)
        };
        let rise_s = crossing(0.1).zip(crossing(0.9)).map(|(t10, t90)| t90 - t10);
        let peak = samples
            .iter()
            .map(|(_, y)| y / target)
            .fold(f64::NEG_INFINITY, f64::max);
        Self {
            rise_s,
            overshoot_pct: 100.0 * (peak - 1.0).max(0.0),
        }
    }

    fn describe(&self) -> String {
        let rise = self.rise_s.map_or("90 % not reached".to_string(), |r| {
            format!("rise {:.3} s", r)
        });
        format!("{rise}, overshoot {:.1} %", self.overshoot_pct)
    }
}

/// Whole number of samples in `seconds`, or an error naming the option.
fn samples(option: &str, seconds: f64) -> Result<usize, CliError> {
    if !(seconds.is_finite() && seconds >= 0.0) {
        return Err(format!("--{option} {seconds}: expected a duration >= 0 s").into());
    }
    Ok((seconds / SAMPLE_DT).round() as usize)
}

/// The lol model's open-loop rate prediction, one sample per [`SAMPLE_DT`].
struct LolPrediction {
    params: Vec<f64>,
    state: Vec<f64>,
    next: Vec<f64>,
    rates_at: usize,
    throttle: f64,
}

impl LolPrediction {
    /// Starts from a measurement; `thrust_n` is the collective thrust the plant's throttle holds.
    fn new(measurement: &[f64], thrust_n: f64) -> Result<Self, CliError> {
        let params = Lol::PARAM_DEFAULTS.to_vec();
        let f_max = Lol::PARAM_NAMES
            .iter()
            .position(|n| *n == "f_max")
            .map(|i| params[i])
            .ok_or("lol model has no f_max parameter")?;
        let rates_at = Lol::STATE_GROUPS
            .iter()
            .find(|g| g.name == "w")
            .ok_or("lol model has no state group w")?
            .start;
        let mut state = vec![0.0; Lol::NX];
        Lol::state_from_measurement(measurement, &params, &mut state)?;
        // The model's t_c is a normalised rotor speed: collective thrust = 4 f_max t_c^2.
        let throttle = (thrust_n / (4.0 * f_max)).sqrt();
        Ok(Self {
            params,
            next: state.clone(),
            state,
            rates_at,
            throttle,
        })
    }

    fn rates(&self) -> [f64; 3] {
        [
            self.state[self.rates_at],
            self.state[self.rates_at + 1],
            self.state[self.rates_at + 2],
        ]
    }

    fn step(&mut self, command: [f64; 3]) -> Result<(), CliError> {
        let u = [self.throttle, command[0], command[1], command[2]];
        Lol::step(&self.state, &u, &self.params, SAMPLE_DT, &mut self.next)?;
        std::mem::swap(&mut self.state, &mut self.next);
        Ok(())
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
        return Err(format!(
            "--magnitude {}: expected a finite, non-zero rate (rad/s)",
            args.magnitude
        )
        .into());
    }
    let (lead, hold, tail) = (
        samples("lead", args.lead)?,
        samples("duration", args.duration)?,
        samples("tail", args.tail)?,
    );
    if hold == 0 {
        return Err(format!(
            "--duration {}: expected at least {SAMPLE_DT} s",
            args.duration
        )
        .into());
    }
    let axis = args.axis as usize;
    let throttle = VehicleState::hover_throttle(&config);
    let thrust = ThrottleModel::new(&config).thrust(throttle);
    let mut sim = Simulator::new(
        &config,
        args.seed,
        VehicleState::hover(&config, [0.0, 0.0, 10.0].into(), 0.0),
    )?;
    let mut csv = std::io::BufWriter::new(
        std::fs::File::create(&args.output)
            .map_err(|e| format!("{}: {e}", args.output.display()))?,
    );
    writeln!(
        csv,
        "t,wx_cmd,wy_cmd,wz_cmd,wx,wy,wz,wx_standard,wy_standard,wz_standard,wx_lol,wy_lol,wz_lol"
    )?;

    let mut lol: Option<LolPrediction> = None;
    let (mut plant_step, mut lol_step) = (Vec::new(), Vec::new());
    let mut cross_peak = [0.0f64; 3];
    for k in 0..=lead + hold + tail {
        let t = k as f64 * SAMPLE_DT;
        let mut command = [0.0; 3];
        if (lead..lead + hold).contains(&k) {
            command[axis] = args.magnitude;
        }
        if k == lead {
            lol = Some(LolPrediction::new(sim.measurement(), thrust)?);
        }
        let plant: [f64; 3] = sim.true_state().body_rate.into();
        let predicted = lol.as_ref().map_or(plant, LolPrediction::rates);
        let in_step = (lead + 1..=lead + hold).contains(&k);
        if in_step {
            let since = t - lead as f64 * SAMPLE_DT;
            plant_step.push((since, plant[axis]));
            lol_step.push((since, predicted[axis]));
            for (peak, (i, w)) in cross_peak.iter_mut().zip(plant.iter().enumerate()) {
                if i != axis {
                    *peak = peak.max(w.abs());
                }
            }
        }
        // Row k shows the command in force over the coming interval and the state now.
        let standard = if k > lead && k <= lead + hold {
            let mut s = [0.0; 3];
            s[axis] = args.magnitude;
            s
        } else {
            [0.0; 3]
        };
        let row = [command, plant, standard, predicted].concat();
        writeln!(
            csv,
            "{t:.2},{}",
            row.iter()
                .map(|v| format!("{v:.6}"))
                .collect::<Vec<_>>()
                .join(",")
        )?;
        sim.set_command(throttle, command)?;
        sim.advance(SAMPLE_DT)?;
        if let Some(model) = lol.as_mut() {
            model.step(command)?;
        }
    }
    csv.flush()?;

    let names = ["roll", "pitch", "yaw"];
    println!(
        "{} step of {} rad/s for {} s from hover at throttle {throttle:.4} ({source})",
        names[axis],
        args.magnitude,
        hold as f64 * SAMPLE_DT
    );
    println!(
        "  plant {}: {}",
        names[axis],
        StepMetrics::of(&plant_step, args.magnitude).describe()
    );
    println!(
        "  lol   {}: {}",
        names[axis],
        StepMetrics::of(&lol_step, args.magnitude).describe()
    );
    for (i, peak) in cross_peak.iter().enumerate().filter(|(i, _)| *i != axis) {
        println!(
            "  plant {}: peak |w| {peak:.3} rad/s while the step is held (commanded 0)",
            names[i]
        );
    }
    println!("  standard: follows the command instantly (rise 0 s, overshoot 0 %)");
    println!(
        "wrote {} ({} rows)",
        args.output.display(),
        lead + hold + tail + 1
    );
    Ok(())
}
