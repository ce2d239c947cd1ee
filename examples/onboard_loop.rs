//! An onboard-style fixed-rate loop on the embeddable core only
//! (`cargo run --release --no-default-features --example onboard_loop`):
//! read the state, tick, send the command, sleep until the next period.
//!
//! Here the "vehicle" is the lol model itself (its RK4 step) and "sending" is
//! a line on stdout; on a real vehicle `read_measurement` reads the estimator
//! (mapped with `Model::state_from_measurement`) and `send` writes the
//! collective thrust and body-rate setpoint to the flight controller.

use std::time::{Duration, Instant};

use lolnmpc::controller::{Nmpc, NmpcSettings, TickStatus};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::{Model, NREF};

/// Controller rate: 100 Hz, as in the paper.
const PERIOD: Duration = Duration::from_millis(10);
/// How long the example flies.
const SECONDS: f64 = 2.0;

/// The model's parameter `name`.
fn param(name: &str) -> f64 {
    Lol::PARAM_DEFAULTS[Lol::PARAM_NAMES.iter().position(|n| *n == name).expect("known parameter")]
}

/// A hover reference at `p`: identity attitude, zero velocity and rates, hover rotor thrusts.
fn hover_reference(p: [f64; 3]) -> [f64; NREF] {
    let mut r = [0.0; NREF];
    r[..3].copy_from_slice(&p);
    r[3] = 1.0;
    r[13..17].fill(param("mass") * param("gravity") / 4.0);
    r
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let settings = NmpcSettings::builder().build()?;
    let mut nmpc = Nmpc::<Lol>::new(&settings)?;
    let params = nmpc.config().params.clone();
    let nodes = nmpc.config().horizon() + 1;

    // The vehicle starts hovering at the origin; the setpoint is 1 m ahead and 0.5 m up.
    let (mut x, mut u) = (vec![0.0; Lol::NX], vec![0.0; Lol::NU]);
    Lol::reference(&hover_reference([0.0, 0.0, 1.0]), &params, &mut x, &mut u)?;
    let target = hover_reference([1.0, 0.0, 1.5]);
    let window: Vec<f64> = (0..nodes).flat_map(|_| target.iter().copied()).collect();
    let mut x_next = vec![0.0; Lol::NX];

    let start = Instant::now();
    let mut next_deadline = start;
    let mut last_tick: Option<Instant> = None;
    let mut worst = Duration::ZERO;
    let ticks = (SECONDS / PERIOD.as_secs_f64()).round() as usize;
    for i in 0..ticks {
        // 1. Read the state (here: the simulated vehicle's).
        let now = Instant::now();
        let elapsed = last_tick.map_or(0.0, |t| (now - t).as_secs_f64());
        last_tick = Some(now);
        // 2. Tick.
        let out = nmpc.tick(&x, &window, elapsed)?;
        worst = worst.max(out.timing.total);
        // 3. Send the command.
        if i % 20 == 0 || !matches!(out.status, TickStatus::Solved) {
            println!(
                "t = {:5.2} s  thrust {:6.2} N  rates [{:+.2} {:+.2} {:+.2}] rad/s  p = [{:+.3} {:+.3} {:+.3}]  {:?} in {:?}",
                (now - start).as_secs_f64(),
                out.command[0],
                out.command[1],
                out.command[2],
                out.command[3],
                x[0],
                x[1],
                x[2],
                out.status,
                out.timing.total,
            );
        }
        // The simulated vehicle follows the plan's first input for one period.
        u.copy_from_slice(&nmpc.planned_inputs()[..Lol::NU]);
        Lol::step(&x, &u, &params, PERIOD.as_secs_f64(), &mut x_next)?;
        x.copy_from_slice(&x_next);
        // 4. Sleep until the next period.
        next_deadline += PERIOD;
        if let Some(rest) = next_deadline.checked_duration_since(Instant::now()) {
            std::thread::sleep(rest);
        }
    }
    let s = nmpc.stats();
    println!("{} ticks: {} solved, {} previous-plan, {} safe; worst tick {:?}", s.ticks, s.solved, s.previous_plan, s.safe_command, worst);
    Ok(())
}
