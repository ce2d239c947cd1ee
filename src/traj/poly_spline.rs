//! The minimum-snap spline through waypoints with given segment durations,
//! rest to rest: degree-7 polynomials per segment, C6 at interior knots,
//! velocity, acceleration and jerk zero at both ends (the Euler-Lagrange
//! conditions of minimising the integral of squared snap), solved as one
//! banded linear system for the three axes.

use nalgebra::Vector3;

use super::banded::BandedMatrix;
use super::TrajError;

/// Coefficients per segment polynomial (degree 7).
const NC: usize = 8;

/// A piecewise-polynomial trajectory through waypoints.
#[derive(Debug, Clone)]
pub struct PolySpline {
    /// Segment start times (s); `knots[i + 1] - knots[i]` is segment `i`'s duration.
    knots: Vec<f64>,
    /// Per segment, coefficients of `p(tau) = sum c_k tau^k` in the
    /// normalised time `tau = (t - knots[i]) / T_i`, per axis.
    coeffs: Vec<[[f64; 3]; NC]>,
}

/// `k! / (k - r)!`, the factor of `tau^(k - r)` in the `r`-th derivative of `tau^k`.
fn falling(k: usize, r: usize) -> f64 {
    if r > k {
        return 0.0;
    }
    ((k - r + 1)..=k).map(|x| x as f64).product()
}

impl PolySpline {
    /// The minimum-snap spline through `waypoints` (at least 2) with segment
    /// `durations` (one per gap, all positive), starting and ending at rest.
    pub fn min_snap(waypoints: &[Vector3<f64>], durations: &[f64]) -> Result<Self, TrajError> {
        let m = durations.len();
        if waypoints.len() < 2 || waypoints.len() != m + 1 {
            return Err(TrajError::invalid(
                "durations",
                format!(
                    "{m} durations for {} waypoints, expected one per gap",
                    waypoints.len()
                ),
            ));
        }
        if let Some(i) = durations.iter().position(|d| !(d.is_finite() && *d > 0.0)) {
            return Err(TrajError::invalid(
                format!("durations[{i}]"),
                format!("{}, expected a finite positive duration", durations[i]),
            ));
        }
        let n = NC * m;
        let mut a = BandedMatrix::zeros(n, 11, 11);
        let mut b = vec![[0.0; 3]; n];
        let w = |i: usize| [waypoints[i].x, waypoints[i].y, waypoints[i].z];
        let mut row = 0;
        // Start: position, then derivatives 1..3 zero (tau = 0).
        for r in 0..4 {
            a.set(row, r, falling(r, r));
            b[row] = if r == 0 { w(0) } else { [0.0; 3] };
            row += 1;
        }
        for i in 0..m - 1 {
            let (c0, c1) = (NC * i, NC * (i + 1));
            for k in 0..NC {
                a.set(row, c0 + k, 1.0);
            }
            b[row] = w(i + 1);
            row += 1;
            a.set(row, c1, 1.0);
            b[row] = w(i + 1);
            row += 1;
            let ratio = durations[i] / durations[i + 1];
            for r in 1..=6 {
                for k in r..NC {
                    a.set(row, c0 + k, falling(k, r));
                }
                a.set(row, c1 + r, -falling(r, r) * ratio.powi(r as i32));
                row += 1;
            }
        }
        // End: position, then derivatives 1..3 zero (tau = 1).
        let c0 = NC * (m - 1);
        for r in 0..4 {
            for k in r..NC {
                a.set(row, c0 + k, falling(k, r));
            }
            b[row] = if r == 0 { w(m) } else { [0.0; 3] };
            row += 1;
        }
        a.solve(&mut b)?;
        let coeffs = (0..m)
            .map(|i| std::array::from_fn(|k| b[NC * i + k]))
            .collect();
        let mut knots = Vec::with_capacity(m + 1);
        knots.push(0.0);
        for d in durations {
            knots.push(knots[knots.len() - 1] + d);
        }
        Ok(PolySpline { knots, coeffs })
    }

    /// The knot times (s), starting at 0.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// The same path flown `factor` times slower (durations multiplied by `factor`).
    pub fn time_scaled(&self, factor: f64) -> Self {
        PolySpline {
            knots: self.knots.iter().map(|t| t * factor).collect(),
            coeffs: self.coeffs.clone(),
        }
    }

    /// Derivative `r` (0 = position ... 4 = snap) of segment `seg` at
    /// normalised time `tau` in [0, 1].
    pub fn segment_derivative(&self, seg: usize, tau: f64, r: usize) -> Vector3<f64> {
        let dur = self.knots[seg + 1] - self.knots[seg];
        let c = &self.coeffs[seg];
        let mut out = [0.0; 3];
        for k in (r..NC).rev() {
            let f = falling(k, r);
            for (ax, o) in out.iter_mut().enumerate() {
                *o = *o * tau + f * c[k][ax];
            }
        }
        Vector3::from(out) / dur.powi(r as i32)
    }

    /// Derivative `r` at time `t`, clamped to the spline's time span.
    pub fn derivative(&self, t: f64, r: usize) -> Vector3<f64> {
        let m = self.coeffs.len();
        let t = t.clamp(0.0, self.duration());
        let seg = (self.knots.partition_point(|k| *k <= t).max(1) - 1).min(m - 1);
        let tau = (t - self.knots[seg]) / (self.knots[seg + 1] - self.knots[seg]);
        self.segment_derivative(seg, tau, r)
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.coeffs.len()
    }
}
