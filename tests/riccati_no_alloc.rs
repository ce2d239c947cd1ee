//! The Riccati solver allocates nothing after setup: a counting global
//! allocator watches its solves of the controller's stage-wise QP on
//! closed-loop data of lol (the generated model as its own plant, the
//! controller flying it).

mod common;

use std::sync::atomic::Ordering;

use common::closed_loop::{hover_reference, hover_state, PERIOD};
use common::counting_alloc::{Counting, ALLOCATIONS, COUNTING};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::Model;
use lolnmpc::qp::{OcpQpSolver, RiccatiSolver, Start};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn fill_and_solve_allocate_nothing() {
    let settings = NmpcSettings::default();
    let mut nmpc = Nmpc::<Lol>::new(&settings).unwrap();
    let cfg = nmpc.config().clone();
    let n = cfg.horizon();
    let mut solver = RiccatiSolver::new(nmpc.last_qp(), settings.solver());
    let r = hover_reference::<Lol>([1.0, 0.0, 2.0]);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let (mut x, mut next) = (hover_state::<Lol>([0.0, 0.0, 2.0]), vec![0.0; Lol::NX]);
    let mut solved = 0;
    for i in 0..30 {
        nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD })
            .unwrap();
        COUNTING.store(true, Ordering::SeqCst);
        let usable = solver.solve(nmpc.last_qp(), Start::Warm).status.is_usable();
        COUNTING.store(false, Ordering::SeqCst);
        solved += usize::from(usable);
        let u = nmpc.planned_inputs()[..Lol::NU].to_vec();
        Lol::step(&x, &u, &cfg.params, PERIOD, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), 0);
    assert_eq!(solved, 30);
}
