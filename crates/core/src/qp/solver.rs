//! The one solver interface: every solver reads the stage-wise [`OcpQp`] and
//! answers with a status that carries the stage-wise solution (after osqp.rs'
//! `Status`, and acados' `ocp_qp_xcond_solver`, where condensing is part of
//! the solver and the caller sees stage-wise data in and out).

use std::time::Duration;

use super::{OcpQp, QpFormulation, QpStatus, SolverSettings};
use crate::linalg::StageShape;

/// Where a solve starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// From the previous solve's solution, where the solver keeps one, the
    /// last solve was usable and [`SolverSettings::warm_start`] allows it
    /// (else cold): for a problem linearised on that solution.
    Warm,
    /// From the solver's own cold start, forgetting the previous solution.
    Cold,
}

/// The stage-wise solution of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<'a> {
    /// States, `(N+1) x NX`.
    pub states: &'a [f64],
    /// Inputs, `N x NU`.
    pub inputs: &'a [f64],
}

/// How a solve ended; the solution comes with every usable status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpOutcome<'a> {
    /// Status.
    pub status: QpStatus,
    /// Interior-point iterations (of every attempt).
    pub iterations: u32,
    /// Time spent forming the solver's own problem from the [`OcpQp`]
    /// (condensing); zero for a solver that reads it as it is.
    pub assemble: Duration,
    /// The solution, `Some` exactly when [`QpStatus::is_usable`].
    pub solution: Option<Solution<'a>>,
}

impl<'a> QpOutcome<'a> {
    /// The outcome of a solve that ended with `status`: `solution` is kept
    /// only if the status is usable.
    pub fn new(status: QpStatus, iterations: u32, assemble: Duration, solution: Solution<'a>) -> Self {
        Self { status, iterations, assemble, solution: status.is_usable().then_some(solution) }
    }
}

/// The size of the problem a solver factorises, for reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QpSize {
    /// Variables.
    pub variables: usize,
    /// Constraint rows: equalities, then one row per finite bound end (and,
    /// for Clarabel, its slack rows).
    pub rows: usize,
}

/// A solver of stage-wise QPs of one shape: built once, then `solve` each tick
/// (after construction a solve of our code allocates nothing).
pub trait OcpQpSolver: Sized + Send {
    /// A solver for problems shaped like `qp` (horizon, dimensions, box and
    /// row structure, which bound ends are finite) in `formulation`, its
    /// loops compiled for `S`'s stage shape where the solver has such loops.
    /// An error for a formulation it does not solve.
    fn new<S: StageShape>(qp: &OcpQp, formulation: QpFormulation, settings: &SolverSettings) -> Result<Self, String>;

    /// Solves `qp` (the shape it was built for, new values) from `start`.
    fn solve(&mut self, qp: &OcpQp, start: Start) -> QpOutcome<'_>;

    /// The size of the problem it factorises.
    fn size(&self) -> QpSize;
}
