//! The condensed QP in Clarabel's form:
//! `min 1/2 z' P z + q' z  s.t.  A z + s = b`, `s` in `{0}^n_eq x R+^(m - n_eq)`.
//!
//! The sparsity pattern is fixed when the solver is built; each solve only
//! the values change.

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

/// A QP with a fixed structure and values refilled each solve.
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
