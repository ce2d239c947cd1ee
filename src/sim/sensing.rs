//! What a high-level controller measures: state samples at a fixed rate
//! (body rates true or as PX4's low-passed gyro), aged by a latency and
//! perturbed by Gaussian noise (white, or for the position, attitude and
//! velocity a first-order Gauss-Markov process: the slowly wandering error
//! of a filtering estimator such as PX4's EKF2), rotor thrusts from
//! sample-and-hold ESC RPM telemetry, and PX4's rate integrator. The result
//! is the flat measurement vector of [`crate::models::NMEAS`], laid out as
//! the models declare ([`crate::models::MEASUREMENT`]): `p`, `q` (w first),
//! `v`, `w`, `f_esc` (N), `i_rate` (FLU).
//!
//! Sensor faults ([`Faults`]): during a dropout no state sample is published
//! (the last one stays); lost RPM telemetry and an unpublished integrator
//! read NaN; a NaN sample has NaN position and velocity.

use std::collections::VecDeque;

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::config::{BodyRateSource, SensingConfig, VehicleConfig};
use super::faults::Faults;
use super::propulsion::Propulsion;
use super::schedule::{to_ns, Schedule, NS_PER_S};
use super::state::VehicleState;
use crate::models::{MEASUREMENT, NMEAS};

/// The true quantities the sensors look at, at one physics step.
#[derive(Debug, Clone, Copy)]
struct Snapshot {
    state: VehicleState,
    px4_rate_flu: Vector3<f64>,
    integrator_flu: Vector3<f64>,
}

/// The sensors and their latest published measurement.
#[derive(Debug, Clone)]
pub(crate) struct Sensing {
    config: SensingConfig,
    propulsion: Propulsion,
    history: VecDeque<Snapshot>,
    latency_steps: usize,
    state_schedule: Schedule,
    rpm_schedule: Schedule,
    held_speed: Vector4<f64>,
    measurement: [f64; NMEAS],
    measured_at_ns: u64,
    physics_dt_ns: u64,
    faults: Faults,
    next_nan_sample: usize,
    estimate_error: EstimateError,
}

/// The current position, attitude and velocity errors of the published
/// samples, each a first-order Gauss-Markov process
/// `e_k = a e_{k-1} + sigma sqrt(1 - a^2) n_k`, `a = exp(-dt / tau)`, started
/// from its stationary distribution; `tau = 0` gives white noise.
#[derive(Debug, Clone)]
struct EstimateError {
    /// Per channel (position, attitude, velocity): the standard deviation and `a`.
    channels: [(f64, f64); 3],
    errors: [Vector3<f64>; 3],
    started: bool,
}

impl EstimateError {
    fn new(config: &SensingConfig) -> Self {
        let dt = 1.0 / config.state_rate_hz;
        let sigmas = [config.position_noise_m, config.attitude_noise_rad, config.velocity_noise_m_s];
        let channels = std::array::from_fn(|i| {
            let tau = config.estimate_error_correlation_s[i];
            (sigmas[i], if tau > 0.0 { (-dt / tau).exp() } else { 0.0 })
        });
        Self { channels, errors: [Vector3::zeros(); 3], started: false }
    }

    /// Advances every channel by one sample period; returns the position,
    /// attitude and velocity errors.
    fn step(&mut self, rng: &mut ChaCha8Rng) -> [Vector3<f64>; 3] {
        for ((sigma, a), error) in self.channels.iter().zip(&mut self.errors) {
            let innovation = Vector3::from_fn(|_, _| gaussian(rng));
            *error = if self.started {
                *a * *error + (sigma * (1.0 - a * a).sqrt()) * innovation
            } else {
                *sigma * innovation
            };
        }
        self.started = true;
        self.errors
    }
}

impl Sensing {
    /// Sensors of a vehicle stepped every `physics_dt_ns`, with validated sensor `faults`.
    pub(crate) fn new(config: &VehicleConfig, physics_dt_ns: u64, faults: &Faults) -> Self {
        let mut faults = faults.clone();
        faults.nan_sample_times_s.sort_by(f64::total_cmp);
        let latency_steps =
            (to_ns(config.sensing.latency_s) as f64 / physics_dt_ns as f64).round() as usize;
        Self {
            config: config.sensing.clone(),
            propulsion: Propulsion::new(&config.propulsion),
            history: VecDeque::with_capacity(latency_steps + 1),
            latency_steps,
            state_schedule: Schedule::at_rate(config.sensing.state_rate_hz),
            rpm_schedule: Schedule::at_rate(config.sensing.rpm_telemetry_rate_hz),
            held_speed: Vector4::zeros(),
            measurement: [0.0; NMEAS],
            measured_at_ns: 0,
            physics_dt_ns,
            faults,
            next_nan_sample: 0,
            estimate_error: EstimateError::new(&config.sensing),
        }
    }

