//! An external-torque observer: the body torque the rotors do not explain.
//!
//! A model that knows the rotor thrusts (lol, motor_speed, motor_force) or
//! plans them (standard) predicts the body-rate derivative from its own
//! allocation matrix. What it leaves out (an offset centre of gravity, a weak
//! motor, a wrong arm length) is a torque the low-level rate integrator
//! cancels in the plant but the model never sees; lol, which also models that
//! integrator, then believes the integrator's extra thrust differential turns
//! the vehicle and fights it. The observer measures the residual
//!
//! ```text
//! tau_ext = J (w_k - w_{k-1}) / dt + w x J w - A(arm_x, arm_y, kappa) f
//! ```
//!
//! with `w` the measured body rates (mid-interval for the gyroscopic term) and
//! `f` the mean of the two ESC-thrust samples, and low-passes it with a time
//! constant; [`Nmpc::set_external_torque`](super::Nmpc::set_external_torque)
//! hands it to the model's `dist_torque_*` parameters. Its inputs are the
//! measurement only, so every controller can use the same observer.
//!
//! Samples with non-finite rates or thrusts, or not newer than the previous
//! one (an estimate dropout republishes the last sample), leave the estimate
//! as it is; so does the first sample after a gap longer than
//! [`MAX_SAMPLE_GAP_S`]; the next usable pair of samples resumes it.

use crate::model::{DimensionError, MeasurementLayout, Model};

use super::NmpcError;

/// The default low-pass time constant (s).
pub const DEFAULT_TORQUE_TIME_CONSTANT_S: f64 = 0.1;

/// Samples further apart than this (s) are not differenced: a rate change
/// over a gap (an estimate dropout) says little about the torque at either end.
pub const MAX_SAMPLE_GAP_S: f64 = 0.05;

/// The rotors the observer's allocation `A(arm_x, arm_y, kappa)` knows: the
/// quad-x geometry's four. A model with another rotor count is refused.
const ROTORS: usize = 4;

/// Rotor position signs (x forward, y left) and spin (+1 counter-clockwise
/// seen from above) in the declared PX4 quad-x order, as
/// `codegen/lolnmpc_codegen/geometry.py` declares them.
const QUAD_X: [(f64, f64, f64); ROTORS] = [(1.0, -1.0, 1.0), (-1.0, 1.0, 1.0), (1.0, 1.0, -1.0), (-1.0, -1.0, -1.0)];

/// The observer: the model's rigid-body parameters, the previous sample and the estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueObserver {
    /// Where the body rates (`w`) and the ESC thrusts (`f_esc`) sit in the measurement.
    layout: MeasurementLayout,
    /// The measurement's length (`M::NMEAS`).
    measurement_len: usize,
    inertia: [f64; 3],
    arm_x: f64,
    arm_y: f64,
    kappa: f64,
    time_constant_s: f64,
    previous: Option<Sample>,
    estimate: [f64; 3],
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    time_s: f64,
    rates: [f64; 3],
    thrusts: [f64; ROTORS],
}

impl TorqueObserver {
    /// An observer for model `M` with parameters `params` (NP: its inertia,
    /// arms and yaw torque constant, `M::RIGID_BODY_PARAMS`) and low-pass time
    /// constant `time_constant_s` (> 0, finite). A model without those
    /// parameters, or whose rotors and ESC thrusts are not the quad-x
    /// geometry's four, is refused naming the model.
    pub fn new<M: Model>(params: &[f64], time_constant_s: f64) -> Result<Self, NmpcError> {
        if params.len() != M::NP {
            return Err(NmpcError::setting("params", format!("{} values", params.len()), format!("{} (NP of `{}`)", M::NP, M::NAME)));
        }
        if !(time_constant_s.is_finite() && time_constant_s > 0.0) {
            return Err(NmpcError::setting("torque_observer.time_constant_s", time_constant_s.to_string(), "a finite time > 0 s"));
        }
        let body = M::RIGID_BODY_PARAMS
            .map_err(|missing| NmpcError::setting("torque_observer", missing.to_string(), "a model with the rigid-body parameters"))?;
        if M::NROTORS != ROTORS || M::MEASUREMENT.f_esc.len != ROTORS {
            return Err(NmpcError::setting(
                "torque_observer",
                format!("model `{}` with {} rotors and {} ESC thrusts", M::NAME, M::NROTORS, M::MEASUREMENT.f_esc.len),
                format!("the quad-x geometry's {ROTORS} (the observer's allocation)"),
            ));
        }
        Ok(Self {
            layout: M::MEASUREMENT,
            measurement_len: M::NMEAS,
            inertia: body.inertia.map(|i| params[i]),
            arm_x: params[body.arm_x],
            arm_y: params[body.arm_y],
            kappa: params[body.kappa],
            time_constant_s,
            previous: None,
            estimate: [0.0; 3],
        })
    }

