//! Controller settings: a validated builder, one doc line per field with its default.
//!
//! Names (weights, bounds, parameters) are checked against the model when the
//! controller is built ([`Nmpc::new`](super::Nmpc::new)); everything else here.

use crate::model::Bound;
use crate::ocp::{CostScaling, QpFormulation, TimeGrid};
use crate::qp::SolverSettings;

use super::NmpcError;

/// RK4 substeps per shooting interval.
#[derive(Debug, Clone, PartialEq)]
pub enum Substeps {
    /// `ceil(dt_k / M::MAX_SUBSTEP)` for interval `k`.
    Auto,
    /// The same count on every interval.
    Uniform(usize),
    /// One count per interval.
    PerInterval(Vec<usize>),
}

/// Validated controller settings; build with [`NmpcSettings::builder`].
#[derive(Debug, Clone, PartialEq)]
pub struct NmpcSettings {
    pub(crate) grid: TimeGrid,
    pub(crate) substeps: Substeps,
    pub(crate) stage_weights: Vec<(String, f64)>,
    pub(crate) terminal_weights: Vec<(String, f64)>,
    pub(crate) cost_scaling: CostScaling,
    pub(crate) input_bounds: Vec<(String, Bound)>,
    pub(crate) state_bounds: Vec<(String, Bound)>,
    pub(crate) constraint_bounds: Vec<(usize, Bound)>,
    pub(crate) integral_relaxation: Option<usize>,
    pub(crate) params: Vec<(String, f64)>,
    pub(crate) formulation: QpFormulation,
    pub(crate) solver: SolverSettings,
}

impl NmpcSettings {
    /// A builder holding every default.
    pub fn builder() -> NmpcSettingsBuilder {
        NmpcSettingsBuilder::default()
    }

    /// The time grid.
    pub fn grid(&self) -> &TimeGrid {
        &self.grid
    }

    /// The QP formulation.
    pub fn formulation(&self) -> QpFormulation {
        self.formulation
    }

    /// The QP solver settings.
    pub fn solver(&self) -> &SolverSettings {
        &self.solver
    }
}

impl Default for NmpcSettings {
    fn default() -> Self {
        NmpcSettingsBuilder::default().build().expect("the defaults are valid")
    }
}

/// Builder of [`NmpcSettings`]; every setter overrides one default.
#[derive(Debug, Clone)]
pub struct NmpcSettingsBuilder {
    /// Interval lengths (s). Default the paper's grid: 10 x 0.02 s, 5 x 0.04 s, 5 x 0.08 s.
    intervals: Vec<f64>,
    /// RK4 substeps per interval. Default [`Substeps::Auto`] (`ceil(dt / M::MAX_SUBSTEP)`).
    substeps: Substeps,
    /// Stage weight overrides by residual name. Default none (`M::RESIDUAL_WEIGHTS`).
    stage_weights: Vec<(String, f64)>,
    /// Terminal weight overrides by residual name. Default none (`M::TERMINAL_WEIGHTS`).
    terminal_weights: Vec<(String, f64)>,
    /// Weighting of each stage by its interval. Default [`CostScaling::IntervalLength`] (acados').
    cost_scaling: CostScaling,
    /// Input bound overrides by input name. Default none (`M::INPUT_BOUNDS`).
    input_bounds: Vec<(String, Bound)>,
    /// State bound overrides (added or replaced) by state name; both ends infinite removes
    /// the bound. Default none (`M::STATE_BOUNDS`, applied at nodes 1..=N).
    state_bounds: Vec<(String, Bound)>,
    /// Path constraint bound overrides by row of `h`. Default none (`M::CONSTRAINT_BOUNDS`).
    constraint_bounds: Vec<(usize, Bound)>,
    /// Integral relaxation: from this node on, the `ki_*` parameters are 0 and the `z`
    /// state bounds are dropped (the paper code's trick). Default `None` (off).
    integral_relaxation: Option<usize>,
    /// Parameter overrides by name. Default none (`M::PARAM_DEFAULTS`).
    params: Vec<(String, f64)>,
    /// QP formulation. Default [`QpFormulation::Riccati`] (the structured
    /// interior-point solver: it matches Clarabel on closed-loop data,
    /// tests/riccati_closed_loop.rs, and `lolnmpc bench-tick` at N = 20 measures
    /// about 10x (lol) and 12x (standard) less CPU per tick than with the fastest
    /// Clarabel formulation, partial condensing with blocks of 5). The
    /// controller's default solver, [`crate::qp::FormulationSolver`], builds
    /// the one it names.
    formulation: QpFormulation,
    /// QP solver settings. Default [`SolverSettings::default`].
    solver: SolverSettings,
}

impl Default for NmpcSettingsBuilder {
    fn default() -> Self {
        Self {
            intervals: TimeGrid::paper().intervals().to_vec(),
            substeps: Substeps::Auto,
            stage_weights: Vec::new(),
            terminal_weights: Vec::new(),
            cost_scaling: CostScaling::IntervalLength,
            input_bounds: Vec::new(),
            state_bounds: Vec::new(),
            constraint_bounds: Vec::new(),
            integral_relaxation: None,
            params: Vec::new(),
            formulation: QpFormulation::Riccati,
            solver: SolverSettings::default(),
        }
    }
}

impl NmpcSettingsBuilder {
    /// A uniform grid of `n` intervals of `dt` seconds.
    pub fn uniform_grid(mut self, n: usize, dt: f64) -> Self {
        self.intervals = vec![dt; n];
        self
    }

    /// Interval lengths (s), one per shooting interval.
    pub fn intervals(mut self, intervals: Vec<f64>) -> Self {
        self.intervals = intervals;
        self
    }

