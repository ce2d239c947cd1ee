//! The PX4 side of the vehicle: the offboard command (collective throttle,
//! body rates in FLU) through the rate controller and the mixer to the four
//! motor outputs. This is the one place where FLU meets PX4's FRD.

use nalgebra::Vector3;

use super::config::VehicleConfig;
use super::mixer::{Mixer, Saturation};
use super::rate_control::RateController;

/// FLU <-> FRD for body vectors (rates, torques, integrators): an involution.
pub(crate) fn flip_flu_frd(v: Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// PX4 1.13's multicopter rate control and mixing, as one unit.
#[derive(Debug, Clone)]
pub struct LowLevelController {
    rate: RateController,
    mixer: Mixer,
    outputs: [f64; 4],
    saturation: Saturation,
}

impl LowLevelController {
    /// At rest at the body rate `gyro_flu` (rad/s), integrators zero.
    pub fn new(config: &VehicleConfig, gyro_flu: Vector3<f64>) -> Self {
        Self {
            rate: RateController::new(&config.px4, flip_flu_frd(gyro_flu)),
            mixer: Mixer::new(config),
            outputs: [0.0; 4],
            saturation: Saturation::default(),
        }
    }

    /// One rate-loop iteration: gyro sample and rate setpoint in FLU (rad/s),
    /// collective throttle in [0, 1]; returns the motor outputs in [0, 1].
    pub fn update(
        &mut self,
        gyro_flu: Vector3<f64>,
        rates_flu: Vector3<f64>,
        throttle: f64,
    ) -> [f64; 4] {
        let torque = self
            .rate
            .update(flip_flu_frd(gyro_flu), flip_flu_frd(rates_flu));
        let (outputs, saturation) = self.mixer.mix(torque.into(), throttle);
        self.rate.set_saturation(saturation);
        self.outputs = outputs;
        self.saturation = saturation;
        outputs
    }

    /// The rate integrator `I`, in FLU (normalised torque).
    pub fn integrator_flu(&self) -> Vector3<f64> {
        flip_flu_frd(self.rate.integrator())
    }

    /// The latest motor outputs in [0, 1] (PX4 motor order).
    pub fn outputs(&self) -> [f64; 4] {
        self.outputs
    }

    /// The mixer's latest saturation report (FRD axes, as PX4 keeps it).
    pub fn saturation(&self) -> Saturation {
        self.saturation
    }
}
