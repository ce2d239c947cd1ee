//! Fault injection in the simulator (sim::Faults), each against a hand
//! computation: the plant's mass, a weak motor, an offset centre of gravity,
//! wind (steady and gust statistics), and the sensor faults.
#![cfg(feature = "sim")]

use lolnmpc::sim::{DropoutSpec, Faults, GustSpec, Simulator, Vehicle, VehicleConfig, VehicleState};
use nalgebra::{UnitQuaternion, Vector3, Vector4};

fn paper() -> VehicleConfig {
    VehicleConfig::paper()
}

/// At rest, level, all rotors at `w`.
fn level(w: f64) -> VehicleState {
    VehicleState {
        position: Vector3::new(0.0, 0.0, 10.0),
        attitude: UnitQuaternion::identity(),
        velocity: Vector3::zeros(),
        body_rate: Vector3::zeros(),
        rotor_speed: Vector4::repeat(w),
    }
}

#[test]
fn heavier_plant_sinks_at_the_hand_computed_rate() {
    // Rotors at the nominal hover speed hold 1.21 kg; the plant weighs 1.2 x
    // that, so it accelerates down at g (1 / 1.2 - 1).
    let config = paper();
    let faults = Faults { mass_scale: 1.2, ..Faults::default() };
    let vehicle = Vehicle::with_faults(&config, &faults);
    let hover = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 10.0), 0.0);
    // One 1 ms step: the body drag of the sinking vehicle changes v_z by
    // ~ a dt^2 d_z / (2 m) ~ 4e-7 m/s, well inside the tolerance.
    let mut state = hover;
    let dt = 1e-3;
    vehicle.step(&mut state, &hover.rotor_speed, dt);
    let g = config.simulation.gravity_m_s2;
    let expected = g * (1.0 / 1.2 - 1.0) * dt;
    assert!((state.velocity.z - expected).abs() < 1e-6, "{} vs {expected}", state.velocity.z);
}

#[test]
fn weak_motor_loses_thrust_and_makes_the_hand_computed_torque() {
    let config = paper();
    let faults = Faults { motor_thrust_scale: [0.85, 1.0, 1.0, 1.0], ..Faults::default() };
    let vehicle = Vehicle::with_faults(&config, &faults);
    let (force, torque) = vehicle.wrench(&level(0.5));
    let f = 20.21 * 0.25;
    assert!((force - Vector3::new(0.0, 0.0, 3.85 * f)).norm() < 1e-12, "{force}");
    // The missing 0.15 f at m1 (0.095, -0.117) and its yaw reaction (ccw: -km f).
    let missing = -0.15 * f;
    let expected = Vector3::new(0.095, -0.117, 0.0).cross(&Vector3::new(0.0, 0.0, missing))
        + Vector3::new(0.0, 0.0, -0.012 * missing);
    assert!((torque - expected).norm() < 1e-12, "{torque} vs {expected}");
    assert!((vehicle.rotor_thrusts(&Vector4::repeat(0.5))[0] - 0.85 * f).abs() < 1e-12);
}

#[test]
fn cog_offset_pitches_the_vehicle_by_the_lever_of_the_thrust() {
    // CoG 2 cm forward: the rotors sit 2 cm further back, so the total thrust
    // T pitches the nose down: tau = -c x (0, 0, T) = (0, 0.02 T, 0).
    let config = paper();
    let faults = Faults { cog_offset_m: [0.02, 0.0, 0.0], ..Faults::default() };
    let vehicle = Vehicle::with_faults(&config, &faults);
    let (force, torque) = vehicle.wrench(&level(0.5));
    let thrust = 4.0 * 20.21 * 0.25;
    assert!((force.z - thrust).abs() < 1e-12);
    assert!((torque - Vector3::new(0.0, 0.02 * thrust, 0.0)).norm() < 1e-12, "{torque}");
}

#[test]
fn steady_wind_drags_a_vehicle_at_rest_downwind() {
    // 5 m/s from -x to +x: air-relative velocity -5 m/s along x, so body drag
    // +0.28 * 5 and rotor drag +0.1 |w| 5 per rotor.
    let config = paper();
    let mut vehicle = Vehicle::new(&config);
    vehicle.set_wind(Vector3::new(5.0, 0.0, 0.0));
    let (force, _) = vehicle.wrench(&level(0.4));
    let expected = 0.28 * 5.0 + 4.0 * 0.1 * 0.4 * 5.0;
    assert!((force.x - expected).abs() < 1e-12, "{} vs {expected}", force.x);
    assert!(force.y.abs() < 1e-12);
}

#[test]
fn gusts_have_the_declared_spread_and_correlation_time() {
    let config = paper();
    let spec = GustSpec { mean_m_s: [1.0, 0.0, 0.0], sigma_m_s: [3.0, 3.0, 1.0], correlation_time_s: 1.0 };
    let faults = Faults { gusts: Some(spec), ..Faults::default() };
    let initial = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 1000.0), 0.0);
    let mut sim = Simulator::with_faults(&config, &faults, 4, initial).unwrap();
    let dt = 0.05;
    let samples: Vec<Vector3<f64>> = (0..8000)
        .map(|_| {
            sim.advance(dt).unwrap();
            sim.wind()
        })
        .collect();
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<Vector3<f64>>() / n;
    let var = |i: usize| samples.iter().map(|w| (w[i] - mean[i]).powi(2)).sum::<f64>() / n;
    assert!((mean.x - 1.0).abs() < 0.4, "mean {mean}");
    for (i, sigma) in [3.0, 3.0, 1.0].into_iter().enumerate() {
        let std = var(i).sqrt();
        assert!((std - sigma).abs() < 0.15 * sigma, "axis {i}: std {std} vs {sigma}");
    }
    // Autocorrelation at one correlation time (20 samples): e^-1.
    let lag = 20;
    let cov: f64 =
        samples.windows(lag + 1).map(|w| (w[0].y - mean.y) * (w[lag].y - mean.y)).sum::<f64>() / (n - lag as f64);
    let rho = cov / var(1);
    assert!((rho - (-1.0f64).exp()).abs() < 0.1, "autocorrelation at tau {rho}");
}

