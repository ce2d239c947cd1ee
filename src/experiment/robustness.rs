//! The robustness table: per controller and fault scenario, how the flights
//! of a study went (tracking, crashes, solver failures, fallbacks, open-loop
//! estimation, invariant violations, worst tick time).

use serde_json::{json, Value};

use super::batch::FlightResult;
use super::outcome::FlightOutcome;
use super::scenario::Scenario;

/// One row of the robustness table: a controller under a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustnessRow {
    /// The scenario.
    pub scenario: Scenario,
    /// The controller (model name).
    pub controller: String,
    /// Flights flown.
    pub flights: usize,
    /// Mean position RMSE over the flights with a tracking result (m; a flight
    /// that crashed during the trajectory counts up to its crash; NaN if none has one).
    pub mean_rmse_m: f64,
    /// Mean position RMSE over the flights that tracked to the end (m; NaN if none did).
    pub mean_rmse_survivors_m: f64,
    /// Flights without a tracking result (crashed before the start, never
    /// solved), with `case seed: outcome` for each.
    pub no_result: Vec<String>,
    /// Crashed flights, with `case seed: why` for each.
    pub crashes: Vec<String>,
    /// Ticks whose QP solver failed.
    pub solver_failures: u64,
    /// Ticks that fell back to the previous plan or the safe command.
    pub fallback_ticks: u64,
    /// Ticks with a low-level state estimated open loop.
    pub open_loop_estimate_ticks: u64,
    /// Ticks whose state estimate was carried forward to now.
    pub predicted_estimate_ticks: u64,
    /// Ticks whose command broke an invariant.
    pub invariant_violations: u64,
    /// Worst tick compute time over the flights (ms).
    pub worst_tick_ms: f64,
}

impl RobustnessRow {
    /// The row of `controller`'s flights in `results` (all under `scenario`).
    pub fn of(scenario: Scenario, controller: &str, results: &[FlightResult]) -> Self {
        let mine: Vec<&FlightResult> = results.iter().filter(|r| r.controller == controller).collect();
        let mean = |values: Vec<f64>| {
            if values.is_empty() {
                f64::NAN
            } else {
                values.iter().sum::<f64>() / values.len() as f64
            }
        };
        Self {
            scenario,
            controller: controller.to_string(),
            flights: mine.len(),
            mean_rmse_m: mean(
                mine.iter().filter(|r| r.summary.outcome.has_tracking_result()).map(|r| r.summary.rmse_position_m).collect(),
            ),
            mean_rmse_survivors_m: mean(
                mine.iter()
                    .filter(|r| r.summary.outcome == FlightOutcome::Tracked)
                    .map(|r| r.summary.rmse_position_m)
                    .collect(),
            ),
            no_result: mine
                .iter()
                .filter(|r| !r.summary.outcome.has_tracking_result())
                .map(|r| format!("{} seed {}: {}", r.case, r.seed, r.summary.outcome))
                .collect(),
            crashes: mine
                .iter()
                .filter_map(|r| r.summary.crash.as_ref().map(|c| format!("{} seed {}: {c}", r.case, r.seed)))
                .collect(),
            solver_failures: mine.iter().map(|r| r.summary.solver_failures).sum(),
            fallback_ticks: mine.iter().map(|r| r.summary.fallback_ticks).sum(),
            open_loop_estimate_ticks: mine.iter().map(|r| r.summary.open_loop_estimate_ticks).sum(),
            predicted_estimate_ticks: mine.iter().map(|r| r.summary.predicted_estimate_ticks).sum(),
            invariant_violations: mine.iter().map(|r| r.summary.invariant_violations).sum(),
            worst_tick_ms: mine.iter().map(|r| r.summary.tick_time.max_us / 1e3).fold(0.0, f64::max),
        }
    }
}

/// An RMSE with three decimals, `-` when there is none (no flight to average).
fn metres(value: f64) -> String {
    if value.is_finite() {
        format!("{value:.3}")
    } else {
        "-".to_string()
    }
}

/// The Markdown table of `rows`.
pub fn robustness_table(rows: &[RobustnessRow]) -> String {
    let mut out = String::from(
        "| scenario | controller | flights | RMSE (m) | RMSE survivors (m) | crashes | no tracking result | solver failures | fallback ticks | open-loop estimate ticks | predicted estimate ticks | invariant violations | worst tick (ms) |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2} |\n",
            r.scenario,
            r.controller,
            r.flights,
            metres(r.mean_rmse_m),
            metres(r.mean_rmse_survivors_m),
            r.crashes.len(),
            r.no_result.len(),
            r.solver_failures,
            r.fallback_ticks,
            r.open_loop_estimate_ticks,
            r.predicted_estimate_ticks,
            r.invariant_violations,
            r.worst_tick_ms
        ));
    }
    out
}

/// The rows as JSON, crashes spelled out.
pub fn robustness_json(rows: &[RobustnessRow]) -> Value {
    let rows: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "scenario": r.scenario.name(),
                "description": r.scenario.description(),
                "controller": r.controller,
                "flights": r.flights,
                "mean_rmse_m": r.mean_rmse_m.is_finite().then_some(r.mean_rmse_m),
                "mean_rmse_survivors_m": r.mean_rmse_survivors_m.is_finite().then_some(r.mean_rmse_survivors_m),
                "no_tracking_result": r.no_result,
                "crashes": r.crashes,
                "solver_failures": r.solver_failures,
                "fallback_ticks": r.fallback_ticks,
                "open_loop_estimate_ticks": r.open_loop_estimate_ticks,
                "predicted_estimate_ticks": r.predicted_estimate_ticks,
                "invariant_violations": r.invariant_violations,
                "worst_tick_ms": r.worst_tick_ms,
            })
        })
        .collect();
    json!({ "rows": rows })
}
