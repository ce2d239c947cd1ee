//! Determinism per seed: the same seed gives the same flight bit for bit,
//! different seeds give different measurements.
#![cfg(feature = "sim")]

use lolnmpc::sim::{Simulator, VehicleConfig, VehicleState};
use nalgebra::Vector3;

/// The paper vehicle with every sensing noise switched on.
fn noisy_config() -> VehicleConfig {
    let mut config = VehicleConfig::paper();
    let s = &mut config.sensing;
    s.position_noise_m = 0.01;
    s.attitude_noise_rad = 0.005;
    s.velocity_noise_m_s = 0.02;
    s.rate_noise_rad_s = 0.01;
    s.rotor_speed_noise = 0.005;
    s.latency_s = 0.005;
    config
}

/// Flies a fixed 3 s command sequence and returns every measurement and true state, as bits.
fn flight(seed: u64) -> (Vec<u64>, Vec<u64>) {
    let config = noisy_config();
    let initial = VehicleState::hover(&config, Vector3::new(0.0, 0.0, 5.0), 0.2);
    let mut sim = Simulator::new(&config, seed, initial).unwrap();
    let hover = VehicleState::hover_throttle(&config);
    let (mut measured, mut truth) = (Vec::new(), Vec::new());
    for k in 0..300 {
        let t = k as f64 * 0.01;
        sim.set_command(
            hover + 0.05 * (3.0 * t).sin(),
            [0.8 * (5.0 * t).sin(), -0.5 * (4.0 * t).cos(), 0.3],
        )
        .unwrap();
        sim.advance(0.01).unwrap();
        measured.extend(sim.measurement().iter().map(|x| x.to_bits()));
        let s = sim.true_state();
        truth.extend(
            s.position
                .iter()
                .chain(s.velocity.iter())
                .chain(s.body_rate.iter())
                .map(|x| x.to_bits()),
        );
        truth.extend(
            s.attitude
                .coords
                .iter()
                .chain(s.rotor_speed.iter())
                .map(|x| x.to_bits()),
        );
    }
    (measured, truth)
}

#[test]
fn same_seed_same_flight_bit_for_bit() {
    assert_eq!(flight(42), flight(42));
}

#[test]
fn different_seeds_differ_in_what_is_measured_only() {
    let (measured_a, truth_a) = flight(42);
    let (measured_b, truth_b) = flight(43);
    assert_ne!(measured_a, measured_b);
    let differing = measured_a
        .iter()
        .zip(&measured_b)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        differing > measured_a.len() / 2,
        "only {differing} of {} values differ",
        measured_a.len()
    );
    // Open-loop commands: the noise never reaches the plant.
    assert_eq!(truth_a, truth_b);
}
