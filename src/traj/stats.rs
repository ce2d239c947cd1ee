//! Gravity, the thrust acceleration and summary figures of a trajectory.

use nalgebra::Vector3;

use super::Trajectory;

/// Standard gravity used throughout (m/s^2), the paper's value.
pub const G: f64 = 9.8066;

/// The gravity vector, world ENU (z up).
pub fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -G)
}

/// Mass-normalised thrust needed for acceleration `a` at velocity `v`
/// against linear world-frame drag `-drag .* v` per unit mass (1/s):
/// `a - g + drag .* v`.
pub fn thrust_acceleration(
    a: &Vector3<f64>,
    v: &Vector3<f64>,
    drag: &Vector3<f64>,
) -> Vector3<f64> {
    a - gravity() + drag.component_mul(v)
}

/// Summary figures of a trajectory, computed from its samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajStats {
    /// Duration (s).
    pub duration: f64,
    /// Largest speed over the samples (m/s).
    pub max_speed: f64,
    /// Largest `|a - g|` over the samples (m/s^2); with drag this is not the
    /// thrust acceleration, since drag also acts.
    pub peak_thrust_acc: f64,
}

impl TrajStats {
    /// The figures of `traj`.
    pub fn of(traj: &Trajectory) -> Self {
        let mut max_speed: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for s in traj.samples() {
            max_speed = max_speed.max(s.v.norm());
            peak = peak.max((s.a - gravity()).norm());
        }
        TrajStats {
            duration: traj.duration(),
            max_speed,
            peak_thrust_acc: peak,
        }
    }
}
