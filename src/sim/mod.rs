//! The closed-loop simulator: a 6-DoF quadrotor plant richer than every NMPC
//! model (real rotor positions, rotor drag with its torques, asymmetric
//! first-order motors behind an ESC map with idle) flown by PX4 v1.13.3's
//! low-level controller as PX4 computes it (gyro filters, rate PID with
//! anti-windup, airmode mixer, PWM output; in f32, matched against PX4's own
//! outputs), and the sensors an NMPC reads.
//!
//! Start from [`VehicleConfig::paper`] (or a `config/vehicle/*.toml` file),
//! build a [`Simulator`] from a [`VehicleState`], then alternate
//! [`Simulator::set_command`], [`Simulator::advance`] and [`Simulator::measurement`].

mod alpha_filter;
mod butterworth;
mod config;
mod config_check;
pub(crate) mod config_lines;
mod error;
mod faults;
mod gyro_filter;
mod low_level;
mod mixer;
mod propulsion;
mod pwm;
mod rate_control;
mod schedule;
mod sensing;
mod simulator;
mod state;
mod throttle;
mod vehicle;
mod wind;

pub use alpha_filter::AlphaFilter;
pub use butterworth::Butterworth2;
pub use config::{
    AxisGains, BodyRateSource, BodyConfig, PropulsionConfig, Px4Config, RotorConfig, SensingConfig,
    SimulationConfig, Spin, VehicleConfig,
};
pub use error::{ConfigError, SimError};
pub use faults::{DropoutSpec, Faults};
pub use low_level::{LowLevelController, Px4Cycle};
pub use mixer::{Airmode, Mixer, MixerStatus};
pub use propulsion::Propulsion;
pub use pwm::PwmOutput;
pub use rate_control::{RateController, Saturation, I_ATTENUATION_RAD_S};
pub use simulator::Simulator;
pub use state::VehicleState;
pub use throttle::ThrottleModel;
pub use vehicle::Vehicle;
pub use wind::GustSpec;
