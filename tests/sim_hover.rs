//! Closed-loop hover: plant + PX4 rate loop at the computed hover throttle.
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

#[test]
fn holds_position_at_hover_throttle() {
    let start = Vector3::new(1.0, -2.0, 3.0);
    let mut sim = hovering(start, 0.7);
    for _ in 0..1000 {
        sim.advance(0.01).unwrap();
    }
    assert!((sim.time() - 10.0).abs() < 1e-12);
    let drift = (sim.true_state().position - start).norm();
    assert!(drift < 0.01, "drift {drift} m over 10 s");
    assert!(sim.true_state().body_rate.norm() < 1e-6);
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
    assert!(
        (total - 1.21 * 9.8066).abs() < 1e-6,
        "rotor thrusts sum to {total} N"
    );
    assert!((meas[2] - 2.0).abs() < 1e-6 && (meas[3] - 1.0).abs() < 1e-9);
}
