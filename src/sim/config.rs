//! The vehicle configuration: one TOML file per vehicle (`config/vehicle/*.toml`).
//!
//! Every key is required and unknown keys are errors; values are checked
//! against their physical ranges by [`VehicleConfig::validate`] (see
//! `config_check.rs`). Units are in the key names.

use std::path::Path;

use serde::Deserialize;

use super::error::ConfigError;
use super::mixer::Airmode;

/// The shipped configuration of the paper's vehicle.
const PAPER_TOML: &str = include_str!("../../config/vehicle/paper.toml");

/// A complete vehicle: rigid body, rotors, propulsion, PX4 low-level controller, sensing.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    /// Integration settings and gravity.
    pub simulation: SimulationConfig,
    /// Mass, inertia and body drag.
    pub body: BodyConfig,
    /// The four rotors, in PX4 motor order (m1 front-right, m2 rear-left, m3 front-left, m4 rear-right).
    pub rotors: Vec<RotorConfig>,
    /// Thrust law, ESC map, motor lag, rotor drag.
    pub propulsion: PropulsionConfig,
    /// The PX4 v1.13.3 rate controller, mixer and output.
    pub px4: Px4Config,
    /// What the high-level controller measures.
    pub sensing: SensingConfig,
}

/// Integration settings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Fixed RK4 step rate of the physics (Hz, in [1000, 1e6], a whole multiple of the rate loop).
    pub physics_rate_hz: f64,
    /// Gravitational acceleration along world -z (m/s^2).
    pub gravity_m_s2: f64,
}

/// The rigid body.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// Total mass (kg).
    pub mass_kg: f64,
    /// Diagonal of the inertia about the centre of mass, FLU (kg m^2).
    pub inertia_kg_m2: [f64; 3],
    /// Linear body drag coefficients, `F_B = -diag(drag) v_B`, FLU (N s/m).
    pub drag_n_s_m: [f64; 3],
}

/// Spin direction of a rotor, seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spin {
    /// Counter-clockwise: reaction torque along body -z.
    Ccw,
    /// Clockwise: reaction torque along body +z.
    Cw,
}

impl Spin {
    /// Sign of the yaw reaction torque (FLU z) this rotor exerts on the body.
    pub fn reaction_sign(self) -> f64 {
        match self {
            Spin::Ccw => -1.0,
            Spin::Cw => 1.0,
        }
    }
}

/// One rotor.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    /// A name for messages and logs.
    pub name: String,
    /// Position of the rotor hub relative to the centre of mass, FLU (m).
    pub position_m: [f64; 3],
    /// Spin direction seen from above.
    pub spin: Spin,
}

/// Propulsion: thrust law, ESC map, motor lag, rotor drag.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropulsionConfig {
    /// Thrust of one rotor at normalised speed 1; `f = max_thrust_n * w |w|` (N).
    pub max_thrust_n: f64,
    /// Yaw reaction torque per unit thrust, `km` (m).
    pub yaw_moment_arm_m: f64,
    /// Rotor drag `-rotor_drag * |w| * v_perp` per rotor (N s/m at w = 1).
    pub rotor_drag_n_s_m: f64,
    /// Normalised speed reference at zero ESC input while armed.
    pub esc_idle: f64,
    /// Slope of the ESC map `w_ref = esc_idle + esc_gain * u`.
    pub esc_gain: f64,
    /// Motor time constant when speeding up (s).
    pub motor_tau_up_s: f64,
    /// Motor time constant when slowing down (s).
    pub motor_tau_down_s: f64,
}

