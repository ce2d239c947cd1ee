//! The PX4 side of the vehicle: the offboard command (collective throttle,
//! body rates in FLU) through PX4 v1.13.3's gyro filters, rate controller,
//! mixer and PWM output to the four ESC inputs, in PX4's order and in f32 like
//! PX4 (the glue of `MulticopterRateControl.cpp` 131-255). This is the one
//! place where FLU meets PX4's FRD, and f64 meets PX4's f32.
//!
//! Why f32: PX4 computes all of it in single precision, and two of its steps
//! are discontinuous (the PWM truncation to whole microseconds, the
//! saturation thresholds of the mixer), so an f64 replica differs from PX4
//! by whole PWM steps and flipped anti-windup flags wherever a value lies
//! within round-off of a threshold. In f32 with PX4's operation order it
//! reproduces PX4's own outputs bit for bit (tests/sim_px4_golden.rs).

use nalgebra::Vector3;

use super::config::VehicleConfig;
use super::gyro_filter::GyroFilter;
use super::mixer::{Mixer, MixerStatus};
use super::pwm::{PwmOutput, DISARMED_US};
use super::rate_control::{RateController, Saturation};

/// FLU <-> FRD for body vectors (rates, torques, integrators): an involution.
pub(crate) fn flip_flu_frd(v: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// The shortest and longest rate-controller step PX4 accepts (s, `MulticopterRateControl.cpp` 134).
const MIN_DT_S: f32 = 0.000125;
const MAX_DT_S: f32 = 0.02;

/// Everything one PX4 cycle computed, in PX4's FRD frame and units.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Px4Cycle {
    /// The low-passed gyro (rad/s).
    pub rate: [f32; 3],
    /// The D term's input: the filtered derivative of the low-passed gyro (rad/s^2).
    pub angular_acceleration: [f32; 3],
    /// The normalised torque sent to the mixer (actuator_controls 0..2).
    pub torque: [f32; 3],
    /// The rate integrator after this cycle's update (normalised torque).
    pub integrator: [f32; 3],
    /// The mixer outputs in [-1, 1].
    pub mix: [f32; 4],
    /// The PWM pulses (us).
    pub pwm_us: [u16; 4],
    /// The ESC inputs in [0, 1] (what SITL sends the simulator).
    pub esc: [f32; 4],
    /// The mixer's saturation status.
    pub status: MixerStatus,
}

/// PX4 v1.13.3's multicopter rate control, mixing and output, as one unit.
#[derive(Debug, Clone)]
pub struct LowLevelController {
    gyro: GyroFilter,
    rate: RateController,
    mixer: Mixer,
    pwm: PwmOutput,
    last_run_us: Option<u64>,
    period_us: u64,
    armed: bool,
    landed: bool,
    previous_status: Option<MixerStatus>,
    cycle: Px4Cycle,
}

impl LowLevelController {
    /// Armed, in flight, its filters in the steady state of the body rate
    /// `gyro_flu` (rad/s), integrators zero.
    pub fn new(config: &VehicleConfig, gyro_flu: Vector3<f64>) -> Self {
        let frd = flip_flu_frd(gyro_flu);
        Self::new_frd(config, [frd.x as f32, frd.y as f32, frd.z as f32])
    }

    /// As [`Self::new`], the body rate given in FRD as PX4 reads it.
    pub fn new_frd(config: &VehicleConfig, gyro_frd: [f32; 3]) -> Self {
        let px4 = &config.px4;
        let rate_hz = px4.rate_loop_hz as f32;
        Self {
            gyro: GyroFilter::new(
                rate_hz,
                px4.gyro_cutoff_hz as f32,
                px4.dgyro_cutoff_hz as f32,
                gyro_frd,
            ),
            rate: RateController::new(px4),
            mixer: Mixer::new(config),
            pwm: PwmOutput::new(px4.pwm_min_us, px4.pwm_max_us),
            last_run_us: None,
            period_us: (1e6 / px4.rate_loop_hz).round() as u64,
            armed: true,
            landed: false,
            previous_status: None,
            cycle: Px4Cycle::default(),
        }
    }

