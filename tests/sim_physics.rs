//! Physics sanity of the plant against analytic solutions: free fall (with
//! and without linear drag), torque-free rotation, drag opposing motion,
//! hand-computed rotor wrenches.
#![cfg(feature = "sim")]

use lolnmpc::sim::{Vehicle, VehicleConfig, VehicleState};
use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector4};

/// The paper's vehicle.
fn paper() -> VehicleConfig {
    VehicleConfig::paper()
}

/// Runs `seconds` of physics at the config's step with a fixed rotor-speed reference.
fn fly(config: &VehicleConfig, state: &mut VehicleState, w_ref: Vector4<f64>, seconds: f64) {
    let vehicle = Vehicle::new(config);
    let dt = config.physics_dt();
    for _ in 0..(seconds / dt).round() as usize {
        vehicle.step(state, &w_ref, dt);
    }
}

/// At rest at the origin, level, rotors stopped.
fn stopped() -> VehicleState {
    VehicleState {
        position: Vector3::new(0.0, 0.0, 100.0),
        attitude: UnitQuaternion::identity(),
        velocity: Vector3::zeros(),
        body_rate: Vector3::zeros(),
        rotor_speed: Vector4::zeros(),
    }
}

#[test]
fn free_fall_without_drag_is_parabolic() {
    let mut config = paper();
    config.body.drag_n_s_m = [0.0; 3];
    let mut state = stopped();
    state.velocity = Vector3::new(1.0, -2.0, 3.0);
    let t = 2.0;
    fly(&config, &mut state, Vector4::zeros(), t);
    let g = 9.8066;
    let expected = Vector3::new(1.0 * t, -2.0 * t, 100.0 + 3.0 * t - 0.5 * g * t * t);
    assert!(
        (state.position - expected).norm() < 1e-9,
        "{} vs {expected}",
        state.position
    );
    assert!((state.velocity - Vector3::new(1.0, -2.0, 3.0 - g * t)).norm() < 1e-9);
    assert!(state.body_rate.norm() < 1e-12);
}

#[test]
fn free_fall_with_body_drag_approaches_terminal_velocity() {
    // m dv/dt = -m g - k v, v(0) = 0: v = -(m g / k)(1 - exp(-k t / m)).
    let config = paper();
    let (m, g, k) = (1.21, 9.8066, 0.70);
    let mut state = stopped();
    let t = 3.0;
    fly(&config, &mut state, Vector4::zeros(), t);
    let decay = (-k * t / m).exp();
    let v = -(m * g / k) * (1.0 - decay);
    let z = 100.0 - (m * g / k) * (t - (m / k) * (1.0 - decay));
    assert!(
        (state.velocity.z - v).abs() < 1e-8,
        "{} vs {v}",
        state.velocity.z
    );
    assert!(
        (state.position.z - z).abs() < 1e-8,
        "{} vs {z}",
        state.position.z
    );
    assert!(state.velocity.xy().norm() < 1e-12);
}

#[test]
fn torque_free_rotation_conserves_momentum_and_energy() {
    let mut config = paper();
    config.body.inertia_kg_m2 = [0.007, 0.009, 0.012];
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.007, 0.009, 0.012));
    let mut state = stopped();
    state.body_rate = Vector3::new(1.5, -2.0, 3.0);
    state.attitude = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
    let momentum = |s: &VehicleState| s.attitude * (inertia * s.body_rate);
    let energy = |s: &VehicleState| 0.5 * s.body_rate.dot(&(inertia * s.body_rate));
    let (l0, e0) = (momentum(&state), energy(&state));
    fly(&config, &mut state, Vector4::zeros(), 5.0);
    assert!(
        (momentum(&state) - l0).norm() < 1e-9 * l0.norm(),
        "{} vs {l0}",
        momentum(&state)
    );
    assert!((energy(&state) - e0).abs() < 1e-9 * e0);
    assert!((state.attitude.quaternion().norm() - 1.0).abs() < 1e-15);
    // The rate really changed direction (the test is not trivial).
    assert!((state.body_rate - Vector3::new(1.5, -2.0, 3.0)).norm() > 0.1);
}