    /// RK4 substeps per interval.
    pub fn substeps(mut self, substeps: Substeps) -> Self {
        self.substeps = substeps;
        self
    }

    /// Overrides the stage weight of the residual component `name`.
    pub fn stage_weight(mut self, name: &str, weight: f64) -> Self {
        self.stage_weights.push((name.into(), weight));
        self
    }

    /// Overrides the terminal weight of the terminal residual component `name`.
    pub fn terminal_weight(mut self, name: &str, weight: f64) -> Self {
        self.terminal_weights.push((name.into(), weight));
        self
    }

    /// How stage weights scale with the interval length.
    pub fn cost_scaling(mut self, cost_scaling: CostScaling) -> Self {
        self.cost_scaling = cost_scaling;
        self
    }

    /// Overrides the bounds of input `name`.
    pub fn input_bound(mut self, name: &str, lower: f64, upper: f64) -> Self {
        self.input_bounds.push((name.into(), Bound { lower, upper }));
        self
    }

    /// Adds or replaces the bounds of state `name` (both infinite: removes them).
    pub fn state_bound(mut self, name: &str, lower: f64, upper: f64) -> Self {
        self.state_bounds.push((name.into(), Bound { lower, upper }));
        self
    }

    /// Overrides the bounds of path constraint row `row`.
    pub fn constraint_bound(mut self, row: usize, lower: f64, upper: f64) -> Self {
        self.constraint_bounds.push((row, Bound { lower, upper }));
        self
    }

    /// Switches the integral relaxation on from shooting node `node`.
    pub fn integral_relaxation(mut self, node: usize) -> Self {
        self.integral_relaxation = Some(node);
        self
    }

    /// Overrides the vehicle parameter `name`.
    pub fn param(mut self, name: &str, value: f64) -> Self {
        self.params.push((name.into(), value));
        self
    }

    /// The QP formulation.
    pub fn formulation(mut self, formulation: QpFormulation) -> Self {
        self.formulation = formulation;
        self
    }

    /// The QP solver settings.
    pub fn solver(mut self, solver: SolverSettings) -> Self {
        self.solver = solver;
        self
    }

    /// Validates every model-independent field; the error names the first bad one.
    pub fn build(self) -> Result<NmpcSettings, NmpcError> {
        if self.intervals.is_empty() {
            return Err(NmpcError::setting("intervals", "an empty list", "at least one interval"));
        }
        for (k, &dt) in self.intervals.iter().enumerate() {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(NmpcError::setting(format!("intervals[{k}]"), dt.to_string(), "a finite length (s) > 0"));
            }
        }
        let n = self.intervals.len();
        match &self.substeps {
            Substeps::Auto => {}
            Substeps::Uniform(0) => return Err(NmpcError::setting("substeps", "0", "a count >= 1")),
            Substeps::Uniform(_) => {}
            Substeps::PerInterval(counts) => {
                if counts.len() != n {
                    return Err(NmpcError::setting("substeps", format!("{} counts", counts.len()), format!("{n} (one per interval)")));
                }
                if let Some(k) = counts.iter().position(|&c| c == 0) {
                    return Err(NmpcError::setting(format!("substeps[{k}]"), "0", "a count >= 1"));
                }
            }
        }
        for (kind, list) in [("stage_weight", &self.stage_weights), ("terminal_weight", &self.terminal_weights)] {
            for (name, w) in list {
                if !(w.is_finite() && *w >= 0.0) {
                    return Err(NmpcError::setting(format!("{kind}.{name}"), w.to_string(), "a finite weight >= 0"));
                }
            }
        }
        for (kind, list) in [("input_bound", &self.input_bounds), ("state_bound", &self.state_bounds)] {
            for (name, b) in list {
                check_bound(&format!("{kind}.{name}"), b)?;
            }
        }
        for (row, b) in &self.constraint_bounds {
            check_bound(&format!("constraint_bound[{row}]"), b)?;
        }
        if let Some(node) = self.integral_relaxation {
            if node > n {
                return Err(NmpcError::setting("integral_relaxation", node.to_string(), format!("a shooting node in 0..={n}")));
            }
        }
        for (name, v) in &self.params {
            if !v.is_finite() {
                return Err(NmpcError::setting(format!("param.{name}"), v.to_string(), "a finite value"));
            }
        }
        if let QpFormulation::PartialCondensing { block_size: 0 } = self.formulation {
            return Err(NmpcError::setting("formulation.block_size", "0", "a block size >= 1"));
        }
        if let Some((field, found, expected)) = self.solver.invalid_field() {
            return Err(NmpcError::setting(field, found, expected));
        }
        Ok(NmpcSettings {
            grid: TimeGrid::from_intervals(self.intervals),
            substeps: self.substeps,
            stage_weights: self.stage_weights,
            terminal_weights: self.terminal_weights,
            cost_scaling: self.cost_scaling,
            input_bounds: self.input_bounds,
            state_bounds: self.state_bounds,
            constraint_bounds: self.constraint_bounds,
            integral_relaxation: self.integral_relaxation,
            params: self.params,
            formulation: self.formulation,
            solver: self.solver,
        })
    }
}

/// A bound must have no NaN end and `lower <= upper`.
fn check_bound(field: &str, b: &Bound) -> Result<(), NmpcError> {
    if b.lower.is_nan() || b.upper.is_nan() || b.lower > b.upper || b.lower == f64::INFINITY || b.upper == f64::NEG_INFINITY {
        return Err(NmpcError::setting(field, format!("[{}, {}]", b.lower, b.upper), "lower <= upper, no NaN"));
    }
    Ok(())
}
