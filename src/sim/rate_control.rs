//! PX4 1.13 multicopter rate controller (`RateControl` + the gyro filtering
//! of `VehicleAngularVelocity`), per axis in PX4's FRD body frame:
//!
//! ```text
//! torque = K P e + I - K D dw_f/dt + FF w_sp,        e = w_sp - w_f
//! I <- clamp(I + i_factor K Ii e dt, +-INT_LIM),    i_factor = max(0, 1 - (e / e_att)^2)
//! ```
//!
//! `w_f` is the gyro through a 2nd-order Butterworth (IMU_GYRO_CUTOFF);
//! `dw_f/dt` is the difference quotient of the raw gyro through another one
//! (IMU_DGYRO_CUTOFF). The integrator runs after the output is formed, and
//! not in a direction the mixer reports saturated. PX4 holds `K Ii` in its
//! integral gain, so `I` is the integral of `K Ii e` (normalised torque).

use nalgebra::Vector3;

use super::butterworth::Butterworth2;
use super::config::{AxisGains, Px4Config};
use super::mixer::Saturation;

/// The rate controller state and gains.
#[derive(Debug, Clone)]
pub struct RateController {
    gain_p: Vector3<f64>,
    gain_i: Vector3<f64>,
    gain_d: Vector3<f64>,
    gain_ff: Vector3<f64>,
    int_lim: Vector3<f64>,
    i_attenuation: f64,
    dt: f64,
    gyro_filter: [Butterworth2; 3],
    dgyro_filter: [Butterworth2; 3],
    previous_raw: Vector3<f64>,
    integrator: Vector3<f64>,
    saturation: Saturation,
}

impl RateController {
    /// A controller at rest at the body rate `gyro` (FRD, rad/s), integrator zero.
    pub fn new(config: &Px4Config, gyro: Vector3<f64>) -> Self {
        let axes: [&AxisGains; 3] = [&config.roll, &config.pitch, &config.yaw];
        let gain = |pick: fn(&AxisGains) -> f64| Vector3::from_fn(|i, _| pick(axes[i]));
        let rate = config.rate_loop_hz;
        let mut controller = Self {
            gain_p: gain(|g| g.k * g.p),
            gain_i: gain(|g| g.k * g.i),
            gain_d: gain(|g| g.k * g.d),
            gain_ff: gain(|g| g.ff),
            int_lim: gain(|g| g.int_lim),
            i_attenuation: config.i_attenuation_rad_s,
            dt: 1.0 / rate,
            gyro_filter: [Butterworth2::new(rate, config.gyro_cutoff_hz); 3],
            dgyro_filter: [Butterworth2::new(rate, config.dgyro_cutoff_hz); 3],
            previous_raw: gyro,
            integrator: Vector3::zeros(),
            saturation: Saturation::default(),
        };
        for axis in 0..3 {
            controller.gyro_filter[axis].reset(gyro[axis]);
            controller.dgyro_filter[axis].reset(0.0);
        }
        controller
    }

    /// One loop iteration: filters the gyro sample, returns the normalised
    /// torque (FRD) for the rate setpoint `setpoint` (FRD, rad/s), then
    /// updates the integrator.
    pub fn update(&mut self, gyro: Vector3<f64>, setpoint: Vector3<f64>) -> Vector3<f64> {
        let mut rate = Vector3::zeros();
        let mut acceleration = Vector3::zeros();
        for axis in 0..3 {
            rate[axis] = self.gyro_filter[axis].apply(gyro[axis]);
            let derivative = (gyro[axis] - self.previous_raw[axis]) / self.dt;
            acceleration[axis] = self.dgyro_filter[axis].apply(derivative);
        }
        self.previous_raw = gyro;
        let error = setpoint - rate;
        let torque = self.gain_p.component_mul(&error) + self.integrator
            - self.gain_d.component_mul(&acceleration)
            + self.gain_ff.component_mul(&setpoint);
        self.update_integral(error);
        torque
    }

    fn update_integral(&mut self, mut error: Vector3<f64>) {
        for axis in 0..3 {
            if self.saturation.positive[axis] {
                error[axis] = error[axis].min(0.0);
            }
            if self.saturation.negative[axis] {
                error[axis] = error[axis].max(0.0);
            }
            let ratio = error[axis] / self.i_attenuation;
            let i_factor = (1.0 - ratio * ratio).max(0.0);
            let next = self.integrator[axis] + i_factor * self.gain_i[axis] * error[axis] * self.dt;
            if next.is_finite() {
                self.integrator[axis] = next.clamp(-self.int_lim[axis], self.int_lim[axis]);
            }
        }
    }

    /// Takes the mixer's latest saturation report (used by the next integrator update).
    pub fn set_saturation(&mut self, saturation: Saturation) {
        self.saturation = saturation;
    }

    /// The rate integrator `I` (FRD, normalised torque).
    pub fn integrator(&self) -> Vector3<f64> {
        self.integrator
    }
}
