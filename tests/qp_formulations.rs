//! Full condensing, partial condensing (several block sizes) and the sparse
//! form give the same plan on the same data, with input, state and path
//! constraints active.

mod common;

use common::linear_model::{reference_window, rk4, BoundedLinear};
use lolnmpc::controller::{Nmpc, NmpcSettings, TickStatus};
use lolnmpc::ocp::QpFormulation;
use lolnmpc::qp::SolverSettings;

const INTERVALS: [f64; 7] = [0.05, 0.05, 0.05, 0.1, 0.1, 0.2, 0.2];
const X0: [f64; 3] = [1.0, 0.3, 0.0];

fn plan(formulation: QpFormulation) -> (Vec<f64>, Vec<f64>) {
    // Tight interior-point tolerances: the plans are compared to 1e-6.
    let solver = SolverSettings { tol_gap_abs: 1e-11, tol_gap_rel: 1e-11, tol_feas: 1e-11, ..SolverSettings::default() };
    let settings =
        NmpcSettings::builder().intervals(INTERVALS.to_vec()).formulation(formulation).solver(solver).build().unwrap();
    let mut nmpc = Nmpc::<BoundedLinear>::new(&settings).unwrap();
    let out = nmpc.tick(&X0, &reference_window(INTERVALS.len() + 1, [0.0; 3]), 0.0).unwrap();
    assert_eq!(out.status, TickStatus::Solved, "{formulation:?}");
    (nmpc.planned_inputs().to_vec(), nmpc.planned_states().to_vec())
}

const FORMULATIONS: [QpFormulation; 6] = [
    QpFormulation::FullCondensing,
    QpFormulation::PartialCondensing { block_size: 1 },
    QpFormulation::PartialCondensing { block_size: 2 },
    QpFormulation::PartialCondensing { block_size: 3 },
    QpFormulation::PartialCondensing { block_size: 7 },
    QpFormulation::Sparse,
];

#[test]
fn every_formulation_gives_the_same_plan() {
    let (u_ref, x_ref) = plan(QpFormulation::FullCondensing);
    for f in FORMULATIONS {
        let (u, x) = plan(f);
        for (a, b) in u.iter().zip(&u_ref) {
            assert!((a - b).abs() < 1e-6, "{f:?}: inputs {u:?} vs full {u_ref:?}");
        }
        for (a, b) in x.iter().zip(&x_ref) {
            assert!((a - b).abs() < 1e-6, "{f:?}: states differ");
        }
    }
}

#[test]
fn the_plan_is_feasible_with_constraints_active_and_follows_the_dynamics() {
    let (u, x) = plan(QpFormulation::Sparse);
    let n = INTERVALS.len();
    let mut active = 0;
    let tol = 1e-6;
    for k in 0..n {
        let (uk, xk) = (&u[2 * k..2 * k + 2], &x[3 * k..3 * k + 3]);
        assert!(uk[0].abs() <= 1.0 + tol && uk[1].abs() <= 2.0 + tol, "input bounds at {k}: {uk:?}");
        let h = xk[0] + uk[0];
        assert!(h.abs() <= 1.5 + tol, "path constraint at {k}: {h}");
        active += usize::from(uk[0].abs() > 1.0 - 1e-5 || (h.abs() > 1.5 - 1e-5));
        // The model is linear: one RTI step lands exactly on its own dynamics.
        let mut next = [0.0; 3];
        let steps = if INTERVALS[k] > 0.05 + 1e-12 { (INTERVALS[k] / 0.05).round() as usize } else { 1 };
        let mut xs = [xk[0], xk[1], xk[2]];
        for _ in 0..steps {
            rk4(&xs, uk, INTERVALS[k] / steps as f64, &mut next);
            xs = next;
        }
        for i in 0..3 {
            assert!((xs[i] - x[3 * (k + 1) + i]).abs() < 1e-8, "dynamics at {k}");
        }
        if k >= 1 {
            assert!(xk[1].abs() <= 0.8 + tol, "state bound at {k}: {}", xk[1]);
            active += usize::from(xk[1].abs() > 0.8 - 1e-5);
        }
    }
    assert!(active >= 2, "the test needs active constraints, found {active}");
}
