//! Mehrotra predictor-corrector interior-point method on [`OcpQp`], every
//! Newton step a Riccati recursion ([`super::recursion`]).
//!
//! Each finite bound end `i` (box or general row) gets a slack and a
//! multiplier: `Cw - lower = s_l`, `upper - Cw = s_u`, `s, lam > 0`. The
//! Newton system is reduced to an LQ problem with Hessian
//! `H + C' diag(lam_l/s_l + lam_u/s_u) C` (for a box, one diagonal entry).
//!
//! Start: cold from `u = 0` rolled out, slacks and multipliers at least 1; or,
//! with [`SolverSettings::warm_start`] after a usable solve, the same primal
//! point (the caller has moved the linearisation onto the previous solution)
//! with the previous multipliers, slacks and multipliers floored at
//! [`SolverSettings::warm_start_floor`] (on closed-loop data ~2.1 instead of
//! ~5.1 iterations for lol, tests/riccati_closed_loop.rs).
//!
//! Step length: the fraction of the distance to the boundary grows as the
//! iterate converges ([`step_fraction`], HPIPM's rule).
//!
//! Residuals: computed from the iterate at the start (whose states are rolled
//! out through the dynamics, so the dynamics residual is zero there,
//! `Kkt::start_residuals`), then stepped (the linear residuals shrink by
//! `1 - alpha`, `Kkt::stepped_residuals`); every verdict below is confirmed
//! on residuals computed afresh from the iterate.
//!
//! Convergence: stationarity within `tol_feas` times `1 + max |linear cost|`,
//! dynamics and rows within `tol_feas` times `1 + max |data|`, and the duality
//! gap `sum s * lam` within `tol_gap_abs` (`tol_gap_rel` is not used: the RTI QPs
//! are flat, and a relative gap leaves input deltas visibly unconverged).
//!
//! Status: `Solved` at the requested tolerances; `AlmostSolved` if the
//! iteration or time limit stops it within the reduced tolerances
//! ([`REDUCED_FEAS`], [`REDUCED_GAP`]), or if the reduced Hessian loses
//! positive definiteness (in rounding, close to convergence) at an iterate
//! within them; `PrimalInfeasible` if a multiplier grows past
//! [`INFEASIBLE_DUAL`] times the cost scale while the rows stay violated;
//! `MaxIterations` / `MaxTime` otherwise (also for a warm start whose gap
//! stalls, [`STALL_WINDOW`], which is then retried cold); `NumericalError` if
//! the reduced Hessian loses positive definiteness elsewhere or a step is not
//! finite.

use std::time::Instant;

use std::time::Duration;

use super::kkt::{Kkt, Residuals};
use crate::linalg::{RuntimeShape, StageShape};
use crate::qp::{OcpQp, OcpQpSolver, QpFormulation, QpOutcome, QpSize, QpStatus, Solution, SolverSettings, Start};

/// Reduced feasibility tolerance (relative) accepted as `AlmostSolved`.
pub const REDUCED_FEAS: f64 = 1e-4;
/// Reduced duality-gap tolerance (absolute, `sum s * lam`) accepted as `AlmostSolved`.
pub const REDUCED_GAP: f64 = 5e-5;
/// Multiplier size (relative to the cost scale) taken as a certificate of infeasibility.
pub const INFEASIBLE_DUAL: f64 = 1e9;
/// Iterations over which a warm start must cut the duality gap by
/// [`STALL_RATIO`]; one that does not is abandoned for a cold start (on
/// closed-loop data a few warm starts leave pairs so far off the central
/// path that the gap stalls for the whole iteration limit, where a cold
/// start converges in ~11 iterations).
const STALL_WINDOW: usize = 4;
/// See [`STALL_WINDOW`].
const STALL_RATIO: f64 = 0.25;
/// Smallest fraction of the distance to the boundary a step may go.
const MIN_STEP_FRACTION: f64 = 0.995;
/// Distance to the boundary every step keeps (relative), however small `mu`.
const MIN_STEP_MARGIN: f64 = 1e-8;

/// The structured solver: every buffer allocated by [`RiccatiSolver::new`].
#[derive(Debug, Clone)]
pub struct RiccatiSolver {
    settings: SolverSettings,
    kkt: Kkt,
    /// Whether the iterate holds a usable solution to warm start from.
    warm: bool,
    size: QpSize,
}

/// How one interior-point run ended.
#[derive(Debug, Clone, Copy)]
struct Attempt {
    status: QpStatus,
    iterations: u32,
}

