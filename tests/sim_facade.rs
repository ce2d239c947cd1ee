//! The Simulator facade: time accounting, and the errors misuse gets.
#![cfg(feature = "sim")]

use lolnmpc::sim::{SimError, Simulator, VehicleConfig, VehicleState};
use nalgebra::{Vector3, Vector4};

/// The paper vehicle hovering at the origin.
fn hovering() -> Simulator {
    let config = VehicleConfig::paper();
    Simulator::new(
        &config,
        0,
        VehicleState::hover(&config, Vector3::zeros(), 0.0),
    )
    .unwrap()
}

#[test]
fn advance_moves_time_by_whole_physics_steps() {
    let mut sim = hovering();
    assert_eq!(sim.time(), 0.0);
    sim.advance(0.01).unwrap();
    sim.advance(0.004).unwrap();
    sim.advance(0.001).unwrap();
    assert!((sim.time() - 0.015).abs() < 1e-15, "{}", sim.time());
    assert_eq!(
        sim.measurement_time(),
        0.01,
        "100 Hz samples at 0, 10, 20 ms"
    );
}

#[test]
fn time_steps_that_are_not_whole_physics_steps_are_refused() {
    let mut sim = hovering();
    for dt in [0.0, -0.01, 0.0015, f64::NAN, f64::INFINITY] {
        let error = sim.advance(dt).unwrap_err();
        assert!(matches!(error, SimError::TimeStep { .. }), "{dt}: {error}");
        assert!(
            error.to_string().contains("physics step 0.001 s"),
            "{error}"
        );
    }
    assert_eq!(sim.time(), 0.0);
}

#[test]
fn bad_commands_are_refused_and_leave_the_command_unchanged() {
    let mut sim = hovering();
    sim.set_command(0.3, [0.1, 0.2, 0.3]).unwrap();
    assert_eq!(sim.set_command(1.2, [0.0; 3]), Err(SimError::Throttle(1.2)));
    assert!(matches!(
        sim.set_command(-0.1, [0.0; 3]),
        Err(SimError::Throttle(_))
    ));
    let error = sim.set_command(0.5, [0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(error.to_string().contains("axis 1"), "{error}");
    assert_eq!(sim.command(), (0.3, [0.1, 0.2, 0.3]));
}

#[test]
fn bad_initial_state_is_refused() {
    let config = VehicleConfig::paper();
    let mut state = VehicleState::hover(&config, Vector3::zeros(), 0.0);
    state.rotor_speed = Vector4::new(0.4, 0.4, 1.3, 0.4);
    let error = Simulator::new(&config, 0, state).unwrap_err().to_string();
    assert!(
        error.contains("rotor_speed") && error.contains("1.3"),
        "{error}"
    );
    state.rotor_speed = Vector4::repeat(0.4);
    state.velocity.y = f64::NAN;
    let error = Simulator::new(&config, 0, state).unwrap_err().to_string();
    assert!(error.contains("velocity"), "{error}");
}

#[test]
fn invalid_configuration_is_refused() {
    let mut config = VehicleConfig::paper();
    config.propulsion.motor_tau_up_s = -0.01;
    let state = VehicleState::hover(&VehicleConfig::paper(), Vector3::zeros(), 0.0);
    let error = Simulator::new(&config, 0, state).unwrap_err().to_string();
    assert!(
        error.contains("propulsion.motor_tau_up_s = -0.01"),
        "{error}"
    );
}

#[test]
fn simulators_can_run_on_worker_threads() {
    fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<Simulator>();
}
