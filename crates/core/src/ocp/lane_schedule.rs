//! Which shooting intervals each lane of [`Model::step_sens_x4`] integrates.
//! Intervals are independent given the plan, their RK4 substeps are not: a
//! lane takes its intervals one after the other, substep by substep, so a
//! tick needs as many 4-lane calls as the busiest lane has substeps. The
//! queues are balanced by substep count (longest first, each to the least
//! loaded lane): the paper's lol grid (10 x 1, 5 x 2, 5 x 4 substeps, 40 in
//! all) takes 10 calls with no idle lane.
//!
//! [`Model::step_sens_x4`]: crate::model::Model::step_sens_x4

/// The number of lanes of `Model::step_sens_x4`.
pub(crate) const LANES: usize = 4;

/// Per lane, the intervals it integrates, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct LaneSchedule {
    queues: [Vec<usize>; LANES],
}

impl LaneSchedule {
    /// Balances intervals with `substeps[k]` RK4 substeps each (0 counts
    /// as 1, as the linearisation integrates every interval at least once).
    pub(crate) fn new(substeps: &[usize]) -> Self {
        let mut order: Vec<usize> = (0..substeps.len()).collect();
        // Longest first; ties in interval order (a stable sort).
        order.sort_by_key(|&k| std::cmp::Reverse(substeps[k].max(1)));
        let mut queues: [Vec<usize>; LANES] = Default::default();
        let mut load = [0usize; LANES];
        for k in order {
            let lane = (0..LANES).min_by_key(|&l| load[l]).unwrap_or(0);
            load[lane] += substeps[k].max(1);
            queues[lane].push(k);
        }
        Self { queues }
    }

    /// The intervals lane `lane` integrates, in order.
    pub(crate) fn queue(&self, lane: usize) -> &[usize] {
        &self.queues[lane]
    }

    /// The number of intervals scheduled (the horizon `N` it was built for).
    pub(crate) fn horizon(&self) -> usize {
        self.queues.iter().map(Vec::len).sum()
    }

    /// The 4-lane calls one pass takes: the busiest lane's substeps.
    #[cfg(test)]
    fn calls(&self, substeps: &[usize]) -> usize {
        self.queues.iter().map(|q| q.iter().map(|&k| substeps[k].max(1)).sum()).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every interval exactly once, over all lanes.
    fn assert_partition(schedule: &LaneSchedule, n: usize) {
        let mut seen = vec![0; n];
        for lane in 0..LANES {
            for &k in schedule.queue(lane) {
                seen[k] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "intervals per lane: {:?}", schedule.queues);
        assert_eq!(schedule.horizon(), n);
    }

    #[test]
    fn the_paper_grids_fill_every_lane_of_every_call() {
        // lol on the paper's grid: 10 x 0.02 s, 5 x 0.04 s, 5 x 0.08 s with 0.02 s substeps.
        let lol: Vec<usize> = [vec![1; 10], vec![2; 5], vec![4; 5]].concat();
        let schedule = LaneSchedule::new(&lol);
        assert_partition(&schedule, 20);
        assert_eq!(schedule.calls(&lol), 10, "40 substeps on 4 lanes");
        // standard: one substep per interval, 20 intervals.
        let standard = vec![1; 20];
        let schedule = LaneSchedule::new(&standard);
        assert_partition(&schedule, 20);
        assert_eq!(schedule.calls(&standard), 5);
    }

    #[test]
    fn uneven_and_short_horizons_are_partitioned_with_the_fewest_calls_a_lane_allows() {
        for substeps in [vec![3], vec![1, 1], vec![5, 1, 1, 1, 1, 1], vec![2, 0, 7, 1, 1, 4, 3], vec![]] {
            let schedule = LaneSchedule::new(&substeps);
            assert_partition(&schedule, substeps.len());
            let total: usize = substeps.iter().map(|&s| s.max(1)).sum();
            let longest = substeps.iter().map(|&s| s.max(1)).max().unwrap_or(0);
            // No schedule can beat the longest interval or a perfect split.
            let bound = longest.max(total.div_ceil(LANES));
            assert_eq!(schedule.calls(&substeps), bound, "{substeps:?}: {:?}", schedule.queues);
        }
    }
}
