//! The inputs a flight applied, with their times: what carries a state
//! estimate sampled in the past (a latency, an estimate dropout) forward to
//! now through the controller's model.

use std::collections::VecDeque;

use crate::controller::normalise_quaternions;
use crate::models::{DimensionError, Model};

/// How far back the history reaches (s): the longest gap it bridges.
pub const MAX_PREDICTION_S: f64 = 0.5;

/// One applied input: from `start_s` for `duration_s`.
#[derive(Debug, Clone, PartialEq)]
struct Applied {
    start_s: f64,
    duration_s: f64,
    u: Vec<f64>,
}

/// The applied inputs of the last [`MAX_PREDICTION_S`] seconds.
#[derive(Debug, Clone, Default)]
pub struct InputHistory {
    entries: VecDeque<Applied>,
    /// The RK4 step's output, reused across predictions.
    next: Vec<f64>,
}

impl InputHistory {
    /// Records that `u` was applied from `start_s` for `duration_s`.
    pub fn push(&mut self, start_s: f64, duration_s: f64, u: &[f64]) {
        let end = start_s + duration_s;
        let mut recycled = None;
        while self.entries.front().is_some_and(|e| e.start_s + e.duration_s < end - MAX_PREDICTION_S) {
            recycled = self.entries.pop_front();
        }
        let mut entry = recycled.unwrap_or_else(|| Applied { start_s, duration_s, u: Vec::new() });
        entry.start_s = start_s;
        entry.duration_s = duration_s;
        entry.u.clear();
        entry.u.extend_from_slice(u);
        self.entries.push_back(entry);
    }

    /// Moves `x`, a state at `from_s`, to `to_s` through `M::step` with the
    /// inputs applied in between (RK4 steps of at most the model's
    /// `MAX_SUBSTEP`), renormalising its quaternion. Returns the seconds it
    /// bridged: 0 when `to_s <= from_s` or no recorded input covers the
    /// interval; less than `to_s - from_s` when the history does not reach
    /// back far enough.
    pub fn predict<M: Model>(&mut self, x: &mut [f64], from_s: f64, to_s: f64, params: &[f64]) -> Result<f64, DimensionError> {
        self.next.resize(x.len(), 0.0);
        let next = &mut self.next;
        let mut bridged = 0.0;
        for e in &self.entries {
            let (start, end) = (e.start_s.max(from_s), (e.start_s + e.duration_s).min(to_s));
            let mut t = start;
            while end - t > 1e-9 {
                let dt = (end - t).min(M::MAX_SUBSTEP);
                M::step(x, &e.u, params, dt, next)?;
                x.copy_from_slice(next);
                t += dt;
                bridged += dt;
            }
        }
        for q in M::STATE_GROUPS.iter().filter(|g| g.name == "q" && g.len == 4) {
            normalise_quaternions(x, x.len(), &[q.start]);
        }
        Ok(bridged)
    }
}
