//! `lolnmpc bench-tick`: times the controller tick on closed-loop data and
//! prints JSON (per-tick median, p99 and max of the total and of its phases
//! linearise / assemble / solve, per QP formulation).
//!
//! Two loops (`--trajectory`), the JSON says which in its `plant` and
//! `trajectory` fields:
//! - `circle`: the model itself is the plant (its RK4 `step`, 2 x 5 ms per
//!   10 ms tick, fed the plan's first input), tracking an analytic circle of
//!   radius 5 m at 8 m/s at 1 m height (attitude from the thrust direction
//!   with zero yaw, zero body-rate reference, hover-share rotor thrusts),
//!   default controller settings;
//! - a case name (`cpc_fig8_3.5g`, ...): the case flown in the simulator
//!   (the paper's vehicle, nominal, seed 0, the default flight protocol) with
//!   the `tuned` configuration ([`Tuning::load`]), every tick of the
//!   trajectory timed (the settle hover before it is not).

use std::time::Duration;

use serde_json::{json, Value};

use super::{ranges, CliError};
use crate::controller::{Nmpc, NmpcSettings, TickStatus};
use crate::experiment::{
    case_trajectory, fly as fly_flight, Case, CrashLimits, FlightProtocol, FlightSpec, FlightSummary, Perturbation,
    Scenario, TrajectorySource, Tuning,
};
use crate::sim::VehicleConfig;
use crate::models::{visit_model, Model, ModelVisitor, MODEL_NAMES, NREF};
use crate::ocp::QpFormulation;
use crate::qp::SolverSettings;

/// Controller period (s).
const PERIOD: f64 = 0.01;
/// Circle radius (m) and speed (m/s).
const RADIUS: f64 = 5.0;
const SPEED: f64 = 8.0;
const HEIGHT: f64 = 1.0;

/// Arguments of this subcommand.
#[derive(clap::Args, Debug)]
pub struct BenchTickArgs {
    /// Model name (see `lolnmpc model list`).
    #[arg(long)]
    model: String,
    /// Shooting intervals N: N/2 of 0.02 s, N/4 of 0.04 s, the rest 0.08 s
    /// (N = 20 is the paper's grid); in [2, 200].
    #[arg(long, default_value_t = 20, value_parser = ranges::horizon)]
    horizon: usize,
    /// `full`, `partial-<block size>`, `sparse`, `riccati`, or `all` (full, partial-2, partial-5, partial-10, sparse, riccati).
    #[arg(long, default_value = "all")]
    formulation: String,
    /// Timed ticks per formulation, in [1, 1000000].
    #[arg(long, default_value_t = 1000, value_parser = ranges::bench_ticks)]
    ticks: usize,
    /// `circle` (the model as its own plant on an analytic circle) or a case
    /// name (`<cpc|pmm|poly>_<fig8|fig8_slanted|hypotrochoid>_<n>g`, flown in
    /// the simulator with the experiments' tuning; `--ticks` and `--warmup`
    /// do not apply: every tick of the trajectory is timed).
    #[arg(long, default_value = "circle")]
    trajectory: String,
    /// Untimed ticks flown first (from hover at the circle's start), in [0, 100000].
    #[arg(long, default_value_t = 100, value_parser = ranges::warmup_ticks)]
    warmup: usize,
    /// Iterative refinement of Clarabel's KKT solves (`true` or `false`).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    iterative_refinement: bool,
    /// Warm start of the Riccati solver from the previous tick (`true` or `false`).
    #[arg(long, default_value_t = SolverSettings::default().warm_start, action = clap::ArgAction::Set)]
    warm_start: bool,
    /// Smallest slack and multiplier of a warm start, in [1e-12, 1].
    #[arg(long, default_value_t = SolverSettings::default().warm_start_floor, value_parser = ranges::warm_start_floor)]
    warm_start_floor: f64,
}

