//! One segment of the point-mass planner: the three axes synchronised to
//! the slowest one, its peak thrust and speed, and the limited thrust (and
//! speed) decomposition that gives the slowest axis what the others leave.

use nalgebra::Vector3;

use super::pmm_axis::{min_time, with_duration, AxisLimits, AxisProfile};
use super::stats::{thrust_acceleration, G};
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

/// Fixed-point steps of the decomposition per call.
const DECOMPOSITION_STEPS: usize = 4;
/// Duration steps tried when an axis cannot be stretched to the slowest's time.
const STRETCH_STEPS: usize = 400;
/// Bisection steps of the final feasibility scaling.
const BISECTION_STEPS: usize = 40;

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
    fn piece_states(&self) -> Vec<(Vector3<f64>, [Vector3<f64>; 2])> {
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

/// The equal per-axis decomposition of the thrust and speed limits: every
/// axis may use `a` with `3 a^2 + 2 g a + g^2 = a_T^2` (all three at once
/// upward stays within the thrust norm), z downward at most free fall; each
/// axis speed `v_max / sqrt(3)`.
pub(crate) fn equal_limits(bounds: &SegmentBounds) -> [AxisLimits; 3] {
    let a = (-2.0 * G + (4.0 * G * G - 12.0 * (G * G - bounds.a_thrust * bounds.a_thrust)).sqrt())
        / 6.0;
    let v = bounds.v_max / 3f64.sqrt();
    let axis = AxisLimits {
        a_max: a,
        a_min: -a,
        v_max: v,
    };
    [
        axis,
        axis,
        AxisLimits {
            a_min: -a.min(G),
            ..axis
        },
    ]
}

/// The limited thrust (and speed) decomposition of one segment.
///
/// Starting from `lims`, repeats: synchronise; give the slowest axis, for
/// each direction it accelerates in, the acceleration left by the other
/// axes' thrust components (incl. gravity and drag) in the pieces where it
/// does, but never less than the equal decomposition; give its cruise speed
/// what the others' velocities leave of the speed cap. Then makes the segment feasible by bisection: the speed caps between
/// the equal decomposition (always within the cap) and the grown ones, and
/// one common factor on all acceleration limits, the largest whose peak
/// thrust stays within `a_T`. Returns the segment and the limits used.
pub(crate) fn decompose(
    p0: &Vector3<f64>,
    v0: &Vector3<f64>,
    p1: &Vector3<f64>,
    v1: &Vector3<f64>,
    lims: &[AxisLimits; 3],
    bounds: &SegmentBounds,
) -> Result<(PmmSegment, [AxisLimits; 3]), TrajError> {
    let mut lims = *lims;
    let eq = equal_limits(bounds);
    let at2 = bounds.a_thrust * bounds.a_thrust;
    for _ in 0..DECOMPOSITION_STEPS {
        let (seg, s) = synchronise(p0, v0, p1, v1, &lims)?;
        let (mut other_up, mut other_down, mut other_speed): (f64, f64, Option<f64>) =
            (0.0, 0.0, None);
        for (a, vs) in seg.piece_states() {
            for v in vs {
                let mut thrust = thrust_acceleration(&a, &v, &bounds.drag);
                thrust[s] = 0.0;
                if a[s] > 0.0 {
                    other_up = other_up.max(thrust.norm_squared());
                } else if a[s] < 0.0 {
                    other_down = other_down.max(thrust.norm_squared());
                } else {
                    let mut vo = v;
                    vo[s] = 0.0;
                    other_speed = Some(other_speed.unwrap_or(0.0).max(vo.norm_squared()));
                }
            }
        }
        let offset = if s == 2 { G } else { 0.0 };
        if other_up < at2 {
            lims[s].a_max = ((at2 - other_up).sqrt() - offset).max(eq[s].a_max);
        }
        if other_down < at2 {
            let down = (-(at2 - other_down).sqrt() - offset).min(eq[s].a_min);
            lims[s].a_min = if s == 2 { down.max(-G) } else { down };
        }
        if let Some(o) = other_speed {
            let vb = v0[s].abs().max(v1[s].abs());
            if bounds.v_max.is_finite() && o < bounds.v_max * bounds.v_max {
                lims[s].v_max = (bounds.v_max * bounds.v_max - o).sqrt().max(vb);
            }
        }
    }
    let grown = lims;
    let with_caps = |mu: f64| {
        let mut l = grown;
        for k in 0..3 {
            if bounds.v_max.is_finite() {
                l[k].v_max = eq[k].v_max + mu * (grown[k].v_max - eq[k].v_max);
            }
        }
        l
    };
    let speed_ok = |l: &[AxisLimits; 3]| -> Result<bool, TrajError> {
        Ok(!bounds.v_max.is_finite()
            || synchronise(p0, v0, p1, v1, l)?.0.max_speed() <= bounds.v_max * (1.0 + 1e-9))
    };
    let mut lims = grown;
    if !speed_ok(&grown)? {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            if speed_ok(&with_caps(mid))? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lims = with_caps(lo);
    }
    let scaled = |k: f64| {
        let mut l = lims.map(|l| AxisLimits {
            a_max: l.a_max * k,
            a_min: l.a_min * k,
            v_max: l.v_max,
        });
        l[2].a_min = l[2].a_min.max(-G);
        l
    };
    let thrust_ok = |k: f64| -> Result<bool, TrajError> {
        Ok(synchronise(p0, v0, p1, v1, &scaled(k))?
            .0
            .peak_thrust(&bounds.drag)
            <= bounds.a_thrust)
    };
    let (mut lo, mut hi) = (0.0, 2.0);
    if thrust_ok(1.0)? {
        lo = 1.0;
    } else {
        hi = 1.0;
    }
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if thrust_ok(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    if lo == 0.0 {
        return Err(TrajError::invalid(
            "pmm segment",
            "no acceleration keeps the thrust within the limit (drag too large?)",
        ));
    }
    let lims = scaled(lo);
    Ok((synchronise(p0, v0, p1, v1, &lims)?.0, lims))
}
