//! The PMM generator: point-mass minimum-time flight through waypoints, rest
//! to rest. Per segment the axes fly bang-bang (or bang-singular-bang at the
//! speed cap) profiles synchronised to the slowest axis, with per-axis limits
//! from the limited thrust decomposition ([`decompose`]); the velocities at
//! the waypoints are optimised by projected gradient descent on the total
//! time.

use nalgebra::Vector3;

use super::pmm_axis::{min_time, AxisLimits};
use super::pmm_decompose::{decompose, equal_limits};
use super::pmm_segment::{PmmSegment, SegmentBounds};
use super::sample::{sample_times, Sample};
use super::stats::G;
use super::{TrajError, Trajectory};

/// Rounds of (gradient descent with fixed limits, then decomposition).
const ROUNDS: usize = 3;
/// Gradient-descent iterations per round.
const DESCENT_ITERATIONS: usize = 300;
/// Step for the finite-difference derivative of an axis time (m/s).
const FD_STEP: f64 = 1e-6;

/// Settings of the PMM generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PmmOptions {
    /// Thrust-to-weight limit `n` (thrust acceleration at most `n g`); no default.
    pub thrust_g: f64,
    /// Speed cap (m/s); default none. Waypoint velocities are kept within
    /// `v_max / sqrt(3)` per axis, cruise speeds within `v_max` in norm.
    pub v_max: Option<f64>,
    /// Linear drag per unit mass per world axis (1/s), counted in the thrust
    /// the limit bounds (the kinematics stay piecewise constant in
    /// acceleration); default none.
    pub drag: Option<Vector3<f64>>,
}

impl PmmOptions {
    /// Options for limit `n`, no speed cap, no drag.
    pub fn new(thrust_g: f64) -> Self {
        PmmOptions {
            thrust_g,
            v_max: None,
            drag: None,
        }
    }
}

/// A planned PMM trajectory: synchronised segments between waypoints.
#[derive(Debug, Clone)]
pub struct PmmTrajectory {
    /// Segment start times (s), one per segment plus the end time.
    knots: Vec<f64>,
    segments: Vec<PmmSegment>,
    waypoint_velocities: Vec<Vector3<f64>>,
}

/// Plans the minimum-time point-mass trajectory through `waypoints` (at
/// least 2), from rest to rest.
pub fn generate_pmm(
    waypoints: &[Vector3<f64>],
    options: &PmmOptions,
) -> Result<PmmTrajectory, TrajError> {
    let n = options.thrust_g;
    if !(n.is_finite() && n > 1.0) {
        return Err(TrajError::invalid(
            "thrust_g",
            format!("{n}, expected a limit above 1 g (hover)"),
        ));
    }
    if waypoints.len() < 2 {
        return Err(TrajError::invalid(
            "waypoints",
            format!("{}, expected at least 2", waypoints.len()),
        ));
    }
    let v_max = options.v_max.unwrap_or(f64::INFINITY);
    if v_max.is_nan() || v_max <= 0.0 {
        return Err(TrajError::invalid(
            "v_max",
            format!("{v_max}, expected a positive speed"),
        ));
    }
    let drag = options.drag.unwrap_or_else(Vector3::zeros);
    if drag.iter().any(|d| !(d.is_finite() && *d >= 0.0)) {
        return Err(TrajError::invalid(
            "drag",
            format!("{drag:?}, expected finite non-negative coefficients"),
        ));
    }
    let bounds = SegmentBounds {
        a_thrust: n * G,
        v_max,
        drag,
    };
    let m = waypoints.len() - 1;
    let box_v = if v_max.is_finite() {
        v_max / 3f64.sqrt()
    } else {
        f64::INFINITY
    };
    let mut lims = vec![equal_limits(&bounds); m];
    let mut vel: Vec<Vector3<f64>> = vec![Vector3::zeros(); m + 1];
    let mut segments = Vec::new();
    for _ in 0..ROUNDS {
        descend(waypoints, &mut vel, &lims, box_v);
        segments.clear();
        for i in 0..m {
            let (seg, l) = decompose(
                &waypoints[i],
                &vel[i],
                &waypoints[i + 1],
                &vel[i + 1],
                &lims[i],
                &bounds,
            )?;
            lims[i] = l;
            segments.push(seg);
        }
    }
    let mut knots = vec![0.0];
    for s in &segments {
        knots.push(knots[knots.len() - 1] + s.duration);
    }
    Ok(PmmTrajectory {
        knots,
        segments,
        waypoint_velocities: vel,
    })
}

