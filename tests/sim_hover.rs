//! Closed-loop hover: plant + PX4 rate loop at the computed hover throttle,
//! which PX4's PWM output truncates to whole microseconds.
#![cfg(feature = "sim")]

use lolnmpc::sim::{Simulator, VehicleConfig, VehicleState};
use nalgebra::Vector3;

/// The paper's vehicle hovering at `start` with heading `yaw`, noise-free sensing.
fn hovering(start: Vector3<f64>, yaw: f64) -> Simulator {
    let config = VehicleConfig::paper();
    let initial = VehicleState::hover(&config, start, yaw);
    let mut sim = Simulator::new(&config, 1, initial).unwrap();
    sim.set_command(VehicleState::hover_throttle(&config), [0.0; 3])
        .unwrap();
    sim
}

/// The collective thrust (N) the rotors give at the hover throttle once PX4
/// has truncated it to whole microseconds: pwm = floor(1000 + 1000 throttle)
/// (SITL's 1000-2000 us with no torque), ESC input (pwm - 1000) / 1000,
/// PARAMETERS.md's ESC map and thrust law.
fn quantised_hover_thrust() -> f64 {
    let throttle = VehicleState::hover_throttle(&VehicleConfig::paper());
    let esc = ((1000.0 + 1000.0 * throttle).floor() - 1000.0) / 1000.0;
    4.0 * 20.21 * (0.15 + 0.85 * esc).powi(2)
}

#[test]
fn holds_position_at_hover_throttle() {
    // Level and still but for a slow sink: the thrust short of the weight by
    // the PWM truncation, against the body-z drag 0.70 N s/m (terminal speed).
    let start = Vector3::new(1.0, -2.0, 3.0);
    let mut sim = hovering(start, 0.7);
    for _ in 0..1000 {
        sim.advance(0.01).unwrap();
    }
    assert!((sim.time() - 10.0).abs() < 1e-12);
    let state = sim.true_state();
    let drift = (state.position - start).xy().norm();
    assert!(drift < 1e-4, "horizontal drift {drift} m over 10 s");
    assert!(state.body_rate.norm() < 1e-6);
    let deficit = 1.21 * 9.8066 - quantised_hover_thrust();
    assert!(deficit > 0.0 && deficit < 0.05, "deficit {deficit} N");
    let terminal = -deficit / 0.70;
    assert!(
        (state.velocity.z - terminal).abs() < 0.01 * terminal.abs(),
        "sink {} m/s, terminal {terminal} m/s",
        state.velocity.z
    );
}

#[test]
fn hover_throttle_is_the_reference_formula_at_the_weight() {
    // PARAMETERS.md: throttle = 0.26 sqrt(F/4) - 0.1765 with F = m g = 1.21 * 9.8066 N.
    let config = VehicleConfig::paper();
    let reference = 0.26 * (1.21 * 9.8066 / 4.0f64).sqrt() - 0.1765;
    let throttle = VehicleState::hover_throttle(&config);
    assert!(
        (throttle - reference).abs() < 0.005,
        "{throttle} vs {reference}"
    );
}

#[test]
fn hover_measurement_shows_the_weight_on_the_rotors() {
    let mut sim = hovering(Vector3::new(0.0, 0.0, 2.0), 0.0);
    sim.advance(0.5).unwrap();
    let meas = sim.measurement();
    let total: f64 = meas[13..17].iter().sum();
    let expected = quantised_hover_thrust();
    assert!(
        (total - expected).abs() < 1e-5,
        "rotor thrusts sum to {total} N, expected {expected} N"
    );
    assert!((meas[2] - 2.0).abs() < 1e-2 && (meas[3] - 1.0).abs() < 1e-9);
}
