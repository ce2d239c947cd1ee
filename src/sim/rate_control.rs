//! PX4 v1.13.3's multicopter rate controller (`RateControl.cpp` 57-108), per
//! axis in PX4's FRD body frame and in f32 like PX4:
//!
//! ```text
//! torque = P e + I - D a + FF w_sp,            e = w_sp - w_f
//! I <- clamp(I + i_factor Ii e dt, +-INT_LIM),  i_factor = max(0, 1 - (e / radians(400))^2)
//! ```
//!
//! with `P`, `Ii`, `D` already multiplied by the axis gain K
//! (`MulticopterRateControl.cpp` 82-85; FF is not), `w_f` the low-passed gyro
//! and `a` its filtered derivative ([`super::gyro_filter`]). The integrator
//! runs after the output is formed, not while landed, and not in a direction
//! the mixer reported saturated on the previous cycle.

use super::config::{AxisGains, Px4Config};

/// The error at which the integrator gain attenuation reaches zero (rad/s):
/// PX4 v1.13.3 hard-codes `math::radians(400.f)` (`RateControl.cpp` 93).
pub const I_ATTENUATION_RAD_S: f32 = 400.0 * (std::f32::consts::PI / 180.0);

/// The anti-windup flags the rate controller receives, per axis (FRD).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturation {
    /// A positive change of this axis' torque would deepen a saturation.
    pub positive: [bool; 3],
    /// A negative change of this axis' torque would deepen a saturation.
    pub negative: [bool; 3],
}

/// The rate controller state and gains.
#[derive(Debug, Clone)]
pub struct RateController {
    gain_p: [f32; 3],
    gain_i: [f32; 3],
    gain_d: [f32; 3],
    gain_ff: [f32; 3],
    int_lim: [f32; 3],
    integrator: [f32; 3],
    saturation: Saturation,
}

impl RateController {
    /// The controller of `config` with its integrator at zero.
    pub fn new(config: &Px4Config) -> Self {
        let axes: [&AxisGains; 3] = [&config.roll, &config.pitch, &config.yaw];
        let gain = |pick: fn(&AxisGains) -> f64| axes.map(|g| pick(g) as f32);
        let k = gain(|g| g.k);
        let times = |x: [f32; 3]| [k[0] * x[0], k[1] * x[1], k[2] * x[2]];
        Self {
            gain_p: times(gain(|g| g.p)),
            gain_i: times(gain(|g| g.i)),
            gain_d: times(gain(|g| g.d)),
            gain_ff: gain(|g| g.ff),
            int_lim: gain(|g| g.int_lim),
            integrator: [0.0; 3],
            saturation: Saturation::default(),
        }
    }

    /// One iteration: the normalised torque (FRD) for the filtered rate
    /// `rate`, the setpoint `setpoint` and the filtered rate derivative
    /// `angular_acceleration`; then, unless `landed`, the integrator update
    /// over `dt` seconds.
    pub fn update(
        &mut self,
        rate: [f32; 3],
        setpoint: [f32; 3],
        angular_acceleration: [f32; 3],
        dt: f32,
        landed: bool,
    ) -> [f32; 3] {
        let error = [0, 1, 2].map(|i| setpoint[i] - rate[i]);
        let torque = [0, 1, 2].map(|i| {
            self.gain_p[i] * error[i] + self.integrator[i]
                - self.gain_d[i] * angular_acceleration[i]
                + self.gain_ff[i] * setpoint[i]
        });
        if !landed {
            self.update_integral(error, dt);
        }
        torque
    }

    fn update_integral(&mut self, mut error: [f32; 3], dt: f32) {
        for axis in 0..3 {
            if self.saturation.positive[axis] {
                error[axis] = error[axis].min(0.0);
            }
            if self.saturation.negative[axis] {
                error[axis] = error[axis].max(0.0);
            }
            let ratio = error[axis] / I_ATTENUATION_RAD_S;
            let i_factor = (1.0 - ratio * ratio).max(0.0);
            let next = self.integrator[axis] + i_factor * self.gain_i[axis] * error[axis] * dt;
            if next.is_finite() {
                self.integrator[axis] = next.clamp(-self.int_lim[axis], self.int_lim[axis]);
            }
        }
    }

    /// Takes the anti-windup flags for the following integrator updates.
    pub fn set_saturation(&mut self, saturation: Saturation) {
        self.saturation = saturation;
    }

    /// Sets the integrator to zero (PX4 does this on every cycle while disarmed).
    pub fn reset_integral(&mut self) {
        self.integrator = [0.0; 3];
    }

    /// The rate integrator `I` (FRD, normalised torque).
    pub fn integrator(&self) -> [f32; 3] {
        self.integrator
    }
}
