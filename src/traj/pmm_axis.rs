//! One axis of the point-mass planner: the double integrator's minimum-time
//! profile between two (position, velocity) states under acceleration bounds
//! and a speed cap (bang-bang, or bang-singular-bang at the cap), and the
//! profile of a prescribed longer duration (for axis synchronisation).

/// Bounds of one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Largest acceleration (> 0, m/s^2).
    pub a_max: f64,
    /// Smallest acceleration (< 0, m/s^2).
    pub a_min: f64,
    /// Speed cap of the axis (> 0, m/s; `f64::INFINITY` for none).
    pub v_max: f64,
}

/// A piecewise-constant-acceleration profile: three phases (duration,
/// acceleration), the middle one a cruise (zero acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisProfile {
    /// Start position (m).
    pub p0: f64,
    /// Start velocity (m/s).
    pub v0: f64,
    /// The phases `(duration s, acceleration m/s^2)`.
    pub phases: [(f64, f64); 3],
}

/// Relative tolerance of the phase-time checks.
const EPS: f64 = 1e-9;

impl AxisProfile {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }

    /// Position, velocity and acceleration at time `t` from the profile's
    /// start (clamped to the profile's span; the acceleration at a phase
    /// boundary is the next phase's).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (mut p, mut v) = (self.p0, self.v0);
        let mut rest = t.max(0.0);
        for (i, &(d, a)) in self.phases.iter().enumerate() {
            let last = i == 2;
            if rest < d || last {
                let h = rest.min(d);
                return (p + v * h + 0.5 * a * h * h, v + a * h, a);
            }
            p += v * d + 0.5 * a * d * d;
            v += a * d;
            rest -= d;
        }
        unreachable!("the last phase returns")
    }

    /// The times (from the start) at which a phase ends, excluding the end.
    pub fn switch_times(&self) -> [f64; 2] {
        [self.phases[0].0, self.phases[0].0 + self.phases[1].0]
    }
}

/// The minimum-time profile from `(p0, v0)` to `(p1, v1)`, or `None` when a
/// boundary speed exceeds the cap or the limits are not usable.
pub fn min_time(p0: f64, v0: f64, p1: f64, v1: f64, lim: &AxisLimits) -> Option<AxisProfile> {
    let (a, d, cap) = (lim.a_max, -lim.a_min, lim.v_max);
    if !(a > 0.0 && d > 0.0 && cap > 0.0)
        || v0.abs() > cap * (1.0 + EPS)
        || v1.abs() > cap * (1.0 + EPS)
    {
        return None;
    }
    let dp = p1 - p0;
    let mut best: Option<AxisProfile> = None;
    let mut consider = |phases: [(f64, f64); 3]| {
        if phases.iter().all(|p| p.0 >= -EPS * (1.0 + p.0.abs())) {
            let phases = phases.map(|(t, acc)| (t.max(0.0), acc));
            let prof = AxisProfile { p0, v0, phases };
            if best.map_or(true, |b| prof.duration() < b.duration()) {
                best = Some(prof);
            }
        }
    };
    // Accelerate then decelerate: peak velocity vm >= max(v0, v1).
    let x = (2.0 * dp * a * d + v0 * v0 * d + v1 * v1 * a) / (a + d);
    if x >= 0.0 {
        for vm in [x.sqrt(), -x.sqrt()] {
            if vm < v0.max(v1) - EPS * (1.0 + vm.abs()) {
                continue;
            }
            if vm > cap {
                let ramps = (cap * cap - v0 * v0) / (2.0 * a) + (cap * cap - v1 * v1) / (2.0 * d);
                consider([
                    ((cap - v0) / a, a),
                    ((dp - ramps) / cap, 0.0),
                    ((cap - v1) / d, -d),
                ]);
            } else {
                consider([((vm - v0) / a, a), (0.0, 0.0), ((vm - v1) / d, -d)]);
            }
        }
    }
    // Decelerate then accelerate: lowest velocity vm <= min(v0, v1).
    let y = (a * v0 * v0 + d * v1 * v1 - 2.0 * a * d * dp) / (a + d);
    if y >= 0.0 {
        for vm in [-y.sqrt(), y.sqrt()] {
            if vm > v0.min(v1) + EPS * (1.0 + vm.abs()) {
                continue;
            }
            if vm < -cap {
                let ramps = (v0 * v0 - cap * cap) / (2.0 * d) + (v1 * v1 - cap * cap) / (2.0 * a);
                consider([
                    ((v0 + cap) / d, -d),
                    ((ramps - dp) / cap, 0.0),
                    ((v1 + cap) / a, a),
                ]);
            } else {
                consider([((v0 - vm) / d, -d), (0.0, 0.0), ((v1 - vm) / a, a)]);
            }
        }
    }
    best
}

