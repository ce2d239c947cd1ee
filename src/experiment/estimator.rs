//! The state estimate a flight hands its controller: the model's
//! `state_from_measurement`, with the low-level states whose telemetry is
//! missing (rotor states from the ESC RPM channels, lol's PID integral from
//! PX4's rate integrator channels of the measurement; both read NaN when
//! missing) estimated open loop: the previous estimate stepped through the
//! model with the input the controller applied.
//! Missing rigid-body states (NaN position, say) are passed on as they are:
//! the controller's own fallbacks handle them.
//!
//! [`Estimator::predict`] then carries an estimate sampled in the past (a
//! state latency, the last sample republished through a dropout) forward to
//! now through the model with the inputs applied since (a standard delay
//! compensation); low-level groups filled in open loop are already at now
//! and are propagated with the rest.

use std::ops::Range;

use crate::models::{DimensionError, Model};

use super::input_history::InputHistory;

/// State groups fed by ESC RPM telemetry, in any model that has them.
pub const ROTOR_GROUPS: &[&str] = &["r", "omega", "f"];
/// State groups fed by PX4's published rate integrator.
pub const INTEGRATOR_GROUPS: &[&str] = &["z"];

/// Open-loop fill-in of the low-level states for model `M`.
#[derive(Debug, Clone)]
pub struct Estimator<M: Model> {
    /// `(range, is_integrator)` of every low-level group of `M`.
    groups: Vec<(Range<usize>, bool)>,
    /// The open-loop prediction of this tick's state, once there is one.
    predicted: Option<Vec<f64>>,
    /// Ticks on which at least one group was estimated open loop.
    open_loop_ticks: u64,
    /// The inputs applied, for [`Estimator::predict`].
    history: InputHistory,
    /// Ticks whose estimate was carried forward in time.
    predicted_ticks: u64,
    model: std::marker::PhantomData<M>,
}

impl<M: Model> Default for Estimator<M> {
    fn default() -> Self {
        let groups = M::STATE_GROUPS
            .iter()
            .filter_map(|g| {
                let range = g.start..g.start + g.len;
                if ROTOR_GROUPS.contains(&g.name) {
                    Some((range, false))
                } else if INTEGRATOR_GROUPS.contains(&g.name) {
                    Some((range, true))
                } else {
                    None
                }
            })
            .collect();
        Self {
            groups,
            predicted: None,
            open_loop_ticks: 0,
            history: InputHistory::default(),
            predicted_ticks: 0,
            model: std::marker::PhantomData,
        }
    }
}

impl<M: Model> Estimator<M> {
    /// The state estimate of `measurement` into `x` (NX): where the channels
    /// a low-level group comes from read non-finite, the open-loop prediction
    /// takes its place; an integrator with no prediction yet starts at 0 (PX4
    /// resets it at arming); rotor states with no prediction stay as mapped.
    pub fn estimate(&mut self, measurement: &[f64], params: &[f64], x: &mut [f64]) -> Result<(), DimensionError> {
        M::state_from_measurement(measurement, params, x)?;
        let available = |channels: Range<usize>| measurement.get(channels).is_some_and(|c| c.iter().all(|v| v.is_finite()));
        let (rpm, integrator) = (available(M::MEASUREMENT.f_esc.range()), available(M::MEASUREMENT.i_rate.range()));
        let mut filled = false;
        for (range, is_integrator) in &self.groups {
            if (*is_integrator && integrator) || (!is_integrator && rpm) {
                continue;
            }
            match &self.predicted {
                Some(p) if p[range.clone()].iter().all(|v| v.is_finite()) => {
                    x[range.clone()].copy_from_slice(&p[range.clone()]);
                    filled = true;
                }
                _ if *is_integrator => {
                    x[range.clone()].fill(0.0);
                    filled = true;
                }
                _ => {}
            }
        }
        self.open_loop_ticks += u64::from(filled);
        Ok(())
    }

    /// Carries `x`, the estimate of the state at `sample_time_s`, to `now_s`
    /// with the inputs applied in between (see [`InputHistory::predict`]);
    /// nothing to do when the sample is of now.
    pub fn predict(&mut self, x: &mut [f64], sample_time_s: f64, now_s: f64, params: &[f64]) -> Result<(), DimensionError> {
        if self.history.predict::<M>(x, sample_time_s, now_s, params)? > 0.0 {
            self.predicted_ticks += 1;
        }
        Ok(())
    }

    /// Records that input `u` (NU) was applied at `at_s` from state `x` for
    /// `dt` seconds: the history [`Estimator::predict`] uses and, for models
    /// with low-level groups, the prediction the next [`Estimator::estimate`]
    /// may fill them in from.
    pub fn applied(&mut self, at_s: f64, x: &[f64], u: &[f64], params: &[f64], dt: f64) -> Result<(), DimensionError> {
        self.history.push(at_s, dt, u);
        if self.groups.is_empty() {
            return Ok(());
        }
        let next = self.predicted.get_or_insert_with(|| vec![0.0; M::NX]);
        M::step(x, u, params, dt, next)
    }

    /// Ticks on which at least one low-level group was estimated open loop.
    pub fn open_loop_ticks(&self) -> u64 {
        self.open_loop_ticks
    }

    /// Ticks whose estimate [`Estimator::predict`] carried forward in time.
    pub fn predicted_ticks(&self) -> u64 {
        self.predicted_ticks
    }
}
