//! The controller: every buffer is allocated here, once.

use std::marker::PhantomData;

use crate::model::{Bound, Model};
use crate::ocp::{stage_qp, LineariseWork, OcpConfig};
use crate::qp::{FormulationSolver, OcpQp, OcpQpSolver, QpSize};

use super::command_bounds::collective_range;
use super::plan::Plan;
use super::resolve::{hover_command, resolve};
use super::{NmpcError, NmpcSettings, TickStats};

/// A real-time-iteration NMPC for model `M`, solving one stage-wise QP per
/// tick with solver `S` (by default the one the settings' formulation names;
/// [`crate::qp::RiccatiSolver`] or [`crate::qp::CondensingSolver`] to fix it
/// at compile time).
pub struct Nmpc<M: Model, S: OcpQpSolver = FormulationSolver> {
    pub(crate) cfg: OcpConfig,
    /// The QP in deltas of the tick, filled in place by the linearisation.
    pub(crate) qp: OcpQp,
    pub(crate) lin_work: LineariseWork<M>,
    pub(crate) solver: S,
    /// The linearisation point: states `(N+1) x NX`, inputs `N x NU`.
    pub(crate) xbar: Vec<f64>,
    pub(crate) ubar: Vec<f64>,
    /// The current plan.
    pub(crate) plan: Plan,
    /// The previous plan shifted to now (the initial guess and fallback 1).
    pub(crate) guess: Plan,
    pub(crate) xref: Vec<f64>,
    pub(crate) uref: Vec<f64>,
    pub(crate) dx: Vec<f64>,
    pub(crate) du: Vec<f64>,
    pub(crate) safe_command: M::Command,
    /// The collective thrust range of the command (N), from the input bounds.
    pub(crate) collective: Bound,
    pub(crate) stats: TickStats,
    pub(crate) model: PhantomData<M>,
}

impl<M: Model, S: OcpQpSolver> Nmpc<M, S> {
    /// A controller for `settings`; names are resolved against `M` here, and the
    /// QP structure and the solver are set up.
    pub fn new(settings: &NmpcSettings) -> Result<Self, NmpcError> {
        let cfg = resolve::<M>(settings)?;
        let collective = collective_range::<M>(&cfg)?;
        let safe_command = hover_command::<M>(&cfg.params, &collective)?;
        let (n, nx, nu) = (cfg.horizon(), cfg.nx, cfg.nu);
        let qp = stage_qp(&cfg).map_err(NmpcError::Solver)?;
        let solver = S::new::<M>(&qp, cfg.formulation, &settings.solver).map_err(NmpcError::Solver)?;
        Ok(Self {
            lin_work: LineariseWork::new(&cfg),
            qp,
            solver,
            xbar: vec![0.0; (n + 1) * nx],
            ubar: vec![0.0; n * nu],
            plan: Plan::new(n, nx, nu),
            guess: Plan::new(n, nx, nu),
            xref: vec![0.0; (n + 1) * nx],
            uref: vec![0.0; (n + 1) * nu],
            dx: vec![0.0; (n + 1) * nx],
            du: vec![0.0; n * nu],
            safe_command,
            collective,
            stats: TickStats::default(),
            model: PhantomData,
            cfg,
        })
    }

    /// The resolved OCP configuration.
    pub fn config(&self) -> &OcpConfig {
        &self.cfg
    }

    /// Planned states, `(N+1) x NX` (node 0 is the last measurement).
    pub fn planned_states(&self) -> &[f64] {
        &self.plan.xs
    }

    /// Planned inputs, `N x NU`.
    pub fn planned_inputs(&self) -> &[f64] {
        &self.plan.us
    }

    /// Whether a plan is held (false before the first successful tick and after a
    /// safe-command fallback or [`Nmpc::reset`]).
    pub fn has_plan(&self) -> bool {
        self.plan.valid
    }

    /// Counters over all ticks so far.
    pub fn stats(&self) -> &TickStats {
        &self.stats
    }

    /// The command sent when no plan can be used: collective `mass * gravity`
    /// held within [`Nmpc::collective_range`], every other component zero.
    pub fn safe_command(&self) -> M::Command {
        self.safe_command
    }

    /// The collective thrust range (N) of every command the tick returns: the
    /// model's command at its input lower and upper bounds.
    pub fn collective_range(&self) -> Bound {
        self.collective
    }

    /// The stage-wise QP of the last tick, in deltas from [`Nmpc::linearisation_point`]
    /// (for inspection, tests and other QP solvers).
    pub fn last_qp(&self) -> &OcpQp {
        &self.qp
    }

    /// The last tick's linearisation point: states `(N+1) x NX`, inputs `N x NU`.
    pub fn linearisation_point(&self) -> (&[f64], &[f64]) {
        (&self.xbar, &self.ubar)
    }

    /// The size of the problem the solver factorises.
    pub fn solver_size(&self) -> QpSize {
        self.solver.size()
    }

    /// Drops the plan: the next tick starts from the measurement and the reference inputs.
    pub fn reset(&mut self) {
        self.plan.valid = false;
    }

    /// Sets the model's external body torque (`dist_torque_{x,y,z}`, N m,
    /// body FLU; e.g. a [`TorqueObserver`](super::TorqueObserver) estimate)
    /// at every node, from the next tick on. An error, changing nothing, for
    /// a model without these parameters or a non-finite value.
    pub fn set_external_torque(&mut self, torque: [f64; 3]) -> Result<(), NmpcError> {
        let Some(indices) = M::DIST_TORQUE_PARAMS else {
            return Err(NmpcError::setting(
                "external_torque",
                format!("model `{}`", M::NAME),
                "a model with parameters dist_torque_x, dist_torque_y, dist_torque_z",
            ));
        };
        if let Some((axis, value)) = ["x", "y", "z"].iter().zip(torque).find(|(_, v)| !v.is_finite()) {
            return Err(NmpcError::setting(format!("external_torque.{axis}"), value.to_string(), "a finite torque (N m)"));
        }
        let np = self.cfg.np;
        for (&i, value) in indices.iter().zip(torque) {
            self.cfg.params[i] = value;
            for node in self.cfg.stage_params.chunks_exact_mut(np) {
                node[i] = value;
            }
        }
        Ok(())
    }

    /// The external body torque the model currently assumes (N m), if it has one.
    pub fn external_torque(&self) -> Option<[f64; 3]> {
        M::DIST_TORQUE_PARAMS.map(|indices| indices.map(|i| self.cfg.params[i]))
    }
}
