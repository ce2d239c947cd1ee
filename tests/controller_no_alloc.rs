//! The tick allocates nothing after warm-up, except inside Clarabel's solve: a
//! counting global allocator watches whole ticks, and a wrapper solver counts
//! what happens inside the solve on its own, so each part is asserted apart
//! (the Riccati solver, all ours, is asserted to allocate nothing).
//!
//! Clarabel 0.11 makes exactly one allocation per `solve`: `DefaultInfo::reset`
//! calls `timers.reset_timer("solve")`, which clears the map of sub-timers and
//! so drops the nested "IP iteration" timer with its own `HashMap`; the first
//! sub-timer inserted into the fresh map during the iterations allocates it
//! again (clarabel `src/timers/timers.rs`). Everything of ours is asserted zero;
//! the solver is asserted to stay at that one allocation per solve.

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use common::closed_loop::{hover_reference, hover_state, PERIOD};
use common::counting_alloc::{Counting, ALLOCATIONS, COUNTING};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;
use lolnmpc::ocp::QpFormulation;
use lolnmpc::linalg::StageShape;
use lolnmpc::qp::{FormulationSolver, OcpQp, OcpQpSolver, QpOutcome, QpSize, SolverSettings, Start};

static SOLVER_ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The controller's solver, with the allocations made during its solve counted apart.
struct Watched(FormulationSolver);

impl OcpQpSolver for Watched {
    fn new<S: StageShape>(qp: &OcpQp, formulation: QpFormulation, settings: &SolverSettings) -> Result<Self, String> {
        FormulationSolver::new::<S>(qp, formulation, settings).map(Watched)
    }
    fn solve(&mut self, qp: &OcpQp, start: Start) -> QpOutcome<'_> {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let out = self.0.solve(qp, start);
        SOLVER_ALLOCATIONS.fetch_add(ALLOCATIONS.load(Ordering::Relaxed) - before, Ordering::Relaxed);
        out
    }
    fn size(&self) -> QpSize {
        self.0.size()
    }
}

/// `(allocations outside the solver, allocations inside it)` over `ticks`
/// closed-loop ticks after 5 warm-up ticks, flying a 1 m step.
fn count<M: Model>(formulation: QpFormulation, ticks: usize) -> (usize, usize) {
    let settings = NmpcSettings::builder().formulation(formulation).build().unwrap();
    let mut nmpc = Nmpc::<M, Watched>::new(&settings).unwrap();
    let n = nmpc.config().horizon();
    let r = hover_reference::<M>([1.0, 0.0, 1.0]);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let p = nmpc.config().params.clone();
    let mut x = hover_state::<M>([0.0, 0.0, 1.0]);
    let mut next = vec![0.0; M::NX];
    let mut u = vec![0.0; M::NU];
    let (mut outside, mut inside) = (0, 0);
    for i in 0..5 + ticks {
        let measured = i >= 5;
        ALLOCATIONS.store(0, Ordering::Relaxed);
        SOLVER_ALLOCATIONS.store(0, Ordering::Relaxed);
        COUNTING.store(true, Ordering::Relaxed);
        let out = nmpc.tick(&x, &window, PERIOD);
        COUNTING.store(false, Ordering::Relaxed);
        let out = out.unwrap();
        assert!(out.status.is_solved(), "{out:?}");
        if measured {
            let (all, solver) = (ALLOCATIONS.load(Ordering::Relaxed), SOLVER_ALLOCATIONS.load(Ordering::Relaxed));
            outside += all - solver;
            inside += solver;
        }
        u.copy_from_slice(&nmpc.planned_inputs()[..M::NU]);
        M::step(&x, &u, &p, PERIOD, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    (outside, inside)
}

const FORMULATIONS: [QpFormulation; 4] =
    [QpFormulation::FullCondensing, QpFormulation::PartialCondensing { block_size: 5 }, QpFormulation::Sparse, QpFormulation::Riccati];

#[test]
fn the_tick_allocates_nothing_outside_the_solver() {
    for f in FORMULATIONS {
        for (name, (outside, inside)) in [("lol", count::<Lol>(f, 20)), ("standard", count::<Standard>(f, 20))] {
            println!("{name} {f:?}: {outside} allocations outside the solver, {inside} inside its solve over 20 ticks");
            assert_eq!(outside, 0, "{name} {f:?}");
            let most = if f == QpFormulation::Riccati { 0 } else { 20 };
            assert!(inside <= most, "{name} {f:?}: the solver allocated {inside} times in 20 solves (expected at most {most}: Clarabel's one per solve, none of ours)");
        }
    }
}
