//! Range checks of a parsed [`VehicleConfig`]: every physical quantity must
//! lie in its physical range, and the loop rates must fit together.

use super::config::{AxisGains, Spin, VehicleConfig};
use super::error::ConfigError;

/// PX4 quad_x: quadrant signs (x, y in FLU) and spin of m1..m4.
const PX4_QUAD_X: [(f64, f64, Spin, &str); 4] = [
    (1.0, -1.0, Spin::Ccw, "front-right"),
    (-1.0, 1.0, Spin::Ccw, "rear-left"),
    (1.0, 1.0, Spin::Cw, "front-left"),
    (-1.0, -1.0, Spin::Cw, "rear-right"),
];

/// The accepted physics step rates (Hz).
const MIN_PHYSICS_RATE_HZ: f64 = 1000.0;
const MAX_PHYSICS_RATE_HZ: f64 = 1e6;

/// The slowest PX4 rate loop (Hz): PX4 runs it at 250 Hz or more; below
/// the 100 Hz NMPC rate it could not follow the commands.
const MIN_RATE_LOOP_HZ: f64 = 50.0;

/// The longest measurement and command latency (s): the sensing keeps one
/// snapshot per physics step of it.
const MAX_LATENCY_S: f64 = 1.0;

/// PX4's ranges of PWM_MAIN_MIN and PWM_MAIN_MAX (us).
const PWM_MIN_RANGE_US: (u16, u16) = (800, 1400);
const PWM_MAX_RANGE_US: (u16, u16) = (1600, 2200);

/// A filter cutoff: 0 (off) or in (0, nyquist).
fn cutoff(key: &str, value: f64, nyquist: f64) -> Result<(), ConfigError> {
    if value == 0.0 || (value > 0.0 && value < nyquist) {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            value,
            &format!("0 (filter off) or a value in (0, {nyquist}) (below half px4.rate_loop_hz)"),
        ))
    }
}

/// Requires `value > 0` (and finite).
fn positive(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "a finite value > 0"))
    }
}

/// Requires `value >= 0` (and finite).
fn non_negative(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "a finite value >= 0"))
    }
}

/// Requires `lower <= value <= upper`.
fn within<T: PartialOrd + std::fmt::Display>(
    key: &str,
    value: T,
    lower: T,
    upper: T,
) -> Result<(), ConfigError> {
    if value >= lower && value <= upper {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            value,
            &format!("a value in [{lower}, {upper}]"),
        ))
    }
}

/// Requires `numerator / denominator` to be a whole number.
fn whole_ratio(key: &str, numerator: f64, denominator: f64, what: &str) -> Result<(), ConfigError> {
    let ratio = numerator / denominator;
    if ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-9 * ratio {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            numerator,
            &format!("a whole multiple of {what} = {denominator}"),
        ))
    }
}

fn check_gains(axis: &str, gains: &AxisGains) -> Result<(), ConfigError> {
    non_negative(&format!("px4.{axis}.p"), gains.p)?;
    non_negative(&format!("px4.{axis}.i"), gains.i)?;
    non_negative(&format!("px4.{axis}.d"), gains.d)?;
    positive(&format!("px4.{axis}.k"), gains.k)?;
    non_negative(&format!("px4.{axis}.ff"), gains.ff)?;
    non_negative(&format!("px4.{axis}.int_lim"), gains.int_lim)
}

fn check_rotors(config: &VehicleConfig) -> Result<(), ConfigError> {
    if config.rotors.len() != PX4_QUAD_X.len() {
        return Err(ConfigError::invalid(
            "rotors",
            config.rotors.len(),
            "4 [[rotors]] tables (quad x)",
        ));
    }
    for (index, (rotor, (sx, sy, spin, place))) in config.rotors.iter().zip(PX4_QUAD_X).enumerate()
    {
        let key = format!("rotors[{index}].position_m");
        let [x, y, z] = rotor.position_m;
        if !(x.is_finite() && y.is_finite() && z.is_finite()) || x * sx <= 0.0 || y * sy <= 0.0 {
            let found = format!("{:?}", rotor.position_m);
            return Err(ConfigError::invalid(
                &key,
                found,
                &format!("m{} {place} in PX4's quad_x order", index + 1),
            ));
        }
        if rotor.spin != spin {
            let found = format!("{:?}", rotor.spin).to_lowercase();
            let expected =
                format!("{:?} for m{} {place} (PX4 quad_x)", spin, index + 1).to_lowercase();
            return Err(ConfigError::invalid(
                &format!("rotors[{index}].spin"),
                found,
                &expected,
            ));
        }
    }
    Ok(())
}

