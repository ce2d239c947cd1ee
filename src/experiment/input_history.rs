//! The inputs a flight applied, with their times: what carries a state
//! estimate sampled in the past (a latency, an estimate dropout) forward to
//! now through the controller's model.

use std::collections::VecDeque;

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
}

impl InputHistory {
    /// Records that `u` was applied from `start_s` for `duration_s`.
    pub fn push(&mut self, start_s: f64, duration_s: f64, u: &[f64]) {
        let end = start_s + duration_s;
        while self.entries.front().is_some_and(|e| e.start_s + e.duration_s < end - MAX_PREDICTION_S) {
            self.entries.pop_front();
        }
        self.entries.push_back(Applied { start_s, duration_s, u: u.to_vec() });
    }

    /// Moves `x`, a state at `from_s`, to `to_s` through `M::step` with the
    /// inputs applied in between (RK4 steps of at most the model's
    /// `MAX_SUBSTEP`), renormalising its quaternion. Returns the seconds it
    /// bridged: 0 when `to_s <= from_s` or no recorded input covers the
    /// interval; less than `to_s - from_s` when the history does not reach
    /// back far enough.
    pub fn predict<M: Model>(&self, x: &mut [f64], from_s: f64, to_s: f64, params: &[f64]) -> Result<f64, DimensionError> {
        let mut next = vec![0.0; x.len()];
        let mut bridged = 0.0;
        for e in &self.entries {
            let (start, end) = (e.start_s.max(from_s), (e.start_s + e.duration_s).min(to_s));
            let mut t = start;
            while end - t > 1e-9 {
                let dt = (end - t).min(M::MAX_SUBSTEP);
                M::step(x, &e.u, params, dt, &mut next)?;
                x.copy_from_slice(&next);
                t += dt;
                bridged += dt;
            }
        }
        if let Some(q) = M::STATE_GROUPS.iter().find(|g| g.name == "q" && g.len == 4) {
            let q = &mut x[q.start..q.start + 4];
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > 0.0 {
                q.iter_mut().for_each(|v| *v /= norm);
            }
        }
        Ok(bridged)
    }
}
