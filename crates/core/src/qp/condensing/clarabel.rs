//! Clarabel on the condensed QP: built once on its fixed sparsity pattern
//! (presolve off, verbose off, data updates checked at setup), then only
//! `update_P/q/A/b` and `solve` each tick.
//!
//! Clarabel's equilibration is computed from the data it is built with, so the
//! solver proper is built at the first solve, from that tick's QP; every later
//! solve reuses it.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::problem::{CscPattern, QpProblem};
use crate::qp::{QpStatus, SolverSettings};

/// Clarabel with its settings and cones, the solver proper built at the first solve.
pub struct ClarabelBackend {
    settings: DefaultSettings<f64>,
    cones: Vec<SupportedConeT<f64>>,
    solver: Option<DefaultSolver<f64>>,
}

impl ClarabelBackend {
    fn build(&self, problem: &QpProblem) -> Result<DefaultSolver<f64>, String> {
        let p = csc(&problem.p, &problem.p_values);
        let a = csc(&problem.a, &problem.a_values);
        let solver = DefaultSolver::new(&p, &problem.q, &a, &problem.b, &self.cones, self.settings.clone())
            .map_err(|e| e.to_string())?;
        if !solver.is_data_update_allowed() {
            return Err("Clarabel does not allow data updates for this problem (presolve or zero dropping active)".into());
        }
        Ok(solver)
    }

    fn update(solver: &mut DefaultSolver<f64>, problem: &QpProblem) -> Result<(), String> {
        solver.update_P(&problem.p_values).map_err(|e| e.to_string())?;
        solver.update_q(&problem.q).map_err(|e| e.to_string())?;
        solver.update_A(&problem.a_values).map_err(|e| e.to_string())?;
        solver.update_b(&problem.b).map_err(|e| e.to_string())?;
        Ok(())
    }
}

impl ClarabelBackend {
    /// A solver for problems with `problem`'s structure.
    pub fn new(problem: &QpProblem, settings: &SolverSettings) -> Result<Self, String> {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(settings.max_iter)
            .time_limit(settings.time_limit)
            .tol_gap_abs(settings.tol_gap_abs)
            .tol_gap_rel(settings.tol_gap_rel)
            .tol_feas(settings.tol_feas)
            .iterative_refinement_enable(settings.iterative_refinement)
            .equilibrate_enable(settings.equilibrate)
            .build()
            .map_err(|e| e.to_string())?;
        let m = problem.a.nrows;
        let mut cones = Vec::new();
        if problem.n_eq > 0 {
            cones.push(SupportedConeT::ZeroConeT(problem.n_eq));
        }
        if m > problem.n_eq {
            cones.push(SupportedConeT::NonnegativeConeT(m - problem.n_eq));
        }
        let backend = Self { settings, cones, solver: None };
        // Check the structure (and that updates will be accepted) now, on trial values.
        let mut trial = problem.clone();
        trial.a_values.fill(1.0);
        backend.build(&trial)?;
        Ok(backend)
    }

    /// Solves `problem` (same structure as at construction, new values): the
    /// status and the interior-point iterations.
    pub fn solve(&mut self, problem: &QpProblem) -> (QpStatus, u32) {
        let failed = (QpStatus::NumericalError, 0);
        match self.solver.as_mut() {
            Some(solver) => {
                if Self::update(solver, problem).is_err() {
                    return failed;
                }
            }
            None => match self.build(problem) {
                Ok(solver) => self.solver = Some(solver),
                Err(_) => return failed,
            },
        }
        let solver = self.solver.as_mut().expect("built above");
        solver.solve();
        let status = match solver.solution.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => QpStatus::PrimalInfeasible,
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => QpStatus::DualInfeasible,
            SolverStatus::MaxIterations => QpStatus::MaxIterations,
            SolverStatus::MaxTime => QpStatus::MaxTime,
            _ => QpStatus::NumericalError,
        };
        (status, solver.solution.iterations)
    }

    /// The primal solution of the last solve (`n` values).
    pub fn solution(&self) -> &[f64] {
        self.solver.as_ref().map_or(&[], |s| &s.solution.x)
    }
}

fn csc(pattern: &CscPattern, values: &[f64]) -> CscMatrix<f64> {
    CscMatrix::new(pattern.nrows, pattern.ncols, pattern.colptr.clone(), pattern.rowval.clone(), values.to_vec())
}
