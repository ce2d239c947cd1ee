//! Our plant as PX4 SITL's physics: the simulator's rigid body, rotors and
//! motors (no rate loop: PX4's own runs), driven by the ESC inputs PX4 sends
//! (HIL_ACTUATOR_CONTROLS) and sampled into the HIL sensors PX4 reads, with
//! the rates and noise of the SITL file.
//!
//! The sensors are consistent with one another and with the truth: the
//! accelerometer measures the specific force of the same wrench the
//! integrator uses, the magnetometer the configured earth field rotated into
//! the body, the barometer the standard-atmosphere pressure of the GPS
//! altitude, the GPS the projection of the position PX4's EKF2 unprojects.
//!
//! Until the first lift-off the vehicle stands on a pad at its initial
//! position (a ground contact that holds it where the rotors cannot lift it),
//! so PX4's estimator initialises at rest and the flight starts where the
//! reference does.

use nalgebra::{Vector3, Vector4};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::sim::{Propulsion, Vehicle, VehicleConfig, VehicleState};

use super::config::SitlConfig;
use super::frames::{enu_to_ned, flu_to_frd};
use super::geodesy::{global_from_local, pressure_hpa, temperature_c};

/// One HIL_SENSOR sample, in PX4's units and frames (FRD body).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Time stamp (us).
    pub time_us: u64,
    /// Specific force (m/s^2, FRD).
    pub accel_frd: Vector3<f64>,
    /// Angular velocity (rad/s, FRD).
    pub gyro_frd: Vector3<f64>,
    /// Magnetic field (gauss, FRD), when a magnetometer sample is due.
    pub mag_frd: Option<Vector3<f64>>,
    /// Pressure (hPa), pressure altitude (m) and temperature (deg C), when a barometer sample is due.
    pub baro: Option<(f64, f64, f64)>,
}

/// One HIL_GPS fix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsFix {
    /// Time stamp (us).
    pub time_us: u64,
    /// Latitude, longitude (deg) and altitude AMSL (m).
    pub lat_lon_alt: (f64, f64, f64),
    /// Velocity (m/s, NED).
    pub velocity_ned: Vector3<f64>,
}

/// What one lockstep step hands PX4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HilStep {
    /// The IMU sample (always).
    pub imu: ImuSample,
    /// A GPS fix, when due.
    pub gps: Option<GpsFix>,
}

/// The plant PX4 flies.
#[derive(Debug, Clone)]
pub struct SitlPlant {
    vehicle: Vehicle,
    propulsion: Propulsion,
    mass: f64,
    gravity: f64,
    sitl: SitlConfig,
    state: VehicleState,
    pad_height: f64,
    on_pad: bool,
    speed_reference: Vector4<f64>,
    physics_dt: f64,
    physics_dt_us: f64,
    steps: u64,
    steps_per_imu: u64,
    imu_samples: u64,
    rng: ChaCha8Rng,
}

