//! Crash detection: a flight ends as crashed when the vehicle is lost.

use std::fmt;

use nalgebra::Vector3;

use crate::sim::VehicleState;

/// When a flight counts as crashed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrashLimits {
    /// Largest tolerated distance from the reference position (m); default 5.
    pub max_position_error_m: f64,
    /// Largest tolerated tilt of the body z axis from world up (rad); default
    /// 120 deg (the paper's trajectories need at most ~80 deg).
    pub max_tilt_rad: f64,
}

impl Default for CrashLimits {
    fn default() -> Self {
        Self { max_position_error_m: 5.0, max_tilt_rad: 120f64.to_radians() }
    }
}

/// Why a flight was ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Crash {
    /// The position error exceeded the limit (m).
    PositionError(f64),
    /// The vehicle tilted past the limit (rad): flipped over.
    Flipped(f64),
    /// The plant state held a non-finite number.
    NonFiniteState,
}

impl fmt::Display for Crash {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Crash::PositionError(e) => write!(f, "position error {e:.2} m"),
            Crash::Flipped(tilt) => write!(f, "flipped over (tilt {:.0} deg)", tilt.to_degrees()),
            Crash::NonFiniteState => f.write_str("non-finite plant state"),
        }
    }
}

impl CrashLimits {
    /// The crash the plant `state` shows against the reference position, if any.
    pub fn check(&self, state: &VehicleState, reference_position: &Vector3<f64>) -> Option<Crash> {
        let finite = state.position.iter().chain(state.velocity.iter()).chain(state.body_rate.iter()).all(|v| v.is_finite())
            && state.attitude.coords.iter().all(|v| v.is_finite());
        if !finite {
            return Some(Crash::NonFiniteState);
        }
        let error = (state.position - reference_position).norm();
        if error > self.max_position_error_m {
            return Some(Crash::PositionError(error));
        }
        let body_z = state.attitude.transform_vector(&Vector3::z());
        let tilt = body_z.z.clamp(-1.0, 1.0).acos();
        (tilt > self.max_tilt_rad).then_some(Crash::Flipped(tilt))
    }
}
