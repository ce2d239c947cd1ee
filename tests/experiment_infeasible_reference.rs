//! An infeasible reference does not flip the vehicle: a climb at 10 m/s
//! forward that stops in 0.2 s at a_z = -35 m/s^2 (the pattern of the paper's
//! `pmm_fig8_slanted_drag_3.5g`, a thrust vector pointing down), flown closed
//! loop in the simulator by both controllers under the default protocol (its
//! reference tilt limit). Neither crashes (without the limit standard flips,
//! 122 deg), both stay below 90 deg of tilt (without the models' tilt
//! residual standard overshot the reference to 97 deg, lol to 89.9 deg), and
//! both are back within `RECOVERED_ERROR_M` of the track `RECOVERY_S` after
//! the stretch. The
//! reference windows obey the rigid-body dynamics across the stretch, and a
//! feasible trajectory's windows are its flat references exactly.
#![cfg(feature = "cli")]

use lolnmpc::experiment::{
    fly_model, CrashLimits, FeasibleReference, FlightProtocol, FlightSpec, Perturbation, Scenario, Tuning,
};
use lolnmpc::models::NREF;
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::{flat_state, full_state_reference, gravity, FlatnessParams, Sample, Trajectory};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Position error (m) the vehicle must be back under after the stretch.
const RECOVERED_ERROR_M: f64 = 0.5;
/// How long after the stretch (s) it has to get there.
const RECOVERY_S: f64 = 1.5;
/// How long (s) it must then stay there: the window ends before the
/// trajectory's own end, where the reference stops.
const HOLD_S: f64 = 1.0;
/// The tilt (deg) both controllers stay below: past it no thrust holds the height.
const UPRIGHT_DEG: f64 = 90.0;
/// The infeasible stretch (s): a_z = -35 m/s^2.
const STRETCH: (f64, f64) = (4.7, 4.9);

/// Piecewise-constant acceleration (start time, acceleration) from rest at the
/// origin: 5 m/s^2 forward for 2 s, a 1 s cruise at 10 m/s, a climb at
/// +10 m/s^2 for 0.7 s (7 m/s up), the stretch, then a level cruise.
fn phases() -> Vec<(f64, Vector3<f64>)> {
    vec![
        (0.0, Vector3::new(5.0, 0.0, 0.0)),
        (2.0, Vector3::zeros()),
        (3.0, Vector3::new(0.0, 0.0, 10.0)),
        (3.7, Vector3::zeros()),
        (STRETCH.0, Vector3::new(0.0, 0.0, -35.0)),
        (STRETCH.1, Vector3::zeros()),
    ]
}

/// The reference sampled every 1 ms for 8 s, integrated exactly.
fn reference() -> Trajectory {
    let phases = phases();
    let dt = 0.001;
    let (mut p, mut v) = (Vector3::zeros(), Vector3::zeros());
    let mut samples = Vec::new();
    for i in 0..=8000 {
        let t = i as f64 * dt;
        let a = phases.iter().rev().find(|(start, _)| *start <= t + 1e-9).unwrap().1;
        samples.push(Sample::kinematic(t, p, v, a));
        p += v * dt + a * (0.5 * dt * dt);
        v += a * dt;
    }
    Trajectory::new(samples, false).unwrap()
}

fn tilt_deg(q: &nalgebra::Vector4<f64>) -> f64 {
    let body_z = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).transform_vector(&Vector3::z());
    body_z.z.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Without the tilt limit the stretch's flat attitude is upside down (the
/// reference really asks for the impossible); with it, every sample's tilt
/// stays within the limit.
#[test]
fn the_stretch_asks_for_a_thrust_pointing_down() {
    let vehicle = VehicleConfig::paper();
    let free = FlatnessParams::new(vehicle.body.mass_kg).unwrap().with_drag(Vector3::from(vehicle.body.drag_n_s_m)).unwrap();
    let limit = FlightProtocol::default().reference_max_tilt_rad.expect("the default protocol limits the reference tilt");
    let limited = free.with_max_tilt(limit).unwrap();
    let sample = reference().sample(0.5 * (STRETCH.0 + STRETCH.1));
    assert!(sample.a.z < gravity().z, "a_z = {}", sample.a.z);
    assert!(tilt_deg(&flat_state(&sample, &free).q) > 150.0);
    for s in reference().samples() {
        assert!(tilt_deg(&flat_state(s, &limited).q) <= limit.to_degrees() + 1e-9, "t = {}", s.t);
    }
}

