//! Criterion benchmark of the controller tick (`cargo bench --bench controller`):
//! standard and lol at N = 20 (the paper's grid), each QP formulation, on
//! states recorded from a closed-loop 1 m step (the model as its own plant).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::{Model, NREF};
use lolnmpc::ocp::QpFormulation;

const PERIOD: f64 = 0.01;
const RECORDED: usize = 150;

fn param<M: Model>(name: &str) -> f64 {
    M::PARAM_DEFAULTS[M::PARAM_NAMES.iter().position(|n| *n == name).unwrap()]
}

fn hover_reference<M: Model>(p: [f64; 3]) -> [f64; NREF] {
    let mut r = [0.0; NREF];
    r[..3].copy_from_slice(&p);
    r[3] = 1.0;
    r[13..17].fill(param::<M>("mass") * param::<M>("gravity") / 4.0);
    r
}

/// States of a closed-loop 1 m step, one per tick.
fn recorded_states<M: Model>(window: &[f64]) -> Vec<Vec<f64>> {
    let mut nmpc = Nmpc::<M>::new(&NmpcSettings::default()).unwrap();
    let p = nmpc.config().params.clone();
    let (mut x, mut u, mut next) = (vec![0.0; M::NX], vec![0.0; M::NU], vec![0.0; M::NX]);
    M::reference(&hover_reference::<M>([0.0, 0.0, 1.0]), &p, &mut x, &mut u).unwrap();
    let mut states = Vec::new();
    for _ in 0..RECORDED {
        states.push(x.clone());
        nmpc.tick(&x, window, PERIOD).unwrap();
        u.copy_from_slice(&nmpc.planned_inputs()[..M::NU]);
        M::step(&x, &u, &p, PERIOD, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    states
}

fn bench_model<M: Model>(c: &mut Criterion) {
    let target = hover_reference::<M>([1.0, 0.0, 1.0]);
    let window: Vec<f64> = (0..21).flat_map(|_| target.iter().copied()).collect();
    let states = recorded_states::<M>(&window);
    let mut group = c.benchmark_group(format!("tick/{}", M::NAME));
    for f in [QpFormulation::FullCondensing, QpFormulation::PartialCondensing { block_size: 5 }, QpFormulation::Sparse, QpFormulation::Riccati] {
        let settings = NmpcSettings::builder().formulation(f).build().unwrap();
        let mut nmpc = Nmpc::<M>::new(&settings).unwrap();
        let mut i = 0;
        group.bench_function(BenchmarkId::from_parameter(f.label()), |b| {
            b.iter(|| {
                let out = nmpc.tick(&states[i % RECORDED], &window, PERIOD).unwrap();
                i += 1;
                out.command
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_model::<Standard>(c);
    bench_model::<Lol>(c);
}

criterion_group! {
    name = controller;
    config = Criterion::default().sample_size(20);
    targets = benches
}
criterion_main!(controller);
