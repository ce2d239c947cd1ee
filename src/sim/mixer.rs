//! PX4 1.13 `MultirotorMixer` for quad_x: airmode desaturation, THR_MDL_FAC,
//! output clipping and the saturation flags the rate controller's
//! anti-windup reads. Works in PX4's FRD body frame, in f64 (PX4: f32).
//!
//! As in PX4, only clipping at the lower end is flagged (airmode 0: roll,
//! pitch and yaw; airmode 1: yaw; airmode 2: nothing), since the upper end is
//! always resolved by reducing thrust. Output slew-rate limiting
//! (MOT_SLEW_MAX, 0 by default) is not modelled.

use serde::Deserialize;

use super::config::VehicleConfig;

/// MC_AIRMODE: how the mixer desaturates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(try_from = "i64")]
pub enum Airmode {
    /// 0: thrust may only be reduced; roll, then pitch, then yaw give way.
    Disabled,
    /// 1: thrust shifts both ways for roll/pitch; yaw mixed separately.
    RollPitch,
    /// 2: all axes mixed, thrust shifts both ways, then yaw gives way.
    RollPitchYaw,
}

impl TryFrom<i64> for Airmode {
    type Error = String;
    fn try_from(value: i64) -> Result<Self, String> {
        match value {
            0 => Ok(Airmode::Disabled),
            1 => Ok(Airmode::RollPitch),
            2 => Ok(Airmode::RollPitchYaw),
            _ => Err(format!("MC_AIRMODE {value}: expected 0, 1 or 2")),
        }
    }
}

/// One mixer row: per unit roll, pitch, yaw (FRD) and thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    roll: f64,
    pitch: f64,
    yaw: f64,
    thrust: f64,
}

/// Per-axis saturation reported to the rate controller (roll, pitch, yaw; FRD).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Saturation {
    /// A positive change of this axis' torque would deepen a saturation.
    pub positive: [bool; 3],
    /// A negative change of this axis' torque would deepen a saturation.
    pub negative: [bool; 3],
}

/// The quad_x mixer.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer {
    rows: [Row; 4],
    airmode: Airmode,
    thrust_factor: f64,
}

/// Direction of a desaturation: one component per motor.
type Direction = [f64; 4];

impl Mixer {
    /// PX4's normalised `4x` table for the vehicle's rotors: roll and pitch
    /// scales of +-1/sqrt(2) by quadrant, yaw +-1 by spin, thrust 1.
    pub fn new(config: &VehicleConfig) -> Self {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let row = |i: usize| {
            let rotor = &config.rotors[i];
            let [x, y_flu, _] = rotor.position_m;
            Row {
                // FRD: +roll lowers the right side (y_frd > 0), +pitch raises the front.
                roll: if -y_flu > 0.0 { -h } else { h },
                pitch: if x > 0.0 { h } else { -h },
                // FRD +yaw is clockwise seen from above: the reaction of a ccw rotor.
                yaw: -rotor.spin.reaction_sign(),
                thrust: 1.0,
            }
        };
        Self {
            rows: [row(0), row(1), row(2), row(3)],
            airmode: config.px4.mc_airmode,
            thrust_factor: config.px4.thr_mdl_fac,
        }
    }

    /// Mixes normalised torques (FRD; clamped to [-1, 1] as PX4 does) and a
    /// collective thrust (clamped to [0, 1]) into motor outputs in [0, 1].
    pub fn mix(&self, torque: [f64; 3], thrust: f64) -> ([f64; 4], Saturation) {
        let [roll, pitch, yaw] = torque.map(|t| t.clamp(-1.0, 1.0));
        let thrust = thrust.clamp(0.0, 1.0);
        let column = |pick: fn(&Row) -> f64| self.rows.map(|r| pick(&r));
        let (thrust_dir, roll_dir, pitch_dir, yaw_dir) = (
            column(|r| r.thrust),
            column(|r| r.roll),
            column(|r| r.pitch),
            column(|r| r.yaw),
        );
        let mix = |with_yaw: bool| {
            self.rows.map(|r| {
                roll * r.roll
                    + pitch * r.pitch
                    + thrust * r.thrust
                    + if with_yaw { yaw * r.yaw } else { 0.0 }
            })
        };
        let mut out;
        match self.airmode {
            Airmode::RollPitch => {
                out = mix(false);
                minimize_saturation(&thrust_dir, &mut out, 0.0, 1.0, false);
                self.mix_yaw(yaw, &mut out);
            }
            Airmode::RollPitchYaw => {
                out = mix(true);
                minimize_saturation(&thrust_dir, &mut out, 0.0, 1.0, false);
                minimize_saturation(&yaw_dir, &mut out, 0.0, 1.0, false);
            }
            Airmode::Disabled => {
                out = mix(false);
                minimize_saturation(&thrust_dir, &mut out, 0.0, 1.0, true);
                minimize_saturation(&roll_dir, &mut out, 0.0, 1.0, false);
                minimize_saturation(&pitch_dir, &mut out, 0.0, 1.0, false);
                self.mix_yaw(yaw, &mut out);
            }
        }
        let mut saturation = Saturation::default();
        for (i, u) in out.iter_mut().enumerate() {
            *u = self.thrust_curve(*u);
            // PX4 maps to [-1, 1] and flags low clipping below -0.99, i.e. u < 0.005.
            let clipped_low = 2.0 * *u - 1.0 < -0.99;
            self.flag_low_clipping(i, clipped_low, &mut saturation);
            *u = u.clamp(0.0, 1.0);
        }
        (out, saturation)
    }

