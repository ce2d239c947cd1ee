//! How the stage-wise QP is handed to a solver: which state deltas are eliminated.

/// The QP formulation of one RTI step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpFormulation {
    /// Every state delta is eliminated: the QP is dense in the `N * NU` input deltas.
    FullCondensing,
    /// The horizon is cut into blocks of `block_size` intervals; inside a block the
    /// states are eliminated, the block's first state stays a variable and the
    /// blocks are linked by dynamics equality rows (HPIPM-style partial condensing).
    PartialCondensing {
        /// Intervals per block (>= 1; the last block may be shorter).
        block_size: usize,
    },
    /// No condensing: every state delta is a variable, the dynamics are equality
    /// rows (partial condensing with blocks of one interval).
    Sparse,
    /// No condensing and no sparse matrices: the stage-wise QP is solved by the
    /// structured interior-point method of [`crate::qp::riccati`] (a Riccati
    /// recursion per Newton step).
    Riccati,
}

impl QpFormulation {
    /// Block size in intervals for a horizon of `n` intervals.
    pub(crate) fn block_size(&self, n: usize) -> usize {
        match *self {
            QpFormulation::FullCondensing => n,
            QpFormulation::PartialCondensing { block_size } => block_size.min(n),
            QpFormulation::Sparse | QpFormulation::Riccati => 1,
        }
    }

    /// Whether the terminal node is folded into the last block (full condensing)
    /// rather than kept as its own state variable.
    pub(crate) fn terminal_in_last_block(&self) -> bool {
        matches!(self, QpFormulation::FullCondensing)
    }

    /// A short name (`full`, `partial-<m>`, `sparse`, `riccati`) for reports.
    pub fn label(&self) -> String {
        match *self {
            QpFormulation::FullCondensing => "full".into(),
            QpFormulation::PartialCondensing { block_size } => format!("partial-{block_size}"),
            QpFormulation::Sparse => "sparse".into(),
            QpFormulation::Riccati => "riccati".into(),
        }
    }
}