    /// One cycle on the gyro sample taken at `timestamp_us`, in the plant's
    /// terms: gyro and rate setpoint in FLU (rad/s), collective throttle;
    /// returns the ESC inputs in [0, 1].
    pub fn update(
        &mut self,
        timestamp_us: u64,
        gyro_flu: Vector3<f64>,
        rates_flu: Vector3<f64>,
        throttle: f64,
    ) -> [f64; 4] {
        let to_f32 = |v: Vector3<f64>| {
            let frd = flip_flu_frd(v);
            [frd.x as f32, frd.y as f32, frd.z as f32]
        };
        self.update_frd(timestamp_us, to_f32(gyro_flu), to_f32(rates_flu), throttle as f32);
        self.outputs()
    }

    /// One cycle as PX4 runs it, in FRD: a gyro sample (rad/s) taken at
    /// `timestamp_us`, the rate setpoint (rad/s; a non-finite component is
    /// replaced by the measured rate) and the collective thrust (non-finite:
    /// 0). A non-finite gyro sample is dropped, as PX4 does, and the
    /// previous cycle stands.
    pub fn update_frd(
        &mut self,
        timestamp_us: u64,
        gyro: [f32; 3],
        setpoint: [f32; 3],
        thrust: f32,
    ) -> &Px4Cycle {
        if !gyro.iter().all(|g| g.is_finite()) {
            return &self.cycle;
        }
        let filtered = self.gyro.apply(timestamp_us, gyro);
        let elapsed_us = match self.last_run_us {
            Some(last) if last <= timestamp_us => timestamp_us - last,
            _ => self.period_us,
        };
        self.last_run_us = Some(timestamp_us);
        let dt = (elapsed_us as f32 * 1e-6).clamp(MIN_DT_S, MAX_DT_S);
        let setpoint = [0, 1, 2].map(|i| {
            if setpoint[i].is_finite() {
                setpoint[i]
            } else {
                filtered.rate[i]
            }
        });
        if !self.armed {
            self.rate.reset_integral();
        }
        if let Some(status) = self.previous_status {
            self.rate.set_saturation(status.anti_windup());
        }
        let torque = self
            .rate
            .update(filtered.rate, setpoint, filtered.angular_acceleration, dt, self.landed)
            .map(|t| if t.is_finite() { t } else { 0.0 });
        let thrust = if thrust.is_finite() { thrust } else { 0.0 };
        let (mix, status) = self.mixer.mix(torque, thrust);
        let pwm_us = if self.armed {
            mix.map(|m| self.pwm.pulse_us(m))
        } else {
            [DISARMED_US; 4]
        };
        self.previous_status = Some(status);
        self.cycle = Px4Cycle {
            rate: filtered.rate,
            angular_acceleration: filtered.angular_acceleration,
            torque,
            integrator: self.rate.integrator(),
            mix,
            pwm_us,
            esc: pwm_us.map(PwmOutput::esc_input),
            status,
        };
        &self.cycle
    }

    /// Arms or disarms: while disarmed the integrator is reset every cycle
    /// and the outputs are the disarmed pulse (ESC input 0).
    pub fn set_armed(&mut self, armed: bool) {
        self.armed = armed;
    }

    /// Whether PX4's land detector reports the vehicle (maybe) landed: the
    /// integrator then holds.
    pub fn set_landed(&mut self, landed: bool) {
        self.landed = landed;
    }

    /// Whether the outputs are armed.
    pub fn armed(&self) -> bool {
        self.armed
    }

    /// The rate integrator `I`, in FLU (normalised torque).
    pub fn integrator_flu(&self) -> Vector3<f64> {
        let [x, y, z] = self.rate.integrator().map(f64::from);
        flip_flu_frd(Vector3::new(x, y, z))
    }

    /// PX4's low-passed gyro of the latest cycle, in FLU (rad/s).
    pub fn filtered_rate_flu(&self) -> Vector3<f64> {
        let [x, y, z] = self.cycle.rate.map(f64::from);
        flip_flu_frd(Vector3::new(x, y, z))
    }

    /// The latest ESC inputs in [0, 1] (PX4 motor order).
    pub fn outputs(&self) -> [f64; 4] {
        self.cycle.esc.map(f64::from)
    }

    /// The anti-windup flags the rate controller takes on the next cycle (FRD axes).
    pub fn saturation(&self) -> Saturation {
        self.cycle.status.anti_windup()
    }

    /// Everything the latest cycle computed.
    pub fn cycle(&self) -> &Px4Cycle {
        &self.cycle
    }
}
