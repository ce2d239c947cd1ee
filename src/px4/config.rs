//! The PX4 SITL file (`config/px4/sitl.toml`): the home the plant's world
//! origin sits at, the rates and noise of the HIL sensors the plant sends
//! PX4, and the offboard bridge's rates, deadline and fallback timings.
//!
//! Every key is required and unknown keys are errors; [`SitlConfig::validate`]
//! checks each value against its range and names the key at fault.

use std::path::Path;

use serde::Deserialize;

/// The shipped file.
const SHIPPED_TOML: &str = include_str!("../../config/px4/sitl.toml");

/// The whole file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SitlConfig {
    /// Where the world origin is on the earth.
    pub home: HomeConfig,
    /// Accelerometer and gyro (HIL_SENSOR).
    pub imu: ImuConfig,
    /// Magnetometer (HIL_SENSOR).
    pub mag: MagConfig,
    /// Barometer (HIL_SENSOR).
    pub baro: BaroConfig,
    /// GPS (HIL_GPS).
    pub gps: GpsConfig,
    /// The offboard bridge.
    pub offboard: OffboardConfig,
}

/// The world origin.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HomeConfig {
    /// Latitude (deg).
    pub latitude_deg: f64,
    /// Longitude (deg).
    pub longitude_deg: f64,
    /// Altitude above mean sea level (m).
    pub altitude_m: f64,
}

/// Accelerometer and gyro.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuConfig {
    /// HIL_SENSOR rate, PX4's lockstep step (Hz).
    pub rate_hz: f64,
    /// White noise per axis (m/s^2).
    pub accel_noise_m_s2: f64,
    /// White noise per axis (rad/s).
    pub gyro_noise_rad_s: f64,
}

/// Magnetometer.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MagConfig {
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// White noise per axis (gauss).
    pub noise_gauss: f64,
    /// Earth field in NED (gauss).
    pub field_ned_gauss: [f64; 3],
}

/// Barometer.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaroConfig {
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// White noise of the pressure altitude (m).
    pub noise_m: f64,
}

/// GPS.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GpsConfig {
    /// Fix rate (Hz).
    pub rate_hz: f64,
    /// White position noise per axis (m).
    pub position_noise_m: f64,
    /// White velocity noise per axis (m/s).
    pub velocity_noise_m_s: f64,
    /// Reported horizontal accuracy (m).
    pub eph_m: f64,
    /// Reported vertical accuracy (m).
    pub epv_m: f64,
    /// Reported satellites in view.
    pub satellites: u8,
}

/// The offboard bridge.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OffboardConfig {
    /// Setpoint rate, the RTI tick (Hz).
    pub rate_hz: f64,
    /// Longest solve whose command is still sent (s).
    pub deadline_s: f64,
    /// Consecutive missed ticks before the hold fallback.
    pub missed_ticks_to_hold: u32,
    /// Age past which the state is stale (s).
    pub stale_state_s: f64,
    /// Hold this long before landing (s).
    pub hold_s: f64,
    /// Silence from PX4 past which the link is lost (s).
    pub link_timeout_s: f64,
    /// Setpoints streamed before asking for offboard mode.
    pub setpoints_before_offboard: u32,
    /// ODOMETRY rate requested from PX4 (Hz).
    pub state_rate_hz: f64,
}

impl SitlConfig {
    /// The shipped `config/px4/sitl.toml`.
    pub fn shipped() -> Self {
        match Self::from_toml_str(SHIPPED_TOML, "config/px4/sitl.toml") {
            Ok(config) => config,
            // The shipped file is checked by the tests; reaching this is a build defect.
            Err(error) => panic!("the shipped PX4 SITL configuration is invalid: {error}"),
        }
    }