    /// Takes the measurement (`M::NMEAS`) sampled at `time_s` and returns the
    /// updated estimate (N m, body FLU); `Err` only for a measurement of the
    /// wrong length.
    pub fn update(&mut self, measurement: &[f64], time_s: f64) -> Result<[f64; 3], DimensionError> {
        if measurement.len() != self.measurement_len {
            return Err(DimensionError {
                function: "TorqueObserver::update",
                argument: "measurement",
                expected: self.measurement_len,
                found: measurement.len(),
            });
        }
        let Some(sample) = sample_of(&self.layout, measurement, time_s) else {
            self.previous = None;
            return Ok(self.estimate);
        };
        match self.previous {
            Some(previous) if sample.time_s > previous.time_s + MAX_SAMPLE_GAP_S => self.previous = Some(sample),
            Some(previous) if sample.time_s > previous.time_s => {
                let residual = self.residual(&previous, &sample);
                if residual.iter().all(|r| r.is_finite()) {
                    let dt = sample.time_s - previous.time_s;
                    let gain = dt / (self.time_constant_s + dt);
                    for (e, r) in self.estimate.iter_mut().zip(residual) {
                        *e += gain * (r - *e);
                    }
                }
                self.previous = Some(sample);
            }
            Some(_) => {}
            None => self.previous = Some(sample),
        }
        Ok(self.estimate)
    }

    /// The current estimate (N m, body FLU); zero before two usable samples.
    pub fn estimate(&self) -> [f64; 3] {
        self.estimate
    }

    /// The torque between two samples that the rotors do not explain.
    fn residual(&self, a: &Sample, b: &Sample) -> [f64; 3] {
        let dt = b.time_s - a.time_s;
        let j = self.inertia;
        let w: [f64; 3] = std::array::from_fn(|i| 0.5 * (a.rates[i] + b.rates[i]));
        let jw = [j[0] * w[0], j[1] * w[1], j[2] * w[2]];
        let gyroscopic = [w[1] * jw[2] - w[2] * jw[1], w[2] * jw[0] - w[0] * jw[2], w[0] * jw[1] - w[1] * jw[0]];
        let mut rotor_torque = [0.0; 3];
        for ((sx, sy, spin), (fa, fb)) in QUAD_X.iter().zip(a.thrusts.iter().zip(&b.thrusts)) {
            let f = 0.5 * (fa + fb);
            rotor_torque[0] += sy * self.arm_y * f;
            rotor_torque[1] -= sx * self.arm_x * f;
            rotor_torque[2] -= spin * self.kappa * f;
        }
        std::array::from_fn(|i| j[i] * (b.rates[i] - a.rates[i]) / dt + gyroscopic[i] - rotor_torque[i])
    }
}

/// The rates and thrusts of a measurement, if they and the time are all finite.
fn sample_of(layout: &MeasurementLayout, measurement: &[f64], time_s: f64) -> Option<Sample> {
    if !time_s.is_finite() {
        return None;
    }
    let rates: [f64; 3] = measurement.get(layout.w.range())?.try_into().ok()?;
    let thrusts: [f64; ROTORS] = measurement.get(layout.f_esc.range())?.try_into().ok()?;
    (rates.iter().chain(&thrusts).all(|v| v.is_finite())).then_some(Sample { time_s, rates, thrusts })
}
