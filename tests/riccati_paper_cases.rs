//! Equivalence on the paper's three trajectory types: lol and standard, with
//! the paper's configuration (`config/tuning/paper`, a fixture that does not
//! move when the controllers are re-tuned), track 2 s of the CPC, PMM and Poly figure 8 at
//! 3.5 g (from 30 % of the trajectory on, started on the reference; the
//! generated model is its own plant, Clarabel at tight tolerances in the
//! loop). At every tick the same linearisation goes stage-wise to the
//! Riccati solver with its default settings (warm started): where Clarabel
//! solved it, its input deltas must match Clarabel's; both must agree on
//! usability. The
//! flights must include ticks with active box bounds (rates, thrusts) and,
//! for lol, active mixer rows.

mod common;

use common::closed_loop::{group, PERIOD};
use common::reference_solver::reference_solver;
use lolnmpc::controller::{Nmpc, TickStatus};
use lolnmpc::experiment::{case_trajectory, Case, TrajectorySource, Tuning};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::{Model, NREF};
use lolnmpc::ocp::QpFormulation;
use lolnmpc::qp::{OcpQpSolver, RiccatiSolver, SolverSettings, Start};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::{full_state_reference, FlatnessParams};

const CASES: [&str; 3] = ["cpc_fig8_3.5g", "pmm_fig8_3.5g", "poly_fig8_3.5g"];
/// Seconds flown per case.
const SECONDS: f64 = 2.0;
/// Multiplier size that counts a bound as active.
const ACTIVE: f64 = 1e-3;

/// What the flights of one model compared.
#[derive(Default)]
struct Tally {
    compared: usize,
    active_boxes: usize,
    active_rows: usize,
    /// Ticks Clarabel only almost solved (usability compared, not the solution).
    almost: usize,
    worst: f64,
}

fn fly_case<M: Model>(case: &str, tally: &mut Tally) {
    let vehicle = VehicleConfig::paper();
    let trajectory = case_trajectory(&Case::parse(case).unwrap(), &TrajectorySource::generated(), &vehicle).unwrap();
    let flatness = FlatnessParams::new(vehicle.body.mass_kg).unwrap();
    let settings = Tuning::load("paper", M::NAME)
        .unwrap()
        .builder()
        .formulation(QpFormulation::PartialCondensing { block_size: 5 })
        .solver(reference_solver())
        .build()
        .unwrap();
    let mut nmpc = Nmpc::<M>::new(&settings).unwrap();
    let cfg = nmpc.config().clone();
    let (n, nu) = (cfg.horizon(), cfg.nu);
    let mut solver = RiccatiSolver::new(nmpc.last_qp(), &SolverSettings::default());
    let times = cfg.grid.node_times().to_vec();
    let start = trajectory.start_time() + 0.3 * trajectory.duration();
    let (mut x, mut u) = (vec![0.0; M::NX], vec![0.0; M::NU]);
    M::reference(&full_state_reference(&trajectory, start, &flatness), &cfg.params, &mut x, &mut u).unwrap();
    let mut window = vec![0.0; times.len() * NREF];
    let q = group::<M>("q");
    let mut next = vec![0.0; M::NX];
    for i in 0..(SECONDS / PERIOD).round() as usize {
        let t = start + i as f64 * PERIOD;
        for (k, tk) in times.iter().enumerate() {
            window[k * NREF..(k + 1) * NREF].copy_from_slice(&full_state_reference(&trajectory, t + tk, &flatness));
        }
        let out = nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD }).unwrap();
        let ubar = nmpc.linearisation_point().1;
        let ours = solver.solve(nmpc.last_qp(), Start::Warm).status;
        let what = format!("{} on {case}, tick {i}", M::NAME);
        match out.status {
            // Clarabel stopped short of its tolerances: not an accurate reference.
            TickStatus::AlmostSolved => {
                assert!(ours.is_usable(), "{what}: Clarabel almost solved, Riccati {ours:?}");
                tally.almost += 1;
            }
            TickStatus::Solved => {
                assert!(ours.is_usable(), "{what}: Clarabel solved, Riccati {ours:?}");
                let scale = 1.0 + solver.inputs().iter().fold(0.0f64, |m, v| m.max(v.abs()));
                for k in 0..n * nu {
                    let clarabel = nmpc.planned_inputs()[k] - ubar[k];
                    let diff = (solver.inputs()[k] - clarabel).abs() / scale;
                    tally.worst = tally.worst.max(diff);
                    assert!(diff < 1e-4, "{what}, du[{k}]: Riccati {} vs Clarabel {clarabel}", solver.inputs()[k]);
                }
                let ((l, h), (bl, bh)) = (solver.row_multipliers(), solver.box_multipliers());
                tally.active_boxes += usize::from(bl.iter().chain(bh).any(|v| *v > ACTIVE));
                tally.active_rows += usize::from(l.iter().chain(h).any(|v| *v > ACTIVE));
                tally.compared += 1;
            }
            status => assert!(!ours.is_usable(), "{what}: Clarabel {status:?}, Riccati {ours:?}"),
        }
        u.copy_from_slice(&nmpc.planned_inputs()[..nu]);
        for _ in 0..2 {
            M::step(&x, &u, &cfg.params, PERIOD / 2.0, &mut next).unwrap();
            x.copy_from_slice(&next);
        }
        let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
        x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
    }
}

fn compare<M: Model>() -> Tally {
    let mut tally = Tally::default();
    for case in CASES {
        fly_case::<M>(case, &mut tally);
    }
    println!(
        "{}: {} ticks compared ({} more Clarabel only almost solved), {} with active boxes, {} with active rows, worst relative du difference {:.2e}",
        M::NAME,
        tally.compared,
        tally.almost,
        tally.active_boxes,
        tally.active_rows,
        tally.worst
    );
    assert!(tally.compared >= 500, "only {} ticks compared", tally.compared);
    assert!(tally.active_boxes >= 10, "only {} ticks with active boxes", tally.active_boxes);
    tally
}

#[test]
fn lol_matches_clarabel_on_the_three_trajectory_types() {
    let tally = compare::<Lol>();
    assert!(tally.active_rows >= 10, "only {} ticks with active mixer rows", tally.active_rows);
}

#[test]
fn standard_matches_clarabel_on_the_three_trajectory_types() {
    compare::<Standard>();
}
