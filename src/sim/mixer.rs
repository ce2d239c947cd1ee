//! PX4 v1.13.3's `MultirotorMixer` for quad_x (`src/lib/mixer/MultirotorMixer/
//! MultirotorMixer.cpp`): airmode desaturation, THR_MDL_FAC, the map to
//! [-1, 1] and the saturation status the rate controller's anti-windup reads.
//! Works in PX4's FRD body frame and in f32, in PX4's operation order, so the
//! outputs and flags are PX4's bit for bit.
//!
//! As in PX4, only clipping at the lower end is flagged per axis (airmode 0:
//! roll, pitch and yaw; airmode 1: yaw; airmode 2: nothing), since the upper
//! end is always resolved by reducing thrust. Output slew-rate limiting
//! (MOT_SLEW_MAX, 0 by default) is not modelled.

use serde::Deserialize;

use super::config::VehicleConfig;
use super::rate_control::Saturation;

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

/// The roll and pitch scale of PX4's normalised quad_x table: 1/sqrt(2) as
/// `px_generate_mixers.py` prints it (`{:9f}`, six decimals) into the
/// generated header PX4 compiles.
const ROLL_PITCH_SCALE: f32 = 0.707107;

/// Upper output limit while yaw gives way (`MultirotorMixer.cpp` 306).
const YAW_HEADROOM: f32 = 1.15;

/// One mixer row: per unit roll, pitch, yaw (FRD) and thrust.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    roll: f32,
    pitch: f32,
    yaw: f32,
    thrust: f32,
}

/// PX4's `saturation_status` bit field (`MultirotorMixer.hpp` 152-167).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MixerStatus(u16);

impl MixerStatus {
    const VALID: u16 = 1 << 0;
    const MOTOR_POS: u16 = 1 << 1;
    const MOTOR_NEG: u16 = 1 << 2;
    /// roll_pos is bit 3, roll_neg bit 4; pitch 5, 6; yaw 7, 8.
    const AXIS_POS: [u16; 3] = [1 << 3, 1 << 5, 1 << 7];
    const AXIS_NEG: [u16; 3] = [1 << 4, 1 << 6, 1 << 8];
    /// thrust_pos is bit 9; thrust_neg (bit 10) needs upper clipping, which
    /// only slew-rate limiting (not modelled) raises.
    const THRUST_POS: u16 = 1 << 9;

    /// The raw bits, as PX4's `saturation_status.value`.
    pub fn bits(self) -> u16 {
        self.0
    }

    /// Every per-axis flag the mixer raised (both directions may be set).
    pub fn axes(self) -> Saturation {
        Saturation {
            positive: Self::AXIS_POS.map(|b| self.0 & b != 0),
            negative: Self::AXIS_NEG.map(|b| self.0 & b != 0),
        }
    }

    /// What the rate controller receives on the next cycle: at most one
    /// direction per axis, positive first (`mixer_module.cpp` 1036-1061 turn
    /// the flags into a signed unallocated torque, `MulticopterRateControl.cpp`
    /// 222-238 turn its sign back into flags).
    pub fn anti_windup(self) -> Saturation {
        let axes = self.axes();
        Saturation {
            positive: axes.positive,
            negative: [0, 1, 2].map(|i| axes.negative[i] && !axes.positive[i]),
        }
    }

    fn set(&mut self, bit: u16) {
        self.0 |= bit;
    }
}

/// The quad_x mixer.
#[derive(Debug, Clone, PartialEq)]
pub struct Mixer {
    rows: [Row; 4],
    airmode: Airmode,
    thrust_factor: f32,
}

impl Mixer {
    /// PX4's normalised `4x` table for the vehicle's rotors: roll and pitch
    /// scales of +-0.707107 by quadrant, yaw +-1 by spin, thrust 1.
    pub fn new(config: &VehicleConfig) -> Self {
        let h = ROLL_PITCH_SCALE;
        let row = |i: usize| {
            let rotor = &config.rotors[i];
            let [x, y_flu, _] = rotor.position_m;
            Row {
                // FRD: +roll lowers the right side (y_frd > 0), +pitch raises the front.
                roll: if -y_flu > 0.0 { -h } else { h },
                pitch: if x > 0.0 { h } else { -h },
                // FRD +yaw is clockwise seen from above: the reaction of a ccw rotor.
                yaw: -rotor.spin.reaction_sign() as f32,
                thrust: 1.0,
            }
        };
        Self {
            rows: [row(0), row(1), row(2), row(3)],
            airmode: config.px4.mc_airmode,
            thrust_factor: config.px4.thr_mdl_fac as f32,
        }
    }

