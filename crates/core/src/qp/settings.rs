//! Settings handed to the QP solver backend.

/// Interior-point settings of the QP solver (validated by
/// the controller's settings builder).
#[derive(Debug, Clone, PartialEq)]
pub struct SolverSettings {
    /// Absolute duality-gap tolerance. Default `1e-10`: the structured
    /// solver stops on it alone (`sum s * lam`), and at `1e-8` its input deltas
    /// on the flat standard-model QPs sat up to 1.6e-4 (relative) from the
    /// optimum (tests/riccati_closed_loop.rs); Clarabel also stops on
    /// [`SolverSettings::tol_gap_rel`], which these small-cost QPs meet first.
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance. Default `1e-8`.
    pub tol_gap_rel: f64,
    /// Primal and dual feasibility tolerance. Default `1e-8`.
    pub tol_feas: f64,
    /// Maximum number of interior-point iterations. Default `50`.
    pub max_iter: u32,
    /// Wall-clock limit of one solve (s); `f64::INFINITY` for none. Default `f64::INFINITY`.
    pub time_limit: f64,
    /// Iterative refinement of each KKT solve. Default `true`.
    pub iterative_refinement: bool,
    /// Ruiz equilibration of the data (computed once, from the first tick's QP). Default `true`.
    pub equilibrate: bool,
    /// Structured (Riccati) solver only: start each solve from the previous
    /// solve's bound multipliers and dynamics multipliers (node by node), with
    /// slacks and multipliers raised to at least [`SolverSettings::warm_start_floor`];
    /// the first solve, and any after an unusable one, start cold. Default `true`.
    pub warm_start: bool,
    /// Smallest slack and multiplier of a warm start. Default `1e-4`: on the
    /// closed-loop QPs of tests/riccati_closed_loop.rs, lol 2.14 iterations on
    /// average (max 9) and standard 2.56 (max 16), against 3.09 (7) and 3.41
    /// (11) at `1e-3`; `1e-5` saves no more (2.13, 2.51) and raises the maximum
    /// (measured before the stall restart of the structured solver; with it,
    /// 2.15 (max 12) and 2.57 (max 13) at `1e-4`).
    pub warm_start_floor: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            tol_gap_abs: 1e-10,
            tol_gap_rel: 1e-8,
            tol_feas: 1e-8,
            max_iter: 50,
            time_limit: f64::INFINITY,
            iterative_refinement: true,
            equilibrate: true,
            warm_start: true,
            warm_start_floor: 1e-4,
        }
    }
}

impl SolverSettings {
    /// The first field that holds an invalid value: `(field, found, expected)`.
    pub(crate) fn invalid_field(&self) -> Option<(&'static str, String, &'static str)> {
        let positive = "a finite number > 0";
        for (field, value) in [
            ("solver.tol_gap_abs", self.tol_gap_abs),
            ("solver.tol_gap_rel", self.tol_gap_rel),
            ("solver.tol_feas", self.tol_feas),
            ("solver.warm_start_floor", self.warm_start_floor),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Some((field, value.to_string(), positive));
            }
        }
        if self.max_iter == 0 {
            return Some(("solver.max_iter", "0".into(), "an iteration count >= 1"));
        }
        if self.time_limit.is_nan() || self.time_limit <= 0.0 {
            return Some(("solver.time_limit", self.time_limit.to_string(), "a duration (s) > 0 or infinity"));
        }
        None
    }
}
