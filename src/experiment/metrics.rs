//! What a flight is judged by: tracking error, speed, compute time, solver
//! failures, saturation, and how well the controller predicted its thrusts.

use std::time::Duration;

use super::log::{FlightLog, TickRecord};
use super::outcome::FlightOutcome;

/// Median, 99th percentile and maximum of a set of durations (microseconds).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TimeStats {
    /// Median (us).
    pub median_us: f64,
    /// 99th percentile (us), nearest rank.
    pub p99_us: f64,
    /// Maximum (us).
    pub max_us: f64,
}

impl TimeStats {
    /// The statistics of `durations` (all zero when empty).
    pub fn of(durations: impl Iterator<Item = Duration>) -> Self {
        let mut us: Vec<f64> = durations.map(|d| d.as_secs_f64() * 1e6).collect();
        if us.is_empty() {
            return Self::default();
        }
        us.sort_by(f64::total_cmp);
        Self { median_us: percentile(&us, 0.5), p99_us: percentile(&us, 0.99), max_us: us[us.len() - 1] }
    }
}

/// Nearest-rank percentile of sorted values.
pub fn percentile(sorted: &[f64], fraction: f64) -> f64 {
    let rank = (fraction * sorted.len() as f64).ceil().max(1.0) as usize;
    sorted[rank.min(sorted.len()) - 1]
}

/// The summary of one flight.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightSummary {
    /// What the flight's outcome is; only flights with a tracking result have an RMSE.
    pub outcome: FlightOutcome,
    /// Root mean square position error over the ticks flown (m); NaN when
    /// the outcome has no tracking result ([`FlightOutcome::has_tracking_result`]).
    pub rmse_position_m: f64,
    /// Largest true speed (m/s).
    pub max_speed_m_s: f64,
    /// Whether (and why) the flight crashed.
    pub crash: Option<String>,
    /// Fraction of the reference flown before the end (1 when not crashed).
    pub completed_fraction: f64,
    /// Whole-tick compute time.
    pub tick_time: TimeStats,
    /// Linearisation time.
    pub linearise_time: TimeStats,
    /// QP assembly time.
    pub assemble_time: TimeStats,
    /// QP solve time.
    pub solve_time: TimeStats,
    /// Ticks whose command did not come from a fresh QP solution.
    pub fallback_ticks: u64,
    /// Ticks whose QP solver failed (status not usable, or a non-finite solution).
    pub solver_failures: u64,
    /// Ticks whose throttle had to be clipped to [0, 1].
    pub throttle_clipped_ticks: u64,
    /// Ticks whose command broke an invariant (`check_command`); 0 in every flight so far.
    pub invariant_violations: u64,
    /// The first invariant violation, if any.
    pub first_violation: Option<String>,
    /// Ticks with a low-level state estimated open loop (missing telemetry).
    pub open_loop_estimate_ticks: u64,
    /// Ticks whose state estimate was carried forward to now (latency, dropouts).
    pub predicted_estimate_ticks: u64,
    /// Ticks with at least one motor output at 0 or 1 (mixer saturation).
    pub saturated_ticks: u64,
    /// Ticks flown.
    pub ticks: usize,
    /// RMSE of the predicted rotor thrusts against the plant's, per horizon node (N).
    pub thrust_prediction_rmse: Vec<f64>,
}

/// Motor outputs this close to 0 or 1 count as saturated.
pub const SATURATION_MARGIN: f64 = 1e-6;