fn limited_flatness() -> FlatnessParams {
    let vehicle = VehicleConfig::paper();
    let limit = FlightProtocol::default().reference_max_tilt_rad.unwrap();
    FlatnessParams::new(vehicle.body.mass_kg)
        .and_then(|f| f.with_drag(Vector3::from(vehicle.body.drag_n_s_m)))
        .and_then(|f| f.with_max_tilt(limit))
        .unwrap()
}

/// A window seen from 0.3 s before the stretch, at 5 ms nodes: the change of
/// its velocity between nodes is the acceleration its own attitude and
/// thrust give at its own velocity (thrust along body z, gravity, body
/// drag), on every node interval clear of the 1 ms ramps where the
/// reference's acceleration switches.
#[test]
fn the_window_follows_the_thrust_it_asks_for() {
    let trajectory = reference();
    let params = limited_flatness();
    window_follows_its_thrust(&FeasibleReference::new(&trajectory, params), &params);
    window_follows_its_thrust(&FeasibleReference::anticipating(&trajectory, params), &params);
}

fn window_follows_its_thrust(windows: &FeasibleReference, params: &FlatnessParams) {
    assert!(windows.has_infeasible_stretch());
    let h = 0.005;
    let nodes: Vec<f64> = (0..400).map(|k| k as f64 * h).collect();
    let mut out = vec![0.0; nodes.len() * NREF];
    let t = STRETCH.0 - 0.3;
    windows.window(t, &nodes, &mut out);
    let d = nalgebra::Matrix3::from_diagonal(&params.body_drag);
    let node = |k: usize| &out[k * NREF..(k + 1) * NREF];
    let velocity = |k: usize| Vector3::from_column_slice(&node(k)[7..10]);
    let thrust_acceleration = |k: usize| {
        let x = node(k);
        let r = UnitQuaternion::from_quaternion(Quaternion::new(x[3], x[4], x[5], x[6])).to_rotation_matrix().into_inner();
        let thrust: f64 = x[13..17].iter().sum();
        (r * Vector3::z() * thrust - r * d * r.transpose() * velocity(k)) / params.mass + gravity()
    };
    let switches: Vec<f64> = phases().iter().map(|(start, _)| *start).collect();
    let mut worst: f64 = 0.0;
    for k in 0..nodes.len() - 1 {
        if switches.iter().any(|&s| s > t + nodes[k] - 0.002 && s < t + nodes[k + 1] + 0.002) {
            continue;
        }
        let dv = (velocity(k + 1) - velocity(k)) / h;
        worst = worst.max((dv - (thrust_acceleration(k) + thrust_acceleration(k + 1)) * 0.5).norm());
    }
    println!("largest gap between the window's acceleration and its thrust's: {worst:.3} m/s^2");
    assert!(worst < 0.5, "{worst} m/s^2");
    let a_z_min = (0..nodes.len() - 1).map(|k| (out[(k + 1) * NREF + 9] - out[k * NREF + 9]) / h).fold(f64::MAX, f64::min);
    assert!(a_z_min > -20.0, "the window still asks for a_z = {a_z_min} m/s^2");
}

/// The node-0 position of the windows against the trajectory's own, every 10 ms.
fn lag(windows: &FeasibleReference, trajectory: &Trajectory) -> Vec<f64> {
    let mut out = vec![0.0; NREF];
    (0..800)
        .map(|i| {
            let t = i as f64 * 0.01;
            windows.window(t, &[0.0], &mut out);
            (Vector3::from_column_slice(&out[0..3]) - trajectory.sample(t).p).norm()
        })
        .collect()
}

