//! One real-time iteration: shift, linearise (into the QP), solve, update, command.
//! Nothing here allocates; failures degrade to the fallbacks of [`TickStatus`].

use std::time::Instant;

use crate::model::{Bound, CommandVector, DimensionError, Model};
use crate::linalg::dense::all_finite;
use crate::ocp::{linearise, OcpConfig};
use crate::qp::{OcpQpSolver, QpStatus, Start};

use super::command_bounds::project_collective;
use super::nmpc::Nmpc;
use super::plan::{normalise_quaternions, shift};
use super::{Failure, TickOutput, TickStatus, TickTiming};

/// How far (absolute, plus the same relative to the bound) a planned value may
/// leave its bound and still be used; it is then projected onto the bound.
pub const BOUND_TOLERANCE: f64 = 1e-6;

impl<M: Model, S: OcpQpSolver> Nmpc<M, S> {
    /// Runs one tick.
    ///
    /// - `x_measured`: the measured state (NX), already mapped with `M::state_from_measurement`;
    /// - `reference`: `N + 1` flat references (`M::NREF` each) at the grid's nodes;
    /// - `elapsed`: seconds since the previous tick (the plan is shifted by it).
    ///
    /// `Err` only for slices of the wrong length; every other problem is a
    /// status with a finite, in-bounds command.
    pub fn tick(&mut self, x_measured: &[f64], reference: &[f64], elapsed: f64) -> Result<TickOutput<M::Command>, DimensionError> {
        let start = Instant::now();
        let (n, nx, nu) = (self.cfg.horizon(), self.cfg.nx, self.cfg.nu);
        check_len("x_measured", x_measured, nx)?;
        let nref = M::NREF;
        check_len("reference", reference, (n + 1) * nref)?;
        let mut timing = TickTiming::default();

        if self.plan.valid {
            shift(&self.cfg.grid, &self.plan, if elapsed.is_finite() { elapsed.max(0.0) } else { 0.0 }, nx, nu, &mut self.guess);
            normalise_quaternions(&mut self.guess.xs, nx, &self.cfg.quaternion_starts);
            self.guess.valid = self.guess.is_finite();
        } else {
            self.guess.valid = false;
        }
        if !(all_finite(x_measured) && all_finite(reference) && elapsed.is_finite() && elapsed >= 0.0) {
            return Ok(self.fall_back(Failure::NonFiniteInput, x_measured, start, timing, 0));
        }
        let p = &self.cfg.params;
        for k in 0..=n {
            let r = &reference[k * nref..(k + 1) * nref];
            let (xr, ur) = (&mut self.xref[k * nx..(k + 1) * nx], &mut self.uref[k * nu..(k + 1) * nu]);
            if M::reference(r, p, xr, ur).is_err() {
                return Ok(self.fall_back(Failure::ModelError, x_measured, start, timing, 0));
            }
        }
        if self.guess.valid {
            self.xbar.copy_from_slice(&self.guess.xs);
            self.ubar.copy_from_slice(&self.guess.us);
        } else {
            for k in 0..=n {
                self.xbar[k * nx..(k + 1) * nx].copy_from_slice(x_measured);
            }
            self.ubar.copy_from_slice(&self.uref[..n * nu]);
        }
        for ((d, x), xb) in self.qp.x0.iter_mut().zip(x_measured).zip(&self.xbar[..nx]) {
            *d = x - xb;
        }
        let point = (self.xbar.as_slice(), self.ubar.as_slice());
        if linearise::<M>(&self.cfg, point, &self.xref, &self.uref, &mut self.qp, &mut self.lin_work).is_err() {
            return Ok(self.fall_back(Failure::ModelError, x_measured, start, timing, 0));
        }
        let t_lin = Instant::now();
        timing.linearise = t_lin - start;
        if !self.qp.is_finite() {
            return Ok(self.fall_back(Failure::NonFiniteQp, x_measured, start, timing, 0));
        }

        // Linearised around the measurement, not the previous solution: nothing to warm start from.
        let from = if self.guess.valid { Start::Warm } else { Start::Cold };
        let outcome = self.solver.solve(&self.qp, from);
        let (status, iterations) = (outcome.status, outcome.iterations);
        timing.assemble = outcome.assemble;
        timing.solve = t_lin.elapsed().saturating_sub(outcome.assemble);
        match outcome.solution {
            Some(solution) => {
                self.dx.copy_from_slice(solution.states);
                self.du.copy_from_slice(solution.inputs);
            }
            None => return Ok(self.fall_back(Failure::Solver(status), x_measured, start, timing, iterations)),
        }
        if !(all_finite(&self.dx) && all_finite(&self.du)) {
            return Ok(self.fall_back(Failure::NonFiniteSolution, x_measured, start, timing, iterations));
        }
        for ((x, xb), d) in self.plan.xs.iter_mut().zip(&self.xbar).zip(&self.dx) {
            *x = xb + d;
        }
        for ((u, ub), d) in self.plan.us.iter_mut().zip(&self.ubar).zip(&self.du) {
            *u = ub + d;
        }
        normalise_quaternions(&mut self.plan.xs, nx, &self.cfg.quaternion_starts);
        if !project_start(&self.cfg, &mut self.plan.xs, &mut self.plan.us) {
            return Ok(self.fall_back(Failure::OutOfBounds, x_measured, start, timing, iterations));
        }
        let mut command = M::Command::ZERO;
        let ok = M::command(x_measured, &self.plan.us[..nu], &self.plan.xs[nx..2 * nx], &self.cfg.params, command.as_mut()).is_ok();
        if !(ok && all_finite(command.as_ref())) {
            return Ok(self.fall_back(Failure::NonFiniteCommand, x_measured, start, timing, iterations));
        }
        if !project_collective::<M>(command.as_mut(), &self.collective, BOUND_TOLERANCE) {
            return Ok(self.fall_back(Failure::OutOfBounds, x_measured, start, timing, iterations));
        }
        self.plan.valid = true;
        let status = if status == QpStatus::Solved { TickStatus::Solved } else { TickStatus::AlmostSolved };
        self.stats.record(status);
        timing.total = start.elapsed();
        Ok(TickOutput { command, status, iterations, timing })
    }