fn hovering(faults: &Faults) -> Simulator {
    let config = paper();
    let initial = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 10.0), 0.0);
    Simulator::with_faults(&config, faults, 1, initial).unwrap()
}

#[test]
fn dropout_freezes_the_state_sample_for_its_length() {
    let faults = Faults {
        dropouts: Some(DropoutSpec { period_s: 1.0, length_s: 0.1, first_s: 0.5 }),
        ..Faults::default()
    };
    let mut sim = hovering(&faults);
    sim.advance(0.49).unwrap();
    let before = sim.measurement_time();
    assert!((before - 0.49).abs() < 1e-9, "{before}");
    sim.advance(0.05).unwrap();
    assert_eq!(sim.measurement_time(), before, "a sample was published inside the gap");
    sim.advance(0.07).unwrap();
    assert!((sim.measurement_time() - 0.61).abs() < 1e-9, "{}", sim.measurement_time());
    // The next gap starts 1 s after the first.
    sim.advance(0.93).unwrap();
    let frozen = sim.measurement_time();
    sim.advance(0.05).unwrap();
    assert_eq!(sim.measurement_time(), frozen);
}

#[test]
fn lost_telemetry_and_unpublished_integrator_read_nan() {
    let faults = Faults { rpm_lost_from_s: Some(0.2), integrator_published: false, ..Faults::default() };
    let mut sim = hovering(&faults);
    sim.advance(0.1).unwrap();
    let m = sim.measurement();
    assert!(m[13..17].iter().all(|f| f.is_finite() && *f > 0.0), "{:?}", &m[13..17]);
    assert!(m[17..20].iter().all(|i| i.is_nan()));
    sim.advance(0.2).unwrap();
    let m = sim.measurement();
    assert!(m[13..17].iter().all(|f| f.is_nan()));
    assert!(m[0..13].iter().all(|v| v.is_finite()));
}

#[test]
fn nan_sample_is_one_sample_of_nan_position_and_velocity() {
    let faults = Faults { nan_sample_times_s: vec![0.3], ..Faults::default() };
    let mut sim = hovering(&faults);
    sim.advance(0.3).unwrap();
    let m = *sim.measurement();
    assert!(m[0..3].iter().chain(&m[7..10]).all(|v| v.is_nan()), "{m:?}");
    assert!(m[3..7].iter().chain(&m[10..17]).all(|v| v.is_finite()));
    sim.advance(0.01).unwrap();
    assert!(sim.measurement().iter().all(|v| v.is_finite()));
}

#[test]
fn bad_faults_are_rejected_naming_the_field() {
    let config = paper();
    let initial = VehicleState::hover(&config, Vector3::zeros(), 0.0);
    let cases = [
        (Faults { mass_scale: 0.0, ..Faults::default() }, "fault mass_scale = 0: expected a finite factor > 0"),
        (
            Faults { motor_thrust_scale: [1.0, f64::NAN, 1.0, 1.0], ..Faults::default() },
            "fault motor_thrust_scale = [1.0, NaN, 1.0, 1.0]: expected factors in [0, 2]",
        ),
        (
            Faults { dropouts: Some(DropoutSpec { period_s: 0.1, length_s: 0.2, first_s: 0.0 }), ..Faults::default() },
            "fault dropouts = DropoutSpec { period_s: 0.1, length_s: 0.2, first_s: 0.0 }: expected 0 < length_s < period_s, first_s >= 0, all finite",
        ),
        (
            Faults { nan_sample_times_s: vec![1.0, -2.0], ..Faults::default() },
            "fault nan_sample_times_s = -2: expected finite times >= 0 s",
        ),
    ];
    for (faults, message) in cases {
        let error = Simulator::with_faults(&config, &faults, 0, initial).unwrap_err();
        assert_eq!(error.to_string(), message);
    }
}

#[test]
fn delayed_faults_move_the_sensor_fault_times_only() {
    let faults = Faults {
        mass_scale: 1.2,
        dropouts: Some(DropoutSpec { period_s: 2.0, length_s: 0.1, first_s: 0.7 }),
        rpm_lost_from_s: Some(1.0),
        nan_sample_times_s: vec![1.5, 3.0],
        ..Faults::default()
    };
    let later = faults.delayed(2.0);
    assert_eq!(later.dropouts, Some(DropoutSpec { period_s: 2.0, length_s: 0.1, first_s: 2.7 }));
    assert_eq!(later.rpm_lost_from_s, Some(3.0));
    assert_eq!(later.nan_sample_times_s, vec![3.5, 5.0]);
    assert_eq!(Faults { dropouts: faults.dropouts, rpm_lost_from_s: Some(1.0), nan_sample_times_s: vec![1.5, 3.0], ..later }, faults);
}