    /// Adds yaw, lets yaw give way (headroom up to 1.15), then reduces thrust only.
    fn mix_yaw(&self, yaw: f64, out: &mut [f64; 4]) {
        let yaw_dir = self.rows.map(|r| r.yaw);
        for (u, d) in out.iter_mut().zip(yaw_dir) {
            *u += yaw * d;
        }
        minimize_saturation(&yaw_dir, out, 0.0, 1.15, false);
        minimize_saturation(&self.rows.map(|r| r.thrust), out, 0.0, 1.0, true);
    }

    /// THR_MDL_FAC: the PWM that gives a thrust `u` under `(1 - a) pwm + a pwm^2`.
    fn thrust_curve(&self, u: f64) -> f64 {
        let a = self.thrust_factor;
        if a > 0.0 {
            let b = (1.0 - a) / (2.0 * a);
            -b + (b * b + if u < 0.0 { 0.0 } else { u / a }).sqrt()
        } else {
            u
        }
    }

    /// PX4 flags static clipping only at the low end: roll/pitch (and yaw)
    /// with airmode disabled, yaw only with airmode roll/pitch; otherwise
    /// thrust is shifted and the integrators may keep running.
    fn flag_low_clipping(&self, motor: usize, clipped: bool, saturation: &mut Saturation) {
        if !clipped {
            return;
        }
        let row = &self.rows[motor];
        let mut flag = |axis: usize, scale: f64| {
            // A motor at its lower limit: a change of the sign of -scale deepens the saturation.
            if scale > 0.0 {
                saturation.negative[axis] = true;
            } else if scale < 0.0 {
                saturation.positive[axis] = true;
            }
        };
        if self.airmode == Airmode::Disabled {
            flag(0, row.roll);
            flag(1, row.pitch);
        }
        if self.airmode != Airmode::RollPitchYaw {
            flag(2, row.yaw);
        }
    }
}

/// PX4's `compute_desaturation_gain`: `k_min + k_max` over the motors outside [lower, upper].
fn desaturation_gain(dir: &Direction, out: &[f64; 4], lower: f64, upper: f64) -> f64 {
    let (mut k_min, mut k_max) = (0.0f64, 0.0f64);
    for (&d, &u) in dir.iter().zip(out) {
        if d.abs() < f64::from(f32::EPSILON) {
            continue;
        }
        for limit in [(u < lower).then_some(lower), (u > upper).then_some(upper)]
            .into_iter()
            .flatten()
        {
            let k = (limit - u) / d;
            k_min = k_min.min(k);
            k_max = k_max.max(k);
        }
    }
    k_min + k_max
}

/// PX4's `minimize_saturation`: `u += k v`, then `u += 0.5 k' v` with the gain recomputed;
/// with `reduce_only` nothing happens when the first gain is positive.
fn minimize_saturation(
    dir: &Direction,
    out: &mut [f64; 4],
    lower: f64,
    upper: f64,
    reduce_only: bool,
) {
    let k1 = desaturation_gain(dir, out, lower, upper);
    if reduce_only && k1 > 0.0 {
        return;
    }
    for (u, d) in out.iter_mut().zip(dir) {
        *u += k1 * d;
    }
    let k2 = 0.5 * desaturation_gain(dir, out, lower, upper);
    for (u, d) in out.iter_mut().zip(dir) {
        *u += k2 * d;
    }
}
