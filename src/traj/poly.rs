//! The Poly generator: a minimum-snap spline through the waypoints, rest to
//! rest, time-scaled so that the peak thrust acceleration reaches its limit.
//!
//! Segment durations are first allocated proportional to the square root of
//! the segment length (the time of a bang-bang move at fixed acceleration
//! scales so); the spline is solved once; then all durations are scaled by one
//! factor `lambda`. Uniform scaling keeps the path and scales acceleration by
//! `1 / lambda^2`, so the limit fixes `lambda` in closed form per evaluation
//! point (a quadratic in `1 / lambda^2`), and the smallest admissible
//! `lambda` over a dense grid of points per segment is taken. With a
//! body-rate limit, `lambda` is then increased (doubling, then bisection)
//! until the flatness body rates (no drag, heading 0) respect it on a grid;
//! body rates shrink monotonically as the path is flown slower.

use nalgebra::Vector3;

use super::flatness::{flat_state, FlatnessParams};
use super::poly_spline::PolySpline;
use super::sample::{sample_times, Sample};
use super::stats::{gravity, G};
use super::{TrajError, Trajectory};

/// Evaluation points per segment used to find the peak acceleration.
const POINTS_PER_SEGMENT: usize = 400;
/// Evaluation points per segment used to check the body rates.
const RATE_POINTS_PER_SEGMENT: usize = 100;
/// Doublings and bisection steps of the body-rate time scaling.
const RATE_SEARCH_STEPS: usize = 40;

/// How the thrust limit `n g` bounds the acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrustLimit {
    /// `|a - g| <= n g`: the mass-normalised thrust norm (default).
    ThrustNorm,
    /// `|a| <= (n - 1) g`: the conservative bound (by the triangle
    /// inequality it implies the thrust norm bound); the paper's Poly files
    /// match it (their peak `|a|` is `(n - 1) g`).
    AccelerationNorm,
}

/// Settings of the Poly generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolyOptions {
    /// Thrust-to-weight limit `n` (the thrust acceleration limit is `n g`); no default.
    pub thrust_g: f64,
    /// How the limit bounds the acceleration; default [`ThrustLimit::ThrustNorm`].
    pub limit: ThrustLimit,
}

impl PolyOptions {
    /// Options for limit `n` with the default [`ThrustLimit::ThrustNorm`].
    pub fn new(thrust_g: f64) -> Self {
        PolyOptions {
            thrust_g,
            limit: ThrustLimit::ThrustNorm,
        }
    }
}

/// Generates the time-scaled minimum-snap spline through `waypoints`.
pub fn generate_poly(
    waypoints: &[Vector3<f64>],
    options: &PolyOptions,
) -> Result<PolySpline, TrajError> {
    let n = options.thrust_g;
    if !(n.is_finite() && n > 1.0) {
        return Err(TrajError::invalid(
            "thrust_g",
            format!("{n}, expected a limit above 1 g (hover)"),
        ));
    }
    let mut durations = Vec::with_capacity(waypoints.len().saturating_sub(1));
    for (i, pair) in waypoints.windows(2).enumerate() {
        let d = (pair[1] - pair[0]).norm();
        if d == 0.0 {
            return Err(TrajError::invalid(
                format!("waypoints[{}]", i + 1),
                "repeats the previous waypoint",
            ));
        }
        durations.push(d.sqrt());
    }
    let base = PolySpline::min_snap(waypoints, &durations)?;
    // mu = 1 / lambda^2 multiplies the base spline's accelerations.
    let a_lim = n * G;
    let mut mu = f64::INFINITY;
    for seg in 0..base.segments() {
        for k in 0..=POINTS_PER_SEGMENT {
            let a = base.segment_derivative(seg, k as f64 / POINTS_PER_SEGMENT as f64, 2);
            mu = mu.min(admissible_scale(&a, a_lim, options.limit));
        }
    }
    if !mu.is_finite() {
        return Err(TrajError::invalid(
            "waypoints",
            "the spline has no acceleration to scale",
        ));
    }
    Ok(base.time_scaled(1.0 / mu.sqrt()))
}

