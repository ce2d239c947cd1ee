//! The safety references the tilt look-ahead is calibrated on
//! ([`super::calibrate_tilt_lookahead`]): infeasible stops, the pattern of the
//! paper's `pmm_fig8_slanted_drag_3.5g` (a climb stopped by a downward
//! acceleration beyond gravity, a thrust vector pointing down), at speeds and
//! along axes that none of the study's cases, paper files or training
//! trajectories fly. None is evaluated on; they exist to find out how far a
//! controller overshoots the governed reference's tilt while it catches up.

use nalgebra::Vector3;

use crate::traj::{Sample, Trajectory};

/// Duration of every safety reference (s).
pub const SAFETY_DURATION_S: f64 = 8.0;
/// The infeasible stretch of every safety reference (s): a_z = -35 m/s^2 for 0.2 s.
pub const SAFETY_STRETCH_S: (f64, f64) = (4.7, 4.9);
/// Forward speeds (m/s) of the stops.
pub const SAFETY_SPEEDS_M_S: [f64; 3] = [6.0, 10.0, 14.0];

/// One safety reference: a name for logs and reports, and the trajectory.
#[derive(Debug, Clone)]
pub struct SafetyReference {
    /// `stop_<axis>_<speed>ms`.
    pub name: String,
    /// The reference, sampled every 1 ms.
    pub trajectory: Trajectory,
}

/// The set: a stop at each of [`SAFETY_SPEEDS_M_S`] forward along x (a pitch
/// manoeuvre) and along y (a roll manoeuvre), six references.
pub fn safety_references() -> Vec<SafetyReference> {
    let mut set = Vec::new();
    for (axis, label) in [(0, "x"), (1, "y")] {
        for speed in SAFETY_SPEEDS_M_S {
            let mut forward = Vector3::zeros();
            forward[axis] = 1.0;
            set.push(SafetyReference { name: format!("stop_{label}_{speed}ms"), trajectory: infeasible_stop(forward, speed) });
        }
    }
    set
}

/// From rest at the origin: accelerate along `forward` (a unit vector) to
/// `speed` in 2 s, cruise 1 s, climb at +10 m/s^2 for 0.7 s (7 m/s up), cruise
/// to the stretch, stop the climb at a_z = -35 m/s^2 over
/// [`SAFETY_STRETCH_S`], then cruise level; integrated exactly every 1 ms.
pub fn infeasible_stop(forward: Vector3<f64>, speed: f64) -> Trajectory {
    let phases = [
        (0.0, forward * (speed / 2.0)),
        (2.0, Vector3::zeros()),
        (3.0, Vector3::new(0.0, 0.0, 10.0)),
        (3.7, Vector3::zeros()),
        (SAFETY_STRETCH_S.0, Vector3::new(0.0, 0.0, -35.0)),
        (SAFETY_STRETCH_S.1, Vector3::zeros()),
    ];
    let dt = 0.001;
    let steps = (SAFETY_DURATION_S / dt).round() as usize;
    let (mut p, mut v) = (Vector3::zeros(), Vector3::zeros());
    let mut samples = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = i as f64 * dt;
        let a = phases.iter().rev().find(|(start, _)| *start <= t + 1e-9).map_or(Vector3::zeros(), |phase| phase.1);
        samples.push(Sample::kinematic(t, p, v, a));
        p += v * dt + a * (0.5 * dt * dt);
        v += a * dt;
    }
    Trajectory::new(samples, false).expect("the safety references' samples are finite and increasing in time")
}