/// A profile of exactly `duration` (at least the minimum time) from
/// `(p0, v0)` to `(p1, v1)` with both accelerations scaled down by one common
/// factor (two phases, or three with a cruise at the cap when the two-phase
/// one would exceed it); among the solutions the one using the smallest
/// fraction of the limits. `None` if there is none within the limits.
///
/// When the limits are asymmetric and no such profile exists, the symmetric
/// limits `+-min(a_max, -a_min)` are tried too.
pub fn with_duration(
    p0: f64,
    v0: f64,
    p1: f64,
    v1: f64,
    lim: &AxisLimits,
    duration: f64,
) -> Option<AxisProfile> {
    scaled_with_duration(p0, v0, p1, v1, lim, duration).or_else(|| {
        let a = lim.a_max.min(-lim.a_min);
        let symmetric = AxisLimits {
            a_max: a,
            a_min: -a,
            v_max: lim.v_max,
        };
        if symmetric == *lim {
            None
        } else {
            scaled_with_duration(p0, v0, p1, v1, &symmetric, duration)
        }
    })
}

fn scaled_with_duration(
    p0: f64,
    v0: f64,
    p1: f64,
    v1: f64,
    lim: &AxisLimits,
    duration: f64,
) -> Option<AxisProfile> {
    let (a, d, cap, tt) = (lim.a_max, -lim.a_min, lim.v_max, duration);
    let (dp, dv) = (p1 - p0, v1 - v0);
    let e = dp - v0 * tt;
    let mut best: Option<(f64, AxisProfile)> = None;
    // u1 = c (sign s), u2 = -r c; r = d/a for accelerate-first, a/d otherwise.
    for (s, r, first_limit) in [(1.0, d / a, a), (-1.0, a / d, d)] {
        let (qa, qb, qc) = (
            0.5 * dv,
            e - dv * tt,
            r * tt * (0.5 * dv * tt - e) / (1.0 + r),
        );
        let mut roots = [f64::NAN; 2];
        if qa.abs() <= 1e-12 * (qb.abs() + qc.abs() / tt.max(1e-12)) {
            if qb != 0.0 {
                roots[0] = -qc / qb;
            } else {
                roots[0] = r * tt / (1.0 + r);
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                roots = [(-qb + sq) / (2.0 * qa), (-qb - sq) / (2.0 * qa)];
            }
        }
        for t1 in roots {
            if !(t1 >= -EPS * tt && t1 <= tt * (1.0 + EPS)) {
                continue;
            }
            let t1 = t1.clamp(0.0, tt);
            let t2 = tt - t1;
            let den_v = t1 - r * t2;
            let den_p = 0.5 * t1 * t1 + t1 * t2 - 0.5 * r * t2 * t2;
            let c = if den_v.abs() * tt >= den_p.abs() {
                dv / den_v
            } else {
                e / den_p
            };
            if !c.is_finite() || c * s < 0.0 {
                continue;
            }
            let usage = c.abs() / first_limit;
            if usage > 1.0 + 1e-7 {
                continue;
            }
            let vpeak = v0 + c * t1;
            let prof = if vpeak.abs() > cap {
                match cruise_profile(p0, v0, v1, dp, tt, r, vpeak.signum() * cap) {
                    Some((c3, prof)) if c3.abs() / first_limit <= 1.0 + 1e-7 => prof,
                    _ => continue,
                }
            } else {
                AxisProfile {
                    p0,
                    v0,
                    phases: [(t1, c), (0.0, 0.0), (t2, -r * c)],
                }
            };
            if best.map_or(true, |(u, _)| usage < u) {
                best = Some((usage, prof));
            }
        }
    }
    best.map(|(_, p)| p)
}

/// The three-phase profile of duration `tt` cruising at velocity `vc`
/// (|vc| = cap): ramps with accelerations `u1`, `-r u1`; returns `(u1, profile)`.
fn cruise_profile(
    p0: f64,
    v0: f64,
    v1: f64,
    dp: f64,
    tt: f64,
    r: f64,
    vc: f64,
) -> Option<(f64, AxisProfile)> {
    // With w = 1 / u1: t1 = (vc - v0) w, t3 = (vc - v1) w / r, and the
    // distance condition is linear in w.
    let den = 0.5 * (vc - v0).powi(2) + 0.5 * (vc - v1).powi(2) / r;
    if den <= 0.0 {
        return None;
    }
    let w = (vc * tt - dp) / den;
    let (t1, t3) = ((vc - v0) * w, (vc - v1) * w / r);
    let t2 = tt - t1 - t3;
    if !(w.is_finite() && w != 0.0) || t1 < -EPS * tt || t3 < -EPS * tt || t2 < -EPS * tt {
        return None;
    }
    let u1 = 1.0 / w;
    Some((
        u1,
        AxisProfile {
            p0,
            v0,
            phases: [
                (t1.max(0.0), u1),
                (t2.max(0.0), 0.0),
                (t3.max(0.0), -r * u1),
            ],
        },
    ))
}