    /// Records the true state after a physics step at `now_ns`, with PX4's
    /// low-passed gyro and rate integrator (FLU), and publishes the samples
    /// that are due.
    pub(crate) fn record(
        &mut self,
        now_ns: u64,
        state: &VehicleState,
        px4_rate_flu: Vector3<f64>,
        integrator_flu: Vector3<f64>,
        rng: &mut ChaCha8Rng,
    ) {
        if self.history.len() > self.latency_steps {
            self.history.pop_front();
        }
        self.history.push_back(Snapshot {
            state: *state,
            px4_rate_flu,
            integrator_flu,
        });
        if self.rpm_schedule.due(now_ns) {
            let sigma = self.config.rotor_speed_noise;
            self.held_speed = state.rotor_speed.map(|w| w + sigma * gaussian(rng));
        }
        let now_s = now_ns as f64 / NS_PER_S;
        if self.state_schedule.due(now_ns) && !self.faults.in_dropout(now_s) {
            // Until the history is as long as the latency, the oldest snapshot stands in.
            let aged = self.history[0];
            let age_ns = (self.history.len() as u64 - 1) * self.physics_dt_ns;
            self.measured_at_ns = now_ns - age_ns;
            self.publish(&aged, rng);
            self.inject_faults(now_s);
        }
    }

    fn publish(&mut self, snapshot: &Snapshot, rng: &mut ChaCha8Rng) {
        let c = &self.config;
        let state = &snapshot.state;
        let [position_error, attitude_error, velocity_error] = self.estimate_error.step(rng);
        let position = state.position + position_error;
        let tilt = UnitQuaternion::from_scaled_axis(attitude_error);
        let attitude = (state.attitude * tilt).into_inner();
        let velocity = state.velocity + velocity_error;
        let rate_noise = Vector3::from_fn(|_, _| c.rate_noise_rad_s * gaussian(rng));
        let rate = match c.body_rate_source {
            BodyRateSource::True => state.body_rate,
            BodyRateSource::Px4Filtered => snapshot.px4_rate_flu,
        } + rate_noise;
        let thrust = self.held_speed.map(|w| self.propulsion.thrust(w));
        let (m, at) = (&mut self.measurement, MEASUREMENT);
        m[at.p.range()].copy_from_slice(position.as_slice());
        m[at.q.range()].copy_from_slice(&[attitude.w, attitude.i, attitude.j, attitude.k]);
        m[at.v.range()].copy_from_slice(velocity.as_slice());
        m[at.w.range()].copy_from_slice(rate.as_slice());
        m[at.f_esc.range()].copy_from_slice(thrust.as_slice());
        m[at.i_rate.range()].copy_from_slice(snapshot.integrator_flu.as_slice());
    }

    /// Overwrites the channels the faults make unavailable in the sample just published at `now_s`.
    fn inject_faults(&mut self, now_s: f64) {
        let (m, at) = (&mut self.measurement, MEASUREMENT);
        if self.faults.rpm_lost_from_s.is_some_and(|t| now_s >= t) {
            m[at.f_esc.range()].fill(f64::NAN);
        }
        if !self.faults.integrator_published {
            m[at.i_rate.range()].fill(f64::NAN);
        }
        let times = &self.faults.nan_sample_times_s;
        let first_due = self.next_nan_sample;
        while times.get(self.next_nan_sample).is_some_and(|t| now_s >= *t) {
            self.next_nan_sample += 1;
        }
        if self.next_nan_sample > first_due {
            m[at.p.range()].fill(f64::NAN);
            m[at.v.range()].fill(f64::NAN);
        }
    }

    /// The latest published measurement.
    pub(crate) fn measurement(&self) -> &[f64; NMEAS] {
        &self.measurement
    }

    /// The physics time the latest measurement shows (ns): its publication time minus the latency.
    pub(crate) fn measured_at_ns(&self) -> u64 {
        self.measured_at_ns
    }
}

/// One standard normal sample.
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}
