//! The lol model's open-loop prediction for a rate command: its
//! `Model::step` integrated from a measured state with `u = [t_c, w_c]`.

use crate::models::lol::{self, Lol};
use crate::models::{Model, NROTORS};

/// Index of the parameter `name` of the lol model, or an error naming it.
pub fn lol_param_index(name: &str) -> Result<usize, String> {
    Lol::PARAM_NAMES
        .iter()
        .position(|n| *n == name)
        .ok_or_else(|| {
            format!(
                "the lol model has no parameter `{name}` (it has {})",
                Lol::PARAM_NAMES.join(", ")
            )
        })
}

/// The lol model integrated open loop from a measured state.
pub struct LolPrediction {
    params: Vec<f64>,
    state: Vec<f64>,
    next: Vec<f64>,
    throttle: f64,
}

impl LolPrediction {
    /// Starts from a measurement (see `models::NMEAS`) with the lol parameters
    /// `params` (`Lol::PARAM_NAMES` order); `thrust_n` is the collective thrust
    /// the plant's throttle command holds, sent as `t_c = sqrt(T / (4 f_max))`
    /// (the model's collective thrust is `4 f_max t_c^2`).
    pub fn new(measurement: &[f64], thrust_n: f64, params: &[f64]) -> Result<Self, String> {
        let f_max = *params.get(lol::PARAM_F_MAX).ok_or_else(|| format!("lol parameters: found {} values, expected {}", params.len(), Lol::NP))?;
        let mut state = vec![0.0; Lol::NX];
        Lol::state_from_measurement(measurement, params, &mut state).map_err(|e| e.to_string())?;
        Ok(Self {
            params: params.to_vec(),
            next: state.clone(),
            state,
            throttle: (thrust_n / (4.0 * f_max)).sqrt(),
        })
    }

    /// Predicted body rates now (FLU, rad/s).
    pub fn rates(&self) -> [f64; 3] {
        let w = &self.state[lol::GROUP_W];
        [w[0], w[1], w[2]]
    }

    /// Predicted rotor thrusts now (N, declared rotor order) under `command`.
    pub fn rotor_thrusts(&self, command: [f64; 3]) -> Result<[f64; NROTORS], String> {
        let mut f = [0.0; NROTORS];
        Lol::rotor_thrusts(&self.state, &self.input(command), &self.params, &mut f)
            .map_err(|e| e.to_string())?;
        Ok(f)
    }

    /// Advances the prediction by `dt` under the rate command `command` (FLU, rad/s).
    pub fn step(&mut self, command: [f64; 3], dt: f64) -> Result<(), String> {
        Lol::step(
            &self.state,
            &self.input(command),
            &self.params,
            dt,
            &mut self.next,
        )
        .map_err(|e| e.to_string())?;
        std::mem::swap(&mut self.state, &mut self.next);
        Ok(())
    }

    fn input(&self, command: [f64; 3]) -> [f64; 4] {
        [self.throttle, command[0], command[1], command[2]]
    }
}
