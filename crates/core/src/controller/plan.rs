//! The plan (predicted states and inputs on the grid nodes), its shift in
//! time and the quaternion renormalisation.

use crate::ocp::TimeGrid;

/// States `(N+1) x NX` and inputs `N x NU` on the grid's nodes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plan {
    pub xs: Vec<f64>,
    pub us: Vec<f64>,
    /// Whether the plan holds a trajectory (false before the first tick and after a reset).
    pub valid: bool,
}

impl Plan {
    pub fn new(n: usize, nx: usize, nu: usize) -> Self {
        Self { xs: vec![0.0; (n + 1) * nx], us: vec![0.0; n * nu], valid: false }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.xs.iter().chain(&self.us).all(|v| v.is_finite())
    }
}

/// `to` = `from` evaluated `tau` seconds later at every node: states linearly
/// interpolated between nodes, inputs linearly interpolated between the
/// interval starts; past the horizon the last node (input) is held.
pub(crate) fn shift(grid: &TimeGrid, from: &Plan, tau: f64, nx: usize, nu: usize, to: &mut Plan) {
    let n = grid.len();
    let times = grid.node_times();
    for (k, &tk) in times.iter().enumerate() {
        let (j, theta) = grid.locate(tk + tau);
        lerp(&from.xs[j * nx..(j + 1) * nx], &from.xs[(j + 1) * nx..(j + 2) * nx], theta, &mut to.xs[k * nx..(k + 1) * nx]);
        if k < n {
            let out = &mut to.us[k * nu..(k + 1) * nu];
            if j + 1 >= n {
                out.copy_from_slice(&from.us[(n - 1) * nu..n * nu]);
            } else {
                lerp(&from.us[j * nu..(j + 1) * nu], &from.us[(j + 1) * nu..(j + 2) * nu], theta, out);
            }
        }
    }
    to.valid = from.valid;
}

fn lerp(a: &[f64], b: &[f64], theta: f64, out: &mut [f64]) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + theta * (y - x);
    }
}

/// Scales every 4-vector starting at `starts` in every node's state to unit norm.
pub fn normalise_quaternions(xs: &mut [f64], nx: usize, starts: &[usize]) {
    for x in xs.chunks_exact_mut(nx) {
        for &s in starts {
            let q = &mut x[s..s + 4];
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > 0.0 && norm.is_finite() {
                q.iter_mut().for_each(|v| *v /= norm);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // x(t) = t on the grid [0, 0.02, 0.06, 0.14]; u(t) = 10 t at the interval starts.
    #[test]
    fn shift_interpolates_on_a_non_uniform_grid() {
        let grid = TimeGrid::from_intervals(vec![0.02, 0.04, 0.08]);
        let times = grid.node_times().to_vec();
        let from = Plan { xs: times.clone(), us: times[..3].iter().map(|t| 10.0 * t).collect(), valid: true };
        let mut to = Plan::new(3, 1, 1);
        shift(&grid, &from, 0.01, 1, 1, &mut to);
        let expect_x = [0.01, 0.03, 0.07, 0.14];
        for (a, b) in to.xs.iter().zip(expect_x) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        // Inputs: 10 t at t = 0.01, 0.03; the last interval holds u_2 = 0.6.
        for (a, b) in to.us.iter().zip([0.1, 0.3, 0.6]) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn quaternions_are_renormalised() {
        let mut xs = vec![1.0, 2.0, 0.0, 0.0, 0.0, 7.0];
        normalise_quaternions(&mut xs, 6, &[1]);
        assert_eq!(&xs[1..5], &[1.0, 0.0, 0.0, 0.0]);
        assert_eq!(xs[0], 1.0);
    }
}