impl SitlPlant {
    /// The plant of `vehicle` standing on a pad at `initial` (its velocity
    /// and body rate are taken as zero), sampled as `sitl` says, its noise
    /// drawn from `seed`.
    pub fn new(vehicle: &VehicleConfig, sitl: &SitlConfig, initial: VehicleState, seed: u64) -> Result<Self, String> {
        vehicle.validate().map_err(|e| e.to_string())?;
        sitl.validate_for(vehicle.simulation.physics_rate_hz)?;
        let finite = initial.position.iter().chain(initial.attitude.coords.iter()).all(|v| v.is_finite());
        if !finite {
            return Err(format!("initial state: found position {:?}, attitude {:?}, expected finite values", initial.position, initial.attitude));
        }
        let physics_dt = vehicle.physics_dt();
        let steps_per_imu = (vehicle.simulation.physics_rate_hz / sitl.imu.rate_hz).round() as u64;
        let state = VehicleState { velocity: Vector3::zeros(), body_rate: Vector3::zeros(), rotor_speed: Vector4::zeros(), ..initial };
        Ok(Self {
            vehicle: Vehicle::new(vehicle),
            propulsion: Propulsion::new(&vehicle.propulsion),
            mass: vehicle.body.mass_kg,
            gravity: vehicle.simulation.gravity_m_s2,
            sitl: sitl.clone(),
            state,
            pad_height: initial.position.z,
            on_pad: true,
            speed_reference: Vector4::zeros(),
            physics_dt,
            physics_dt_us: physics_dt * 1e6,
            steps: 0,
            steps_per_imu,
            imu_samples: 0,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// Applies PX4's ESC inputs: `controls[0..4]` in [0, 1] (PX4 motor
    /// order) through the vehicle's ESC map while `armed`, stopped rotors
    /// while disarmed. Non-finite or out-of-range inputs are an error naming
    /// the channel (PX4 clamps them, so one is a corrupt message).
    pub fn set_actuators(&mut self, controls: &[f32], armed: bool) -> Result<(), String> {
        if controls.len() < 4 {
            return Err(format!("HIL_ACTUATOR_CONTROLS: found {} controls, expected at least 4", controls.len()));
        }
        let mut reference = Vector4::zeros();
        for (i, &u) in controls[..4].iter().enumerate() {
            if !(u.is_finite() && (0.0..=1.0).contains(&u)) {
                return Err(format!("HIL_ACTUATOR_CONTROLS controls[{i}]: found {u}, expected a value in [0, 1]"));
            }
            reference[i] = if armed { self.propulsion.speed_reference(f64::from(u)) } else { 0.0 };
        }
        self.speed_reference = reference;
        Ok(())
    }

    /// Advances one IMU period (physics steps with the ESC inputs held) and
    /// returns what PX4 receives for it.
    pub fn step(&mut self) -> HilStep {
        for _ in 0..self.steps_per_imu {
            self.physics_step();
        }
        self.imu_samples += 1;
        let time_us = self.time_us();
        let (force, _) = self.vehicle.wrench(&self.state);
        let specific_force_flu = if self.on_pad {
            self.state.attitude.inverse_transform_vector(&Vector3::new(0.0, 0.0, self.gravity))
        } else {
            force / self.mass
        };
        let imu = self.sitl.imu;
        let accel_frd = flu_to_frd(&specific_force_flu) + self.noise3(imu.accel_noise_m_s2);
        let gyro_frd = flu_to_frd(&self.state.body_rate) + self.noise3(imu.gyro_noise_rad_s);
        let mag_frd = self.due(self.sitl.mag.rate_hz).then(|| {
            let field_enu = super::frames::ned_to_enu(&Vector3::from(self.sitl.mag.field_ned_gauss));
            flu_to_frd(&self.state.attitude.inverse_transform_vector(&field_enu)) + self.noise3(self.sitl.mag.noise_gauss)
        });
        let altitude = self.sitl.home.altitude_m + self.state.position.z;
        let baro = self.due(self.sitl.baro.rate_hz).then(|| {
            let measured = altitude + self.noise(self.sitl.baro.noise_m);
            (pressure_hpa(measured), measured, temperature_c(altitude))
        });
        let gps = self.due(self.sitl.gps.rate_hz).then(|| {
            let noisy = self.state.position + self.noise3(self.sitl.gps.position_noise_m);
            let velocity = self.state.velocity + self.noise3(self.sitl.gps.velocity_noise_m_s);
            GpsFix { time_us, lat_lon_alt: global_from_local(&self.sitl.home, &noisy), velocity_ned: enu_to_ned(&velocity) }
        });
        HilStep { imu: ImuSample { time_us, accel_frd, gyro_frd, mag_frd, baro }, gps }
    }

    fn physics_step(&mut self) {
        if self.on_pad {
            let (force, _) = self.vehicle.wrench(&self.state);
            let lift = (self.state.attitude * force).z;
            self.state.rotor_speed +=
                Vector4::from_fn(|i, _| self.propulsion.speed_rate(self.state.rotor_speed[i], self.speed_reference[i]) * self.physics_dt);
            if lift <= self.mass * self.gravity {
                self.steps += 1;
                return;
            }
            self.on_pad = false;
        }
        self.vehicle.step(&mut self.state, &self.speed_reference, self.physics_dt);
        self.steps += 1;
    }

    /// Whether a sensor at `rate_hz` samples at this IMU sample (the first sample counts).
    fn due(&self, rate_hz: f64) -> bool {
        let every = (self.sitl.imu.rate_hz / rate_hz).round() as u64;
        (self.imu_samples - 1) % every == 0
    }

    fn noise(&mut self, std: f64) -> f64 {
        match Normal::new(0.0, std) {
            Ok(normal) if std > 0.0 => normal.sample(&mut self.rng),
            _ => 0.0,
        }
    }

    fn noise3(&mut self, std: f64) -> Vector3<f64> {
        Vector3::new(self.noise(std), self.noise(std), self.noise(std))
    }

    /// Plant time (us), stamped on what PX4 receives.
    pub fn time_us(&self) -> u64 {
        (self.steps as f64 * self.physics_dt_us).round() as u64
    }

    /// One IMU period, the plant's step between two exchanges with PX4 (s).
    pub fn imu_period(&self) -> f64 {
        self.steps_per_imu as f64 * self.physics_dt
    }

    /// Plant time (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.physics_dt
    }

    /// The true state.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// Whether the vehicle still stands on its pad.
    pub fn on_pad(&self) -> bool {
        self.on_pad
    }

    /// Height of the pad (m, world z).
    pub fn pad_height(&self) -> f64 {
        self.pad_height
    }

    /// True rotor thrusts (N, PX4 motor order).
    pub fn rotor_thrusts(&self) -> Vector4<f64> {
        self.vehicle.rotor_thrusts(&self.state.rotor_speed)
    }

    /// The rotor-speed references the ESC inputs set (normalised).
    pub fn speed_reference(&self) -> Vector4<f64> {
        self.speed_reference
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn quiet() -> SitlConfig {
        let mut sitl = SitlConfig::shipped();
        sitl.imu.accel_noise_m_s2 = 0.0;
        sitl.imu.gyro_noise_rad_s = 0.0;
        sitl.mag.noise_gauss = 0.0;
        sitl.baro.noise_m = 0.0;
        sitl.gps.position_noise_m = 0.0;
        sitl.gps.velocity_noise_m_s = 0.0;
        sitl
    }

    #[test]
    fn on_the_pad_the_imu_reads_gravity_up_and_the_field_of_the_heading() {
        let vehicle = VehicleConfig::paper();
        let sitl = quiet();
        // Nose north in ENU (yaw +90 deg): PX4 sees heading 0.
        let initial = VehicleState::hover(&vehicle, Vector3::new(1.0, 2.0, 3.0), std::f64::consts::FRAC_PI_2);
        let mut plant = SitlPlant::new(&vehicle, &sitl, initial, 1).unwrap();
        plant.set_actuators(&[0.0; 4], false).unwrap();
        let step = plant.step();
        // Specific force of a body at rest is up: -g along FRD z.
        assert!((step.imu.accel_frd - Vector3::new(0.0, 0.0, -vehicle.simulation.gravity_m_s2)).norm() < 1e-12);
        // Facing north, the body FRD axes are NED's: the field reads as configured.
        let mag = step.imu.mag_frd.unwrap();
        assert!((mag - Vector3::from(sitl.mag.field_ned_gauss)).norm() < 1e-12, "{mag:?}");
        assert_eq!(plant.state().position, Vector3::new(1.0, 2.0, 3.0));
        let (_, _, alt) = step.gps.unwrap().lat_lon_alt;
        assert!((alt - (sitl.home.altitude_m + 3.0)).abs() < 1e-9);
        let (pressure, pressure_alt, _) = step.imu.baro.unwrap();
        assert!((pressure_alt - alt).abs() < 1e-9 && (pressure - pressure_hpa(alt)).abs() < 1e-12);
    }

    #[test]
    fn full_throttle_lifts_off_and_the_accelerometer_matches_the_climb() {
        let vehicle = VehicleConfig::paper();
        let mut plant = SitlPlant::new(&vehicle, &quiet(), VehicleState::hover(&vehicle, Vector3::zeros(), 0.0), 1).unwrap();
        plant.set_actuators(&[1.0; 4], true).unwrap();
        let mut last_velocity = 0.0;
        let mut climbs = 0;
        for _ in 0..100 {
            let step = plant.step();
            if !plant.on_pad() {
                // Level flight: world vertical acceleration = -accel_z(FRD) - g, from the velocity difference.
                let v = plant.state().velocity.z;
                let dv = (v - last_velocity) * 250.0;
                let from_imu = -step.imu.accel_frd.z - vehicle.simulation.gravity_m_s2;
                // Once the rotors have spun up (their time constant ~50 ms, 12 steps).
                if climbs > 40 {
                    assert!((dv - from_imu).abs() < 0.5, "dv/dt {dv} vs imu {from_imu}");
                }
                climbs += 1;
                last_velocity = v;
            }
        }
        assert!(climbs > 50 && plant.state().position.z > 0.05);
    }

    #[test]
    fn disarmed_rotors_stop_and_bad_controls_are_refused() {
        let vehicle = VehicleConfig::paper();
        let mut plant = SitlPlant::new(&vehicle, &quiet(), VehicleState::hover(&vehicle, Vector3::zeros(), 0.0), 1).unwrap();
        plant.set_actuators(&[0.5; 4], false).unwrap();
        assert_eq!(plant.speed_reference(), Vector4::zeros());
        let error = plant.set_actuators(&[0.5, f32::NAN, 0.5, 0.5], true).unwrap_err();
        assert!(error.contains("controls[1]") && error.contains("NaN"), "{error}");
        assert!(plant.set_actuators(&[0.5; 3], true).unwrap_err().contains("found 3"));
        let tilted = VehicleState { attitude: UnitQuaternion::from_euler_angles(f64::NAN, 0.0, 0.0), ..VehicleState::hover(&vehicle, Vector3::zeros(), 0.0) };
        assert!(SitlPlant::new(&vehicle, &quiet(), tilted, 1).is_err());
    }
}
