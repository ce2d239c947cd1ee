//! One time point of a reference trajectory and the interpolation between two.

use nalgebra::{Vector3, Vector4};

use super::trajectory::{MAX_DURATION_S, MAX_RESAMPLE_STEPS};
use super::TrajError;

/// The reference at one instant. Optional fields are present when the
/// trajectory's source provides them.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Position, world ENU (m).
    pub p: Vector3<f64>,
    /// Velocity, world (m/s).
    pub v: Vector3<f64>,
    /// Acceleration, world (m/s^2).
    pub a: Vector3<f64>,
    /// Jerk, world (m/s^3).
    pub jerk: Option<Vector3<f64>>,
    /// Snap, world (m/s^4).
    pub snap: Option<Vector3<f64>>,
    /// Heading (yaw of the body x axis about world z, rad); 0 when the source has none.
    pub heading: f64,
    /// Heading rate (rad/s); 0 when the source has none.
    pub heading_rate: f64,
    /// Attitude quaternion world-from-body, `(w, x, y, z)`.
    pub q: Option<Vector4<f64>>,
    /// Body rates, body FLU (rad/s).
    pub w: Option<Vector3<f64>>,
    /// Rotor thrusts (N), declared rotor order.
    pub f: Option<Vector4<f64>>,
}

impl Sample {
    /// A sample with position, velocity and acceleration only.
    pub fn kinematic(t: f64, p: Vector3<f64>, v: Vector3<f64>, a: Vector3<f64>) -> Self {
        Sample {
            t,
            p,
            v,
            a,
            jerk: None,
            snap: None,
            heading: 0.0,
            heading_rate: 0.0,
            q: None,
            w: None,
            f: None,
        }
    }

    /// This sample held at time `t` with every rate set to zero (velocity,
    /// acceleration, jerk, snap, heading rate, body rates): the reference
    /// before the start or after the end of a trajectory.
    pub fn held_at(&self, t: f64) -> Self {
        let zero = Vector3::zeros();
        Sample {
            t,
            v: zero,
            a: zero,
            jerk: self.jerk.map(|_| zero),
            snap: self.snap.map(|_| zero),
            heading_rate: 0.0,
            w: self.w.map(|_| zero),
            ..self.clone()
        }
    }
}

/// Interpolates between samples `s0` and `s1` at time `t` (`s0.t <= t <= s1.t`).
///
/// Position is a cubic Hermite interpolant of position and velocity (exact for
/// piecewise-constant acceleration up to O(h^3)); every other field is linear;
/// the quaternion is linearly blended (sign-aligned) and renormalised. An
/// optional field is present only if both samples have it.
pub fn interpolate(s0: &Sample, s1: &Sample, t: f64) -> Sample {
    let h = s1.t - s0.t;
    let s = if h > 0.0 {
        ((t - s0.t) / h).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp3 = |a: &Vector3<f64>, b: &Vector3<f64>| a + (b - a) * s;
    let lerp4 = |a: &Vector4<f64>, b: &Vector4<f64>| a + (b - a) * s;
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    let p = s0.p * h00 + s0.v * (h10 * h) + s1.p * h01 + s1.v * (h11 * h);
    let q = match (s0.q, s1.q) {
        (Some(a), Some(b)) => {
            let b = if a.dot(&b) < 0.0 { -b } else { b };
            let m = lerp4(&a, &b);
            Some(m / m.norm())
        }
        _ => None,
    };
    Sample {
        t,
        p,
        v: lerp3(&s0.v, &s1.v),
        a: lerp3(&s0.a, &s1.a),
        jerk: s0.jerk.zip(s1.jerk).map(|(a, b)| lerp3(&a, &b)),
        snap: s0.snap.zip(s1.snap).map(|(a, b)| lerp3(&a, &b)),
        heading: s0.heading + (s1.heading - s0.heading) * s,
        heading_rate: s0.heading_rate + (s1.heading_rate - s0.heading_rate) * s,
        q,
        w: s0.w.zip(s1.w).map(|(a, b)| lerp3(&a, &b)),
        f: s0.f.zip(s1.f).map(|(a, b)| lerp4(&a, &b)),
    }
}

/// Times `0, dt, 2 dt, ...` up to `end`, plus `end` itself when the grid
/// misses it: where a generator samples its plan. A plan longer than
/// [`MAX_DURATION_S`] or a grid of more than [`MAX_RESAMPLE_STEPS`] steps is
/// an error before anything is allocated.
pub(crate) fn sample_times(end: f64, dt: f64) -> Result<Vec<f64>, TrajError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TrajError::invalid("dt", format!("{dt}, expected a finite positive step")));
    }
    if !(end.is_finite() && end > 0.0 && end <= MAX_DURATION_S) {
        return Err(TrajError::invalid(
            "duration",
            format!("the plan lasts {end} s, expected a trajectory of more than 0 and at most {MAX_DURATION_S} s"),
        ));
    }
    let steps = (end / dt).floor();
    if steps > MAX_RESAMPLE_STEPS as f64 {
        return Err(TrajError::invalid(
            "dt",
            format!("{dt} s gives {steps} samples over {end} s, expected at most {MAX_RESAMPLE_STEPS}"),
        ));
    }
    let steps = steps as usize;
    let mut times: Vec<f64> = (0..=steps).map(|k| k as f64 * dt).collect();
    if end - times[times.len() - 1] > 1e-9 * dt {
        times.push(end);
    }
    Ok(times)
}