/// The PX4 v1.13.3 multicopter rate controller, mixer and output.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Px4Config {
    /// Gyro, rate controller and mixer rate (Hz, from 50 to the physics rate).
    pub rate_loop_hz: f64,
    /// MC_AIRMODE (0, 1 or 2).
    pub mc_airmode: Airmode,
    /// THR_MDL_FAC in [0, 1] (0: linear thrust curve).
    pub thr_mdl_fac: f64,
    /// IMU_GYRO_CUTOFF: 2nd-order low-pass of the gyro (Hz, below half the
    /// rate loop; 0 turns the filter off, as in PX4).
    pub gyro_cutoff_hz: f64,
    /// IMU_DGYRO_CUTOFF: 1st-order low-pass of the derivative of the filtered
    /// gyro, the D term's input (Hz, below half the rate loop; 0: the raw
    /// difference quotient, as in PX4).
    pub dgyro_cutoff_hz: f64,
    /// PWM_MAIN_MIN: pulse at mixer output -1 (us, 800 to 1400; SITL 1000).
    pub pwm_min_us: u16,
    /// PWM_MAIN_MAX: pulse at mixer output +1 (us, 1600 to 2200; SITL 2000).
    pub pwm_max_us: u16,
    /// Age of an offboard command when PX4 first uses it (s, in [0, 1]).
    pub command_latency_s: f64,
    /// Roll-rate gains (MC_ROLLRATE_*).
    pub roll: AxisGains,
    /// Pitch-rate gains (MC_PITCHRATE_*).
    pub pitch: AxisGains,
    /// Yaw-rate gains (MC_YAWRATE_*).
    pub yaw: AxisGains,
}

/// Gains of one rate axis, as PX4 names them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisGains {
    /// Proportional gain (normalised torque per rad/s).
    pub p: f64,
    /// Integral gain (normalised torque per rad).
    pub i: f64,
    /// Derivative gain on the measured rate (normalised torque per rad/s^2).
    pub d: f64,
    /// Overall gain K multiplying P, I and D.
    pub k: f64,
    /// Feed-forward gain on the rate setpoint.
    pub ff: f64,
    /// Integrator limit (normalised torque).
    pub int_lim: f64,
}

/// The measurement the high-level controller receives.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensingConfig {
    /// Rate of the state samples (Hz).
    pub state_rate_hz: f64,
    /// Age of a sample when it is published (s, in [0, 1]).
    pub latency_s: f64,
    /// Position noise standard deviation, per component (m).
    pub position_noise_m: f64,
    /// Attitude noise standard deviation, per rotation component (rad).
    pub attitude_noise_rad: f64,
    /// Velocity noise standard deviation, per component (m/s).
    pub velocity_noise_m_s: f64,
    /// Body-rate noise standard deviation, per component (rad/s).
    pub rate_noise_rad_s: f64,
    /// Correlation time of the position, attitude and velocity noise (s):
    /// each is a first-order Gauss-Markov process of its standard deviation,
    /// the error of a state estimator that filters its sensors; 0 = white
    /// (independent from sample to sample).
    pub estimate_error_correlation_s: [f64; 3],
    /// Which body rate the samples carry.
    pub body_rate_source: BodyRateSource,
    /// ESC RPM telemetry rate (Hz); values are held between samples.
    pub rpm_telemetry_rate_hz: f64,
    /// Noise standard deviation of the normalised rotor-speed telemetry.
    pub rotor_speed_noise: f64,
}

/// The body rate in the state samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyRateSource {
    /// The plant's true body rate.
    True,
    /// PX4's low-passed gyro of the latest rate-loop cycle (what PX4 publishes
    /// as the vehicle's angular velocity).
    Px4Filtered,
}

impl VehicleConfig {
    /// The paper's vehicle, parsed from the shipped `config/vehicle/paper.toml`.
    pub fn paper() -> Self {
        match Self::from_toml_str(PAPER_TOML, "config/vehicle/paper.toml") {
            Ok(config) => config,
            // The shipped file is checked by the tests; reaching this is a build defect.
            Err(error) => panic!("the shipped vehicle configuration is invalid: {error}"),
        }
    }

    /// Reads, parses and validates a vehicle file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let source = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| ConfigError::io(&source, &e))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
            let line = valid.iter().filter(|&&b| b == b'\n').count() + 1;
            ConfigError::not_utf8(&source, line, e.as_bytes()[valid.len()])
        })?;
        Self::from_toml_str(&text, &source)
    }

    /// Parses and validates TOML text (a leading UTF-8 byte-order mark is
    /// accepted); `source` names the file in errors, with the line of the
    /// key at fault.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, ConfigError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let config: Self = toml::from_str(text).map_err(|e| ConfigError::parse(source, &e))?;
        config.validate().map_err(|e| e.in_file(source, text))?;
        Ok(config)
    }

    /// Physics step (s).
    pub fn physics_dt(&self) -> f64 {
        1.0 / self.simulation.physics_rate_hz
    }
}
