//! One segment of the point-mass planner: the three axes synchronised to
//! the slowest one, and its exact peak thrust and speed.

use nalgebra::Vector3;

use super::pmm_axis::{min_time, with_duration, AxisLimits, AxisProfile};
use super::stats::thrust_acceleration;
use super::TrajError;

/// One synchronised segment: three axis profiles of equal duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PmmSegment {
    /// Duration (s).
    pub duration: f64,
    /// The x, y, z profiles.
    pub axes: [AxisProfile; 3],
}

/// What bounds a segment: the thrust-acceleration norm, the speed norm, drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SegmentBounds {
    /// Thrust acceleration limit `n g` (m/s^2).
    pub a_thrust: f64,
    /// Speed cap (m/s), `f64::INFINITY` for none.
    pub v_max: f64,
    /// Linear drag per unit mass, per world axis (1/s).
    pub drag: Vector3<f64>,
}

/// Duration steps tried when an axis cannot be stretched to the slowest's time.
const STRETCH_STEPS: usize = 400;

impl PmmSegment {
    /// Position, velocity, acceleration at time `t` from the segment start.
    pub fn eval(&self, t: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let e = self.axes.map(|ax| ax.eval(t));
        (
            Vector3::new(e[0].0, e[1].0, e[2].0),
            Vector3::new(e[0].1, e[1].1, e[2].1),
            Vector3::new(e[0].2, e[1].2, e[2].2),
        )
    }

    /// The constant-acceleration pieces `(start, end)` between all axes' switches.
    fn pieces(&self) -> Vec<(f64, f64)> {
        let mut ts = vec![0.0, self.duration];
        for ax in &self.axes {
            ts.extend(
                ax.switch_times()
                    .iter()
                    .copied()
                    .filter(|t| *t > 0.0 && *t < self.duration),
            );
        }
        ts.sort_by(f64::total_cmp);
        ts.windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| (w[0], w[1]))
            .collect()
    }

    /// Per piece: the piece's acceleration and the velocities at its ends.
    pub(crate) fn piece_states(&self) -> Vec<(Vector3<f64>, [Vector3<f64>; 2])> {
        self.pieces()
            .into_iter()
            .map(|(t0, t1)| {
                let (_, _, a) = self.eval(0.5 * (t0 + t1));
                let (_, v0, _) = self.eval(t0);
                let (_, v1, _) = self.eval(t1);
                (a, [v0, v1])
            })
            .collect()
    }

    /// Largest thrust-acceleration norm over the segment (exact: the norm is
    /// convex along each constant-acceleration piece, so its maximum is at an end).
    pub(crate) fn peak_thrust(&self, drag: &Vector3<f64>) -> f64 {
        let mut peak: f64 = 0.0;
        for (a, vs) in self.piece_states() {
            for v in vs {
                peak = peak.max(thrust_acceleration(&a, &v, drag).norm());
            }
        }
        peak
    }

    /// Largest speed over the segment (exact, at piece ends).
    pub(crate) fn max_speed(&self) -> f64 {
        self.piece_states()
            .iter()
            .flat_map(|(_, vs)| vs.iter().map(|v| v.norm()))
            .fold(0.0, f64::max)
    }
}

/// The axes' minimum-time profiles synchronised to the slowest; returns the
/// segment and the slowest axis.
pub(crate) fn synchronise(
    p0: &Vector3<f64>,
    v0: &Vector3<f64>,
    p1: &Vector3<f64>,
    v1: &Vector3<f64>,
    lims: &[AxisLimits; 3],
) -> Result<(PmmSegment, usize), TrajError> {
    let mut fastest = [None; 3];
    for k in 0..3 {
        fastest[k] = Some(
            min_time(p0[k], v0[k], p1[k], v1[k], &lims[k]).ok_or_else(|| {
                TrajError::invalid(
                    "pmm segment",
                    format!(
                        "axis {k}: boundary speed {} or {} above the axis cap {}",
                        v0[k], v1[k], lims[k].v_max
                    ),
                )
            })?,
        );
    }
    let fastest = fastest.map(|p| p.expect("set above"));
    let slowest = (0..3)
        .max_by(|&i, &j| fastest[i].duration().total_cmp(&fastest[j].duration()))
        .expect("three axes");
    let t_min = fastest[slowest].duration();
    let stretch = |k: usize, duration: f64| {
        if k == slowest && duration == t_min {
            Some(fastest[k])
        } else {
            with_duration(p0[k], v0[k], p1[k], v1[k], &lims[k], duration)
        }
    };
    // An axis may have no profile of the slowest axis's time within its
    // limits (the double integrator's infeasible time intervals); the
    // segment then takes the next duration, in 0.5 % steps, all axes admit.
    let mut duration = t_min;
    for _ in 0..STRETCH_STEPS {
        if let [Some(x), Some(y), Some(z)] = [0, 1, 2].map(|k| stretch(k, duration)) {
            return Ok((
                PmmSegment {
                    duration,
                    axes: [x, y, z],
                },
                slowest,
            ));
        }
        duration *= 1.005;
    }
    let stuck: Vec<String> = (0..3)
        .filter(|&k| stretch(k, t_min * 1.01).is_none())
        .map(|k| {
            format!(
                "axis {k}: {} m at {} m/s to {} m at {} m/s within {:?}",
                p0[k], v0[k], p1[k], v1[k], lims[k]
            )
        })
        .collect();
    Err(TrajError::invalid(
        "pmm segment",
        format!(
            "no common duration of the axes from {t_min} s to {duration} s ({})",
            stuck.join("; ")
        ),
    ))
}
