//! The named fault scenarios of the robustness study: seeded presets of
//! [`Faults`] (and, for latency and noise, of the vehicle's sensing) that `lolnmpc fly
//! --scenario`, `lolnmpc paper --scenario` and `lolnmpc robustness` accept.
//! The controller and the reference generator always see the nominal vehicle
//! file; only the plant and its sensors change.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::sim::{DropoutSpec, Faults, GustSpec, VehicleConfig};

/// A fault scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// The vehicle file as it is.
    Nominal,
    /// Plant mass +20 %.
    MassPlus20,
    /// Plant mass -10 %.
    MassMinus10,
    /// Motor m1 (front right) gives 85 % of its thrust.
    WeakMotor,
    /// Centre of gravity 2 cm forward of where the file (and PX4's mixer) put it.
    CogOffset,
    /// Dryden-like wind gusts, 5 m/s RMS horizontally.
    Gusts,
    /// The state estimate arrives 30 ms old.
    Latency,
    /// No new state sample for 100 ms, every 2 s.
    Dropouts,
    /// ESC RPM telemetry lost from 1 s on.
    RpmLost,
    /// PX4 does not publish its rate integrator.
    IntegratorUnpublished,
    /// Three state samples with NaN position and velocity.
    NanEstimate,
    /// Gaussian noise on every state and telemetry channel.
    SensingNoise,
    /// What PX4 v1.13 sends over MAVLink: neither ESC RPM nor the rate integrator.
    Px4Mavlink,
}

impl Scenario {
    /// Every scenario, nominal first.
    pub const ALL: [Scenario; 13] = [
        Scenario::Nominal,
        Scenario::MassPlus20,
        Scenario::MassMinus10,
        Scenario::WeakMotor,
        Scenario::CogOffset,
        Scenario::Gusts,
        Scenario::Latency,
        Scenario::Dropouts,
        Scenario::RpmLost,
        Scenario::IntegratorUnpublished,
        Scenario::NanEstimate,
        Scenario::SensingNoise,
        Scenario::Px4Mavlink,
    ];

    /// The scenario's name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Nominal => "nominal",
            Scenario::MassPlus20 => "mass_plus_20",
            Scenario::MassMinus10 => "mass_minus_10",
            Scenario::WeakMotor => "motor_85",
            Scenario::CogOffset => "cog_offset_2cm",
            Scenario::Gusts => "gusts_5ms",
            Scenario::Latency => "latency_30ms",
            Scenario::Dropouts => "dropouts_100ms",
            Scenario::RpmLost => "rpm_lost",
            Scenario::IntegratorUnpublished => "integrator_unpublished",
            Scenario::NanEstimate => "nan_estimate",
            Scenario::SensingNoise => "sensing_noise",
            Scenario::Px4Mavlink => "px4_mavlink",
        }
    }

    /// What the scenario does, precisely, for reports.
    pub fn description(self) -> &'static str {
        match self {
            Scenario::Nominal => "the vehicle file as it is",
            Scenario::MassPlus20 => "plant mass x 1.2 (inertia kept), the controller's model keeps 1.21 kg",
            Scenario::MassMinus10 => "plant mass x 0.9 (inertia kept), the controller's model keeps 1.21 kg",
            Scenario::WeakMotor => "motor m1 (front right) gives 85 % of its nominal thrust (and yaw torque)",
            Scenario::CogOffset => "centre of gravity 2 cm forward of the file's (rotor arms shifted for the physics, PX4's mixer unchanged)",
            Scenario::Gusts => "Dryden-like gusts: per world axis a first-order Gauss-Markov wind, sigma 3.54 / 3.54 / 1.0 m/s (5 m/s RMS horizontally), correlation time 1 s, zero mean",
            Scenario::Latency => "the state estimate is published 30 ms after it was sampled",
            Scenario::Dropouts => "no new state sample for 100 ms, every 2 s, the first gap at a seeded time in [0.5, 2.5) s; the last sample stays published",
            Scenario::RpmLost => "ESC RPM telemetry lost (reads NaN) from 1 s on; models with rotor states estimate them open loop",
            Scenario::IntegratorUnpublished => "PX4's rate integrator is never published (reads NaN); lol starts its z at 0 and estimates it open loop",
            Scenario::NanEstimate => "three state samples, at seeded times in [1, 10) s, have NaN position and velocity",
            Scenario::SensingNoise => "seeded Gaussian noise (std) on every sample: position 1 cm, attitude 0.005 rad, velocity 3 cm/s, body rates 0.02 rad/s, normalised rotor speed 0.01 (a motion-capture-fused PX4 estimate)",
            Scenario::Px4Mavlink => "what PX4 v1.13 sends over MAVLink: no ESC RPM and no rate integrator from the start; models with rotor states estimate them open loop, lol its z too",
        }
    }

    /// What flight-log file names carry for this scenario: nothing for
    /// nominal, `_<name>` otherwise.
    pub fn file_suffix(self) -> String {
        match self {
            Scenario::Nominal => String::new(),
            other => format!("_{other}"),
        }
    }

    /// The scenario called `name`, or an error listing the names.
    pub fn from_name(name: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|s| s.name() == name).ok_or_else(|| {
            let names: Vec<_> = Self::ALL.iter().map(|s| s.name()).collect();
            format!("unknown scenario `{name}`: expected one of {}", names.join(", "))
        })
    }

    /// The plant's vehicle file and faults under this scenario for a flight
    /// with `seed` (the seeded parts draw from their own stream of it).
    pub fn plant(self, vehicle: &VehicleConfig, seed: u64) -> (VehicleConfig, Faults) {
        let mut vehicle = vehicle.clone();
        let mut faults = Faults::default();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xfa_0175);
        match self {
            Scenario::Nominal => {}
            Scenario::MassPlus20 => faults.mass_scale = 1.2,
            Scenario::MassMinus10 => faults.mass_scale = 0.9,
            Scenario::WeakMotor => faults.motor_thrust_scale[0] = 0.85,
            Scenario::CogOffset => faults.cog_offset_m = [0.02, 0.0, 0.0],
            Scenario::Gusts => {
                let horizontal = 5.0 / std::f64::consts::SQRT_2;
                faults.gusts = Some(GustSpec {
                    mean_m_s: [0.0; 3],
                    sigma_m_s: [horizontal, horizontal, 1.0],
                    correlation_time_s: 1.0,
                });
            }
            Scenario::Latency => vehicle.sensing.latency_s = 0.03,
            Scenario::Dropouts => {
                faults.dropouts = Some(DropoutSpec { period_s: 2.0, length_s: 0.1, first_s: rng.gen_range(0.5..2.5) })
            }
            Scenario::RpmLost => faults.rpm_lost_from_s = Some(1.0),
            Scenario::IntegratorUnpublished => faults.integrator_published = false,
            Scenario::Px4Mavlink => {
                faults.rpm_lost_from_s = Some(0.0);
                faults.integrator_published = false;
            }
            Scenario::NanEstimate => faults.nan_sample_times_s = (0..3).map(|_| rng.gen_range(1.0..10.0)).collect(),
            Scenario::SensingNoise => {
                let sensing = &mut vehicle.sensing;
                sensing.position_noise_m = 0.01;
                sensing.attitude_noise_rad = 0.005;
                sensing.velocity_noise_m_s = 0.03;
                sensing.rate_noise_rad_s = 0.02;
                sensing.rotor_speed_noise = 0.01;
            }
        }
        (vehicle, faults)
    }
}

impl std::fmt::Display for Scenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
