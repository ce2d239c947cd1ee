//! The limited thrust (and speed) decomposition of a PMM segment: the equal
//! per-axis split of the thrust and speed limits, grown for the slowest axis
//! by what the other axes leave, then made exactly feasible by bisection.

use nalgebra::Vector3;

use super::pmm_axis::AxisLimits;
use super::pmm_segment::{synchronise, PmmSegment, SegmentBounds};
use super::stats::{thrust_acceleration, G};
use super::TrajError;

/// Fixed-point steps of the decomposition per call.
const DECOMPOSITION_STEPS: usize = 4;
/// Bisection steps of the final feasibility scaling.
const BISECTION_STEPS: usize = 40;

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
