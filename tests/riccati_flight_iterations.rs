//! The Riccati solver's iteration count in a simulated flight: the standard
//! controller on the CPC figure 8 at 3.5 g (the paper's vehicle, nominal,
//! seed 0, the default protocol and tuning). Without the stall rule four
//! warm starts there (t = 0.40-0.44 s) cycle with a stalled duality gap for
//! the whole 50-iteration limit before the cold retry (56-57 iterations per
//! tick); a stalled warm start is abandoned after 4 iterations, and no tick
//! takes more than 30.
#![cfg(feature = "cli")]

use lolnmpc::controller::TickStatus;
use lolnmpc::experiment::{
    case_trajectory, fly_model, Case, CrashLimits, FlightProtocol, FlightSpec, Perturbation, Scenario, TrajectorySource,
    Tuning,
};
use lolnmpc::sim::VehicleConfig;

/// Most iterations one tick may take (a cold solve takes ~11).
const MAX_TICK_ITERATIONS: u32 = 30;

#[test]
fn no_tick_spends_the_iteration_limit_on_a_stalled_warm_start() {
    let vehicle = VehicleConfig::paper();
    let trajectory = case_trajectory(&Case::parse("cpc_fig8_3.5g").unwrap(), &TrajectorySource::generated(), &vehicle).unwrap();
    let (plant, faults) = Scenario::Nominal.plant(&vehicle, 0);
    let spec = FlightSpec {
        vehicle: &plant,
        faults: &faults,
        trajectory: &trajectory,
        label: "cpc_fig8_3.5g".into(),
        seed: 0,
        perturbation: Perturbation::default(),
        protocol: FlightProtocol::default(),
        crash: CrashLimits::default(),
    };
    let log = fly_model("standard", &spec, &Tuning::load("tuned", "standard").unwrap().settings().unwrap()).unwrap();
    assert!(log.crash.is_none(), "{:?}", log.crash);
    assert!(log.ticks.len() >= 2000, "{} ticks", log.ticks.len());
    let worst = log.ticks.iter().max_by_key(|t| t.iterations).unwrap();
    println!("standard, cpc_fig8_3.5g: at most {} iterations (t = {:.2} s)", worst.iterations, worst.t);
    assert!(log.ticks.iter().all(|t| matches!(t.status, TickStatus::Solved | TickStatus::AlmostSolved)));
    assert!(
        worst.iterations <= MAX_TICK_ITERATIONS,
        "t = {:.2} s: {} iterations, at most {MAX_TICK_ITERATIONS} expected",
        worst.t,
        worst.iterations
    );
}
