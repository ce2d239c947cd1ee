//! The lol model's low-level parameters read off the plant instead of fitted:
//! PX4's own rate gains (P, I, D, times K) and the torque gains that carry
//! one unit of PX4's normalised torque through the plant's ESC, thrust law
//! and arms into the model's rotor speeds and arms.
//!
//! One unit of PX4 torque on an axis moves every plant rotor's normalised
//! speed by `esc_gain G` (ESC map `w = esc_idle + esc_gain u`); with the
//! thrust laws `f = F_p w^2` (plant) and `f = F_m r^2` (model) the same
//! rotor thrust has `r = sqrt(F_p / F_m) w`, so the model's speeds move by
//! `esc_gain sqrt(F_p / F_m) G`. The model's rigid body turns those thrusts
//! into torque with its own arms (and yaw arm), so the gain that gives the
//! model the plant's torque is that factor times the plant's arm over the
//! model's: roll uses the y offsets, pitch the x offsets, yaw the reaction
//! torque arm. The motor time constant is the mean of the plant's up and
//! down lags.

use crate::models::lol::{self, Lol};
use crate::models::Model;
use crate::sim::VehicleConfig;


/// The lol parameters (names of `Lol::PARAM_NAMES`) that put PX4's rate
/// loop of `vehicle` into the model whose other parameters are `params`.
pub fn px4_mapped_overrides(vehicle: &VehicleConfig, params: &[f64]) -> Result<Vec<(&'static str, f64)>, String> {
    if params.len() != Lol::NP {
        return Err(format!("lol parameters: found {} values, expected {}", params.len(), Lol::NP));
    }
    let [f_max, arm_x, arm_y, kappa] = [lol::PARAM_F_MAX, lol::PARAM_ARM_X, lol::PARAM_ARM_Y, lol::PARAM_KAPPA].map(|i| params[i]);
    let propulsion = &vehicle.propulsion;
    let rotors = vehicle.rotors.len().max(1) as f64;
    let mean_abs = |axis: usize| vehicle.rotors.iter().map(|r| r.position_m[axis].abs()).sum::<f64>() / rotors;
    let speed_gain = propulsion.esc_gain * (propulsion.max_thrust_n / f_max).sqrt();
    let torque_gains = [
        speed_gain * mean_abs(1) / arm_y,
        speed_gain * mean_abs(0) / arm_x,
        speed_gain * propulsion.yaw_moment_arm_m / kappa,
    ];
    if torque_gains.iter().any(|g| !(g.is_finite() && *g > 0.0)) {
        return Err(format!(
            "PX4-mapped torque gains {torque_gains:?}: expected finite positive values (model arms {arm_x}, {arm_y} m, kappa {kappa} m, f_max {f_max} N)"
        ));
    }
    let px4 = &vehicle.px4;
    let mut overrides = Vec::with_capacity(13);
    let name = |index: usize| Lol::PARAM_NAMES[index];
    for (axis, gains, torque_gain) in [(0, &px4.roll, torque_gains[0]), (1, &px4.pitch, torque_gains[1]), (2, &px4.yaw, torque_gains[2])] {
        overrides.extend([
            (name(RATE_P[axis]), gains.k * gains.p),
            (name(RATE_I[axis]), gains.k * gains.i),
            (name(RATE_D[axis]), gains.k * gains.d),
            (name(TORQUE_GAIN[axis]), torque_gain),
        ]);
    }
    overrides.push((name(lol::PARAM_K_MOT), 0.5 * (propulsion.motor_tau_up_s + propulsion.motor_tau_down_s)));
    Ok(overrides)
}

/// lol's rate-loop P, I and D gains and torque gains, by axis (x, y, z).
const RATE_P: [usize; 3] = [lol::PARAM_KP_X, lol::PARAM_KP_Y, lol::PARAM_KP_Z];
const RATE_I: [usize; 3] = [lol::PARAM_KI_X, lol::PARAM_KI_Y, lol::PARAM_KI_Z];
const RATE_D: [usize; 3] = [lol::PARAM_KD_X, lol::PARAM_KD_Y, lol::PARAM_KD_Z];
const TORQUE_GAIN: [usize; 3] = [lol::PARAM_TORQUE_GAIN_X, lol::PARAM_TORQUE_GAIN_Y, lol::PARAM_TORQUE_GAIN_Z];
