//! The stage-wise OCP-QP and its solvers: one problem type, [`OcpQp`], that
//! the linearisation fills in place, and one interface, [`OcpQpSolver`], that
//! every solver implements (after acados' `ocp_qp_in` and
//! `ocp_qp_xcond_solver`):
//!
//! ```text
//! OcpQp --> RiccatiSolver      (structured IPM, reads the stages as they are)
//!       \-> CondensingSolver   (full / partial / no condensing, then Clarabel)
//! FormulationSolver: the one of the two a QpFormulation names
//! ```
//!
//! Each solver is built once for one problem shape; a solve changes values only.

mod by_formulation;
pub mod condensing;
mod formulation;
mod ocp_qp;
pub mod riccati;
mod settings;
mod solver;

pub use by_formulation::FormulationSolver;
pub use condensing::CondensingSolver;
pub use formulation::QpFormulation;
pub use ocp_qp::OcpQp;
pub use riccati::RiccatiSolver;
pub use settings::SolverSettings;
pub use solver::{OcpQpSolver, QpOutcome, QpSize, Solution, Start};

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
