//! The tilt look-ahead's calibration (docs/tuning.md): the safety references
//! are the infeasible stops they claim to be (analytic kinematics), and the
//! shipped `tuned` files carry the look-ahead the calibration chooses for them
//! under today's protocol: the file's value passes on every safety reference
//! and every smaller value of the grid fails on at least one (so a change of
//! the plant, the protocol or the weights that moves it fails here, with the
//! command that rewrites the file).
#![cfg(feature = "cli")]

use lolnmpc::experiment::{
    calibrate_tilt_lookahead, safety_references, FlightProtocol, Tuning, LOOKAHEAD_GRID_S, SAFETY_DURATION_S,
    SAFETY_SPEEDS_M_S, SAFETY_STRETCH_S,
};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::gravity;

#[test]
fn the_safety_references_are_climbs_stopped_beyond_gravity() {
    let set = safety_references();
    assert_eq!(set.len(), 2 * SAFETY_SPEEDS_M_S.len());
    for (i, r) in set.iter().enumerate() {
        let speed = SAFETY_SPEEDS_M_S[i % SAFETY_SPEEDS_M_S.len()];
        let axis = i / SAFETY_SPEEDS_M_S.len();
        let t = &r.trajectory;
        assert!((t.duration() - SAFETY_DURATION_S).abs() < 1e-9, "{}", r.name);
        // Cruise before the climb: `speed` along the axis, level.
        let cruise = t.sample(2.5);
        assert!((cruise.v[axis] - speed).abs() < 1e-6 && cruise.v.z.abs() < 1e-9, "{}: {:?}", r.name, cruise.v);
        // Climbing at 7 m/s before the stretch, level after it.
        assert!((t.sample(SAFETY_STRETCH_S.0 - 0.01).v.z - 7.0).abs() < 1e-6, "{}", r.name);
        assert!(t.sample(SAFETY_STRETCH_S.1 + 0.01).v.z.abs() < 1e-6, "{}", r.name);
        // The stretch asks for over three times the downward acceleration gravity gives.
        let stop = t.sample(0.5 * (SAFETY_STRETCH_S.0 + SAFETY_STRETCH_S.1));
        assert!(stop.a.z < 3.0 * gravity().z, "{}: a_z = {}", r.name, stop.a.z);
        // Height gained: 0.5 * 7 * 0.7 (climb) + 7 * 1.0 (cruise) + 0.5 * 7 * 0.2 (stop).
        let expected = 0.5 * 7.0 * 0.7 + 7.0 * 1.0 + 0.5 * 7.0 * 0.2;
        assert!((t.sample(SAFETY_DURATION_S).p.z - expected).abs() < 0.02, "{}: {}", r.name, t.sample(SAFETY_DURATION_S).p.z);
    }
}

#[test]
fn the_tuned_files_carry_the_calibrated_lookahead() {
    let vehicle = VehicleConfig::paper();
    for model in ["standard", "lol"] {
        let tuning = Tuning::load("tuned", model).unwrap();
        let shipped = tuning.params.iter().rev().find(|(name, _)| name == "tilt_lookahead").map(|&(_, v)| v);
        let shipped = shipped.unwrap_or_else(|| panic!("config/tuning/tuned/{model}.toml sets no tilt_lookahead"));
        let calibration = calibrate_tilt_lookahead(&tuning, &vehicle, FlightProtocol::default(), 0, &|_, _| {}).unwrap();
        for f in &calibration.flights {
            println!("{model}: {} s on {}: peak {:.1} deg, {:.3} m after: {:?}", f.lookahead_s, f.reference, f.peak_tilt_deg, f.recovered_error_m, f.failure);
        }
        assert_eq!(
            calibration.chosen_s,
            Some(shipped),
            "{model}: the file says {shipped} s; rewrite it with `lolnmpc tune-lookahead --model {model}`"
        );
        for &smaller in LOOKAHEAD_GRID_S.iter().filter(|&&l| l < shipped) {
            assert!(
                calibration.flights.iter().any(|f| f.lookahead_s == smaller && f.failure.is_some()),
                "{model}: {smaller} s passes every safety reference"
            );
        }
    }
}