/// [`generate_poly`], then flown slower where needed so that the body rates
/// (flatness, no drag, heading 0) stay within `max_body_rate` per body axis
/// (rad/s, each > 0).
pub fn generate_poly_rate_limited(
    waypoints: &[Vector3<f64>],
    options: &PolyOptions,
    max_body_rate: &Vector3<f64>,
) -> Result<PolySpline, TrajError> {
    if max_body_rate.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(TrajError::invalid(
            "max_body_rate",
            format!("{max_body_rate:?}, expected positive rates in rad/s"),
        ));
    }
    let thrust_limited = generate_poly(waypoints, options)?;
    let unit = thrust_limited.time_scaled(1.0 / thrust_limited.duration());
    let scale = rate_limited_scale(&unit, thrust_limited.duration(), max_body_rate)?;
    Ok(unit.time_scaled(scale))
}

/// The smallest time scale at least `lambda` at which the body rates of
/// `base` flown `scale` times slower stay within `limit` on the grid.
fn rate_limited_scale(
    base: &PolySpline,
    lambda: f64,
    limit: &Vector3<f64>,
) -> Result<f64, TrajError> {
    let params = FlatnessParams::new(1.0)?;
    let within = |scale: f64| {
        (0..base.segments()).all(|seg| {
            (0..=RATE_POINTS_PER_SEGMENT).all(|k| {
                let tau = k as f64 / RATE_POINTS_PER_SEGMENT as f64;
                let d = |r: usize| base.segment_derivative(seg, tau, r) / scale.powi(r as i32);
                let mut s = Sample::kinematic(0.0, d(0), d(1), d(2));
                s.jerk = Some(d(3));
                let w = flat_state(&s, &params).w;
                (0..3).all(|i| w[i].abs() <= limit[i])
            })
        })
    };
    if within(lambda) {
        return Ok(lambda);
    }
    let (mut lo, mut hi) = (lambda, 2.0 * lambda);
    let mut steps = 0;
    while !within(hi) {
        (lo, hi) = (hi, 2.0 * hi);
        steps += 1;
        if steps == RATE_SEARCH_STEPS {
            return Err(TrajError::invalid(
                "max_body_rate",
                format!("{limit:?} not met even {hi} times slower"),
            ));
        }
    }
    for _ in 0..RATE_SEARCH_STEPS {
        let mid = 0.5 * (lo + hi);
        if within(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// The largest `mu` with the limit holding for acceleration `mu a`.
fn admissible_scale(a: &Vector3<f64>, a_lim: f64, limit: ThrustLimit) -> f64 {
    let aa = a.norm_squared();
    if aa == 0.0 {
        return f64::INFINITY;
    }
    match limit {
        ThrustLimit::AccelerationNorm => (a_lim - G) / aa.sqrt(),
        ThrustLimit::ThrustNorm => {
            // |mu a - g|^2 = aa mu^2 - 2 (a.g) mu + G^2 <= a_lim^2, larger root.
            let ag = a.dot(&gravity());
            (ag + (ag * ag - aa * (G * G - a_lim * a_lim)).sqrt()) / aa
        }
    }
}

impl PolySpline {
    /// Samples the spline every `dt` seconds (and at its end) into a
    /// [`Trajectory`] with jerk and snap; heading fixed at 0.
    pub fn to_trajectory(&self, dt: f64) -> Result<Trajectory, TrajError> {
        let samples = sample_times(self.duration(), dt)?
            .into_iter()
            .map(|t| {
                let mut s = Sample::kinematic(
                    t,
                    self.derivative(t, 0),
                    self.derivative(t, 1),
                    self.derivative(t, 2),
                );
                s.jerk = Some(self.derivative(t, 3));
                s.snap = Some(self.derivative(t, 4));
                s
            })
            .collect();
        Trajectory::new(samples, true)
    }
}
