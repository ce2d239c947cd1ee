//! Propulsion of one rotor: ESC map, first-order motor lag, thrust law.
//!
//! Rotor speeds are normalised: `w = 1` gives `max_thrust_n`.

use super::config::PropulsionConfig;

/// ESC, motor and propeller of the vehicle (all four rotors alike).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    max_thrust: f64,
    esc_idle: f64,
    esc_gain: f64,
    tau_up: f64,
    tau_down: f64,
}

impl Propulsion {
    /// From the `[propulsion]` section of a validated configuration.
    pub fn new(config: &PropulsionConfig) -> Self {
        Self {
            max_thrust: config.max_thrust_n,
            esc_idle: config.esc_idle,
            esc_gain: config.esc_gain,
            tau_up: config.motor_tau_up_s,
            tau_down: config.motor_tau_down_s,
        }
    }

    /// Rotor speed reference of the armed ESC for a mixer output `u` in [0, 1]:
    /// `w_ref = esc_idle + esc_gain * u`.
    pub fn speed_reference(&self, u: f64) -> f64 {
        self.esc_idle + self.esc_gain * u
    }

    /// Mixer output that makes the ESC command speed `w_ref` (inverse of [`Self::speed_reference`]).
    pub fn esc_input(&self, w_ref: f64) -> f64 {
        (w_ref - self.esc_idle) / self.esc_gain
    }

    /// Thrust of one rotor at normalised speed `w`: `max_thrust * w |w|` (N).
    pub fn thrust(&self, w: f64) -> f64 {
        self.max_thrust * w * w.abs()
    }

    /// Normalised speed that gives `thrust` (N) in steady state (`thrust >= 0`).
    pub fn speed_for_thrust(&self, thrust: f64) -> f64 {
        (thrust / self.max_thrust).sqrt()
    }

    /// First-order motor lag: `dw/dt = (w_ref - w) / tau`, with `tau_up` when
    /// speeding up and `tau_down` when slowing down.
    pub fn speed_rate(&self, w: f64, w_ref: f64) -> f64 {
        let tau = if w_ref > w {
            self.tau_up
        } else {
            self.tau_down
        };
        (w_ref - w) / tau
    }
}