#[test]
fn drag_opposes_horizontal_motion_at_hover() {
    // Level hover, rotors at w_h: each axis decays as exp(-(k_body + 4 c_r w_h) t / m).
    let config = paper();
    let mut state = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 10.0), 0.0);
    let w_h = state.rotor_speed[0];
    state.velocity = Vector3::new(3.0, -2.0, 0.0);
    let t = 2.0;
    fly(&config, &mut state, Vector4::repeat(w_h), t);
    let m = 1.21;
    let rate = |k: f64| (k + 4.0 * 0.1 * w_h) / m;
    let vx = 3.0 * (-rate(0.28) * t).exp();
    let vy = -2.0 * (-rate(0.35) * t).exp();
    assert!(
        (state.velocity.x - vx).abs() < 1e-8,
        "{} vs {vx}",
        state.velocity.x
    );
    assert!(
        (state.velocity.y - vy).abs() < 1e-8,
        "{} vs {vy}",
        state.velocity.y
    );
    let x = 3.0 * (1.0 - (-rate(0.28) * t).exp()) / rate(0.28);
    assert!((state.position.x - x).abs() < 1e-8);
    assert!(state.velocity.z.abs() < 1e-9 && state.body_rate.norm() < 1e-9);
}

#[test]
fn rotor_drag_damps_yaw_rotation() {
    // J_z dr/dt = -c_r w_h r sum(x_i^2 + y_i^2): exponential decay of the yaw rate.
    let config = paper();
    let mut state = VehicleState::hover(&config, Vector3::zeros(), 0.0);
    let w_h = state.rotor_speed[0];
    state.body_rate = Vector3::new(0.0, 0.0, 2.0);
    let t = 1.5;
    fly(&config, &mut state, Vector4::repeat(w_h), t);
    let arm2 = 4.0 * (0.095f64.powi(2) + 0.117f64.powi(2));
    let expected = 2.0 * (-0.1 * w_h * arm2 / 0.010 * t).exp();
    assert!(
        (state.body_rate.z - expected).abs() < 1e-8,
        "{} vs {expected}",
        state.body_rate.z
    );
    assert!(state.velocity.norm() < 1e-9);
}

#[test]
fn rotor_wrench_is_hand_computed() {
    // Only m3 (front-left, cw) spinning at w = 0.5: f = 20.21 / 4 = 5.0525 N at (0.095, 0.117).
    let config = paper();
    let vehicle = Vehicle::new(&config);
    let mut state = stopped();
    state.rotor_speed = Vector4::new(0.0, 0.0, 0.5, 0.0);
    let (force, torque) = vehicle.wrench(&state);
    let f = 5.0525;
    assert!((force - Vector3::new(0.0, 0.0, f)).norm() < 1e-12);
    let expected = Vector3::new(0.117 * f, -0.095 * f, 0.012 * f);
    assert!((torque - expected).norm() < 1e-12, "{torque} vs {expected}");
}

#[test]
fn rotor_drag_acts_at_the_hub() {
    // Only m1 (front-right, ccw) at w = 1, body moving +x at 2 m/s:
    // rotor drag -0.1 * 2 = -0.2 N along x at (0.095, -0.117, 0), body drag -0.28 * 2 N.
    let config = paper();
    let vehicle = Vehicle::new(&config);
    let mut state = stopped();
    state.rotor_speed = Vector4::new(1.0, 0.0, 0.0, 0.0);
    state.velocity = Vector3::new(2.0, 0.0, 0.0);
    let (force, torque) = vehicle.wrench(&state);
    assert!(
        (force - Vector3::new(-0.2 - 0.56, 0.0, 20.21)).norm() < 1e-12,
        "{force}"
    );
    let r = Vector3::new(0.095, -0.117, 0.0);
    let expected =
        r.cross(&Vector3::new(-0.2, 0.0, 20.21)) + Vector3::new(0.0, 0.0, -0.012 * 20.21);
    assert!((torque - expected).norm() < 1e-12, "{torque} vs {expected}");
}