impl FlightSummary {
    /// Summarises `log`.
    pub fn of(log: &FlightLog) -> Self {
        let n = log.ticks.len().max(1) as f64;
        let squared: f64 = log.ticks.iter().map(|t| (t.position - t.reference_position).norm_squared()).fold(0.0, |a, e| a + e);
        let flown = log.ticks.last().map_or(0.0, |t| t.t);
        let outcome = FlightOutcome::of(log);
        Self {
            outcome,
            rmse_position_m: if outcome.has_tracking_result() { (squared / n).sqrt() } else { f64::NAN },
            max_speed_m_s: log.ticks.iter().map(|t| t.velocity.norm()).fold(0.0, f64::max),
            crash: log.crash.map(|c| c.to_string()),
            completed_fraction: if log.crash.is_some() { flown / log.reference_duration.max(1e-9) } else { 1.0 },
            tick_time: TimeStats::of(log.ticks.iter().map(|t| t.timing.total)),
            linearise_time: TimeStats::of(log.ticks.iter().map(|t| t.timing.linearise)),
            assemble_time: TimeStats::of(log.ticks.iter().map(|t| t.timing.assemble)),
            solve_time: TimeStats::of(log.ticks.iter().map(|t| t.timing.solve)),
            fallback_ticks: log.stats.previous_plan + log.stats.safe_command,
            solver_failures: log.stats.solver_failed + log.stats.non_finite_solution,
            throttle_clipped_ticks: log.throttle_clipped,
            invariant_violations: log.invariant_violations,
            first_violation: log.first_violation.clone(),
            open_loop_estimate_ticks: log.open_loop_estimate_ticks,
            predicted_estimate_ticks: log.predicted_estimate_ticks,
            saturated_ticks: log
                .ticks
                .iter()
                .filter(|t| t.motor_outputs.iter().any(|&u| u <= SATURATION_MARGIN || u >= 1.0 - SATURATION_MARGIN))
                .count() as u64,
            ticks: log.ticks.len(),
            thrust_prediction_rmse: thrust_prediction_rmse(log),
        }
    }
}

/// Per horizon node k: RMSE over ticks and rotors between the thrust predicted
/// at tick i for time t_i + tau_k and the plant's thrust then (linearly
/// interpolated between ticks; pairs beyond the flight are left out).
pub fn thrust_prediction_rmse(log: &FlightLog) -> Vec<f64> {
    prediction_rmse(log, |l, i, k| l.prediction(i, k), |t| t.rotor_thrusts.as_slice().to_vec())
}

/// Per horizon node k: RMSE over ticks and axes between the body rates
/// predicted at tick i for time t_i + tau_k and the plant's true rates then
/// (as [`thrust_prediction_rmse`]).
pub fn rate_prediction_rmse(log: &FlightLog) -> Vec<f64> {
    prediction_rmse(log, |l, i, k| l.rate_prediction(i, k), |t| t.body_rate.as_slice().to_vec())
}

/// Per node: RMSE between `predicted(log, tick, node)` and `actual(tick)`
/// interpolated at the node's time.
fn prediction_rmse(
    log: &FlightLog,
    predicted: impl Fn(&FlightLog, usize, usize) -> &[f64],
    actual: impl Fn(&TickRecord) -> Vec<f64>,
) -> Vec<f64> {
    let ticks = &log.ticks;
    let Some(last) = ticks.last() else { return vec![0.0; log.node_times.len()] };
    let dt = if ticks.len() > 1 { ticks[1].t - ticks[0].t } else { 1.0 };
    let actuals: Vec<Vec<f64>> = ticks.iter().map(actual).collect();
    log.node_times
        .iter()
        .enumerate()
        .map(|(k, tau)| {
            let (mut sum, mut count) = (0.0, 0usize);
            for (i, tick) in ticks.iter().enumerate() {
                let when = tick.t + tau;
                if when > last.t {
                    break;
                }
                let position = (when - ticks[0].t) / dt;
                let j = (position.floor() as usize).min(ticks.len() - 1);
                let frac = position - j as f64;
                let (now, next) = (&actuals[j], &actuals[(j + 1).min(ticks.len() - 1)]);
                for (r, p) in predicted(log, i, k).iter().enumerate() {
                    sum += (p - (now[r] * (1.0 - frac) + next[r] * frac)).powi(2);
                    count += 1;
                }
            }
            if count == 0 { 0.0 } else { (sum / count as f64).sqrt() }
        })
        .collect()
}
