//! The horizon's time grid: interval lengths, node times, interpolation.

/// A horizon of `N` shooting intervals with (possibly) different lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeGrid {
    intervals: Vec<f64>,
    node_times: Vec<f64>,
}

impl TimeGrid {
    /// The grid from its interval lengths (s). The caller guarantees at least
    /// one interval and positive finite lengths (the settings builder checks).
    pub(crate) fn from_intervals(intervals: Vec<f64>) -> Self {
        let mut node_times = Vec::with_capacity(intervals.len() + 1);
        let mut t = 0.0;
        node_times.push(t);
        for dt in &intervals {
            t += dt;
            node_times.push(t);
        }
        Self { intervals, node_times }
    }

    /// The paper's grid: 10 x 0.02 s, 5 x 0.04 s, 5 x 0.08 s (N = 20, 0.8 s).
    pub fn paper() -> Self {
        let mut intervals = vec![0.02; 10];
        intervals.extend([0.04; 5]);
        intervals.extend([0.08; 5]);
        Self::from_intervals(intervals)
    }

    /// Number of shooting intervals `N`.
    pub fn len(&self) -> usize {
        self.intervals.len()
    }

    /// Always false: a grid has at least one interval.
    pub fn is_empty(&self) -> bool {
        self.intervals.is_empty()
    }

    /// Interval lengths (s), `N` of them.
    pub fn intervals(&self) -> &[f64] {
        &self.intervals
    }

    /// Node times (s) from 0, `N + 1` of them.
    pub fn node_times(&self) -> &[f64] {
        &self.node_times
    }

    /// Total horizon length (s).
    pub fn duration(&self) -> f64 {
        self.node_times[self.len()]
    }

    /// Where time `t` falls: `(k, theta)` with `t = t_k + theta (t_{k+1} - t_k)`,
    /// `theta` in `[0, 1]`. Times before 0 map to `(0, 0)`, times past the end
    /// to `(N - 1, 1)` (hold the last node).
    pub fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.len();
        if t <= 0.0 || t.is_nan() {
            return (0, 0.0);
        }
        if t >= self.duration() {
            return (n - 1, 1.0);
        }
        // Node times are sorted: the first node strictly after t closes the interval.
        let k = self.node_times.partition_point(|&tk| tk <= t) - 1;
        let k = k.min(n - 1);
        let theta = (t - self.node_times[k]) / self.intervals[k];
        (k, theta.clamp(0.0, 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_grid_has_twenty_intervals_over_point_eight_seconds() {
        let g = TimeGrid::paper();
        assert_eq!(g.len(), 20);
        assert!((g.duration() - 0.8).abs() < 1e-12);
        assert!((g.node_times()[10] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn locate_splits_time_into_interval_and_fraction() {
        let g = TimeGrid::from_intervals(vec![0.02, 0.04, 0.08]);
        assert_eq!(g.locate(0.01), (0, 0.5));
        let (k, th) = g.locate(0.03);
        assert_eq!(k, 1);
        assert!((th - 0.25).abs() < 1e-12);
        assert_eq!(g.locate(-1.0), (0, 0.0));
        assert_eq!(g.locate(5.0), (2, 1.0));
    }
}
