//! The vehicle-side throttle model: the collective throttle a high-level
//! controller sends for a collective thrust.

use super::config::VehicleConfig;
use super::propulsion::Propulsion;

/// Steady-state map between the collective throttle sent to PX4 and the total
/// thrust of four equal rotors: the exact inverse of the mixer's thrust curve
/// (THR_MDL_FAC), the ESC map and the thrust law.
///
/// For the paper's vehicle (THR_MDL_FAC = 0) it is
/// `throttle = sqrt(F / 4) / (esc_gain sqrt(max_thrust)) - esc_idle / esc_gain`
/// `= 0.26 sqrt(F/4) - 0.1765`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrottleModel {
    propulsion: Propulsion,
    thr_mdl_fac: f64,
    rotor_count: f64,
}

impl ThrottleModel {
    /// The throttle model of a vehicle.
    pub fn new(config: &VehicleConfig) -> Self {
        Self {
            propulsion: Propulsion::new(&config.propulsion),
            thr_mdl_fac: config.px4.thr_mdl_fac,
            rotor_count: config.rotors.len() as f64,
        }
    }

    /// Collective throttle for a collective thrust `thrust_n` (N, >= 0).
    ///
    /// Values outside [0, 1] mean the thrust is outside what the armed vehicle
    /// can hold (below the idle thrust, above full thrust); they are returned
    /// unclipped so the caller sees it.
    pub fn throttle(&self, thrust_n: f64) -> f64 {
        let speed = self
            .propulsion
            .speed_for_thrust(thrust_n / self.rotor_count);
        let pwm = self.propulsion.esc_input(speed);
        // PX4's thrust model: throttle = (1 - a) pwm + a pwm^2.
        (1.0 - self.thr_mdl_fac) * pwm + self.thr_mdl_fac * pwm * pwm
    }

    /// Collective thrust (N) held in steady state at a collective throttle in [0, 1].
    pub fn thrust(&self, throttle: f64) -> f64 {
        let a = self.thr_mdl_fac;
        let pwm = if a > 0.0 {
            let b = (1.0 - a) / (2.0 * a);
            -b + (b * b + throttle / a).sqrt()
        } else {
            throttle
        };
        self.rotor_count * self.propulsion.thrust(self.propulsion.speed_reference(pwm))
    }
}
