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

/// The longest correlation time of the estimate error (s): a state
/// estimator whose error stays for longer than a minute is not tracking.
const MAX_CORRELATION_S: f64 = 60.0;

/// PX4's ranges of PWM_MAIN_MIN and PWM_MAIN_MAX (us).
const PWM_MIN_RANGE_US: (u16, u16) = (800, 1400);
const PWM_MAX_RANGE_US: (u16, u16) = (1600, 2200);

/// A filter cutoff: 0 (off) or in (0, nyquist).
fn cutoff(key: &str, value: f64, nyquist: f64) -> Result<(), ConfigError> {
    if value == 0.0 || (value >= MIN_FILTER_CUTOFF_HZ && value < nyquist) {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            value,
            &format!("0 (filter off) or a value in [{MIN_FILTER_CUTOFF_HZ}, {nyquist}) (below half px4.rate_loop_hz)"),
        ))
    }
}

/// The lowest cutoff of the rate loop's gyro filters (Hz): below it the
/// filter delays the measured rate by more than 0.2 s (a second-order
/// Butterworth's group delay at DC is sqrt(2) / (2 pi f_c)), so the rate
/// loop it feeds cannot hold any multicopter upright; the filter is not a
/// setting but a broken vehicle file.
const MIN_FILTER_CUTOFF_HZ: f64 = 1.0;

/// The farthest a rotor hub may sit from the centre of mass, per axis (m).
const MAX_ROTOR_OFFSET_M: f64 = 5.0;

/// Requires `value > 0` (and finite).
fn positive(key: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::invalid(key, value, "a finite value > 0"))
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

/// PX4's rate gains within twice PX4 1.13's own parameter limits
/// (MC_ROLLRATE_P <= 0.5, D <= 0.01, K in [0.01, 5]); the integrator limit
/// is a normalised torque (at most 1).
fn check_gains(axis: &str, gains: &AxisGains) -> Result<(), ConfigError> {
    within(&format!("px4.{axis}.p"), gains.p, 0.0, 1.0)?;
    within(&format!("px4.{axis}.i"), gains.i, 0.0, 2.0)?;
    within(&format!("px4.{axis}.d"), gains.d, 0.0, 0.05)?;
    within(&format!("px4.{axis}.k"), gains.k, 0.01, 5.0)?;
    within(&format!("px4.{axis}.ff"), gains.ff, 0.0, 2.0)?;
    within(&format!("px4.{axis}.int_lim"), gains.int_lim, 0.0, 1.0)
}

/// The four rotors at full ESC input must lift the vehicle's weight.
fn check_lift(config: &VehicleConfig) -> Result<(), ConfigError> {
    let prop = &config.propulsion;
    let full_speed = prop.esc_idle + prop.esc_gain;
    let lift = config.rotors.len() as f64 * prop.max_thrust_n * full_speed * full_speed;
    let weight = config.body.mass_kg * config.simulation.gravity_m_s2;
    if lift > weight {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            "propulsion.max_thrust_n",
            prop.max_thrust_n,
            &format!(
                "rotors that lift the weight body.mass_kg * simulation.gravity_m_s2 = {weight} N \
                 (their full thrust is {lift} N)"
            ),
        ))
    }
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
        let reach = [x, y, z].iter().all(|v| v.abs() <= MAX_ROTOR_OFFSET_M);
        if !(x.is_finite() && y.is_finite() && z.is_finite()) || !reach || x * sx <= 0.0 || y * sy <= 0.0 {
            let found = format!("{:?}", rotor.position_m);
            return Err(ConfigError::invalid(
                &key,
                found,
                &format!("m{} {place} in PX4's quad_x order, within {MAX_ROTOR_OFFSET_M} m of the centre of mass", index + 1),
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
    /// Checks every value against its physical range (the ranges the
    /// comments of `config/vehicle/*.toml` state); the error names the key.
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
        within("simulation.gravity_m_s2", sim.gravity_m_s2, 0.1, 30.0)?;

        // A 10 g micro quadrotor to a 100 kg heavy-lift one.
        within("body.mass_kg", self.body.mass_kg, 0.01, 100.0)?;
        for (i, &j) in self.body.inertia_kg_m2.iter().enumerate() {
            within(&format!("body.inertia_kg_m2[{i}]"), j, 1e-6, 100.0)?;
        }
        for (i, &d) in self.body.drag_n_s_m.iter().enumerate() {
            within(&format!("body.drag_n_s_m[{i}]"), d, 0.0, 100.0)?;
        }
        check_rotors(self)?;

        let prop = &self.propulsion;
        within("propulsion.max_thrust_n", prop.max_thrust_n, 0.01, 1000.0)?;
        within("propulsion.yaw_moment_arm_m", prop.yaw_moment_arm_m, 0.0, 1.0)?;
        within("propulsion.rotor_drag_n_s_m", prop.rotor_drag_n_s_m, 0.0, 10.0)?;
        within("propulsion.esc_idle", prop.esc_idle, 0.0, 1.0)?;
        positive("propulsion.esc_gain", prop.esc_gain)?;
        within(
            "propulsion.esc_gain",
            prop.esc_gain,
            0.0,
            1.0 - prop.esc_idle,
        )?;
        // No motor spins up or down in under a millisecond.
        within("propulsion.motor_tau_up_s", prop.motor_tau_up_s, 1e-3, 1.0)?;
        within("propulsion.motor_tau_down_s", prop.motor_tau_down_s, 1e-3, 1.0)?;
        check_lift(self)?;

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
        within(
            "sensing.state_rate_hz",
            sensing.state_rate_hz,
            1.0,
            sim.physics_rate_hz,
        )?;
        within("sensing.latency_s", sensing.latency_s, 0.0, MAX_LATENCY_S)?;
        within("sensing.position_noise_m", sensing.position_noise_m, 0.0, 1.0)?;
        within("sensing.attitude_noise_rad", sensing.attitude_noise_rad, 0.0, 0.5)?;
        within("sensing.velocity_noise_m_s", sensing.velocity_noise_m_s, 0.0, 10.0)?;
        within("sensing.rate_noise_rad_s", sensing.rate_noise_rad_s, 0.0, 10.0)?;
        for (i, &tau) in sensing.estimate_error_correlation_s.iter().enumerate() {
            within(&format!("sensing.estimate_error_correlation_s[{i}]"), tau, 0.0, MAX_CORRELATION_S)?;
        }
        within(
            "sensing.rpm_telemetry_rate_hz",
            sensing.rpm_telemetry_rate_hz,
            1.0,
            sim.physics_rate_hz,
        )?;
        within("sensing.rotor_speed_noise", sensing.rotor_speed_noise, 0.0, 1.0)
    }
}
