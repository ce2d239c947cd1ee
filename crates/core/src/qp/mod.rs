//! QP solver backends behind one small trait, and the problem they solve:
//! `min 1/2 z' P z + q' z  s.t.  A z + s = b`, `s` in `{0}^n_eq x R+^(m - n_eq)`.
//!
//! The sparsity pattern is fixed when the backend is built; each tick only
//! the values change.

mod clarabel_backend;
mod settings;
pub mod riccati;

pub use clarabel_backend::ClarabelBackend;
pub use settings::SolverSettings;

/// A compressed-sparse-column pattern (values live elsewhere).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CscPattern {
    /// Rows.
    pub nrows: usize,
    /// Columns.
    pub ncols: usize,
    /// Column pointers (`ncols + 1`).
    pub colptr: Vec<usize>,
    /// Row index of every nonzero.
    pub rowval: Vec<usize>,
}

impl CscPattern {
    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.rowval.len()
    }
}

/// A QP with a fixed structure and values refilled each tick.
#[derive(Debug, Clone)]
pub struct QpProblem {
    /// Upper triangle of `P`.
    pub p: CscPattern,
    /// Values of `P`'s nonzeros.
    pub p_values: Vec<f64>,
    /// Linear cost.
    pub q: Vec<f64>,
    /// Constraint matrix.
    pub a: CscPattern,
    /// Values of `A`'s nonzeros.
    pub a_values: Vec<f64>,
    /// Right-hand side.
    pub b: Vec<f64>,
    /// Number of leading equality rows.
    pub n_eq: usize,
}

impl QpProblem {
    /// Zero values on the given patterns.
    pub fn new(p: CscPattern, a: CscPattern, n_eq: usize) -> Self {
        let (n, m) = (p.ncols, a.nrows);
        Self { p_values: vec![0.0; p.nnz()], q: vec![0.0; n], a_values: vec![0.0; a.nnz()], b: vec![0.0; m], p, a, n_eq }
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.p.ncols
    }

    /// Whether every value is finite.
    pub fn is_finite(&self) -> bool {
        [&self.p_values, &self.q, &self.a_values, &self.b].iter().all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Converged to the requested tolerances.
    Solved,
    /// Converged to the reduced tolerances.
    AlmostSolved,
    /// The constraints admit no point (possibly with reduced accuracy).
    PrimalInfeasible,
    /// The cost is unbounded below (possibly with reduced accuracy).
    DualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// The solver failed numerically or stopped making progress.
    NumericalError,
}

impl QpStatus {
    /// Whether the solution may be used.
    pub fn is_usable(self) -> bool {
        matches!(self, QpStatus::Solved | QpStatus::AlmostSolved)
    }
}

/// Result of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpOutcome {
    /// Status.
    pub status: QpStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// A QP solver that keeps its structure across solves.
pub trait QpBackend: Sized + Send {
    /// A solver for problems with `problem`'s structure.
    fn new(problem: &QpProblem, settings: &SolverSettings) -> Result<Self, String>;
    /// Solves `problem` (same structure as at construction, new values).
    fn solve(&mut self, problem: &QpProblem) -> QpOutcome;
    /// The primal solution of the last solve (`n` values).
    fn solution(&self) -> &[f64];
}
