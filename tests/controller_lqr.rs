//! With a linear model and no active constraints, the first RTI input is the
//! finite-horizon LQR input, computed here independently by a discrete Riccati
//! recursion on the RK4 matrices of each (non-uniform, substepped) interval.

mod common;

use common::linear_model::{reference_window, Linear, AC, BC};
use lolnmpc::controller::{Nmpc, NmpcSettings, TickStatus};
use lolnmpc::models::Model;
use lolnmpc::ocp::{CostScaling, QpFormulation};
use nalgebra::{DMatrix, DVector};

/// RK4 of `xdot = A x + B u` over `h` as matrices: `x+ = M x + Nm u`.
fn rk4_matrices(h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_fn(3, 3, |i, j| AC[i][j]);
    let b = DMatrix::from_fn(3, 2, |i, j| BC[i][j]);
    let i3 = DMatrix::<f64>::identity(3, 3);
    let ha = &a * h;
    let ha2 = &ha * &ha;
    let ha3 = &ha2 * &ha;
    let m = &i3 + &ha + &ha2 / 2.0 + &ha3 / 6.0 + &ha3 * &ha / 24.0;
    let nm = (&i3 * h + &ha * (h / 2.0) + &ha2 * (h / 6.0) + &ha3 * (h / 24.0)) * b;
    (m, nm)
}

/// The interval's map with `s` substeps: `A = M^s`, `B = sum_i M^i Nm`.
fn interval(dt: f64, s: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let (m, nm) = rk4_matrices(dt / s as f64);
    let mut a = DMatrix::<f64>::identity(3, 3);
    let mut b = DMatrix::<f64>::zeros(3, 2);
    for _ in 0..s {
        b = &m * b + &nm;
        a = &m * a;
    }
    (a, b)
}

/// First input of the finite-horizon LQR from `x0` (reference 0); stage
/// weights times the interval length when `scaled` (the default cost scaling).
fn lqr_first_input(intervals: &[f64], substeps: &[usize], x0: &DVector<f64>, scaled: bool) -> DVector<f64> {
    let q = DMatrix::from_diagonal(&DVector::from_column_slice(&Linear::RESIDUAL_WEIGHTS[..3]));
    let r = DMatrix::from_diagonal(&DVector::from_column_slice(&Linear::RESIDUAL_WEIGHTS[3..]));
    let mut p = DMatrix::from_diagonal(&DVector::from_column_slice(Linear::TERMINAL_WEIGHTS));
    let mut k0 = DMatrix::zeros(2, 3);
    for k in (0..intervals.len()).rev() {
        let (a, b) = interval(intervals[k], substeps[k]);
        let f = if scaled { intervals[k] } else { 1.0 };
        let (q, r) = (&q * f, &r * f);
        let gain = (&r + b.transpose() * &p * &b).try_inverse().unwrap() * b.transpose() * &p * &a;
        p = &q + a.transpose() * &p * &a - a.transpose() * &p * &b * &gain;
        k0 = gain;
    }
    -k0 * x0
}

fn first_input(formulation: QpFormulation, scaling: CostScaling, intervals: &[f64], x0: &[f64]) -> (Vec<f64>, TickStatus) {
    let settings =
        NmpcSettings::builder().intervals(intervals.to_vec()).formulation(formulation).cost_scaling(scaling).build().unwrap();
    let mut nmpc = Nmpc::<Linear>::new(&settings).unwrap();
    let out = nmpc.tick(x0, &reference_window(intervals.len() + 1, [0.0; 3]), 0.0).unwrap();
    (nmpc.planned_inputs()[..2].to_vec(), out.status)
}

#[test]
fn first_input_equals_the_riccati_solution_on_a_non_uniform_substepped_grid() {
    // MAX_SUBSTEP = 0.05 s: 1, 1, 2, 2, 4, 4 substeps.
    let intervals = [0.05, 0.05, 0.1, 0.1, 0.2, 0.2];
    let substeps = [1, 1, 2, 2, 4, 4];
    let x0 = [0.7, -0.3, 0.4];
    for (scaling, scaled) in [(CostScaling::IntervalLength, true), (CostScaling::None, false)] {
    let expected = lqr_first_input(&intervals, &substeps, &DVector::from_column_slice(&x0), scaled);
    for formulation in
        [QpFormulation::FullCondensing, QpFormulation::PartialCondensing { block_size: 4 }, QpFormulation::Sparse]
    {
        let (u0, status) = first_input(formulation, scaling, &intervals, &x0);
        assert_eq!(status, TickStatus::Solved, "{formulation:?}");
        for i in 0..2 {
            assert!((u0[i] - expected[i]).abs() < 1e-6 * (1.0 + expected[i].abs()), "{formulation:?}: u0 = {u0:?}, LQR {expected}");
        }
    }
    }
}

#[test]
fn the_wrong_substep_count_gives_a_different_input() {
    // The check above would pass trivially if substeps did not matter; they do.
    let intervals = [0.05, 0.05, 0.1, 0.1, 0.2, 0.2];
    let x0 = DVector::from_column_slice(&[0.7, -0.3, 0.4]);
    let right = lqr_first_input(&intervals, &[1, 1, 2, 2, 4, 4], &x0, true);
    let wrong = lqr_first_input(&intervals, &[1; 6], &x0, true);
    assert!((&right - wrong).norm() > 1e-4);
    // Nor would it if the cost scaling did not matter.
    let unscaled = lqr_first_input(&intervals, &[1, 1, 2, 2, 4, 4], &x0, false);
    assert!((right - unscaled).norm() > 1e-4);
}

#[test]
fn a_uniform_grid_matches_too() {
    let intervals = [0.05; 15];
    let x0 = [-0.2, 0.5, 1.0];
    let expected = lqr_first_input(&intervals, &[1; 15], &DVector::from_column_slice(&x0), true);
    let (u0, _) = first_input(QpFormulation::FullCondensing, CostScaling::IntervalLength, &intervals, &x0);
    for i in 0..2 {
        assert!((u0[i] - expected[i]).abs() < 1e-6 * (1.0 + expected[i].abs()), "u0 = {u0:?}, LQR {expected}");
    }
}