/// Runs the subcommand.
pub fn run(args: BenchTickArgs) -> Result<(), CliError> {
    let formulations = parse_formulations(&args.formulation)?;
    let case = match args.trajectory.as_str() {
        "circle" => None,
        name => Some(Case::parse(name).map_err(|e| format!("--trajectory {name}: expected `circle` or a case name: {e}"))?),
    };
    let report = visit_model(&args.model, Bench { args: &args, formulations, case })
        .ok_or_else(|| format!("--model {}: unknown model, expected one of {MODEL_NAMES:?}", args.model))??;
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

/// The paper's grid pattern for `n` intervals.
pub fn grid_for(n: usize) -> Vec<f64> {
    let (a, b) = (n / 2, n / 4);
    let mut g = vec![0.02; a];
    g.extend(std::iter::repeat(0.04).take(b));
    g.extend(std::iter::repeat(0.08).take(n - a - b));
    g
}

fn parse_formulations(s: &str) -> Result<Vec<QpFormulation>, CliError> {
    let one = |s: &str| -> Result<QpFormulation, CliError> {
        match s {
            "full" => Ok(QpFormulation::FullCondensing),
            "sparse" => Ok(QpFormulation::Sparse),
            "riccati" => Ok(QpFormulation::Riccati),
            _ => match s.strip_prefix("partial-").map(str::parse::<usize>) {
                Some(Ok(block_size)) if block_size >= 1 => Ok(QpFormulation::PartialCondensing { block_size }),
                _ => Err(format!("--formulation {s}: expected full, partial-<block size >= 1>, sparse, riccati or all").into()),
            },
        }
    };
    if s == "all" {
        Ok(vec![
            QpFormulation::FullCondensing,
            QpFormulation::PartialCondensing { block_size: 2 },
            QpFormulation::PartialCondensing { block_size: 5 },
            QpFormulation::PartialCondensing { block_size: 10 },
            QpFormulation::Sparse,
            QpFormulation::Riccati,
        ])
    } else {
        Ok(vec![one(s)?])
    }
}

struct Bench<'a> {
    args: &'a BenchTickArgs,
    formulations: Vec<QpFormulation>,
    /// The case to fly in the simulator, or `None` for the circle.
    case: Option<Case>,
}

impl ModelVisitor for Bench<'_> {
    type Output = Result<Value, CliError>;

    fn visit<M: Model>(self) -> Self::Output {
        let mut results = Vec::new();
        for &f in &self.formulations {
            results.push(match &self.case {
                None => fly::<M>(self.args, f)?,
                Some(case) => fly_case::<M>(self.args, f, case)?,
            });
        }
        let (plant, trajectory) = match &self.case {
            None => (
                "model itself (no simulator): its RK4 step, 2 x 5 ms per 10 ms tick".to_string(),
                format!("analytic circle, radius {RADIUS} m, {SPEED} m/s, height {HEIGHT} m"),
            ),
            Some(case) => (
                "simulator: the paper's vehicle with the PX4-style low-level controller, nominal, seed 0, default flight protocol".to_string(),
                format!("{} (generated), the experiments' tuning", case.name()),
            ),
        };
        Ok(json!({
            "model": M::NAME,
            "horizon": self.args.horizon,
            "grid_s": grid_for(self.args.horizon),
            "plant": plant,
            "trajectory": trajectory,
            "load_average_1min": std::fs::read_to_string("/proc/loadavg").ok().and_then(|s| s.split(' ').next()?.parse::<f64>().ok()),
            "cores": std::thread::available_parallelism().map(|n| n.get()).ok(),
            "iterative_refinement": self.args.iterative_refinement,
            "warm_start": self.args.warm_start,
            "warm_start_floor": self.args.warm_start_floor,
            // A case times every tick of its trajectory (see each formulation's `timed_ticks`).
            "warmup_ticks": self.case.is_none().then_some(self.args.warmup),
            "timed_ticks": self.case.is_none().then_some(self.args.ticks),
            "formulations": results,
        }))
    }
}

/// The solver settings of the arguments.
fn solver_settings(args: &BenchTickArgs) -> SolverSettings {
    SolverSettings {
        iterative_refinement: args.iterative_refinement,
        warm_start: args.warm_start,
        warm_start_floor: args.warm_start_floor,
        ..SolverSettings::default()
    }
}