impl OcpQpSolver for RiccatiSolver {
    /// [`RiccatiSolver::for_shape`], for [`QpFormulation::Riccati`] only.
    fn new<S: StageShape>(qp: &OcpQp, formulation: QpFormulation, settings: &SolverSettings) -> Result<Self, String> {
        match formulation {
            QpFormulation::Riccati => Ok(Self::for_shape::<S>(qp, settings)),
            other => Err(format!("RiccatiSolver: formulation `{}`, expected `riccati` (condensed formulations are CondensingSolver's)", other.label())),
        }
    }

    /// Solves `qp` (same shape as at construction) from `u = 0` rolled out
    /// through the dynamics: cold (slacks and multipliers at least 1), or warm
    /// from the previous solution's multipliers (see [`SolverSettings::warm_start`]).
    ///
    /// A warm-started solve that ends unusable (iteration limit, numerical
    /// error, infeasibility) is retried once cold within the same time limit;
    /// the iterations of both attempts are counted.
    fn solve(&mut self, qp: &OcpQp, start: Start) -> QpOutcome<'_> {
        if start == Start::Cold {
            self.warm = false;
        }
        let attempt = self.run(qp);
        let solution = Solution { states: self.kkt.states(), inputs: self.kkt.inputs() };
        QpOutcome::new(attempt.status, attempt.iterations, Duration::ZERO, solution)
    }

    /// `(N+1) NX + N NU` variables; `(N+1) NX` equalities (`x_0` and the
    /// dynamics) and a row per finite bound end.
    fn size(&self) -> QpSize {
        self.size
    }
}

impl RiccatiSolver {
    /// A solver for problems shaped like `qp`, its loops compiled for
    /// dimensions read at run time (see [`RiccatiSolver::for_shape`]).
    pub fn new(qp: &OcpQp, settings: &SolverSettings) -> Self {
        Self::for_shape::<RuntimeShape>(qp, settings)
    }

    /// A solver for problems shaped like `qp` whose loops are compiled for
    /// `S`'s stage shape (a model type) where it is `qp`'s: the same
    /// arithmetic, unrolled for the dimensions.
    pub fn for_shape<S: StageShape>(qp: &OcpQp, settings: &SolverSettings) -> Self {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        let ends = |lower: &[f64], upper: &[f64]| lower.iter().chain(upper).filter(|v| v.is_finite()).count();
        let rows = (n + 1) * nx + ends(&qp.box_lower, &qp.box_upper) + ends(&qp.lower, &qp.upper);
        Self {
            settings: settings.clone(),
            kkt: Kkt::new::<S>(qp),
            warm: false,
            size: QpSize { variables: (n + 1) * nx + n * nu, rows },
        }
    }

    /// The solve of [`OcpQpSolver::solve`], warm if the previous one allows it.
    fn run(&mut self, qp: &OcpQp) -> Attempt {
        let start = Instant::now();
        let warm = self.warm;
        // Loaded once: an attempt changes nothing `load` wrote (the reduced
        // Hessian's changed entries are rewritten from `qp` by every factorisation).
        self.kkt.load(qp);
        let mut outcome = self.solve_from_start(qp, warm, start);
        if warm && !outcome.status.is_usable() && outcome.status != QpStatus::MaxTime {
            let first = outcome.iterations;
            outcome = self.solve_from_start(qp, false, start);
            outcome.iterations += first;
        }
        self.warm = self.settings.warm_start && outcome.status.is_usable();
        outcome
    }

