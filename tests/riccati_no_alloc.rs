//! The Riccati solver and the stage-wise QP fill allocate nothing after
//! setup: a counting global allocator watches both on closed-loop data of lol
//! (the generated model as its own plant, the controller flying it).

mod common;

use std::sync::atomic::Ordering;

use common::closed_loop::{hover_reference, hover_state, PERIOD};
use common::counting_alloc::{Counting, ALLOCATIONS, COUNTING};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::Model;
use lolnmpc::ocp::{fill_stage_qp, stage_qp};
use lolnmpc::qp::riccati::RiccatiSolver;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn fill_and_solve_allocate_nothing() {
    let settings = NmpcSettings::default();
    let mut nmpc = Nmpc::<Lol>::new(&settings).unwrap();
    let cfg = nmpc.config().clone();
    let n = cfg.horizon();
    let mut sqp = stage_qp(&cfg).unwrap();
    let mut solver = RiccatiSolver::new(&sqp, settings.solver());
    let r = hover_reference::<Lol>([1.0, 0.0, 2.0]);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let (mut x, mut next) = (hover_state::<Lol>([0.0, 0.0, 2.0]), vec![0.0; Lol::NX]);
    let mut solved = 0;
    for i in 0..30 {
        nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD })
            .unwrap();
        COUNTING.store(true, Ordering::SeqCst);
        fill_stage_qp(&cfg, nmpc.last_linearisation(), &mut sqp);
        let out = solver.solve(&sqp);
        COUNTING.store(false, Ordering::SeqCst);
        solved += usize::from(out.status.is_usable());
        let u = nmpc.planned_inputs()[..Lol::NU].to_vec();
        Lol::step(&x, &u, &cfg.params, PERIOD, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), 0);
    assert_eq!(solved, 30);
}