/// Flies `case` in the simulator with one formulation and summarises every
/// tick of the trajectory.
fn fly_case<M: Model>(args: &BenchTickArgs, formulation: QpFormulation, case: &Case) -> Result<Value, CliError> {
    let vehicle = VehicleConfig::paper();
    let trajectory = case_trajectory(case, &TrajectorySource::generated(), &vehicle)?;
    let (plant, faults) = Scenario::Nominal.plant(&vehicle, 0);
    let spec = FlightSpec {
        vehicle: &plant,
        faults: &faults,
        trajectory: &trajectory,
        label: case.name(),
        seed: 0,
        perturbation: Perturbation::default(),
        protocol: FlightProtocol::default(),
        crash: CrashLimits::default(),
    };
    let settings = Tuning::load("tuned", M::NAME)?
        .builder()
        .intervals(grid_for(args.horizon))
        .formulation(formulation)
        .solver(solver_settings(args))
        .build()?;
    let shape = Nmpc::<M>::new(&settings)?;
    let log = fly_flight::<M>(&spec, &settings)?;
    let samples: Vec<[Duration; 4]> =
        log.ticks.iter().map(|t| [t.timing.total, t.timing.linearise, t.timing.assemble, t.timing.solve]).collect();
    let iterations: Vec<u32> = log.ticks.iter().map(|t| t.iterations).collect();
    let not_solved = log.ticks.iter().filter(|t| !matches!(t.status, TickStatus::Solved | TickStatus::AlmostSolved)).count();
    let mut result = summarise(formulation, &shape, samples, iterations, not_solved, FlightSummary::of(&log).rmse_position_m);
    result["timed_ticks"] = json!(log.ticks.len());
    result["crashed"] = json!(log.crash.is_some());
    Ok(result)
}

/// Flies warm-up plus timed ticks with one formulation and summarises them.
fn fly<M: Model>(args: &BenchTickArgs, formulation: QpFormulation) -> Result<Value, CliError> {
    let solver = solver_settings(args);
    let settings =
        NmpcSettings::builder().intervals(grid_for(args.horizon)).formulation(formulation).solver(solver).build()?;
    let mut nmpc = Nmpc::<M>::new(&settings)?;
    let cfg = nmpc.config().clone();
    let (nx, nu) = (M::NX, M::NU);
    let times = cfg.grid.node_times().to_vec();
    let mut window = vec![0.0; times.len() * NREF];
    let (mut x, mut u) = (vec![0.0; nx], vec![0.0; nu]);
    let hover = M::HOVER_PARAMS.map_err(|missing| format!("bench-tick needs the hover thrust: {missing}"))?;
    let weight = (cfg.params[hover.mass], cfg.params[hover.gravity]);
    M::reference(&circle::<M>(0.0, weight, false), &cfg.params, &mut x, &mut u)?;
    let mut next = vec![0.0; nx];
    let q = M::STATE_GROUPS.iter().find(|g| g.name == "q").map(|g| g.start);
    let mut samples: Vec<[Duration; 4]> = Vec::with_capacity(args.ticks);
    let mut cpu_start = None;
    let (mut iterations, mut not_solved, mut sq_err) = (Vec::with_capacity(args.ticks), 0usize, 0.0);
    for i in 0..args.warmup + args.ticks {
        let t = i as f64 * PERIOD;
        for (k, tk) in times.iter().enumerate() {
            window[k * NREF..(k + 1) * NREF].copy_from_slice(&circle::<M>(t + tk, weight, true));
        }
        if i == args.warmup {
            cpu_start = thread_cpu_seconds();
        }
        let out = nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD })?;
        if i >= args.warmup {
            let tm = out.timing;
            samples.push([tm.total, tm.linearise, tm.assemble, tm.solve]);
            iterations.push(out.iterations);
            not_solved += usize::from(!matches!(out.status, TickStatus::Solved | TickStatus::AlmostSolved));
            let r = circle::<M>(t, weight, true);
            sq_err += (0..3).map(|j| (x[j] - r[j]).powi(2)).sum::<f64>();
        }
        u.copy_from_slice(&nmpc.planned_inputs()[..nu]);
        for _ in 0..2 {
            M::step(&x, &u, &cfg.params, PERIOD / 2.0, &mut next)?;
            x.copy_from_slice(&next);
        }
        if let Some(q) = q {
            let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
            x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
        }
    }
    // CPU time of this thread over the timed ticks (plant steps included, a few us
    // per tick): the wall-clock figures above include time lost to other processes.
    let cpu_per_tick_us = match (cpu_start, thread_cpu_seconds()) {
        (Some(a), Some(b)) => Some((b - a) / args.ticks.max(1) as f64 * 1e6),
        _ => None,
    };
    let rmse = (sq_err / args.ticks.max(1) as f64).sqrt();
    let mut result = summarise(formulation, &nmpc, samples, iterations, not_solved, rmse);
    result["thread_cpu_us_per_tick_mean"] = json!(cpu_per_tick_us);
    Ok(result)
}

