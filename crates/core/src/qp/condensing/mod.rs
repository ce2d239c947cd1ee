//! Condensing composed with Clarabel as one [`OcpQpSolver`]: the state deltas
//! are eliminated block by block ([`QpFormulation::FullCondensing`], partial
//! condensing, or none for [`QpFormulation::Sparse`]), the condensed QP is
//! solved by Clarabel, and the states are rolled out again from its inputs.
//!
//! ```text
//! OcpQp -> condense (layout fixed at construction) -> QpProblem -> Clarabel -> z
//!       <- states by the dynamics, inputs read from z <-------------------------'
//! ```
//!
//! Clarabel has no warm start here: every solve starts cold. The parts are
//! public for inspection and tests: [`QpAssembler`] condenses an [`OcpQp`]
//! into a [`QpProblem`].

mod assemble;
mod clarabel;
mod condense;
mod layout;
mod problem;

pub use self::assemble::QpAssembler;
pub use self::problem::{CscPattern, QpProblem};

use std::time::Instant;

use self::clarabel::ClarabelBackend;
use crate::linalg::StageShape;
use crate::qp::{OcpQp, OcpQpSolver, QpFormulation, QpOutcome, QpSize, QpStatus, Solution, SolverSettings, Start};

/// Condensing and Clarabel (see the [module](self) docs); every buffer allocated by `new`.
pub struct CondensingSolver {
    assembler: QpAssembler,
    problem: QpProblem,
    clarabel: ClarabelBackend,
    states: Vec<f64>,
    inputs: Vec<f64>,
}

impl OcpQpSolver for CondensingSolver {
    /// The layout of `qp` condensed as `formulation` says, and Clarabel built
    /// on its pattern; an error for [`QpFormulation::Riccati`] (`S` is unused).
    fn new<S: StageShape>(qp: &OcpQp, formulation: QpFormulation, settings: &SolverSettings) -> Result<Self, String> {
        if formulation == QpFormulation::Riccati {
            return Err("CondensingSolver: formulation `riccati`, expected full, partial-<m> or sparse (riccati is RiccatiSolver's)".into());
        }
        let assembler = QpAssembler::new(qp, formulation);
        let problem = assembler.problem();
        let clarabel = ClarabelBackend::new(&problem, settings)?;
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        Ok(Self { assembler, problem, clarabel, states: vec![0.0; (n + 1) * nx], inputs: vec![0.0; n * nu] })
    }

    /// Condenses `qp`, solves the condensed QP cold (`start` does not apply)
    /// and recovers the stage-wise solution; `NumericalError` if the
    /// condensed data are not finite (where condensing overflowed).
    fn solve(&mut self, qp: &OcpQp, _start: Start) -> QpOutcome<'_> {
        let start = Instant::now();
        self.assembler.assemble(qp, &mut self.problem);
        let assemble = start.elapsed();
        let (mut status, iterations) =
            if self.problem.is_finite() { self.clarabel.solve(&self.problem) } else { (QpStatus::NumericalError, 0) };
        if status.is_usable() {
            let z = self.clarabel.solution();
            if z.len() == self.problem.n() {
                self.assembler.recover(qp, z, &mut self.states, &mut self.inputs);
            } else {
                status = QpStatus::NumericalError;
            }
        }
        QpOutcome::new(status, iterations, assemble, Solution { states: &self.states, inputs: &self.inputs })
    }

    /// The condensed QP's variables and Clarabel rows.
    fn size(&self) -> QpSize {
        QpSize { variables: self.problem.n(), rows: self.problem.b.len() }
    }
}
