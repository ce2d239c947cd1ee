//! Sensing: measurement layout (models::NMEAS), latency, RPM telemetry
//! sample-and-hold, noise statistics, PX4-filtered body rates, command latency.
#![cfg(feature = "sim")]

use lolnmpc::models::NMEAS;
use lolnmpc::sim::{BodyRateSource, Simulator, VehicleConfig, VehicleState};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// A manoeuvring flight of the given configuration (roll and yaw rates, more throttle).
fn manoeuvring(config: &VehicleConfig) -> Simulator {
    let initial = VehicleState::hover(config, Vector3::new(0.0, 0.0, 5.0), 0.0);
    let mut sim = Simulator::new(config, 9, initial).unwrap();
    sim.set_command(VehicleState::hover_throttle(config) + 0.1, [1.0, 0.0, 0.5])
        .unwrap();
    sim
}

/// The true state as the first 13 measurement entries: p, q (w first), v, w.
fn truth_vector(sim: &Simulator) -> [f64; 13] {
    let s = sim.true_state();
    let q = s.attitude.quaternion();
    let mut x = [0.0; 13];
    x[0..3].copy_from_slice(s.position.as_slice());
    x[3..7].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    x[7..10].copy_from_slice(s.velocity.as_slice());
    x[10..13].copy_from_slice(s.body_rate.as_slice());
    x
}

#[test]
fn noise_free_measurement_is_the_true_state() {
    let config = VehicleConfig::paper();
    let mut sim = manoeuvring(&config);
    sim.advance(0.5).unwrap();
    let meas = sim.measurement();
    assert_eq!(meas.len(), NMEAS);
    let truth = truth_vector(&sim);
    for i in 0..13 {
        assert!(
            (meas[i] - truth[i]).abs() < 1e-12,
            "entry {i}: {} vs {}",
            meas[i],
            truth[i]
        );
    }
    for axis in 0..3 {
        assert_eq!(meas[17 + axis], sim.rate_integrator()[axis]);
    }
    assert!(
        sim.rate_integrator().norm() > 0.0,
        "the integrator is exercised"
    );
}

#[test]
fn latency_shows_the_state_of_the_past() {
    let mut config = VehicleConfig::paper();
    config.sensing.latency_s = 0.03;
    let mut delayed = manoeuvring(&config);
    let mut reference = manoeuvring(&VehicleConfig::paper());
    reference.advance(0.47).unwrap();
    let past = truth_vector(&reference);
    delayed.advance(0.5).unwrap();
    assert!((delayed.measurement_time() - 0.47).abs() < 1e-12);
    for (i, (measured, truth)) in delayed.measurement().iter().zip(past).enumerate() {
        assert!((measured - truth).abs() < 1e-12, "entry {i}");
    }
}

#[test]
fn rotor_thrusts_are_held_between_telemetry_samples() {
    // 65 Hz telemetry: samples at k * 15.384615 ms, rounded up to the 1 ms physics clock.
    let config = VehicleConfig::paper();
    let mut sim = manoeuvring(&config);
    let mut changes = Vec::new();
    let mut last = sim.measurement()[13..17].to_vec();
    for k in 1..=100 {
        sim.advance(0.01).unwrap();
        let now = sim.measurement()[13..17].to_vec();
        if now != last {
            changes.push(k);
        }
        last = now;
    }
    // Over 1 s of 100 Hz publication about 65 samples see a new telemetry value, and no
    // three consecutive ones all do (three telemetry samples span 30.8 ms > 30 ms).
    assert!(
        (60..=66).contains(&changes.len()),
        "{} changes",
        changes.len()
    );
    assert!(changes.windows(3).all(|w| w[2] - w[0] >= 3), "{changes:?}");
    // The held value is the thrust law at the held speed (within its rotor thrust range).
    let f = &sim.measurement()[13..17];
    assert!(f.iter().all(|&fi| fi > 0.0 && fi < 20.21));
}

#[test]
fn noise_has_the_configured_spread() {
    let mut config = VehicleConfig::paper();
    config.sensing.position_noise_m = 0.02;
    config.sensing.velocity_noise_m_s = 0.05;
    let initial = VehicleState::hover(&config, Vector3::zeros(), 0.0);
    let mut sim = Simulator::new(&config, 5, initial).unwrap();
    let (mut sp, mut sv, mut n) = (0.0, 0.0, 0.0);
    for _ in 0..2000 {
        sim.advance(0.01).unwrap();
        let meas = sim.measurement();
        let truth = truth_vector(&sim);
        for axis in 0..3 {
            sp += (meas[axis] - truth[axis]).powi(2);
            sv += (meas[7 + axis] - truth[7 + axis]).powi(2);
        }
        n += 3.0;
    }
    let (std_p, std_v) = ((sp / n).sqrt(), (sv / n).sqrt());
    // 6000 samples: the sample standard deviation is within ~2 % (1 sigma) of the truth.
    assert!(
        (std_p - 0.02).abs() < 0.1 * 0.02,
        "position noise std {std_p}"
    );
    assert!(
        (std_v - 0.05).abs() < 0.1 * 0.05,
        "velocity noise std {std_v}"
    );
}

