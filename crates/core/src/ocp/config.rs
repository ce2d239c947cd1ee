//! The OCP of one controller, resolved against its model: dimensions, grid,
//! substeps, weights, bounds and per-stage parameters as plain numbers.

use crate::model::Bound;

use super::{CostScaling, QpFormulation, TimeGrid};

/// Everything the OCP assembly needs, with every name already resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct OcpConfig {
    /// State dimension.
    pub nx: usize,
    /// Input dimension.
    pub nu: usize,
    /// Parameter dimension.
    pub np: usize,
    /// Stage residual dimension.
    pub ny: usize,
    /// Terminal residual dimension.
    pub nye: usize,
    /// Number of path constraints.
    pub nh: usize,
    /// The time grid (`N` intervals).
    pub grid: TimeGrid,
    /// RK4 substeps per interval.
    pub substeps: Vec<usize>,
    /// Stage weights, one per stage residual component.
    pub stage_weights: Vec<f64>,
    /// Factor on the stage weights of every interval (its length under
    /// [`CostScaling::IntervalLength`], else 1).
    pub stage_cost_scale: Vec<f64>,
    /// Terminal weights, one per terminal residual component.
    pub terminal_weights: Vec<f64>,
    /// Input bounds, one per input.
    pub input_bounds: Vec<Bound>,
    /// State bounds per node `0..=N` (node 0 is the measurement and never bounded).
    pub node_state_bounds: Vec<Vec<(usize, Bound)>>,
    /// Path constraint bounds, one per row of `h`.
    pub constraint_bounds: Vec<Bound>,
    /// The vehicle parameters.
    pub params: Vec<f64>,
    /// Parameters per node `0..=N` (differ from `params` under integral relaxation).
    pub stage_params: Vec<f64>,
    /// First index of every 4-component state group named `q` (renormalised after updates).
    pub quaternion_starts: Vec<usize>,
    /// The QP formulation.
    pub formulation: QpFormulation,
}

impl OcpConfig {
    /// Number of shooting intervals `N`.
    pub fn horizon(&self) -> usize {
        self.grid.len()
    }

    /// Parameters of node `k`.
    #[inline]
    pub fn stage_params(&self, k: usize) -> &[f64] {
        &self.stage_params[k * self.np..(k + 1) * self.np]
    }
}

impl CostScaling {
    /// The factor on the stage weights of an interval of length `dt`.
    pub fn factor(self, dt: f64) -> f64 {
        match self {
            CostScaling::None => 1.0,
            CostScaling::IntervalLength => dt,
        }
    }
}

/// Whether a bound constrains anything (at least one finite end).
pub(crate) fn is_active(b: &Bound) -> bool {
    b.lower.is_finite() || b.upper.is_finite()
}
