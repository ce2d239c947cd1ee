//! The lol model's open-loop prediction of the body rates for a rate command.

use super::super::CliError;
use crate::models::{lol::Lol, Model};

/// `Model::step` of the lol model integrated from a measured state with
/// `u = [t_c, w_c]`, its default (the paper's NMPC) parameters.
pub(super) struct LolPrediction {
    params: Vec<f64>,
    state: Vec<f64>,
    next: Vec<f64>,
    rates_at: usize,
    throttle: f64,
}

impl LolPrediction {
    /// Starts from a measurement (see `models::NMEAS`); `thrust_n` is the
    /// collective thrust the plant's throttle command holds.
    pub(super) fn new(measurement: &[f64], thrust_n: f64) -> Result<Self, CliError> {
        let params = Lol::PARAM_DEFAULTS.to_vec();
        let f_max = Lol::PARAM_NAMES
            .iter()
            .position(|n| *n == "f_max")
            .map(|i| params[i])
            .ok_or("the lol model has no parameter f_max")?;
        let rates_at = Lol::STATE_GROUPS
            .iter()
            .find(|g| g.name == "w")
            .ok_or("the lol model has no state group w")?
            .start;
        let mut state = vec![0.0; Lol::NX];
        Lol::state_from_measurement(measurement, &params, &mut state)?;
        // The model's t_c is a normalised rotor speed: collective thrust = 4 f_max t_c^2.
        let throttle = (thrust_n / (4.0 * f_max)).sqrt();
        Ok(Self {
            params,
            next: state.clone(),
            state,
            rates_at,
            throttle,
        })
    }

    /// Predicted body rates now (FLU, rad/s).
    pub(super) fn rates(&self) -> [f64; 3] {
        let w = &self.state[self.rates_at..self.rates_at + 3];
        [w[0], w[1], w[2]]
    }

    /// Advances the prediction by `dt` under the rate command `command` (FLU, rad/s).
    pub(super) fn step(&mut self, command: [f64; 3], dt: f64) -> Result<(), CliError> {
        let u = [self.throttle, command[0], command[1], command[2]];
        Lol::step(&self.state, &u, &self.params, dt, &mut self.next)?;
        std::mem::swap(&mut self.state, &mut self.next);
        Ok(())
    }
}