/// The JSON of one formulation's timed ticks: phase times (total,
/// linearise, assemble, solve per sample), iterations, failures, RMSE.
fn summarise<M: Model>(
    formulation: QpFormulation,
    nmpc: &Nmpc<M>,
    samples: Vec<[Duration; 4]>,
    mut iterations: Vec<u32>,
    not_solved: usize,
    position_rmse_m: f64,
) -> Value {
    iterations.sort_unstable();
    let n = iterations.len().max(1) as f64;
    let phase = |j: usize| summary(samples.iter().map(|s| s[j]).collect());
    json!({
        "formulation": formulation.label(),
        "qp_variables": nmpc.solver_size().variables,
        "qp_rows": nmpc.solver_size().rows,
        "total_us": phase(0),
        "linearise_us": phase(1),
        "assemble_us": phase(2),
        "solve_us": phase(3),
        "iterations": {
            "median": iterations.get(iterations.len() / 2),
            "p99": iterations.get(((iterations.len().max(1) - 1) as f64 * 0.99).round() as usize),
            "mean": iterations.iter().map(|&i| f64::from(i)).sum::<f64>() / n,
            "max": iterations.last(),
        },
        "ticks_not_solved": not_solved,
        "position_rmse_m": position_rmse_m,
    })
}

/// User + system CPU time of the calling thread (Linux `/proc/thread-self/stat`,
/// clock ticks of 10 ms), or `None` where that file does not exist.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    let (utime, stime): (f64, f64) = (fields.get(11)?.parse().ok()?, fields.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0)
}

/// Median, p99 and max of `d` in microseconds.
fn summary(mut d: Vec<Duration>) -> Value {
    d.sort_unstable();
    if d.is_empty() {
        return Value::Null;
    }
    let at = |q: f64| d[((d.len() - 1) as f64 * q).round() as usize].as_secs_f64() * 1e6;
    json!({ "median": at(0.5), "p99": at(0.99), "max": at(1.0) })
}

/// The flat reference (see [`NREF`], laid out as `M` declares) of the circle
/// at time `t` for a vehicle of `(mass, gravity)`; `moving` false gives the
/// start point at rest (hover there).
fn circle<M: Model>(t: f64, (mass, g): (f64, f64), moving: bool) -> [f64; NREF] {
    let at = M::REFERENCE;
    let w = SPEED / RADIUS;
    let (s, c) = (w * t).sin_cos();
    let mut r = [0.0; NREF];
    r[at.p.range()].copy_from_slice(&[RADIUS * c, RADIUS * s, HEIGHT]);
    let (vel, acc) = if moving {
        ([-SPEED * s, SPEED * c, 0.0], [-SPEED * w * c, -SPEED * w * s, 0.0])
    } else {
        ([0.0; 3], [0.0; 3])
    };
    // Body z along the thrust direction a + g e_z, minimal rotation from world z.
    let thrust = [acc[0], acc[1], acc[2] + g];
    let norm = thrust.iter().map(|v| v * v).sum::<f64>().sqrt();
    let z = thrust.map(|v| v / norm);
    // q = [1 + z_z, -z_y, z_x, 0] normalised rotates e_z onto z.
    let qv = [1.0 + z[2], -z[1], z[0], 0.0];
    let qn = qv.iter().map(|v| v * v).sum::<f64>().sqrt();
    r[at.q.range()].copy_from_slice(&qv.map(|v| v / qn));
    r[at.v.range()].copy_from_slice(&vel);
    r[at.f.range()].fill(mass * norm / at.f.len as f64);
    r
}
