//! The solver a [`QpFormulation`] names, chosen when the controller is built:
//! only that one is constructed (no Clarabel workspace when Riccati solves).

use super::condensing::CondensingSolver;
use super::riccati::RiccatiSolver;
use super::{OcpQp, OcpQpSolver, QpFormulation, QpOutcome, QpSize, SolverSettings, Start};
use crate::linalg::StageShape;

/// [`RiccatiSolver`] for [`QpFormulation::Riccati`], [`CondensingSolver`] for the others.
pub enum FormulationSolver {
    /// The structured interior-point method.
    Riccati(RiccatiSolver),
    /// Condensing and Clarabel.
    Condensing(Box<CondensingSolver>),
}

impl OcpQpSolver for FormulationSolver {
    fn new<S: StageShape>(qp: &OcpQp, formulation: QpFormulation, settings: &SolverSettings) -> Result<Self, String> {
        Ok(match formulation {
            QpFormulation::Riccati => Self::Riccati(<RiccatiSolver as OcpQpSolver>::new::<S>(qp, formulation, settings)?),
            _ => Self::Condensing(Box::new(CondensingSolver::new::<S>(qp, formulation, settings)?)),
        })
    }

    fn solve(&mut self, qp: &OcpQp, start: Start) -> QpOutcome<'_> {
        match self {
            Self::Riccati(s) => s.solve(qp, start),
            Self::Condensing(s) => s.solve(qp, start),
        }
    }

    fn size(&self) -> QpSize {
        match self {
            Self::Riccati(s) => s.size(),
            Self::Condensing(s) => s.size(),
        }
    }
}
