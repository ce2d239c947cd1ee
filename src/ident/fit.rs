//! The fitted low-level parameters of the lol model and the prediction error
//! they leave on a set of recordings.

use super::excitation::Recording;
use super::prediction::LolPrediction;
use crate::models::lol::{self, Lol};
use crate::models::Model;

/// The lol parameters the identification fits. `f_max` is held: with
/// `t_c = sqrt(T / (4 f_max))` the predicted rotor speeds scale as
/// `1 / sqrt(f_max)` and the thrusts `f_max r^2` do not depend on it once the
/// gains are rescaled by `sqrt(f_max)`, so responses cannot identify it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowLevelParams {
    /// Rate P gain, roll and pitch (kp_x = kp_y).
    pub kp_xy: f64,
    /// Rate P gain, yaw.
    pub kp_z: f64,
    /// Rate I gain, roll and pitch (ki_x = ki_y).
    pub ki_xy: f64,
    /// Rate I gain, yaw.
    pub ki_z: f64,
    /// Rotor speed time constant (s).
    pub k_mot: f64,
    /// Thrust per rotor at normalised speed 1 (N), held during the fit.
    pub f_max: f64,
}

/// Names of the fitted parameters as `LowLevelParams::to_vector` orders them.
pub const FITTED_NAMES: [&str; 5] = ["kp_xy", "kp_z", "ki_xy", "ki_z", "k_mot"];

impl LowLevelParams {
    /// The lol model's defaults (the paper's NMPC values).
    pub fn paper() -> Self {
        let get = |index: usize| Lol::PARAM_DEFAULTS[index];
        Self {
            kp_xy: get(lol::PARAM_KP_X),
            kp_z: get(lol::PARAM_KP_Z),
            ki_xy: get(lol::PARAM_KI_X),
            ki_z: get(lol::PARAM_KI_Z),
            k_mot: get(lol::PARAM_K_MOT),
            f_max: get(lol::PARAM_F_MAX),
        }
    }

    /// The fitted parameters as a vector (see [`FITTED_NAMES`]).
    pub fn to_vector(&self) -> [f64; 5] {
        [self.kp_xy, self.kp_z, self.ki_xy, self.ki_z, self.k_mot]
    }

    /// The fitted parameters from a vector (see [`FITTED_NAMES`]), `f_max` from `self`.
    pub fn with_vector(&self, v: &[f64; 5]) -> Self {
        Self {
            kp_xy: v[0],
            kp_z: v[1],
            ki_xy: v[2],
            ki_z: v[3],
            k_mot: v[4],
            f_max: self.f_max,
        }
    }

    /// The lol parameters these set, by index (kp_x and kp_y both, ...).
    fn indexed(&self) -> [(usize, f64); 8] {
        [
            (lol::PARAM_KP_X, self.kp_xy),
            (lol::PARAM_KP_Y, self.kp_xy),
            (lol::PARAM_KP_Z, self.kp_z),
            (lol::PARAM_KI_X, self.ki_xy),
            (lol::PARAM_KI_Y, self.ki_xy),
            (lol::PARAM_KI_Z, self.ki_z),
            (lol::PARAM_K_MOT, self.k_mot),
            (lol::PARAM_F_MAX, self.f_max),
        ]
    }

    /// Overrides as lol parameter names and values (kp_x and kp_y both set, ...),
    /// for a tuning file.
    pub fn overrides(&self) -> [(&'static str, f64); 8] {
        self.indexed().map(|(index, value)| (Lol::PARAM_NAMES[index], value))
    }

    /// The full lol parameter vector: defaults with these parameters applied.
    pub fn model_params(&self) -> Vec<f64> {
        let mut params = Lol::PARAM_DEFAULTS.to_vec();
        for (index, value) in self.indexed() {
            params[index] = value;
        }
        params
    }
}

/// The lol model's open-loop prediction of one recording: body rates and
/// rotor thrusts at the end of every interval.
pub fn predict(
    recording: &Recording,
    params: &[f64],
) -> Result<(Vec<[f64; 3]>, Vec<[f64; 4]>), String> {
    let mut model = LolPrediction::new(
        &recording.measurement,
        recording.excitation.thrust_n,
        params,
    )?;
    let (mut rates, mut thrusts) = (Vec::new(), Vec::new());
    for command in &recording.commands {
        model.step(*command, super::excitation::SAMPLE_DT)?;
        rates.push(model.rates());
        thrusts.push(model.rotor_thrusts(*command)?);
    }
    Ok((rates, thrusts))
}

/// Mean squared prediction error over `recordings`: body-rate errors in units
/// of each experiment's command magnitude and rotor-thrust errors in units of
/// its mean rotor thrust, every component weighted equally. Infinite when the
/// prediction is not finite (an unstable parameter set).
pub fn fit_error(recordings: &[Recording], params: &LowLevelParams) -> Result<f64, String> {
    prediction_error(recordings, &params.model_params())
}

/// [`fit_error`] of a full lol parameter vector (`Lol::PARAM_NAMES` order).
pub fn prediction_error(recordings: &[Recording], model_params: &[f64]) -> Result<f64, String> {
    let (mut sum, mut count) = (0.0, 0usize);
    for recording in recordings {
        let (rates, thrusts) = predict(recording, model_params)?;
        let rate_scale = recording.excitation.magnitude.abs();
        let thrust_scale = recording.excitation.thrust_n / 4.0;
        for k in 0..rates.len() {
            for i in 0..3 {
                sum += ((rates[k][i] - recording.rates[k][i]) / rate_scale).powi(2);
            }
            for i in 0..4 {
                sum += ((thrusts[k][i] - recording.thrusts[k][i]) / thrust_scale).powi(2);
            }
            count += 7;
        }
    }
    let mean = sum / count.max(1) as f64;
    Ok(if mean.is_finite() {
        mean
    } else {
        f64::INFINITY
    })
}
