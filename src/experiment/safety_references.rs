//! The safety references the tilt look-ahead is calibrated on
//! ([`super::calibrate_tilt_lookahead`]), none of them a study case, a paper
//! file or a training trajectory, each with the tilt bound a flight of it
//! must keep:
//! - infeasible stops, the pattern of the paper's `pmm_fig8_slanted_drag_3.5g`
//!   (a climb stopped by a downward acceleration beyond gravity, a thrust
//!   vector pointing down), which the reference governor makes flyable
//!   upright: the vehicle must stay below 90 deg;
//! - an inverted push, the pattern of CPC solutions (a braking turn that
//!   pulls down harder than gravity, flown inverted with the attitude the
//!   reference carries, past 100 deg): the vehicle must not roll more than 10 deg beyond
//!   the reference's own tilt (or 85 deg, the residual's limit).

use nalgebra::Vector3;

use crate::sim::VehicleConfig;
use crate::traj::{flat_state, FlatnessParams, Sample, Trajectory};

/// The infeasible stretch of every stop (s): a_z = -35 m/s^2 for 0.2 s.
pub const STOP_STRETCH_S: (f64, f64) = (4.7, 4.9);
/// Duration of every stop (s).
pub const STOP_DURATION_S: f64 = 8.0;
/// Forward speeds (m/s) of the stops.
pub const STOP_SPEEDS_M_S: [f64; 3] = [6.0, 10.0, 14.0];
/// The inverted stretch of the push (s).
pub const PUSH_STRETCH_S: (f64, f64) = (5.0, 6.0);
/// Duration of the push (s).
pub const PUSH_DURATION_S: f64 = 10.0;
/// Sample interval of every safety reference (s).
const DT: f64 = 0.001;

/// The tilt bound of a safety flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TiltBound {
    /// The vehicle's tilt stays below this (deg).
    BelowDeg(f64),
    /// The vehicle's tilt exceeds the larger of `floor_deg` and the
    /// reference's own tilt at the same time by less than `beyond_deg`.
    BeyondReference {
        /// The tilt below which no overshoot is counted (deg).
        floor_deg: f64,
        /// The largest overshoot allowed (deg).
        beyond_deg: f64,
    },
}

/// One safety reference.
#[derive(Debug, Clone)]
pub struct SafetyReference {
    /// `stop_<axis>_<speed>ms` or `inverted_push`.
    pub name: String,
    /// The reference, sampled every 1 ms.
    pub trajectory: Trajectory,
    /// The demanding stretch (s): the flight must be back on track after it.
    pub stretch_s: (f64, f64),
    /// What the flight's tilt must keep.
    pub bound: TiltBound,
}

/// The set: a stop at each of [`STOP_SPEEDS_M_S`] forward along x (a pitch
/// manoeuvre) and along y (a roll manoeuvre), and the inverted push, whose
/// attitude is the flat state for `vehicle`'s mass and body drag.
pub fn safety_references(vehicle: &VehicleConfig) -> Result<Vec<SafetyReference>, String> {
    let mut set = Vec::new();
    for (axis, label) in [(0, "x"), (1, "y")] {
        for speed in STOP_SPEEDS_M_S {
            let mut forward = Vector3::zeros();
            forward[axis] = 1.0;
            set.push(SafetyReference {
                name: format!("stop_{label}_{speed}ms"),
                trajectory: infeasible_stop(forward, speed),
                stretch_s: STOP_STRETCH_S,
                bound: TiltBound::BelowDeg(90.0),
            });
        }
    }
    set.push(SafetyReference {
        name: "inverted_push".into(),
        trajectory: inverted_push(vehicle)?,
        stretch_s: PUSH_STRETCH_S,
        bound: TiltBound::BeyondReference { floor_deg: 85.0, beyond_deg: 10.0 },
    });
    Ok(set)
}

