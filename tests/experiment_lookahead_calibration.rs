//! The tilt look-ahead's calibration (docs/tuning.md): the safety references
//! are the infeasible stops and the inverted push they claim to be (analytic
//! kinematics; the push's carried attitude against the thrust direction its
//! own velocity needs), and the
//! shipped `tuned` and `tuned_ekf2` files (each on the vehicle it was tuned
//! on) carry the look-ahead the calibration chooses for them
//! under today's protocol: the file's value passes on every safety reference
//! and every smaller value of the grid fails on at least one (so a change of
//! the plant, the protocol or the weights that moves it fails here, with the
//! command that rewrites the file).
#![cfg(feature = "cli")]

use lolnmpc::experiment::{
    calibrate_tilt_lookahead, inverted_push, safety_references, FlightProtocol, TiltBound, Tuning, LOOKAHEAD_GRID_S,
    PUSH_STRETCH_S, STOP_DURATION_S, STOP_SPEEDS_M_S, STOP_STRETCH_S,
};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::gravity;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn body_z(q: &nalgebra::Vector4<f64>) -> Vector3<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).transform_vector(&Vector3::z())
}

#[test]
fn the_safety_references_are_climbs_stopped_beyond_gravity() {
    let set = safety_references(&VehicleConfig::paper()).unwrap();
    let stops: Vec<_> = set.iter().filter(|r| r.name.starts_with("stop_")).collect();
    assert_eq!(stops.len(), 2 * STOP_SPEEDS_M_S.len());
    for (i, r) in stops.iter().enumerate() {
        assert_eq!(r.bound, TiltBound::BelowDeg(90.0));
        let speed = STOP_SPEEDS_M_S[i % STOP_SPEEDS_M_S.len()];
        let axis = i / STOP_SPEEDS_M_S.len();
        let t = &r.trajectory;
        assert!((t.duration() - STOP_DURATION_S).abs() < 1e-9, "{}", r.name);
        // Cruise before the climb: `speed` along the axis, level.
        let cruise = t.sample(2.5);
        assert!((cruise.v[axis] - speed).abs() < 1e-6 && cruise.v.z.abs() < 1e-9, "{}: {:?}", r.name, cruise.v);
        // Climbing at 7 m/s before the stretch, level after it.
        assert!((t.sample(STOP_STRETCH_S.0 - 0.01).v.z - 7.0).abs() < 1e-6, "{}", r.name);
        assert!(t.sample(STOP_STRETCH_S.1 + 0.01).v.z.abs() < 1e-6, "{}", r.name);
        // The stretch asks for over three times the downward acceleration gravity gives.
        let stop = t.sample(0.5 * (STOP_STRETCH_S.0 + STOP_STRETCH_S.1));
        assert!(stop.a.z < 3.0 * gravity().z, "{}: a_z = {}", r.name, stop.a.z);
        // Height gained: 0.5 * 7 * 0.7 (climb) + 7 * 1.0 (cruise) + 0.5 * 7 * 0.2 (stop).
        let expected = 0.5 * 7.0 * 0.7 + 7.0 * 1.0 + 0.5 * 7.0 * 0.2;
        assert!((t.sample(STOP_DURATION_S).p.z - expected).abs() < 0.02, "{}: {}", r.name, t.sample(STOP_DURATION_S).p.z);
    }
}

