//! `lolnmpc bench-tick`: times the controller tick on closed-loop data and
//! prints JSON (per-tick median, p99 and max of the total and of its phases
//! linearise / assemble / solve, per QP formulation).
//!
//! The loop: the model itself is the plant (its RK4 `step`, 2 x 5 ms per
//! 10 ms tick, fed the plan's first input), tracking an analytic circle of
//! radius 5 m at 8 m/s at 1 m height (attitude from the thrust direction with
//! zero yaw, zero body-rate reference, hover-share rotor thrusts). The JSON
//! says so in its `plant` and `trajectory` fields.

use std::time::Duration;

use serde_json::{json, Value};

use super::CliError;
use crate::controller::{Nmpc, NmpcSettings, TickStatus};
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
    /// (N = 20 is the paper's grid).
    #[arg(long, default_value_t = 20)]
    horizon: usize,
    /// `full`, `partial-<block size>`, `sparse`, `riccati`, or `all` (full, partial-2, partial-5, partial-10, sparse, riccati).
    #[arg(long, default_value = "all")]
    formulation: String,
    /// Timed ticks per formulation.
    #[arg(long, default_value_t = 1000)]
    ticks: usize,
    /// Untimed ticks flown first (from hover at the circle's start).
    #[arg(long, default_value_t = 100)]
    warmup: usize,
    /// Iterative refinement of Clarabel's KKT solves (`true` or `false`).
    #[arg(long, default_value_t = true, action = clap::ArgAction::Set)]
    iterative_refinement: bool,
    /// Warm start of the Riccati solver from the previous tick (`true` or `false`).
    #[arg(long, default_value_t = SolverSettings::default().warm_start, action = clap::ArgAction::Set)]
    warm_start: bool,
    /// Smallest slack and multiplier of a warm start.
    #[arg(long, default_value_t = SolverSettings::default().warm_start_floor)]
    warm_start_floor: f64,
}

/// Runs the subcommand.
pub fn run(args: BenchTickArgs) -> Result<(), CliError> {
    if args.horizon < 2 {
        return Err(format!("--horizon {}: expected at least 2 intervals", args.horizon).into());
    }
    let formulations = parse_formulations(&args.formulation)?;
    let report = visit_model(&args.model, Bench { args: &args, formulations })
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
}

impl ModelVisitor for Bench<'_> {
    type Output = Result<Value, CliError>;

    fn visit<M: Model>(self) -> Self::Output {
        let mut results = Vec::new();
        for &f in &self.formulations {
            results.push(fly::<M>(self.args, f)?);
        }
        Ok(json!({
            "model": M::NAME,
            "horizon": self.args.horizon,
            "grid_s": grid_for(self.args.horizon),
            "plant": "model itself (no simulator): its RK4 step, 2 x 5 ms per 10 ms tick",
            "trajectory": format!("analytic circle, radius {RADIUS} m, {SPEED} m/s, height {HEIGHT} m"),
            "load_average_1min": std::fs::read_to_string("/proc/loadavg").ok().and_then(|s| s.split(' ').next()?.parse::<f64>().ok()),
            "cores": std::thread::available_parallelism().map(|n| n.get()).ok(),
            "iterative_refinement": self.args.iterative_refinement,
            "warm_start": self.args.warm_start,
            "warm_start_floor": self.args.warm_start_floor,
            "warmup_ticks": self.args.warmup,
            "timed_ticks": self.args.ticks,
            "formulations": results,
        }))
    }
}

/// Flies warm-up plus timed ticks with one formulation and summarises them.
fn fly<M: Model>(args: &BenchTickArgs, formulation: QpFormulation) -> Result<Value, CliError> {
    let solver = SolverSettings {
        iterative_refinement: args.iterative_refinement,
        warm_start: args.warm_start,
        warm_start_floor: args.warm_start_floor,
        ..SolverSettings::default()
    };
    let settings =
        NmpcSettings::builder().intervals(grid_for(args.horizon)).formulation(formulation).solver(solver).build()?;
    let mut nmpc = Nmpc::<M>::new(&settings)?;
    let cfg = nmpc.config().clone();
    let (nx, nu) = (M::NX, M::NU);
    let times = cfg.grid.node_times().to_vec();
    let mut window = vec![0.0; times.len() * NREF];
    let (mut x, mut u) = (vec![0.0; nx], vec![0.0; nu]);
    M::reference(&circle(0.0, &cfg.params, M::PARAM_NAMES, false), &cfg.params, &mut x, &mut u)?;
    let mut next = vec![0.0; nx];
    let q = M::STATE_GROUPS.iter().find(|g| g.name == "q").map(|g| g.start);
    let mut samples: Vec<[Duration; 4]> = Vec::with_capacity(args.ticks);
    let mut cpu_start = None;
    let (mut iterations, mut not_solved, mut sq_err) = (Vec::with_capacity(args.ticks), 0usize, 0.0);
    for i in 0..args.warmup + args.ticks {
        let t = i as f64 * PERIOD;
        for (k, tk) in times.iter().enumerate() {
            window[k * NREF..(k + 1) * NREF].copy_from_slice(&circle(t + tk, &cfg.params, M::PARAM_NAMES, true));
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
            let r = circle(t, &cfg.params, M::PARAM_NAMES, true);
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
    iterations.sort_unstable();
    let n = args.ticks.max(1) as f64;
    let phase = |j: usize| summary(samples.iter().map(|s| s[j]).collect());
    Ok(json!({
        "formulation": formulation.label(),
        "qp_variables": nmpc.last_qp().n(),
        "qp_rows": nmpc.last_qp().b.len(),
        "total_us": phase(0),
        "linearise_us": phase(1),
        "assemble_us": phase(2),
        "solve_us": phase(3),
        "iterations": {
            "median": iterations.get(iterations.len() / 2),
            "mean": iterations.iter().map(|&i| f64::from(i)).sum::<f64>() / n,
            "max": iterations.last(),
        },
        "ticks_not_solved": not_solved,
        "thread_cpu_us_per_tick_mean": cpu_per_tick_us,
        "position_rmse_m": (sq_err / n).sqrt(),
    }))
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

/// The flat reference (see [`NREF`]) of the circle at time `t`; `moving`
/// false gives the start point at rest (hover there).
fn circle(t: f64, params: &[f64], names: &[&str], moving: bool) -> [f64; NREF] {
    let param = |n: &str| names.iter().position(|m| *m == n).map_or(f64::NAN, |i| params[i]);
    let (mass, g) = (param("mass"), param("gravity"));
    let w = SPEED / RADIUS;
    let (s, c) = (w * t).sin_cos();
    let mut r = [0.0; NREF];
    r[..3].copy_from_slice(&[RADIUS * c, RADIUS * s, HEIGHT]);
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
    r[3..7].copy_from_slice(&qv.map(|v| v / qn));
    r[7..10].copy_from_slice(&vel);
    r[13..17].fill(mass * norm / 4.0);
    r
}