    /// Mixes normalised torques (FRD; constrained to [-1, 1] as PX4 does) and
    /// a collective thrust (constrained to [0, 1]) into PX4's motor outputs
    /// in [-1, 1] and the saturation status.
    pub fn mix(&self, torque: [f32; 3], thrust: f32) -> ([f32; 4], MixerStatus) {
        let [roll, pitch, yaw] = torque.map(|t| constrain(t, -1.0, 1.0));
        let thrust = constrain(thrust, 0.0, 1.0);
        let mut status = MixerStatus::default();
        let column = |pick: fn(&Row) -> f32| self.rows.map(|r| pick(&r));
        let thrust_dir = column(|r| r.thrust);
        let with_yaw = self.airmode == Airmode::RollPitchYaw;
        let mut out = self.rows.map(|r| {
            if with_yaw {
                roll * r.roll + pitch * r.pitch + yaw * r.yaw + thrust * r.thrust
            } else {
                roll * r.roll + pitch * r.pitch + thrust * r.thrust
            }
        });
        match self.airmode {
            Airmode::RollPitch => {
                minimize_saturation(&thrust_dir, &mut out, &mut status, 0.0, 1.0, false);
                self.mix_yaw(yaw, &mut out, &mut status);
            }
            Airmode::RollPitchYaw => {
                minimize_saturation(&thrust_dir, &mut out, &mut status, 0.0, 1.0, false);
                minimize_saturation(&column(|r| r.yaw), &mut out, &mut status, 0.0, 1.0, false);
            }
            Airmode::Disabled => {
                minimize_saturation(&thrust_dir, &mut out, &mut status, 0.0, 1.0, true);
                minimize_saturation(&column(|r| r.roll), &mut out, &mut status, 0.0, 1.0, false);
                minimize_saturation(&column(|r| r.pitch), &mut out, &mut status, 0.0, 1.0, false);
                self.mix_yaw(yaw, &mut out, &mut status);
            }
        }
        for (i, u) in out.iter_mut().enumerate() {
            *u = constrain(2.0 * self.thrust_curve(*u) - 1.0, -1.0, 1.0);
            if *u < -0.99 {
                self.flag_low_clipping(i, &mut status);
            }
        }
        status.set(MixerStatus::VALID);
        (out, status)
    }

    /// Adds yaw, lets yaw give way (headroom up to 1.15), then reduces thrust only.
    fn mix_yaw(&self, yaw: f32, out: &mut [f32; 4], status: &mut MixerStatus) {
        let yaw_dir = self.rows.map(|r| r.yaw);
        for (u, d) in out.iter_mut().zip(yaw_dir) {
            *u += yaw * d;
        }
        minimize_saturation(&yaw_dir, out, status, 0.0, YAW_HEADROOM, false);
        minimize_saturation(&self.rows.map(|r| r.thrust), out, status, 0.0, 1.0, true);
    }

    /// THR_MDL_FAC `a`: the PWM that gives a thrust `u` under
    /// `(1 - a) pwm + a pwm^2`, in PX4's own form (`MultirotorMixer.cpp` 353-357).
    fn thrust_curve(&self, u: f32) -> f32 {
        let a = self.thrust_factor;
        if a > 0.0 {
            -(1.0 - a) / (2.0 * a)
                + ((1.0 - a) * (1.0 - a) / (4.0 * a * a) + if u < 0.0 { 0.0 } else { u / a })
                    .sqrt()
        } else {
            u
        }
    }

    /// `update_saturation_status` for a motor below -0.99: roll/pitch (and
    /// yaw, and thrust_pos) with airmode disabled, yaw only with airmode
    /// roll/pitch; nothing with airmode 2.
    fn flag_low_clipping(&self, motor: usize, status: &mut MixerStatus) {
        let row = &self.rows[motor];
        let flag = |status: &mut MixerStatus, axis: usize, scale: f32| {
            // A motor at its lower limit: a change of the sign of -scale deepens the saturation.
            if scale > 0.0 {
                status.set(MixerStatus::AXIS_NEG[axis]);
            } else if scale < 0.0 {
                status.set(MixerStatus::AXIS_POS[axis]);
            }
        };
        if self.airmode == Airmode::Disabled {
            flag(status, 0, row.roll);
            flag(status, 1, row.pitch);
            status.set(MixerStatus::THRUST_POS);
        }
        if self.airmode != Airmode::RollPitchYaw {
            flag(status, 2, row.yaw);
        }
    }
}

/// PX4's `math::constrain`.
fn constrain(value: f32, lower: f32, upper: f32) -> f32 {
    if value < lower {
        lower
    } else if value > upper {
        upper
    } else {
        value
    }
}

/// PX4's `compute_desaturation_gain`: `k_min + k_max` over the motors outside
/// [lower, upper]; raises motor_neg / motor_pos for them.
fn desaturation_gain(
    dir: &[f32; 4],
    out: &[f32; 4],
    status: &mut MixerStatus,
    lower: f32,
    upper: f32,
) -> f32 {
    let (mut k_min, mut k_max) = (0.0f32, 0.0f32);
    for (&d, &u) in dir.iter().zip(out) {
        if d.abs() < f32::EPSILON {
            continue;
        }
        let mut include = |k: f32| {
            if k < k_min {
                k_min = k;
            }
            if k > k_max {
                k_max = k;
            }
        };
        if u < lower {
            include((lower - u) / d);
            status.set(MixerStatus::MOTOR_NEG);
        }
        if u > upper {
            include((upper - u) / d);
            status.set(MixerStatus::MOTOR_POS);
        }
    }
    k_min + k_max
}

/// PX4's `minimize_saturation`: `u += k v`, then `u += 0.5 k' v` with the gain
/// recomputed; with `reduce_only` nothing happens when the first gain is positive.
fn minimize_saturation(
    dir: &[f32; 4],
    out: &mut [f32; 4],
    status: &mut MixerStatus,
    lower: f32,
    upper: f32,
    reduce_only: bool,
) {
    let k1 = desaturation_gain(dir, out, status, lower, upper);
    if reduce_only && k1 > 0.0 {
        return;
    }
    for (u, d) in out.iter_mut().zip(dir) {
        *u += k1 * d;
    }
    let k2 = 0.5 * desaturation_gain(dir, out, status, lower, upper);
    for (u, d) in out.iter_mut().zip(dir) {
        *u += k2 * d;
    }
}
