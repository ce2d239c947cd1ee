//! What a tick reports: status, command, timing, and the running statistics.

use std::time::Duration;

use crate::qp::QpStatus;

/// Why a tick could not use a fresh QP solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The measured state, the reference window or the elapsed time was not finite
    /// (or the elapsed time was negative).
    NonFiniteInput,
    /// A generated model function refused its arguments (a dimension mismatch).
    ModelError,
    /// The linearisation (the stage-wise QP) held a non-finite number (a
    /// condensed QP that overflows is the solver's `NumericalError`).
    NonFiniteQp,
    /// The QP solver did not reach `Solved` / `AlmostSolved`.
    Solver(QpStatus),
    /// The QP solution held a non-finite number.
    NonFiniteSolution,
    /// The planned first input or node-1 state left its bounds by more than the
    /// tolerance, or the command's collective thrust left its range.
    OutOfBounds,
    /// The model's command function returned a non-finite value.
    NonFiniteCommand,
}

/// The outcome of a tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TickStatus {
    /// The QP was solved; the command comes from the new plan.
    Solved,
    /// The QP was solved to reduced accuracy; the command comes from the new plan.
    AlmostSolved,
    /// Fallback 1: the command comes from the previous plan, shifted to now.
    PreviousPlan(Failure),
    /// Fallback 2: no usable plan; the safe command (hover thrust from the `mass`
    /// and `gravity` parameters within the collective range, zero body rates)
    /// was sent and the plan dropped.
    SafeCommand(Failure),
}

impl TickStatus {
    /// Whether the command comes from a fresh QP solution.
    pub fn is_solved(self) -> bool {
        matches!(self, TickStatus::Solved | TickStatus::AlmostSolved)
    }
}

/// Wall-clock time of the phases of one tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickTiming {
    /// Shift, reference mapping and linearisation of every stage.
    pub linearise: Duration,
    /// Forming the solver's own problem from the stage-wise QP (condensing
    /// and filling Clarabel's values; zero for the Riccati solver, which reads it as it is).
    pub assemble: Duration,
    /// The QP solve (data update included), `assemble` excepted.
    pub solve: Duration,
    /// The whole tick.
    pub total: Duration,
}

/// The result of one tick; `C` is the model's command (`Model::Command`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickOutput<C> {
    /// The low-level command, laid out as the model's `COMMAND` (collective
    /// thrust (N), body rates (rad/s) for the paper's models).
    pub command: C,
    /// What happened.
    pub status: TickStatus,
    /// Interior-point iterations of the QP solve (0 if it was not run).
    pub iterations: u32,
    /// Time spent per phase.
    pub timing: TickTiming,
}

/// Counters over the controller's lifetime.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TickStats {
    /// Ticks run.
    pub ticks: u64,
    /// Ticks with status `Solved`.
    pub solved: u64,
    /// Ticks with status `AlmostSolved`.
    pub almost_solved: u64,
    /// Ticks that fell back to the previous plan.
    pub previous_plan: u64,
    /// Ticks that sent the safe command.
    pub safe_command: u64,
    /// Failures by kind: non-finite input.
    pub non_finite_input: u64,
    /// Failures by kind: model function error.
    pub model_error: u64,
    /// Failures by kind: non-finite linearisation or QP data.
    pub non_finite_qp: u64,
    /// Failures by kind: solver status not usable.
    pub solver_failed: u64,
    /// Failures by kind: non-finite solution.
    pub non_finite_solution: u64,
    /// Failures by kind: planned input or node-1 state out of bounds.
    pub out_of_bounds: u64,
    /// Failures by kind: non-finite command.
    pub non_finite_command: u64,
}

impl TickStats {
    /// Counts one tick's status.
    pub(crate) fn record(&mut self, status: TickStatus) {
        self.ticks += 1;
        let failure = match status {
            TickStatus::Solved => {
                self.solved += 1;
                return;
            }
            TickStatus::AlmostSolved => {
                self.almost_solved += 1;
                return;
            }
            TickStatus::PreviousPlan(f) => {
                self.previous_plan += 1;
                f
            }
            TickStatus::SafeCommand(f) => {
                self.safe_command += 1;
                f
            }
        };
        *match failure {
            Failure::NonFiniteInput => &mut self.non_finite_input,
            Failure::ModelError => &mut self.model_error,
            Failure::NonFiniteQp => &mut self.non_finite_qp,
            Failure::Solver(_) => &mut self.solver_failed,
            Failure::NonFiniteSolution => &mut self.non_finite_solution,
            Failure::OutOfBounds => &mut self.out_of_bounds,
            Failure::NonFiniteCommand => &mut self.non_finite_command,
        } += 1;
    }
}