impl VehicleConfig {
    /// Checks every value against its physical range; the error names the key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let sim = &self.simulation;
        // Above 1 MHz the step would be under a microsecond, and the physics
        // clock counts whole nanoseconds.
        within(
            "simulation.physics_rate_hz",
            sim.physics_rate_hz,
            MIN_PHYSICS_RATE_HZ,
            MAX_PHYSICS_RATE_HZ,
        )?;
        positive("simulation.gravity_m_s2", sim.gravity_m_s2)?;

        positive("body.mass_kg", self.body.mass_kg)?;
        for (i, &j) in self.body.inertia_kg_m2.iter().enumerate() {
            positive(&format!("body.inertia_kg_m2[{i}]"), j)?;
        }
        for (i, &d) in self.body.drag_n_s_m.iter().enumerate() {
            non_negative(&format!("body.drag_n_s_m[{i}]"), d)?;
        }
        check_rotors(self)?;

        let prop = &self.propulsion;
        positive("propulsion.max_thrust_n", prop.max_thrust_n)?;
        non_negative("propulsion.yaw_moment_arm_m", prop.yaw_moment_arm_m)?;
        non_negative("propulsion.rotor_drag_n_s_m", prop.rotor_drag_n_s_m)?;
        within("propulsion.esc_idle", prop.esc_idle, 0.0, 1.0)?;
        positive("propulsion.esc_gain", prop.esc_gain)?;
        within(
            "propulsion.esc_gain",
            prop.esc_gain,
            0.0,
            1.0 - prop.esc_idle,
        )?;
        positive("propulsion.motor_tau_up_s", prop.motor_tau_up_s)?;
        positive("propulsion.motor_tau_down_s", prop.motor_tau_down_s)?;

        let px4 = &self.px4;
        within(
            "px4.rate_loop_hz",
            px4.rate_loop_hz,
            MIN_RATE_LOOP_HZ,
            sim.physics_rate_hz,
        )?;
        whole_ratio(
            "simulation.physics_rate_hz",
            sim.physics_rate_hz,
            px4.rate_loop_hz,
            "px4.rate_loop_hz",
        )?;
        within("px4.thr_mdl_fac", px4.thr_mdl_fac, 0.0, 1.0)?;
        let nyquist = 0.5 * px4.rate_loop_hz;
        cutoff("px4.gyro_cutoff_hz", px4.gyro_cutoff_hz, nyquist)?;
        cutoff("px4.dgyro_cutoff_hz", px4.dgyro_cutoff_hz, nyquist)?;
        within("px4.pwm_min_us", px4.pwm_min_us, PWM_MIN_RANGE_US.0, PWM_MIN_RANGE_US.1)?;
        within("px4.pwm_max_us", px4.pwm_max_us, PWM_MAX_RANGE_US.0, PWM_MAX_RANGE_US.1)?;
        within("px4.command_latency_s", px4.command_latency_s, 0.0, MAX_LATENCY_S)?;
        check_gains("roll", &px4.roll)?;
        check_gains("pitch", &px4.pitch)?;
        check_gains("yaw", &px4.yaw)?;

        let sensing = &self.sensing;
        positive("sensing.state_rate_hz", sensing.state_rate_hz)?;
        within(
            "sensing.state_rate_hz",
            sensing.state_rate_hz,
            0.0,
            sim.physics_rate_hz,
        )?;
        within("sensing.latency_s", sensing.latency_s, 0.0, MAX_LATENCY_S)?;
        non_negative("sensing.position_noise_m", sensing.position_noise_m)?;
        non_negative("sensing.attitude_noise_rad", sensing.attitude_noise_rad)?;
        non_negative("sensing.velocity_noise_m_s", sensing.velocity_noise_m_s)?;
        non_negative("sensing.rate_noise_rad_s", sensing.rate_noise_rad_s)?;
        positive(
            "sensing.rpm_telemetry_rate_hz",
            sensing.rpm_telemetry_rate_hz,
        )?;
        within(
            "sensing.rpm_telemetry_rate_hz",
            sensing.rpm_telemetry_rate_hz,
            0.0,
            sim.physics_rate_hz,
        )?;
        non_negative("sensing.rotor_speed_noise", sensing.rotor_speed_noise)
    }
}
