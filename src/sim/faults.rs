//! Deviations of the world from the vehicle file that a robustness study
//! injects: a plant that differs from its nominal description (mass, a weak
//! motor, an offset centre of gravity, wind) and sensors that misbehave
//! (dropouts, lost RPM telemetry, an unpublished rate integrator, NaN
//! samples). The vehicle file stays the nominal description that the
//! controller and the reference generator are built from; only the plant and
//! its sensors see the faults.

use super::error::SimError;
use super::wind::GustSpec;

/// Periodic gaps in the state estimate: no new sample for `length_s`, every `period_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DropoutSpec {
    /// Time from the start of one gap to the start of the next (s).
    pub period_s: f64,
    /// How long each gap lasts (s).
    pub length_s: f64,
    /// Start of the first gap (s).
    pub first_s: f64,
}

/// Everything a [`Simulator`](super::Simulator) may do differently from its
/// vehicle file. [`Faults::default`] is none of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Faults {
    /// The plant's mass over the vehicle file's (the inertia is kept: the
    /// extra or missing mass sits at the centre of gravity).
    pub mass_scale: f64,
    /// Per rotor (PX4 order), its thrust over the nominal thrust law's.
    pub motor_thrust_scale: [f64; 4],
    /// Where the centre of gravity really is, relative to the vehicle file's
    /// (body FLU, m): the rotors sit at their file positions minus this
    /// offset, for the physics only (PX4's mixer keeps the file geometry).
    pub cog_offset_m: [f64; 3],
    /// Wind gusts, if any.
    pub gusts: Option<GustSpec>,
    /// Gaps in the state estimate, if any: during a gap the last sample stays published.
    pub dropouts: Option<DropoutSpec>,
    /// From this time on (s) the ESC RPM telemetry is lost: the measurement's
    /// rotor thrusts read NaN.
    pub rpm_lost_from_s: Option<f64>,
    /// Whether PX4 publishes its rate integrator; when not, the
    /// measurement's integrator reads NaN throughout.
    pub integrator_published: bool,
    /// Times (s) of state samples whose position and velocity read NaN.
    pub nan_sample_times_s: Vec<f64>,
}

impl Default for Faults {
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            motor_thrust_scale: [1.0; 4],
            cog_offset_m: [0.0; 3],
            gusts: None,
            dropouts: None,
            rpm_lost_from_s: None,
            integrator_published: true,
            nan_sample_times_s: Vec::new(),
        }
    }
}

impl Faults {
    /// These faults with every sensor-fault time (dropouts, RPM loss, NaN
    /// samples) moved `dt` seconds later: a flight that hovers before its
    /// trajectory counts the scenario's times from the trajectory's start.
    pub fn delayed(&self, dt: f64) -> Faults {
        Faults {
            dropouts: self.dropouts.map(|d| DropoutSpec { first_s: d.first_s + dt, ..d }),
            rpm_lost_from_s: self.rpm_lost_from_s.map(|t| t + dt),
            nan_sample_times_s: self.nan_sample_times_s.iter().map(|t| t + dt).collect(),
            ..self.clone()
        }
    }

    /// Checks every field, naming the first that is out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |field: &'static str, found: String, expected: &'static str| {
            Err(SimError::Fault { field, found, expected })
        };
        if !(self.mass_scale.is_finite() && self.mass_scale > 0.0) {
            return bad("mass_scale", self.mass_scale.to_string(), "a finite factor > 0");
        }
        if !self.motor_thrust_scale.iter().all(|s| s.is_finite() && (0.0..=2.0).contains(s)) {
            return bad("motor_thrust_scale", format!("{:?}", self.motor_thrust_scale), "factors in [0, 2]");
        }
        if !self.cog_offset_m.iter().all(|c| c.is_finite() && c.abs() <= 0.1) {
            return bad("cog_offset_m", format!("{:?}", self.cog_offset_m), "finite offsets within 0.1 m");
        }
        if let Some(gusts) = &self.gusts {
            gusts.validate()?;
        }
        if let Some(d) = &self.dropouts {
            let ok = d.period_s.is_finite()
                && d.length_s.is_finite()
                && d.first_s.is_finite()
                && d.length_s > 0.0
                && d.period_s > d.length_s
                && d.first_s >= 0.0;
            if !ok {
                return bad("dropouts", format!("{d:?}"), "0 < length_s < period_s, first_s >= 0, all finite");
            }
        }
        if let Some(t) = self.rpm_lost_from_s {
            if !(t.is_finite() && t >= 0.0) {
                return bad("rpm_lost_from_s", t.to_string(), "a finite time >= 0 s");
            }
        }
        if let Some(t) = self.nan_sample_times_s.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
            return bad("nan_sample_times_s", t.to_string(), "finite times >= 0 s");
        }
        Ok(())
    }

    /// Whether the state sample taken at `t` (s) falls in a dropout gap.
    pub(crate) fn in_dropout(&self, t: f64) -> bool {
        self.dropouts.is_some_and(|d| t >= d.first_s && (t - d.first_s) % d.period_s < d.length_s)
    }
}
