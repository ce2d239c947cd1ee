//! The fault scenarios in closed loop: every scenario, both controllers, the
//! first seconds of a 3.5 g PMM figure 8: no panic, no invariant violation,
//! every command finite whether or not the flight crashes (crashes are
//! results, reported by `lolnmpc robustness`), and each scenario visibly
//! doing what it says in the flights that survive (the open-loop estimator
//! takes over when telemetry is lost, NaN samples make the controller fall
//! back). Plus the estimator, the invariants and the
//! scenario names on their own.
#![cfg(feature = "cli")]

use lolnmpc::experiment::{
    case_trajectory, check_command, fly_model, Case, CrashLimits, Estimator, FlightLog, FlightProtocol, FlightSpec, Perturbation,
    Scenario, TrajectorySource, Tuning, INTEGRATOR_GROUPS, ROTOR_GROUPS,
};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES, NMEAS};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::Trajectory;

/// The first `seconds` of `case`.
fn opening(case: &str, seconds: f64) -> Trajectory {
    let vehicle = VehicleConfig::paper();
    let full = case_trajectory(&Case::parse(case).unwrap(), &TrajectorySource::generated(), &vehicle).unwrap();
    let t0 = full.start_time();
    let samples: Vec<_> = full.samples().iter().filter(|s| s.t <= t0 + seconds).cloned().collect();
    Trajectory::new(samples, full.fields().heading).unwrap()
}

fn fly(model: &str, scenario: Scenario, trajectory: &Trajectory) -> FlightLog {
    let vehicle = VehicleConfig::paper();
    let seed = 7;
    let (plant, faults) = scenario.plant(&vehicle, seed);
    let spec = FlightSpec {
        vehicle: &plant,
        faults: &faults,
        trajectory,
        label: format!("{scenario}"),
        seed,
        perturbation: Perturbation::default(),
        protocol: FlightProtocol::default(),
        crash: CrashLimits::default(),
    };
    fly_model(model, &spec, &Tuning::load("tuned", model).unwrap().settings().unwrap()).unwrap()
}

#[test]
fn every_scenario_flies_without_invariant_violations() {
    let trajectory = opening("pmm_fig8_3.5g", 10.5);
    for scenario in Scenario::ALL {
        for model in ["standard", "lol"] {
            let log = fly(model, scenario, &trajectory);
            let what = format!("{model} under {scenario}");
            assert_eq!(log.invariant_violations, 0, "{what}: {:?}", log.first_violation);
            assert!(log.ticks.iter().all(|t| t.command.iter().all(|c| c.is_finite())), "{what}");
            assert!(log.ticks.iter().all(|t| (0.0..=1.0).contains(&t.throttle)), "{what}");
            if log.crash.is_some() {
                continue;
            }
            let open_loop = log.open_loop_estimate_ticks;
            match (scenario, model) {
                // Telemetry lost from 1 s after the trajectory's start on: every later tick estimates r.
                (Scenario::RpmLost, "lol") => assert!(open_loop >= 900, "{what}: {open_loop}"),
                // Neither the integrator nor (from the start) the RPM: every tick estimates both.
                (Scenario::IntegratorUnpublished | Scenario::Px4Mavlink, "lol") => {
                    assert_eq!(open_loop, log.settle_ticks + log.ticks.len() as u64, "{what}")
                }
                _ => assert_eq!(open_loop, 0, "{what}"),
            }
            let predicted = log.predicted_estimate_ticks;
            match scenario {
                // Every sample is 30 ms old: all but the very first tick (no input applied yet) carry it to now.
                Scenario::Latency => assert_eq!(predicted, log.settle_ticks + log.ticks.len() as u64 - 1, "{what}"),
                // 100 ms gaps every 2 s: the ticks of the gaps (more than 20 in 10.5 s).
                Scenario::Dropouts => assert!((20..=log.ticks.len() as u64 / 10).contains(&predicted), "{what}: {predicted}"),
                _ => assert_eq!(predicted, 0, "{what}"),
            }
            let fallbacks = log.stats.previous_plan + log.stats.safe_command;
            if scenario == Scenario::NanEstimate {
                assert_eq!(log.stats.non_finite_input, 3, "{what}: one fallback per NaN sample");
                assert_eq!(fallbacks, 3, "{what}");
            } else {
                assert_eq!(log.stats.non_finite_input, 0, "{what}");
            }
        }
    }
}