    /// One interior point run on the loaded `qp`, warm or cold, its time limit counted from `start`.
    fn solve_from_start(&mut self, qp: &OcpQp, warm: bool, start: Instant) -> Attempt {
        let s = &self.settings;
        let k = &mut self.kkt;
        if warm {
            k.warm_start(qp, s.warm_start_floor);
        } else {
            k.cold_start(qp);
        }
        let scale = k.scales(qp);
        let mut it = 0;
        let mut res = k.start_residuals(qp);
        // The duality gap of the last STALL_WINDOW iterations, by `it % STALL_WINDOW`.
        let mut gaps = [f64::INFINITY; STALL_WINDOW];
        // Whether `res` was computed from the iterate rather than stepped.
        let mut exact = true;
        loop {
            let status = if !res.is_finite() {
                Some(QpStatus::NumericalError)
            } else if converged(&res, &scale, s.tol_feas, s.tol_gap_abs) {
                Some(QpStatus::Solved)
            } else if k.max_dual() > INFEASIBLE_DUAL * scale.cost
                && res.ineq > s.tol_feas * scale.primal
            {
                Some(QpStatus::PrimalInfeasible)
            } else if warm && res.gap > STALL_RATIO * gaps[it as usize % STALL_WINDOW] {
                // The slot still holds the gap of iteration `it - STALL_WINDOW`.
                Some(QpStatus::MaxIterations)
            } else if it >= s.max_iter || start.elapsed().as_secs_f64() > s.time_limit {
                let limit = if it >= s.max_iter {
                    QpStatus::MaxIterations
                } else {
                    QpStatus::MaxTime
                };
                Some(if converged(&res, &scale, REDUCED_FEAS, REDUCED_GAP) {
                    QpStatus::AlmostSolved
                } else {
                    limit
                })
            } else {
                None
            };
            if let Some(status) = status {
                if exact {
                    return Attempt {
                        status,
                        iterations: it,
                    };
                }
                // Every verdict is taken on residuals computed from the iterate.
                res = k.residuals(qp);
                exact = true;
                continue;
            }
            // Recorded once the iteration goes on, so a verdict re-taken on
            // exact residuals compares against the same earlier gap.
            gaps[it as usize % STALL_WINDOW] = res.gap;
            if !k.factorise(qp) {
                // Close to convergence, multipliers over slacks of 1e10 and
                // more can cost the reduced Hessian its definiteness in
                // rounding: the iterate is then kept if it is good enough.
                let res = k.residuals(qp);
                // (Non-finite residuals fail every comparison.)
                let near = converged(&res, &scale, REDUCED_FEAS, REDUCED_GAP);
                return Attempt {
                    status: if near {
                        QpStatus::AlmostSolved
                    } else {
                        QpStatus::NumericalError
                    },
                    iterations: it,
                };
            }
            // Predictor (affine) step.
            k.direction(0.0, false);
            let alpha_aff = k.max_step(1.0);
            let mu_aff = k.mu_after(alpha_aff);
            let sigma = if res.mu > 0.0 {
                (mu_aff / res.mu).clamp(0.0, 1.0).powi(3)
            } else {
                0.0
            };
            k.keep_affine();
            // Corrector step.
            k.direction(sigma * res.mu, true);
            // The fraction applies to the distance to the boundary: a full
            // step stays full when the boundary lies beyond it.
            let fraction = step_fraction(res.mu);
            let alpha = (fraction * k.max_step(1.0 / fraction)).min(1.0);
            if !k.take_step(alpha) {
                return Attempt {
                    status: QpStatus::NumericalError,
                    iterations: it + 1,
                };
            }
            res = k.stepped_residuals(&res, alpha);
            exact = false;
            it += 1;
        }
    }

    /// States of the last solve, `(N+1) x NX`.
    pub fn states(&self) -> &[f64] {
        self.kkt.states()
    }

    /// Inputs of the last solve, `N x NU`.
    pub fn inputs(&self) -> &[f64] {
        self.kkt.inputs()
    }

    /// Dynamics multipliers of the last solve, `N x NX` (`pi_k` for `x_{k+1} = A_k x_k + ...`).
    pub fn dynamics_multipliers(&self) -> &[f64] {
        self.kkt.multipliers()
    }

    /// General-row multipliers of the last solve (lower and upper ends; zero for infinite ends).
    pub fn row_multipliers(&self) -> (&[f64], &[f64]) {
        self.kkt.row_multipliers()
    }

    /// Box-bound multipliers of the last solve (lower and upper ends; zero for infinite ends).
    pub fn box_multipliers(&self) -> (&[f64], &[f64]) {
        self.kkt.box_multipliers()
    }
}

/// Fraction of the distance to the boundary the step may go at mean
/// complementarity `mu`: HPIPM's adaptive rule `max(0.995, 1 - mu)`, so steps
/// approach the boundary as the iterate converges (on the closed-loop QPs of
/// tests/riccati_closed_loop.rs ~3.1 instead of ~4.1 iterations for lol with
/// a warm-start floor of 1e-3), kept
/// [`MIN_STEP_MARGIN`] away from it so slacks never reach zero.
fn step_fraction(mu: f64) -> f64 {
    (1.0 - mu).clamp(MIN_STEP_FRACTION, 1.0 - MIN_STEP_MARGIN)
}

/// Scales of the tolerances of one problem.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scales {
    /// `1 + max |linear cost|`.
    pub cost: f64,
    /// `1 + max(|c|, |x0|, |finite bounds|)`.
    pub primal: f64,
}

fn converged(r: &Residuals, s: &Scales, tol: f64, tol_mu: f64) -> bool {
    r.stat <= tol * s.cost
        && r.dyn_ <= tol * s.primal
        && r.ineq <= tol * s.primal
        && r.gap <= tol_mu
}
