//! Speed of the trajectory generators on the paper's figure-8 (5 loops, the
//! paper's PMM runs used 4): PMM at 2.5 g capped at 15 m/s (goal <= 50 ms)
//! and Poly at 2.5 g (goal <= 10 ms), plus sampling each to the paper's rate.
//!
//! Run: `cargo bench --bench traj`

use criterion::{criterion_group, criterion_main, Criterion};
use lolnmpc::traj::{generate_pmm, generate_poly, PmmOptions, PolyOptions, Shape};
use std::hint::black_box;

fn generators(c: &mut Criterion) {
    let waypoints = Shape::Fig8.waypoints();
    let pmm = PmmOptions {
        thrust_g: 2.5,
        v_max: Some(15.0),
        drag: None,
    };
    let poly = PolyOptions::new(2.5);
    c.bench_function("pmm_fig8_2.5g_vmax15", |b| {
        b.iter(|| {
            generate_pmm(black_box(&waypoints), &pmm)
                .unwrap()
                .duration()
        })
    });
    c.bench_function("poly_fig8_2.5g", |b| {
        b.iter(|| {
            generate_poly(black_box(&waypoints), &poly)
                .unwrap()
                .duration()
        })
    });
    let plan = generate_pmm(&waypoints, &pmm).unwrap();
    let spline = generate_poly(&waypoints, &poly).unwrap();
    c.bench_function("pmm_fig8_sample_1ms", |b| {
        b.iter(|| {
            plan.to_trajectory(black_box(0.001))
                .unwrap()
                .samples()
                .len()
        })
    });
    c.bench_function("poly_fig8_sample_10ms", |b| {
        b.iter(|| {
            spline
                .to_trajectory(black_box(0.01))
                .unwrap()
                .samples()
                .len()
        })
    });
}

criterion_group!(benches, generators);
criterion_main!(benches);
