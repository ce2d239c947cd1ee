//! Clarabel settings for reference solves in equivalence tests.

#![allow(dead_code)]

use lolnmpc::qp::SolverSettings;

/// Gap and feasibility far below the defaults, iterations to match: at its
/// default tolerances Clarabel stops up to 1.6e-4 (relative) from the
/// optimum on the flat standard-model QPs of tests/riccati_closed_loop.rs,
/// measured against the same flights at these settings.
pub fn reference_solver() -> SolverSettings {
    SolverSettings { tol_gap_abs: 1e-12, tol_gap_rel: 1e-12, tol_feas: 1e-11, max_iter: 200, ..SolverSettings::default() }
}
