//! Speed of the plant plus PX4 low-level controller, without an NMPC: a 30 s
//! flight (5 s hover, then 25 s of body-rate and throttle manoeuvres)
//! commanded at 100 Hz. Goal: >= 200x real time on one core (<= 0.15 s).
//!
//! Run: `cargo bench --bench sim`

use criterion::{criterion_group, criterion_main, Criterion};
use lolnmpc::sim::{Simulator, VehicleConfig, VehicleState};
use nalgebra::Vector3;
use std::hint::black_box;

/// Command of the manoeuvre at time `t` (s): collective throttle, body rates (FLU, rad/s).
fn command(hover: f64, t: f64) -> (f64, [f64; 3]) {
    if t < 5.0 {
        return (hover, [0.0; 3]);
    }
    let s = t - 5.0;
    let throttle = hover + 0.15 * (1.3 * s).sin();
    (
        throttle,
        [
            4.0 * (2.1 * s).sin(),
            3.0 * (1.7 * s).cos() - 3.0,
            1.5 * (0.9 * s).sin(),
        ],
    )
}

/// Flies the 30 s flight and returns the final position (so nothing is optimised away).
fn thirty_second_flight(config: &VehicleConfig) -> Vector3<f64> {
    let initial = VehicleState::hover(config, Vector3::new(0.0, 0.0, 50.0), 0.0);
    let mut sim = Simulator::new(config, 1, initial).expect("valid configuration");
    let hover = VehicleState::hover_throttle(config);
    for k in 0..3000 {
        let (throttle, rates) = command(hover, k as f64 * 0.01);
        sim.set_command(throttle, rates).expect("valid command");
        sim.advance(0.01).expect("valid step");
        black_box(sim.measurement());
    }
    sim.true_state().position
}

fn bench_sim(c: &mut Criterion) {
    let config = VehicleConfig::paper();
    let mut group = c.benchmark_group("sim");
    group.sample_size(20);
    group.bench_function("paper_30s_hover_to_manoeuvre_1kHz", |b| {
        b.iter(|| thirty_second_flight(black_box(&config)))
    });
    group.finish();
}

criterion_group!(benches, bench_sim);
criterion_main!(benches);
