//! How the stage cost of each interval is weighted on the time grid.

/// How the stage cost of each interval is weighted on a non-uniform grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostScaling {
    /// Every stage carries the weights as given.
    None,
    /// Stage `k` carries the weights times its interval length `dt_k` (s), the
    /// terminal cost is unscaled: acados' convention, so the cost approximates
    /// an integral over the horizon whatever the grid.
    IntervalLength,
}
