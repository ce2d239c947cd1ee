//! Equivalence on closed-loop data: lol and standard fly (the generated model
//! as its own plant, Clarabel in the loop); at every tick the same
//! linearisation is handed stage-wise to the Riccati solver (default
//! settings), whose input deltas must match Clarabel's and whose status must
//! agree on usability. Clarabel runs at tight tolerances
//! ([`reference_solver`]) so that it is an accurate reference: at its default
//! tolerances it stops up to 1.6e-4 (relative) from the optimum on the flat
//! standard-model QPs here, measured against the same flights at 1e-12.
//! The solver runs twice per tick: warm started from its previous tick
//! (the default) and cold; both must match, and warm must take fewer
//! iterations on average.

mod common;

use std::time::Instant;

use common::closed_loop::{group, hover_reference, hover_state, PERIOD};
use common::reference_solver::reference_solver;
use lolnmpc::controller::{Failure, Nmpc, NmpcSettings, TickStatus};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;
use lolnmpc::ocp::QpFormulation;
use lolnmpc::qp::{OcpQpSolver, RiccatiSolver, SolverSettings, Start};

/// Counters of one comparison run.
#[derive(Default)]
struct Tally {
    compared: usize,
    active: usize,
    worst: f64,
    solve_us: Vec<f64>,
    iterations: Vec<u32>,
    cold_iterations: Vec<u32>,
}

/// Flies `seconds` from `x0` towards hover at `target`, comparing every tick.
fn compare<M: Model>(x0: &[f64], target: [f64; 3], seconds: f64, tally: &mut Tally) {
    let settings = NmpcSettings::builder()
        .formulation(QpFormulation::PartialCondensing { block_size: 5 })
        .solver(reference_solver())
        .build()
        .unwrap();
    let mut nmpc = Nmpc::<M>::new(&settings).unwrap();
    let cfg = nmpc.config().clone();
    let (n, nu) = (cfg.horizon(), cfg.nu);
    let defaults = SolverSettings::default();
    let mut solver = RiccatiSolver::new(nmpc.last_qp(), &defaults);
    assert!(defaults.warm_start, "the default settings warm start");
    let cold_settings = SolverSettings {
        warm_start: false,
        ..defaults
    };
    let mut cold = RiccatiSolver::new(nmpc.last_qp(), &cold_settings);
    let r = hover_reference::<M>(target);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let q = group::<M>("q");
    let (mut x, mut next) = (x0.to_vec(), vec![0.0; M::NX]);
    for i in 0..(seconds / PERIOD).round() as usize {
        let out = nmpc
            .tick(&x, &window, if i == 0 { 0.0 } else { PERIOD })
            .unwrap();
        let (sqp, ubar) = (nmpc.last_qp(), nmpc.linearisation_point().1);
        let t = Instant::now();
        let ours = solver.solve(sqp, Start::Warm);
        let ours = (ours.status, ours.iterations);
        tally.solve_us.push(t.elapsed().as_secs_f64() * 1e6);
        tally.iterations.push(ours.1);
        let cold_out = cold.solve(sqp, Start::Warm);
        let cold_out = (cold_out.status, cold_out.iterations);
        tally.cold_iterations.push(cold_out.1);
        assert_eq!(
            cold_out.0.is_usable(),
            ours.0.is_usable(),
            "{}: tick {i}: warm {ours:?}, cold {cold_out:?}",
            M::NAME
        );
        match out.status {
            TickStatus::Solved | TickStatus::AlmostSolved => {
                assert!(
                    ours.0.is_usable(),
                    "{}: tick {i}: Clarabel solved, Riccati {:?}",
                    M::NAME,
                    ours
                );
                let scale = 1.0 + solver.inputs().iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for k in 0..n * nu {
                    let (warm, cold) = (solver.inputs()[k], cold.inputs()[k]);
                    assert!(
                        (warm - cold).abs() / scale < 1e-4,
                        "{}: tick {i}, du[{k}]: warm {warm} vs cold {cold}",
                        M::NAME
                    );
                    let clarabel = nmpc.planned_inputs()[k] - ubar[k];
                    let diff = (solver.inputs()[k] - clarabel).abs() / scale;
                    tally.worst = tally.worst.max(diff);
                    assert!(
                        diff < 1e-4,
                        "{}: tick {i}, du[{k}]: Riccati {} vs Clarabel {clarabel}",
                        M::NAME,
                        solver.inputs()[k]
                    );
                }
                let ((l, u), (bl, bu)) = (solver.row_multipliers(), solver.box_multipliers());
                tally.active +=
                    usize::from(l.iter().chain(u).chain(bl).chain(bu).any(|v| *v > 1e-3));
                tally.compared += 1;
            }
            TickStatus::PreviousPlan(Failure::Solver(s))
            | TickStatus::SafeCommand(Failure::Solver(s)) => {
                assert!(
                    !ours.0.is_usable(),
                    "{}: tick {i}: Clarabel {s:?}, Riccati {:?}",
                    M::NAME,
                    ours
                );
            }
            _ => {}
        }
        let u = nmpc.planned_inputs()[..M::NU].to_vec();
        for _ in 0..2 {
            M::step(&x, &u, &cfg.params, PERIOD / 2.0, &mut next).unwrap();
            x.copy_from_slice(&next);
        }
        let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
    }
}