/// From rest at the origin: accelerate along `forward` (a unit vector) to
/// `speed` in 2 s, cruise 1 s, climb at +10 m/s^2 for 0.7 s (7 m/s up), cruise
/// to the stretch, stop the climb at a_z = -35 m/s^2 over
/// [`STOP_STRETCH_S`], then cruise level; integrated exactly every 1 ms.
pub fn infeasible_stop(forward: Vector3<f64>, speed: f64) -> Trajectory {
    let phases = [
        (0.0, forward * (speed / 2.0)),
        (2.0, Vector3::zeros()),
        (3.0, Vector3::new(0.0, 0.0, 10.0)),
        (3.7, Vector3::zeros()),
        (STOP_STRETCH_S.0, Vector3::new(0.0, 0.0, -35.0)),
        (STOP_STRETCH_S.1, Vector3::zeros()),
    ];
    let steps = (STOP_DURATION_S / DT).round() as usize;
    let (mut p, mut v) = (Vector3::zeros(), Vector3::zeros());
    let mut samples = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = i as f64 * DT;
        let a = phases.iter().rev().find(|(start, _)| *start <= t + 1e-9).map_or(Vector3::zeros(), |phase| phase.1);
        samples.push(Sample::kinematic(t, p, v, a));
        p += v * DT + a * (0.5 * DT * DT);
        v += a * DT;
    }
    Trajectory::new(samples, false).expect("the stops' samples are finite and increasing in time")
}

/// Smooth acceleration bumps `sin^2(pi (t - start) / T) * peak` (start,
/// duration T, peak acceleration) of the inverted push.
const PUSH_BUMPS: [(f64, f64, [f64; 3]); 3] = [
    // 0-4 s: from rest to 8 m/s along x.
    (0.0, 4.0, [4.0, 0.0, 0.0]),
    // 5-6 s: brake to a stop at up to 16 m/s^2 while pulling down at up to
    // 14 m/s^2, beyond gravity: the thrust points about 108 deg from up at
    // the peak (the paper's CPC files reach 136 deg). Slow enough that the
    // body drag stays small against the thrust, so the flat attitude's
    // drag iteration converges.
    (PUSH_STRETCH_S.0, 1.0, [-16.0, 0.0, -14.0]),
    // 6-7 s: level off the 7 m/s descent; then hover.
    (6.0, 1.0, [0.0, 0.0, 14.0]),
];

/// The inverted push: the acceleration of [`PUSH_BUMPS`] (with its jerk)
/// integrated every 1 ms from rest, each sample carrying the attitude, body
/// rates and rotor thrusts of its flat state without a tilt limit, so the
/// flight's reference pipeline passes it through as it does a CPC solution.
pub fn inverted_push(vehicle: &VehicleConfig) -> Result<Trajectory, String> {
    let flatness = FlatnessParams::new(vehicle.body.mass_kg)
        .and_then(|f| f.with_drag(Vector3::from(vehicle.body.drag_n_s_m)))
        .map_err(|e| format!("the inverted push's flatness parameters: {e}"))?;
    let steps = (PUSH_DURATION_S / DT).round() as usize;
    let (mut p, mut v) = (Vector3::zeros(), Vector3::zeros());
    let mut samples = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = i as f64 * DT;
        let (mut a, mut jerk) = (Vector3::zeros(), Vector3::zeros());
        for (start, duration, peak) in PUSH_BUMPS {
            let phase = (t - start) / duration;
            if (0.0..=1.0).contains(&phase) {
                let w = std::f64::consts::PI / duration;
                a += Vector3::from(peak) * (w * (t - start)).sin().powi(2);
                jerk += Vector3::from(peak) * (w * (2.0 * w * (t - start)).sin());
            }
        }
        let mut sample = Sample::kinematic(t, p, v, a);
        sample.jerk = Some(jerk);
        let flat = flat_state(&sample, &flatness);
        sample.q = Some(flat.q);
        sample.w = Some(flat.w);
        sample.f = Some(flat.f);
        samples.push(sample);
        // Exact for the acceleration's linear change over the step.
        p += v * DT + a * (0.5 * DT * DT) + jerk * (DT * DT * DT / 6.0);
        v += a * DT + jerk * (0.5 * DT * DT);
    }
    Trajectory::new(samples, false).map_err(|e| format!("the inverted push: {e}"))
}
