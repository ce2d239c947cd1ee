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

use super::prediction::lol_param_index;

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
    for (axis, gains, torque_gain) in [("x", &px4.roll, torque_gains[0]), ("y", &px4.pitch, torque_gains[1]), ("z", &px4.yaw, torque_gains[2])] {
        overrides.extend([
            (name("kp", axis)?, gains.k * gains.p),
            (name("ki", axis)?, gains.k * gains.i),
            (name("kd", axis)?, gains.k * gains.d),
            (name("torque_gain", axis)?, torque_gain),
        ]);
    }
    overrides.push(("k_mot", 0.5 * (propulsion.motor_tau_up_s + propulsion.motor_tau_down_s)));
    Ok(overrides)
}

/// `<prefix>_<axis>` as one of the model's parameter names.
fn name(prefix: &str, axis: &str) -> Result<&'static str, String> {
    let wanted = format!("{prefix}_{axis}");
    lol_param_index(&wanted).map(|i| Lol::PARAM_NAMES[i])
}