/// Three flights: a 2 m step, a 45 degree tilt recovery and a hover with a lateral offset.
fn flights<M: Model>() {
    let mut tally = Tally::default();
    let start = [0.0, 0.0, 2.0];
    compare::<M>(&hover_state::<M>(start), [2.0, 0.0, 2.0], 2.0, &mut tally);
    let mut tilted = hover_state::<M>(start);
    let qi = group::<M>("q");
    let a = std::f64::consts::FRAC_PI_8;
    tilted[qi] = a.cos();
    tilted[qi + 1] = a.sin();
    compare::<M>(&tilted, start, 2.0, &mut tally);
    compare::<M>(&hover_state::<M>(start), [0.0, -1.0, 2.5], 1.0, &mut tally);
    tally.solve_us.sort_by(f64::total_cmp);
    let med = tally.solve_us[tally.solve_us.len() / 2];
    let mean = |v: &[u32]| v.iter().map(|&i| f64::from(i)).sum::<f64>() / v.len() as f64;
    let (warm_it, cold_it) = (mean(&tally.iterations), mean(&tally.cold_iterations));
    let max_it = tally.iterations.iter().max().copied().unwrap_or(0);
    println!(
        "{}: {} ticks compared, {} with active bounds, worst relative du difference {:.2e}, Riccati solve median {med:.0} us, iterations mean {warm_it:.2} warm (max {max_it}) vs {cold_it:.2} cold",
        M::NAME,
        tally.compared,
        tally.active,
        tally.worst
    );
    assert!(
        warm_it < cold_it,
        "warm start: {warm_it:.2} iterations on average, cold {cold_it:.2}"
    );
    assert!(
        tally.compared >= 250,
        "only {} ticks compared",
        tally.compared
    );
    assert!(
        tally.active >= 10,
        "only {} ticks with active rows",
        tally.active
    );
}

#[test]
fn lol_closed_loop_inputs_match_clarabel() {
    flights::<Lol>();
}

#[test]
fn standard_closed_loop_inputs_match_clarabel() {
    flights::<Standard>();
}

/// A controller with [`QpFormulation::Riccati`] and one with Clarabel see the
/// same measurements (the Clarabel one flies); their commands must agree.
fn controllers_agree<M: Model>() {
    let clarabel = NmpcSettings::builder()
        .formulation(QpFormulation::PartialCondensing { block_size: 5 })
        .build()
        .unwrap();
    let riccati = NmpcSettings::builder()
        .formulation(QpFormulation::Riccati)
        .build()
        .unwrap();
    let (mut a, mut b) = (
        Nmpc::<M>::new(&clarabel).unwrap(),
        Nmpc::<M>::new(&riccati).unwrap(),
    );
    let n = a.config().horizon();
    let r = hover_reference::<M>([1.5, -0.5, 2.5]);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let p = a.config().params.clone();
    let q = group::<M>("q");
    let (mut x, mut next) = (hover_state::<M>([0.0, 0.0, 2.0]), vec![0.0; M::NX]);
    for i in 0..150 {
        let dt = if i == 0 { 0.0 } else { PERIOD };
        let (oa, ob) = (
            a.tick(&x, &window, dt).unwrap(),
            b.tick(&x, &window, dt).unwrap(),
        );
        assert_eq!(oa.status, ob.status, "{}: tick {i}", M::NAME);
        for j in 0..M::NU {
            let (ua, ub) = (a.planned_inputs()[j], b.planned_inputs()[j]);
            assert!(
                (ua - ub).abs() < 1e-4 * (1.0 + ua.abs()),
                "{}: tick {i}, u0[{j}]: {ua} vs {ub}",
                M::NAME
            );
        }
        let u = a.planned_inputs()[..M::NU].to_vec();
        for _ in 0..2 {
            M::step(&x, &u, &p, PERIOD / 2.0, &mut next).unwrap();
            x.copy_from_slice(&next);
        }
        let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
    }
}

#[test]
fn lol_controller_with_the_riccati_formulation_matches_clarabel() {
    controllers_agree::<Lol>();
}

#[test]
fn standard_controller_with_the_riccati_formulation_matches_clarabel() {
    controllers_agree::<Standard>();
}
