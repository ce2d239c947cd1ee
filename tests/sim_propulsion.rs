//! Propulsion against its analytic behaviour: asymmetric first-order motor
//! lag, the ESC map with its armed idle, the thrust law.
#![cfg(feature = "sim")]

use lolnmpc::sim::{Simulator, Vehicle, VehicleConfig, VehicleState};
use nalgebra::{UnitQuaternion, Vector3, Vector4};

/// Level and at rest, rotors at `w`, far from anything.
fn at_rest(w: f64) -> VehicleState {
    VehicleState {
        position: Vector3::new(0.0, 0.0, 100.0),
        attitude: UnitQuaternion::identity(),
        velocity: Vector3::zeros(),
        body_rate: Vector3::zeros(),
        rotor_speed: Vector4::repeat(w),
    }
}

#[test]
fn motors_lag_with_tau_up_and_tau_down() {
    // w(t) = w_ref + (w0 - w_ref) exp(-t / tau), tau_up = 48.6 ms, tau_down = 54.5 ms.
    let config = VehicleConfig::paper();
    let vehicle = Vehicle::new(&config);
    let dt = config.physics_dt();
    let mut state = at_rest(0.3);
    let reference = Vector4::new(0.8, 0.8, 0.1, 0.1);
    for _ in 0..100 {
        vehicle.step(&mut state, &reference, dt);
    }
    let t = 0.1;
    let up = 0.8 + (0.3 - 0.8) * (-t / 0.0486f64).exp();
    let down = 0.1 + (0.3 - 0.1) * (-t / 0.0545f64).exp();
    for (i, expected) in [up, up, down, down].into_iter().enumerate() {
        let w = state.rotor_speed[i];
        assert!((w - expected).abs() < 1e-9, "rotor {i}: {w} vs {expected}");
    }
}

/// Steady rotor speeds after 1 s at collective throttle `throttle`, zero body rates.
fn steady_speeds(throttle: f64) -> Vector4<f64> {
    let config = VehicleConfig::paper();
    let mut sim = Simulator::new(
        &config,
        0,
        VehicleState::hover(&config, Vector3::zeros(), 0.0),
    )
    .unwrap();
    sim.set_command(throttle, [0.0; 3]).unwrap();
    sim.advance(1.0).unwrap();
    sim.rotor_speeds()
}

#[test]
fn esc_map_has_the_armed_idle() {
    // w_ref = 0.15 + 0.85 u: idle 0.15 at zero throttle, 1 at full throttle.
    for (throttle, expected) in [(0.0, 0.15), (0.4, 0.15 + 0.85 * 0.4), (1.0, 1.0)] {
        let w = steady_speeds(throttle);
        for i in 0..4 {
            assert!(
                (w[i] - expected).abs() < 1e-6,
                "throttle {throttle}: rotor {i} at {}",
                w[i]
            );
        }
    }
}

#[test]
fn thrust_law_is_quadratic_in_speed() {
    // f = 20.21 w |w|.
    let config = VehicleConfig::paper();
    let vehicle = Vehicle::new(&config);
    let f = vehicle.rotor_thrusts(&Vector4::new(0.0, 0.5, 1.0, 0.15));
    let expected = Vector4::new(0.0, 20.21 * 0.25, 20.21, 20.21 * 0.0225);
    assert!((f - expected).norm() < 1e-12, "{f}");
}
