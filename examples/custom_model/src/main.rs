//! `lolnmpc-custom-model [CASE] [SEED]`: flies this crate's own model `lol_d`
//! in the lolnmpc simulator (the paper's vehicle, nominal scenario, the
//! default flight protocol) on a case (default `poly_fig8_2.5g`, seed 0) and
//! prints the position RMSE, whether it crashed and the tick times, like
//! `lolnmpc fly`. Exits non-zero on a crash, on a command that broke an
//! invariant and on any error.

use std::process::ExitCode;

use lolnmpc::experiment::{
    case_trajectory, fly, Case, CrashLimits, FlightProtocol, FlightSpec, FlightSummary, Perturbation, Scenario, TrajectorySource, Tuning,
};
use lolnmpc::sim::VehicleConfig;
use lolnmpc_custom_model::lol_d::{self, LolD};
use lolnmpc_custom_model::Model;

/// The controller configuration: `config/<model>.toml` of this package.
const CONFIG_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/config");

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(2)
        }
    }
}

/// Flies once; `Ok(false)` when the flight crashed or broke an invariant.
fn run() -> Result<bool, String> {
    let mut args = std::env::args().skip(1);
    let case_name = args.next().unwrap_or_else(|| "poly_fig8_2.5g".to_string());
    let seed: u64 = match args.next() {
        Some(text) => text.parse().map_err(|_| format!("SEED: found `{text}`, expected a non-negative integer"))?,
        None => 0,
    };
    if let Some(extra) = args.next() {
        return Err(format!("unexpected argument `{extra}`: usage lolnmpc-custom-model [CASE] [SEED]"));
    }

    let vehicle = VehicleConfig::paper();
    let case = Case::parse(&case_name).map_err(|e| format!("CASE `{case_name}`: {e}"))?;
    let trajectory = case_trajectory(&case, &TrajectorySource::generated(), &vehicle)?;
    let tuning = Tuning::load_for::<LolD>(CONFIG_DIR)?;
    let (plant, faults) = Scenario::from_name("nominal")?.plant(&vehicle, seed);
    let spec = FlightSpec {
        vehicle: &plant,
        faults: &faults,
        trajectory: &trajectory,
        label: case.name(),
        seed,
        perturbation: Perturbation::default(),
        protocol: FlightProtocol::default(),
        crash: CrashLimits::default(),
    };
    let log = fly::<LolD>(&spec, &tuning.settings()?)?;
    let summary = FlightSummary::of(&log);

    println!("model           {}: {}", LolD::NAME, lol_d::DESCRIPTION);
    println!("configuration   {}", tuning.source);
    println!("trajectory      {}: {:.2} s, seed {seed}", case.name(), log.reference_duration);
    println!("outcome         {}", summary.outcome);
    if summary.outcome.has_tracking_result() {
        println!("rmse position   {:.4} m", summary.rmse_position_m);
    } else {
        println!("rmse position   none (no tracking result)");
    }
    println!("crashed         {}", summary.crash.as_deref().unwrap_or("no"));
    println!(
        "tick time (us)  median {:.0}  p99 {:.0}  max {:.0}",
        summary.tick_time.median_us, summary.tick_time.p99_us, summary.tick_time.max_us
    );
    println!("fallback ticks  {}  solver failures {}", summary.fallback_ticks, summary.solver_failures);
    println!("invariant violations {}", summary.invariant_violations);
    if let Some(first) = &summary.first_violation {
        println!("  first: {first}");
    }
    Ok(summary.crash.is_none() && summary.invariant_violations == 0)
}