    /// Fallback 1 (the shifted previous plan) if it is usable, else fallback 2
    /// (the safe command, plan dropped).
    fn fall_back(&mut self, failure: Failure, x_measured: &[f64], start: Instant, mut timing: TickTiming, iterations: u32) -> TickOutput<M::Command> {
        let nx = self.cfg.nx;
        let nu = self.cfg.nu;
        let mut command = M::Command::ZERO;
        let mut status = TickStatus::SafeCommand(failure);
        if self.guess.valid {
            let in_bounds = project_start(&self.cfg, &mut self.guess.xs, &mut self.guess.us);
            let x0 = if all_finite(x_measured) { x_measured } else { &self.guess.xs[..nx] };
            let x1 = &self.guess.xs[nx..2 * nx];
            if in_bounds
                && M::command(x0, &self.guess.us[..nu], x1, &self.cfg.params, command.as_mut()).is_ok()
                && all_finite(command.as_ref())
                && project_collective::<M>(command.as_mut(), &self.collective, BOUND_TOLERANCE)
            {
                status = TickStatus::PreviousPlan(failure);
            }
        }
        match status {
            TickStatus::PreviousPlan(_) => {
                self.plan.xs.copy_from_slice(&self.guess.xs);
                self.plan.us.copy_from_slice(&self.guess.us);
                self.plan.valid = true;
            }
            _ => {
                command = self.safe_command;
                self.plan.valid = false;
            }
        }
        self.stats.record(status);
        timing.total = start.elapsed();
        TickOutput { command, status, iterations, timing }
    }
}

/// Checks the first input and the node-1 state of a plan against their bounds,
/// projecting values within [`BOUND_TOLERANCE`] onto them; false if one is
/// further out or not finite.
fn project_start(cfg: &OcpConfig, xs: &mut [f64], us: &mut [f64]) -> bool {
    let nx = cfg.nx;
    let inputs = us.iter_mut().zip(&cfg.input_bounds).all(|(v, b)| project(v, b));
    let states = cfg.node_state_bounds[1].iter().all(|(i, b)| project(&mut xs[nx + i], b));
    inputs && states
}

fn project(v: &mut f64, b: &Bound) -> bool {
    let tol_lo = BOUND_TOLERANCE * (1.0 + b.lower.abs().min(1e12));
    let tol_hi = BOUND_TOLERANCE * (1.0 + b.upper.abs().min(1e12));
    if !v.is_finite() || *v < b.lower - tol_lo || *v > b.upper + tol_hi {
        return false;
    }
    *v = v.clamp(b.lower, b.upper);
    true
}

fn check_len(argument: &'static str, slice: &[f64], expected: usize) -> Result<(), DimensionError> {
    if slice.len() == expected {
        Ok(())
    } else {
        Err(DimensionError { function: "Nmpc::tick", argument, expected, found: slice.len() })
    }
}