/// The push brakes from 8 m/s to a stop while pulling down beyond gravity: its
/// carried attitude tilts past 100 deg, and its body z axis is the direction
/// of the thrust that central differences of its own velocity need,
/// `m (dv/dt - g) + R D R' v`, wherever that thrust exceeds 5 N.
#[test]
fn the_inverted_push_flies_inverted_with_the_thrust_its_motion_needs() {
    let vehicle = VehicleConfig::paper();
    let push = inverted_push(&vehicle).unwrap();
    let samples = push.samples();
    assert!((samples[0].v.norm()) < 1e-12);
    assert!((push.sample(4.5).v.x - 8.0).abs() < 1e-3, "{:?}", push.sample(4.5).v);
    let end = push.sample(push.duration());
    assert!(end.v.norm() < 1e-3, "{:?}", end.v);
    let tilt = |q: &nalgebra::Vector4<f64>| body_z(q).z.clamp(-1.0, 1.0).acos().to_degrees();
    let peak = samples.iter().map(|s| tilt(&s.q.unwrap())).fold(0.0, f64::max);
    assert!((100.0..120.0).contains(&peak), "peak tilt {peak:.1} deg");
    let (m, d) = (vehicle.body.mass_kg, nalgebra::Matrix3::from_diagonal(&Vector3::from(vehicle.body.drag_n_s_m)));
    let mut worst: f64 = 0.0;
    let mut worst_at = (0.0, Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for k in 1..samples.len() - 1 {
        let (before, s, after) = (&samples[k - 1], &samples[k], &samples[k + 1]);
        let dv = (after.v - before.v) / (after.t - before.t);
        let r = UnitQuaternion::from_quaternion(Quaternion::new(s.q.unwrap()[0], s.q.unwrap()[1], s.q.unwrap()[2], s.q.unwrap()[3]))
            .to_rotation_matrix()
            .into_inner();
        let thrust = (dv - gravity()) * m + r * d * r.transpose() * s.v;
        if thrust.norm() > 5.0 {
            let gap = thrust.normalize().dot(&body_z(&s.q.unwrap())).clamp(-1.0, 1.0).acos().to_degrees();
            if gap > worst {
                (worst, worst_at) = (gap, (s.t, thrust, body_z(&s.q.unwrap()), s.a, s.v));
            }
        }
        let in_stretch = (PUSH_STRETCH_S.0..=PUSH_STRETCH_S.1).contains(&s.t);
        assert!(in_stretch || tilt(&s.q.unwrap()) < 90.0, "t = {}: inverted outside the stretch", s.t);
    }
    assert!(worst < 0.5, "body z {worst:.2} deg from the thrust direction at (t, thrust, body z, a, v) = {worst_at:?}");
}

#[test]
fn the_tuned_files_carry_the_calibrated_lookahead() {
    // Each tuned configuration on the vehicle it was tuned on.
    let ekf2 = VehicleConfig::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/config/vehicle/paper_ekf2.toml")).unwrap();
    for (config, vehicle) in [("tuned", VehicleConfig::paper()), ("tuned_ekf2", ekf2)] {
        for model in ["standard", "lol"] {
            let tuning = Tuning::load(config, model).unwrap();
            let shipped = tuning.params.iter().rev().find(|(name, _)| name == "tilt_lookahead").map(|&(_, v)| v);
            let shipped = shipped.unwrap_or_else(|| panic!("config/tuning/{config}/{model}.toml sets no tilt_lookahead"));
            let calibration = calibrate_tilt_lookahead(&tuning, &vehicle, FlightProtocol::default(), 0, &|_, _| {}).unwrap();
            for f in &calibration.flights {
                println!(
                    "{config}/{model}: {} s on {}: peak {:.1} deg ({:.1} deg beyond its bound), {:.3} m after: {:?}",
                    f.lookahead_s, f.reference, f.peak_tilt_deg, f.excess_deg, f.recovered_error_m, f.failure
                );
            }
            assert_eq!(
                calibration.chosen_s,
                Some(shipped),
                "{config}/{model}: the file says {shipped} s; rewrite it with `lolnmpc tune-lookahead --model {model} --config {config}`"
            );
            for &smaller in LOOKAHEAD_GRID_S.iter().filter(|&&l| l < shipped) {
                assert!(
                    calibration.flights.iter().any(|f| f.lookahead_s == smaller && f.failure.is_some()),
                    "{config}/{model}: {smaller} s passes every safety reference"
                );
            }
        }
    }
}