/// Time of one segment with fixed limits: the slowest axis's minimum time.
fn segment_time(
    p0: &Vector3<f64>,
    v0: &Vector3<f64>,
    p1: &Vector3<f64>,
    v1: &Vector3<f64>,
    lims: &[AxisLimits; 3],
) -> Option<(f64, usize)> {
    let mut best = (0.0, 0);
    for k in 0..3 {
        let t = min_time(p0[k], v0[k], p1[k], v1[k], &lims[k])?.duration();
        if t > best.0 {
            best = (t, k);
        }
    }
    Some(best)
}

fn total_time(w: &[Vector3<f64>], vel: &[Vector3<f64>], lims: &[[AxisLimits; 3]]) -> f64 {
    (0..lims.len())
        .map(|i| {
            segment_time(&w[i], &vel[i], &w[i + 1], &vel[i + 1], &lims[i])
                .map_or(f64::INFINITY, |t| t.0)
        })
        .sum()
}

/// Projected gradient descent with an adaptive step on the interior
/// waypoint velocities (each axis within `[-box_v, box_v]` and the axis caps).
fn descend(w: &[Vector3<f64>], vel: &mut [Vector3<f64>], lims: &[[AxisLimits; 3]], box_v: f64) {
    let m = lims.len();
    let bound = |i: usize, k: usize| box_v.min(lims[i - 1][k].v_max).min(lims[i][k].v_max);
    let mut step = 1.0;
    let mut current = total_time(w, vel, lims);
    let mut grad: Vec<Vector3<f64>> = vec![Vector3::zeros(); m + 1];
    for _ in 0..DESCENT_ITERATIONS {
        grad.iter_mut().for_each(|g| *g = Vector3::zeros());
        for i in 0..m {
            let Some((_, k)) = segment_time(&w[i], &vel[i], &w[i + 1], &vel[i + 1], &lims[i])
            else {
                return;
            };
            let t = |v0: f64, v1: f64| {
                min_time(w[i][k], v0, w[i + 1][k], v1, &lims[i][k]).map(|p| p.duration())
            };
            let (v0, v1) = (vel[i][k], vel[i + 1][k]);
            if i > 0 {
                if let (Some(a), Some(b)) = (t(v0 + FD_STEP, v1), t(v0 - FD_STEP, v1)) {
                    grad[i][k] += (a - b) / (2.0 * FD_STEP);
                }
            }
            if i + 1 < m {
                if let (Some(a), Some(b)) = (t(v0, v1 + FD_STEP), t(v0, v1 - FD_STEP)) {
                    grad[i + 1][k] += (a - b) / (2.0 * FD_STEP);
                }
            }
        }
        let mut improved = false;
        while step > 1e-9 {
            let trial: Vec<Vector3<f64>> = (0..=m)
                .map(|i| {
                    if i == 0 || i == m {
                        return vel[i];
                    }
                    Vector3::from_fn(|k, _| {
                        let b: f64 = bound(i, k);
                        let v: f64 = vel[i][k] - step * grad[i][k];
                        v.clamp(-b, b)
                    })
                })
                .collect();
            let t = total_time(w, &trial, lims);
            if t < current {
                vel.copy_from_slice(&trial);
                current = t;
                step *= 1.5;
                improved = true;
                break;
            }
            step *= 0.5;
        }
        if !improved {
            return;
        }
    }
}

impl PmmTrajectory {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// The times at which the waypoints are passed (s), starting at 0.
    pub fn waypoint_times(&self) -> &[f64] {
        &self.knots
    }

    /// The optimised velocities at the waypoints (m/s).
    pub fn waypoint_velocities(&self) -> &[Vector3<f64>] {
        &self.waypoint_velocities
    }

    /// The synchronised segments.
    pub fn segments(&self) -> &[PmmSegment] {
        &self.segments
    }

    /// Position, velocity and acceleration at time `t` (clamped to the span).
    pub fn eval(&self, t: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let t = t.clamp(0.0, self.duration());
        let i = (self.knots.partition_point(|k| *k <= t).max(1) - 1).min(self.segments.len() - 1);
        self.segments[i].eval(t - self.knots[i])
    }

    /// Samples the plan every `dt` seconds (and at its end) into a
    /// [`Trajectory`] (no jerk: the acceleration is piecewise constant).
    pub fn to_trajectory(&self, dt: f64) -> Result<Trajectory, TrajError> {
        let samples = sample_times(self.duration(), dt)?
            .into_iter()
            .map(|t| {
                let (p, v, a) = self.eval(t);
                Sample::kinematic(t, p, v, a)
            })
            .collect();
        Trajectory::new(samples, false)
    }
}