/// The position, attitude and velocity errors of a hover's samples, one row per sample.
fn estimate_errors(config: &VehicleConfig, seconds: f64) -> Vec<[Vector3<f64>; 3]> {
    let initial = VehicleState::hover(config, Vector3::zeros(), 0.0);
    let mut sim = Simulator::new(config, 5, initial).unwrap();
    let samples = (seconds * config.sensing.state_rate_hz).round() as usize;
    (0..samples)
        .map(|_| {
            sim.advance(1.0 / config.sensing.state_rate_hz).unwrap();
            let (m, truth) = (sim.measurement(), sim.true_state());
            let q = UnitQuaternion::from_quaternion(Quaternion::new(m[3], m[4], m[5], m[6]));
            [
                Vector3::new(m[0], m[1], m[2]) - truth.position,
                (truth.attitude.inverse() * q).scaled_axis(),
                Vector3::new(m[7], m[8], m[9]) - truth.velocity,
            ]
        })
        .collect()
}

/// RMS over samples and axes of channel `c`, and of its sample-to-sample increments.
fn spread_and_increment(errors: &[[Vector3<f64>; 3]], c: usize) -> (f64, f64) {
    let n = errors.len() as f64;
    let spread = (errors.iter().map(|e| e[c].norm_squared()).sum::<f64>() / (3.0 * n)).sqrt();
    let steps = errors.windows(2).map(|w| (w[1][c] - w[0][c]).norm_squared());
    (spread, (steps.sum::<f64>() / (3.0 * (n - 1.0))).sqrt())
}

#[test]
fn correlated_estimate_error_is_a_gauss_markov_process() {
    // A first-order Gauss-Markov process e_k = a e_{k-1} + sigma sqrt(1 - a^2) n_k
    // keeps the standard deviation sigma and has increments of RMS
    // sigma sqrt(2 (1 - a)), a = exp(-dt / tau); white noise (tau = 0) sigma sqrt(2).
    let mut config = VehicleConfig::paper();
    let sigmas = [0.02, 0.005, 0.03];
    config.sensing.position_noise_m = sigmas[0];
    config.sensing.attitude_noise_rad = sigmas[1];
    config.sensing.velocity_noise_m_s = sigmas[2];
    config.sensing.estimate_error_correlation_s = [1.0, 0.25, 0.0];
    let dt = 1.0 / config.sensing.state_rate_hz;
    let errors = estimate_errors(&config, 200.0);
    for (c, name) in ["position", "attitude", "velocity"].iter().enumerate() {
        let tau = config.sensing.estimate_error_correlation_s[c];
        let a = if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
        let (spread, increment) = spread_and_increment(&errors, c);
        // 200 s at tau <= 1 s: at least 300 independent stretches per axis, the spread within ~3 % (1 sigma).
        assert!((spread / sigmas[c] - 1.0).abs() < 0.12, "{name}: spread {spread}, expected {}", sigmas[c]);
        let expected = sigmas[c] * (2.0 * (1.0 - a)).sqrt();
        // 20000 nearly independent increments per axis: within ~0.5 % (1 sigma).
        assert!((increment / expected - 1.0).abs() < 0.03, "{name}: increment RMS {increment}, expected {expected}");
    }
}

#[test]
fn px4_filtered_body_rates_lag_the_true_rates() {
    // PX4's 30 Hz low-pass (about 8 ms of group delay) in the samples: during
    // the roll-up the measured rate trails the true one; in a steady turn they meet.
    let mut config = VehicleConfig::paper();
    config.sensing.body_rate_source = BodyRateSource::Px4Filtered;
    let mut sim = manoeuvring(&config);
    sim.advance(0.05).unwrap();
    let (measured, truth) = (sim.measurement()[10], sim.true_state().body_rate.x);
    assert!(truth > 0.1 && measured < truth - 0.01, "measured {measured}, true {truth}");
    sim.set_command(VehicleState::hover_throttle(&config), [0.0; 3]).unwrap();
    sim.advance(1.0).unwrap();
    let (measured, truth) = (sim.measurement()[10], sim.true_state().body_rate.x);
    assert!((measured - truth).abs() < 1e-3, "measured {measured}, true {truth}");
}

#[test]
fn command_latency_delays_the_response_by_the_latency() {
    // A roll step sent at 0.1 s with 20 ms of command latency: the roll rate
    // is the undelayed one 20 ms later (the hover before it is the same but
    // for its slow sink, PWM truncation leaving the hover throttle up to
    // 1 us short, whose rotor drag couples in at ~1e-6 rad/s; a delay off
    // by one 4 ms tick would differ by ~0.1 rad/s while the rate rises).
    let rates = |latency: f64| {
        let mut config = VehicleConfig::paper();
        config.px4.command_latency_s = latency;
        let initial = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 5.0), 0.0);
        let mut sim = Simulator::new(&config, 9, initial).unwrap();
        sim.advance(0.1).unwrap();
        sim.set_command(VehicleState::hover_throttle(&config), [2.0, 0.0, 0.0]).unwrap();
        (0..40)
            .map(|_| {
                sim.advance(0.01).unwrap();
                sim.true_state().body_rate.x
            })
            .collect::<Vec<f64>>()
    };
    let (prompt, delayed) = (rates(0.0), rates(0.02));
    assert!(delayed[0].abs() < 1e-9 && delayed[1].abs() < 1e-9, "nothing before 20 ms: {delayed:?}");
    for k in 0..38 {
        assert!((delayed[k + 2] - prompt[k]).abs() < 1e-4, "{k}: {} vs {}", delayed[k + 2], prompt[k]);
    }
    assert!(prompt[10] > 1.0, "the step is flown: {}", prompt[10]);
}
