//! The models' linear drag fit: exact on an analytic force balance with a
//! known drag, and on flights of a plant whose only drag is the linear body
//! drag of its vehicle file it recovers that drag.
#![cfg(feature = "cli")]

use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use lolnmpc::experiment::{
    drag_samples, fit_linear_drag, fly_model, training_set, CrashLimits, DragSample, FlightProtocol, FlightSpec,
    Perturbation, Tuning,
};
use lolnmpc::sim::{Faults, VehicleConfig};

const MASS: f64 = 1.21;
const GRAVITY: f64 = 9.8066;

/// Samples of `m a = R (T e3 - D v_B) + m g` at random attitudes, velocities and thrusts.
fn analytic_samples(drag: Vector3<f64>, count: usize) -> Vec<DragSample> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..count)
        .map(|_| {
            let attitude = UnitQuaternion::from_euler_angles(rng.gen_range(-1.2..1.2), rng.gen_range(-1.2..1.2), rng.gen_range(-3.0..3.0));
            let velocity = Vector3::new(rng.gen_range(-20.0..20.0), rng.gen_range(-20.0..20.0), rng.gen_range(-5.0..5.0));
            let thrust_n = rng.gen_range(5.0..60.0);
            let v_body = attitude.inverse_transform_vector(&velocity);
            let body_force = Vector3::new(0.0, 0.0, thrust_n) - drag.component_mul(&v_body);
            let acceleration = attitude.transform_vector(&body_force) / MASS + Vector3::new(0.0, 0.0, -GRAVITY);
            DragSample { attitude, velocity, acceleration, thrust_n }
        })
        .collect()
}

#[test]
fn fit_recovers_a_known_drag_from_an_exact_force_balance() {
    let drag = Vector3::new(0.41, 0.57, 0.83);
    let fit = fit_linear_drag(&analytic_samples(drag, 200), MASS, GRAVITY).unwrap();
    assert_eq!(fit.samples, 200);
    for axis in 0..3 {
        assert!((fit.drag[axis] - drag[axis]).abs() < 1e-9, "axis {axis}: fitted {} expected {}", fit.drag[axis], drag[axis]);
        assert!(fit.residual_rms_n[axis] < 1e-8, "axis {axis}: residual {}", fit.residual_rms_n[axis]);
    }
}

#[test]
fn fit_rejects_samples_without_velocity_on_an_axis() {
    let mut samples = analytic_samples(Vector3::new(0.3, 0.3, 0.7), 10);
    for s in &mut samples {
        s.attitude = UnitQuaternion::identity();
        s.velocity.z = 0.0;
    }
    let error = fit_linear_drag(&samples, MASS, GRAVITY).unwrap_err();
    assert!(error.contains("axis 2"), "{error}");
}

#[test]
fn fit_on_flights_recovers_the_plants_body_drag_without_rotor_drag() {
    let mut vehicle = VehicleConfig::paper();
    vehicle.propulsion.rotor_drag_n_s_m = 0.0;
    let expected = Vector3::from(vehicle.body.drag_n_s_m);
    let training = training_set(0, 2, &vehicle).unwrap();
    let settings = Tuning::load("paper", "standard").unwrap().settings().unwrap();
    let faults = Faults::default();
    let mut samples = Vec::new();
    for t in &training {
        let spec = FlightSpec {
            vehicle: &vehicle,
            faults: &faults,
            trajectory: &t.trajectory,
            label: t.name.clone(),
            seed: 0,
            perturbation: Perturbation::default(),
            protocol: FlightProtocol::default(),
            crash: CrashLimits::default(),
        };
        let log = fly_model("standard", &spec, &settings).unwrap();
        assert!(log.crash.is_none(), "{}: crashed", t.name);
        samples.extend(drag_samples(&log));
    }
    let fit = fit_linear_drag(&samples, vehicle.body.mass_kg, vehicle.simulation.gravity_m_s2).unwrap();
    // The log's rotor thrusts and attitude are sampled at the tick, the
    // acceleration is a 20 ms central difference: a few per cent of error.
    for axis in 0..3 {
        let relative = (fit.drag[axis] - expected[axis]).abs() / expected[axis];
        assert!(relative < 0.05, "axis {axis}: fitted {:.4}, the vehicle file's {:.4}", fit.drag[axis], expected[axis]);
    }
}