#[test]
fn lost_rpm_is_estimated_by_the_model_from_the_applied_input() {
    let params = Lol::PARAM_DEFAULTS;
    let mut measurement = [0.0; NMEAS];
    measurement[3] = 1.0; // identity attitude
    measurement[13..17].fill(4.0);
    let mut estimator = Estimator::<Lol>::default();
    let mut x = vec![0.0; Lol::NX];
    estimator.estimate(&measurement, params, &mut x).unwrap();
    assert_eq!(estimator.open_loop_ticks(), 0);
    let r = (4.0 / 17.0f64).sqrt();
    assert!(x[16..20].iter().all(|v| (v - r).abs() < 1e-12), "{:?}", &x[16..20]);

    let u = [0.5, 1.0, -0.5, 0.2];
    estimator.applied(0.0, &x, &u, params, 0.01).unwrap();
    let mut expected = vec![0.0; Lol::NX];
    Lol::step(&x, &u, params, 0.01, &mut expected).unwrap();
    measurement[13..17].fill(f64::NAN);
    let mut next = vec![0.0; Lol::NX];
    estimator.estimate(&measurement, params, &mut next).unwrap();
    assert_eq!(&next[16..20], &expected[16..20], "r is the model's prediction");
    assert_eq!(&next[..13], &x[..13], "the rigid body still comes from the measurement");
    assert_eq!(estimator.open_loop_ticks(), 1);
}

#[test]
fn unpublished_integrator_starts_at_zero_then_follows_the_model() {
    let params = Lol::PARAM_DEFAULTS;
    let mut measurement = [0.0; NMEAS];
    measurement[3] = 1.0;
    measurement[13..17].fill(3.0);
    measurement[17..20].fill(f64::NAN);
    let mut estimator = Estimator::<Lol>::default();
    let mut x = vec![0.0; Lol::NX];
    estimator.estimate(&measurement, params, &mut x).unwrap();
    assert_eq!(&x[13..16], &[0.0; 3]);
    let u = [0.5, 1.0, 0.0, 0.0];
    estimator.applied(0.0, &x, &u, params, 0.01).unwrap();
    estimator.estimate(&measurement, params, &mut x).unwrap();
    // z_dot = w_c - w = (1, 0, 0) from w = 0: z_x grows by ~ 0.01.
    assert!((x[13] - 0.01).abs() < 1e-3, "{}", x[13]);
}

#[test]
fn models_without_low_level_states_pass_the_measurement_through() {
    let mut measurement = [0.0; NMEAS];
    measurement[3] = 1.0;
    measurement[13..20].fill(f64::NAN);
    let mut estimator = Estimator::<Standard>::default();
    let mut x = vec![0.0; Standard::NX];
    estimator.estimate(&measurement, Standard::PARAM_DEFAULTS, &mut x).unwrap();
    let mut direct = vec![0.0; Standard::NX];
    Standard::state_from_measurement(&measurement, Standard::PARAM_DEFAULTS, &mut direct).unwrap();
    assert_eq!(x, direct);
    assert_eq!(estimator.open_loop_ticks(), 0);
}

struct UncoveredGroups;
impl ModelVisitor for UncoveredGroups {
    type Output = Vec<&'static str>;
    fn visit<M: Model>(self) -> Self::Output {
        M::STATE_GROUPS
            .iter()
            .map(|g| g.name)
            .filter(|n| !["p", "q", "v", "w"].contains(n) && !ROTOR_GROUPS.contains(n) && !INTEGRATOR_GROUPS.contains(n))
            .collect()
    }
}

#[test]
fn every_low_level_state_group_has_a_telemetry_source() {
    for name in MODEL_NAMES {
        let uncovered = visit_model(name, UncoveredGroups).unwrap();
        assert!(uncovered.is_empty(), "{name}: groups {uncovered:?} are in neither ROTOR_GROUPS nor INTEGRATOR_GROUPS");
    }
}

#[test]
fn invariant_violations_are_named() {
    assert_eq!(check_command(&[10.0, 1.0, -2.0, 0.5], 0.3), Ok(()));
    assert_eq!(
        check_command(&[10.0, f64::NAN, 0.0, 0.0], 0.3).unwrap_err(),
        "command component 1 = NaN: expected a finite value"
    );
    assert_eq!(
        check_command(&[90.0, 0.0, 0.0, 0.0], 1.2).unwrap_err(),
        "throttle 1.2 (thrust 90 N): expected a value in [0, 1]"
    );
    assert_eq!(
        check_command(&[10.0, 0.0, 0.0, -3.5], 0.3).unwrap_err(),
        "body-rate command -3.5 rad/s on axis 2: expected a rate in [-3, 3]"
    );
}

#[test]
fn scenario_names_round_trip_and_unknown_names_are_listed() {
    for scenario in Scenario::ALL {
        assert_eq!(Scenario::from_name(scenario.name()), Ok(scenario));
    }
    assert_eq!(
        Scenario::from_name("windy").unwrap_err(),
        "unknown scenario `windy`: expected one of nominal, mass_plus_20, mass_minus_10, motor_85, cog_offset_2cm, \
         gusts_5ms, latency_30ms, dropouts_100ms, rpm_lost, integrator_unpublished, nan_estimate, sensing_noise, px4_mavlink"
    );
}