/// The anticipating governor starts braking before the stretch (the
/// causal one departs from the trajectory only once it begins) and leaves
/// less lag: in the linear regime a deficit split evenly before and after
/// the stretch carries half the squared lag of one taken after it; here the
/// projection is nonlinear, so at most 70 % of the causal governor's squared
/// lag is asked for.
#[test]
fn the_anticipating_governor_brakes_ahead_and_lags_less() {
    let trajectory = reference();
    let params = limited_flatness();
    let causal = lag(&FeasibleReference::new(&trajectory, params), &trajectory);
    let ahead = lag(&FeasibleReference::anticipating(&trajectory, params), &trajectory);
    let before = |lag: &[f64]| lag[..(STRETCH.0 * 100.0) as usize].iter().fold(0.0, |m: f64, &e| m.max(e));
    assert_eq!(before(&causal), 0.0);
    assert!(before(&ahead) > 0.05, "{} m before the stretch", before(&ahead));
    let squared = |lag: &[f64]| lag.iter().map(|e| e * e).sum::<f64>();
    let ratio = squared(&ahead) / squared(&causal);
    println!("squared lag, anticipating over causal: {ratio:.3}; peak {:.3} vs {:.3} m", before(&ahead).max(ahead.iter().fold(0.0, |m: f64, &e| m.max(e))), causal.iter().fold(0.0, |m: f64, &e| m.max(e)));
    assert!(ratio < 0.7, "ratio {ratio}");
}

/// Without an infeasible stretch the windows are the flat references, bit for bit.
#[test]
fn a_feasible_trajectory_is_left_as_it_is() {
    let mut gentle = reference().samples().to_vec();
    for s in &mut gentle {
        s.a.z = s.a.z.max(-5.0);
    }
    let trajectory = Trajectory::new(gentle, false).unwrap();
    let params = limited_flatness();
    for windows in [FeasibleReference::new(&trajectory, params), FeasibleReference::anticipating(&trajectory, params)] {
        assert!(!windows.has_infeasible_stretch());
        let nodes = [0.0, 0.013, 0.1, 0.5, 1.7];
        let mut out = vec![0.0; nodes.len() * NREF];
        for t in [-1.0, 0.0, 2.345, 4.8, 7.9] {
            windows.window(t, &nodes, &mut out);
            for (k, tk) in nodes.iter().enumerate() {
                assert_eq!(out[k * NREF..(k + 1) * NREF], full_state_reference(&trajectory, t + tk, &params), "t = {t}, node {k}");
            }
        }
    }
}

#[test]
fn both_controllers_lag_the_stretch_without_flipping_and_recover() {
    let vehicle = VehicleConfig::paper();
    let trajectory = reference();
    let (plant, faults) = Scenario::Nominal.plant(&vehicle, 0);
    for model in ["standard", "lol"] {
        let spec = FlightSpec {
            vehicle: &plant,
            faults: &faults,
            trajectory: &trajectory,
            label: "infeasible_stop".into(),
            seed: 0,
            perturbation: Perturbation::default(),
            protocol: FlightProtocol::default(),
            crash: CrashLimits::default(),
        };
        let log = fly_model(model, &spec, &Tuning::load("tuned", model).unwrap().settings().unwrap()).unwrap();
        assert!(log.crash.is_none(), "{model}: {:?}", log.crash);
        let max_tilt = log.ticks.iter().map(|t| tilt_deg(&t.attitude)).fold(0.0, f64::max);
        let error = |t: &lolnmpc::experiment::TickRecord| (t.position - t.reference_position).norm();
        let peak = log.ticks.iter().map(error).fold(0.0, f64::max);
        let recovered = STRETCH.1 + RECOVERY_S..=STRETCH.1 + RECOVERY_S + HOLD_S;
        let after = log.ticks.iter().filter(|t| recovered.contains(&t.t)).map(error).fold(0.0, f64::max);
        println!("{model}: max tilt {max_tilt:.1} deg, peak error {peak:.3} m, error from {RECOVERY_S} s after the stretch {after:.3} m");
        assert!(max_tilt < UPRIGHT_DEG, "{model}: tilt {max_tilt:.1} deg, below {UPRIGHT_DEG} expected");
        assert!(log.ticks.last().unwrap().t > 7.9, "{model}: the flight ended early");
        assert!(after < RECOVERED_ERROR_M, "{model}: error {after:.3} m, at most {RECOVERED_ERROR_M} m expected");
    }
}
