//! The true state of the simulated vehicle.

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::config::VehicleConfig;
use super::throttle::ThrottleModel;

/// Full plant state: rigid body (world ENU, body FLU) and the four rotor speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Position of the centre of mass, world ENU (m).
    pub position: Vector3<f64>,
    /// Attitude, body FLU to world ENU.
    pub attitude: UnitQuaternion<f64>,
    /// Velocity of the centre of mass, world ENU (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity, body FLU (rad/s).
    pub body_rate: Vector3<f64>,
    /// Normalised rotor speeds, PX4 motor order m1..m4.
    pub rotor_speed: Vector4<f64>,
}

impl VehicleState {
    /// At rest at `position` with heading `yaw` (rad), rotors spinning at the
    /// speed that holds the vehicle's weight.
    pub fn hover(config: &VehicleConfig, position: Vector3<f64>, yaw: f64) -> Self {
        let weight = config.body.mass_kg * config.simulation.gravity_m_s2;
        let per_rotor = weight / config.rotors.len() as f64;
        let speed = (per_rotor / config.propulsion.max_thrust_n).sqrt();
        Self {
            position,
            attitude: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            velocity: Vector3::zeros(),
            body_rate: Vector3::zeros(),
            rotor_speed: Vector4::repeat(speed),
        }
    }

    /// Collective throttle that holds the weight of the vehicle (its throttle model at `m g`).
    pub fn hover_throttle(config: &VehicleConfig) -> f64 {
        ThrottleModel::new(config).throttle(config.body.mass_kg * config.simulation.gravity_m_s2)
    }

    /// Velocity in the body frame, FLU (m/s).
    pub fn body_velocity(&self) -> Vector3<f64> {
        self.attitude.inverse_transform_vector(&self.velocity)
    }
}