    /// Reads, parses and validates a SITL file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, String> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Parses and validates TOML text; `source` names the file in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self, String> {
        let config: Self = toml::from_str(text).map_err(|e| format!("{source}: {e}"))?;
        config.validate().map_err(|e| format!("{source}: {e}"))?;
        Ok(config)
    }

    /// Checks every value against its range, and the sensor rates against
    /// the physics rate `physics_rate_hz` they are sampled from.
    pub fn validate_for(&self, physics_rate_hz: f64) -> Result<(), String> {
        self.validate()?;
        divides("imu.rate_hz", self.imu.rate_hz, physics_rate_hz, "the vehicle's simulation.physics_rate_hz")
    }

    /// Checks every value against its range (see the shipped file's comments).
    pub fn validate(&self) -> Result<(), String> {
        let h = &self.home;
        within("home.latitude_deg", h.latitude_deg, -85.0, 85.0)?;
        within("home.longitude_deg", h.longitude_deg, -180.0, 180.0)?;
        within("home.altitude_m", h.altitude_m, -400.0, 9000.0)?;
        within("imu.rate_hz", self.imu.rate_hz, 50.0, 2000.0)?;
        within("imu.accel_noise_m_s2", self.imu.accel_noise_m_s2, 0.0, 5.0)?;
        within("imu.gyro_noise_rad_s", self.imu.gyro_noise_rad_s, 0.0, 1.0)?;
        divides("mag.rate_hz", self.mag.rate_hz, self.imu.rate_hz, "imu.rate_hz")?;
        within("mag.noise_gauss", self.mag.noise_gauss, 0.0, 0.1)?;
        let field = self.mag.field_ned_gauss;
        let norm = field.iter().map(|b| b * b).sum::<f64>().sqrt();
        within("mag.field_ned_gauss (norm)", norm, 0.2, 0.7)?;
        divides("baro.rate_hz", self.baro.rate_hz, self.imu.rate_hz, "imu.rate_hz")?;
        within("baro.noise_m", self.baro.noise_m, 0.0, 5.0)?;
        divides("gps.rate_hz", self.gps.rate_hz, self.imu.rate_hz, "imu.rate_hz")?;
        within("gps.position_noise_m", self.gps.position_noise_m, 0.0, 10.0)?;
        within("gps.velocity_noise_m_s", self.gps.velocity_noise_m_s, 0.0, 5.0)?;
        within("gps.eph_m", self.gps.eph_m, 0.01, 100.0)?;
        within("gps.epv_m", self.gps.epv_m, 0.01, 100.0)?;
        within("gps.satellites", f64::from(self.gps.satellites), 6.0, 40.0)?;
        let o = &self.offboard;
        within("offboard.rate_hz", o.rate_hz, 20.0, 500.0)?;
        if !(o.deadline_s > 0.0 && o.deadline_s <= 1.0 / o.rate_hz) {
            return Err(format!("offboard.deadline_s: found {}, expected a time in (0, 1 / offboard.rate_hz] s", o.deadline_s));
        }
        within("offboard.missed_ticks_to_hold", f64::from(o.missed_ticks_to_hold), 1.0, 100.0)?;
        within("offboard.stale_state_s", o.stale_state_s, 0.01, 1.0)?;
        within("offboard.hold_s", o.hold_s, 0.0, 30.0)?;
        within("offboard.link_timeout_s", o.link_timeout_s, 0.05, 10.0)?;
        within("offboard.setpoints_before_offboard", f64::from(o.setpoints_before_offboard), 2.0, 1000.0)?;
        within("offboard.state_rate_hz", o.state_rate_hz, 10.0, 250.0)
    }
}

fn within(key: &str, value: f64, low: f64, high: f64) -> Result<(), String> {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(())
    } else {
        Err(format!("{key}: found {value}, expected a value in [{low}, {high}]"))
    }
}

/// `rate` is positive and a whole divisor of `base`.
fn divides(key: &str, rate: f64, base: f64, base_name: &str) -> Result<(), String> {
    let ratio = base / rate;
    if rate.is_finite() && rate > 0.0 && ratio >= 1.0 && (ratio - ratio.round()).abs() < 1e-9 {
        Ok(())
    } else {
        Err(format!("{key}: found {rate}, expected a whole divisor of {base_name} ({base} Hz)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_file_is_valid_for_the_paper_vehicle() {
        let config = SitlConfig::shipped();
        config.validate_for(crate::sim::VehicleConfig::paper().simulation.physics_rate_hz).unwrap();
    }

    #[test]
    fn errors_name_the_key_and_what_was_expected() {
        let text = SHIPPED_TOML.replace("rate_hz = 50.0                  # (Hz, a whole divisor of imu.rate_hz)\nnoise_gauss", "rate_hz = 60.0\nnoise_gauss");
        let error = SitlConfig::from_toml_str(&text, "x.toml").unwrap_err();
        assert!(error.contains("x.toml") && error.contains("mag.rate_hz: found 60") && error.contains("whole divisor"), "{error}");
        let text = SHIPPED_TOML.replace("satellites = 12", "satellites = 3");
        let error = SitlConfig::from_toml_str(&text, "x.toml").unwrap_err();
        assert!(error.contains("gps.satellites: found 3"), "{error}");
        let error = SitlConfig::from_toml_str("[home]\nlatitude_deg = 1.0\n", "x.toml").unwrap_err();
        assert!(error.contains("x.toml") && error.contains("missing field"), "{error}");
    }
}
