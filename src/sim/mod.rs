//! The closed-loop simulator: a 6-DoF quadrotor plant richer than every NMPC
//! model (real rotor positions, rotor drag with its torques, asymmetric
//! first-order motors behind an ESC map with idle) flown by a faithful PX4
//! 1.13 low-level controller (filtered rate PID with anti-windup, airmode
//! mixer), and the sensors an NMPC reads.
//!
//! Start from [`VehicleConfig::paper`] (or a `config/vehicle/*.toml` file),
//! build a [`Simulator`] from a [`VehicleState`], then alternate
//! [`Simulator::set_command`], [`Simulator::advance`] and [`Simulator::measurement`].

mod butterworth;
mod config;
mod config_check;
pub(crate) mod config_lines;
mod error;
mod faults;
mod low_level;
mod mixer;
mod propulsion;
mod rate_control;
mod schedule;
mod sensing;
mod simulator;
mod state;
mod throttle;
mod vehicle;
mod wind;

pub use butterworth::Butterworth2;
pub use config::{
    AxisGains, BodyConfig, PropulsionConfig, Px4Config, RotorConfig, SensingConfig,
    SimulationConfig, Spin, VehicleConfig,
};
pub use error::{ConfigError, SimError};
pub use faults::{DropoutSpec, Faults};
pub use low_level::LowLevelController;
pub use mixer::{Airmode, Mixer, Saturation};
pub use propulsion::Propulsion;
pub use rate_control::RateController;
pub use simulator::Simulator;
pub use state::VehicleState;
pub use throttle::ThrottleModel;
pub use vehicle::Vehicle;
pub use wind::GustSpec;