#[test]
fn seeded_parts_of_a_scenario_depend_on_the_seed_only() {
    let vehicle = VehicleConfig::paper();
    let (_, a) = Scenario::NanEstimate.plant(&vehicle, 3);
    let (_, b) = Scenario::NanEstimate.plant(&vehicle, 3);
    let (_, c) = Scenario::NanEstimate.plant(&vehicle, 4);
    assert_eq!(a, b);
    assert_ne!(a.nan_sample_times_s, c.nan_sample_times_s);
    assert!(a.nan_sample_times_s.iter().all(|t| (1.0..10.0).contains(t)));
    let (latency, _) = Scenario::Latency.plant(&vehicle, 0);
    assert_eq!(latency.sensing.latency_s, 0.03);
}

#[test]
fn the_settle_hover_is_flown_before_the_trajectory_and_not_logged() {
    let trajectory = opening("poly_fig8_2.5g", 1.0);
    let log = fly("standard", Scenario::Nominal, &trajectory);
    assert_eq!(log.settle_ticks, 200, "2 s at 100 Hz");
    assert_eq!(log.ticks.len(), 100, "1 s of trajectory");
    assert_eq!(log.ticks[0].t, 0.0, "the log starts with the trajectory");
    // The hover settled the start perturbation (5 cm std position): the first
    // logged tick is within a centimetre of the reference's first position.
    let first = &log.ticks[0];
    assert!((first.position - first.reference_position).norm() < 0.01, "{:?} vs {:?}", first.position, first.reference_position);
}

#[test]
fn a_settle_time_out_of_range_is_an_error_naming_it() {
    let vehicle = VehicleConfig::paper();
    let trajectory = opening("poly_fig8_2.5g", 1.0);
    let faults = lolnmpc::sim::Faults::default();
    for bad in [-1.0, 61.0, f64::NAN] {
        let spec = FlightSpec {
            vehicle: &vehicle,
            faults: &faults,
            trajectory: &trajectory,
            label: "bad".into(),
            seed: 0,
            perturbation: Perturbation::default(),
            protocol: FlightProtocol { settle_s: bad, ..FlightProtocol::default() },
            crash: CrashLimits::default(),
        };
        let err = fly_model("lol", &spec, &Tuning::load("tuned", "lol").unwrap().settings().unwrap()).unwrap_err();
        assert_eq!(err, format!("settle_s: found {bad}, expected a time in [0, 60] s"));
    }
}

#[test]
fn predict_carries_a_past_sample_to_now_with_the_inputs_applied_since() {
    let params = Lol::PARAM_DEFAULTS;
    let mut measurement = [0.0; NMEAS];
    measurement[3] = 1.0;
    measurement[9] = 0.5; // climbing at 0.5 m/s
    measurement[13..17].fill(3.0);
    let mut estimator = Estimator::<Lol>::default();
    let mut x0 = vec![0.0; Lol::NX];
    estimator.estimate(&measurement, params, &mut x0).unwrap();
    let (u1, u2) = ([0.4, 1.0, 0.0, 0.0], [0.45, -1.0, 0.5, 0.0]);
    estimator.applied(0.00, &x0, &u1, params, 0.01).unwrap();
    estimator.applied(0.01, &x0, &u2, params, 0.01).unwrap();

    // A sample of t = 0.005 read at t = 0.02: 5 ms of u1, then 10 ms of u2.
    let mut x = x0.clone();
    estimator.predict(&mut x, 0.005, 0.02, params).unwrap();
    let (mut a, mut b) = (vec![0.0; Lol::NX], vec![0.0; Lol::NX]);
    Lol::step(&x0, &u1, params, 0.005, &mut a).unwrap();
    Lol::step(&a, &u2, params, 0.01, &mut b).unwrap();
    let q = &b[3..7];
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    b[3..7].iter_mut().for_each(|v| *v /= norm);
    for (i, (got, want)) in x.iter().zip(&b).enumerate() {
        assert!((got - want).abs() < 1e-12, "state {i}: {got} vs {want}");
    }
    assert!((x[2] - 0.015 * 0.5).abs() < 1e-3, "climbed {} m in 15 ms", x[2]);
    assert_eq!(estimator.predicted_ticks(), 1);

    // A sample of now needs nothing.
    let mut now = x0.clone();
    estimator.predict(&mut now, 0.02, 0.02, params).unwrap();
    assert_eq!(now, x0);
    assert_eq!(estimator.predicted_ticks(), 1);
}
