//! The study's report: a Markdown table laid out like the paper's Table I,
//! compute-time statistics per controller, and the JSON summary.

use std::fmt::Write as _;

use serde_json::{json, Value};

use super::batch::FlightResult;
use super::case::{Case, Method};
use super::metrics::percentile;
use super::outcome::FlightOutcome;
use super::paper_table::{paper_row, PAPER_AVERAGE_GAIN, PAPER_MAX_GAIN};
use crate::traj::Shape;

/// The statistics of one controller on one case over its seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct CellStats {
    /// Mean RMSE (m) over the flights with a tracking result; NaN when none has one.
    pub mean: f64,
    /// Sample standard deviation of that RMSE (m); 0 for one flight, NaN for none.
    pub std: f64,
    /// Flights that crashed (during the trajectory or before it).
    pub crashes: usize,
    /// Flights.
    pub flights: usize,
    /// Flights with a tracking result ([`FlightOutcome::has_tracking_result`]), which the RMSE is over.
    pub scored: usize,
    /// Flights that crashed during the trajectory (under a controller that solved).
    pub crashed_during: usize,
    /// Flights that crashed before the trajectory started.
    pub crashed_before_start: usize,
    /// Flights whose controller never produced a solved command.
    pub never_solved: usize,
    /// Mean of the flights' max speeds (m/s).
    pub max_speed: f64,
}

/// The cell of `controller` on `case`, if it was flown.
pub fn cell(results: &[FlightResult], case: &Case, controller: &str) -> Option<CellStats> {
    let flights: Vec<&FlightResult> = results.iter().filter(|r| r.case == *case && r.controller == controller).collect();
    if flights.is_empty() {
        return None;
    }
    let rmse: Vec<f64> = flights
        .iter()
        .filter(|r| r.summary.outcome.has_tracking_result())
        .map(|r| r.summary.rmse_position_m)
        .collect();
    let n = rmse.len() as f64;
    let mean = if rmse.is_empty() { f64::NAN } else { rmse.iter().sum::<f64>() / n };
    let std = match rmse.len() {
        0 => f64::NAN,
        1 => 0.0,
        _ => (rmse.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt(),
    };
    let count = |outcome: FlightOutcome| flights.iter().filter(|r| r.summary.outcome == outcome).count();
    Some(CellStats {
        mean,
        std,
        crashes: flights.iter().filter(|r| r.summary.crash.is_some()).count(),
        flights: flights.len(),
        scored: rmse.len(),
        crashed_during: count(FlightOutcome::Crashed),
        crashed_before_start: count(FlightOutcome::CrashedBeforeStart),
        never_solved: count(FlightOutcome::NeverSolved),
        max_speed: flights.iter().map(|r| r.summary.max_speed_m_s).sum::<f64>() / flights.len() as f64,
    })
}

/// One controller against the baseline over the cases of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSummary {
    /// The controller.
    pub controller: String,
    /// The baseline it is compared with.
    pub baseline: String,
    /// Cases both flew.
    pub cases: usize,
    /// Cases where the controller's mean RMSE is below the baseline's.
    pub better: usize,
    /// Mean of the per-case gains (%).
    pub mean_gain: f64,
    /// Largest per-case gain (%).
    pub max_gain: f64,
    /// The controller's crashed flights and flights.
    pub crashed: (usize, usize),
    /// The baseline's crashed flights and flights, on the same cases.
    pub baseline_crashed: (usize, usize),
}

/// `controller` against `baseline` over the `cases` both flew; `None` when they share none.
pub fn table_summary(results: &[FlightResult], cases: &[Case], baseline: &str, controller: &str) -> Option<TableSummary> {
    let pairs: Vec<(CellStats, CellStats)> =
        cases.iter().filter_map(|case| Some((cell(results, case, baseline)?, cell(results, case, controller)?))).collect();
    if pairs.is_empty() {
        return None;
    }
    let gains: Vec<f64> = pairs.iter().map(|(b, c)| gain_percent(b.mean, c.mean)).collect();
    let count = |cells: Vec<&CellStats>| (cells.iter().map(|c| c.crashes).sum(), cells.iter().map(|c| c.flights).sum());
    Some(TableSummary {
        controller: controller.to_string(),
        baseline: baseline.to_string(),
        cases: pairs.len(),
        better: pairs.iter().filter(|(b, c)| c.mean < b.mean).count(),
        mean_gain: gains.iter().sum::<f64>() / gains.len() as f64,
        max_gain: gains.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        crashed: count(pairs.iter().map(|p| &p.1).collect()),
        baseline_crashed: count(pairs.iter().map(|p| &p.0).collect()),
    })
}

impl TableSummary {
    /// The summary as JSON.
    pub fn to_json(&self) -> Value {
        json!({
            "controller": self.controller,
            "baseline": self.baseline,
            "cases": self.cases,
            "better": self.better,
            "mean_gain_percent": self.mean_gain,
            "max_gain_percent": self.max_gain,
            "crashed_flights": self.crashed.0,
            "flights": self.crashed.1,
            "baseline_crashed_flights": self.baseline_crashed.0,
            "baseline_flights": self.baseline_crashed.1,
        })
    }
}

/// Gain of `ours` over `baseline` (%): positive when ours tracks better.
pub fn gain_percent(baseline: f64, ours: f64) -> f64 {
    100.0 * (baseline - ours) / baseline
}

fn shape_label(shape: Shape) -> &'static str {
    match shape {
        Shape::Fig8 => "fig 8",
        Shape::Fig8Slanted => "sl. fig 8",
        Shape::Hypotrochoid => "hyp.",
    }
}

fn method_label(method: Method) -> &'static str {
    match method {
        Method::Cpc => "CPC",
        Method::Pmm => "PMM",
        Method::Poly => "Poly",
    }
}

fn cell_text(stats: &CellStats) -> String {
    let mut notes = Vec::new();
    for (count, what) in [
        (stats.crashed_during, "crashed"),
        (stats.crashed_before_start, "crashed before the start"),
        (stats.never_solved, "never solved"),
    ] {
        if count > 0 {
            notes.push(format!("{count} of {} {what}", stats.flights));
        }
    }
    let notes = if notes.is_empty() { String::new() } else { format!(" ({})", notes.join(", ")) };
    if stats.scored == 0 {
        format!("no tracking result{notes}")
    } else {
        format!("{:.3} ± {:.3}{notes}", stats.mean, stats.std)
    }
}

/// The Markdown table of RMSE per case: `baseline` first, then each other
/// controller with its gain over the baseline, the max speed, and the paper's
/// numbers where the paper has the case.
pub fn markdown_table(results: &[FlightResult], cases: &[Case], baseline: &str, others: &[String]) -> String {
    let mut out = String::new();
    let mut header = format!("| type | trajectory | acc. | {baseline} (m) |");
    let mut rule = String::from("|---|---|---:|---:|");
    for other in others {
        let _ = write!(header, " {other} (m) | gain (%) |");
        rule.push_str("---:|---:|");
    }
    header.push_str(" max v (m/s) | paper standard (m) | paper ours (m) | paper gain (%) |");
    rule.push_str("---:|---:|---:|---:|");
    let _ = writeln!(out, "{header}\n{rule}");
    for case in cases {
        let Some(base) = cell(results, case, baseline) else { continue };
        let mut line = format!(
            "| {} | {} | {}g | {} |",
            method_label(case.method),
            shape_label(case.shape),
            case.thrust_g,
            cell_text(&base)
        );
        let mut max_speed = base.max_speed;
        for other in others {
            match cell(results, case, other) {
                Some(stats) if stats.scored == 0 || base.scored == 0 => {
                    max_speed = max_speed.max(stats.max_speed);
                    let _ = write!(line, " {} | - |", cell_text(&stats));
                }
                Some(stats) => {
                    let gain = gain_percent(base.mean, stats.mean);
                    max_speed = max_speed.max(stats.max_speed);
                    let _ = write!(line, " {} | {gain:.2} |", cell_text(&stats));
                }
                None => line.push_str(" - | - |"),
            }
        }
        let _ = write!(line, " {max_speed:.2} |");
        match paper_row(&case.name()) {
            Some(p) => {
                let _ = write!(
                    line,
                    " {:.3} ± {:.3} | {:.3} ± {:.3} | {:.2} |",
                    p.standard_mean, p.standard_std, p.lol_mean, p.lol_std, p.gain_percent
                );
            }
            None => line.push_str(" - | - | - |"),
        }
        let _ = writeln!(out, "{line}");
    }
    let _ = writeln!(out);
    for other in others {
        let Some(t) = table_summary(results, cases, baseline, other) else { continue };
        let _ = writeln!(
            out,
            "{other} vs {baseline}: better in {} of {} cases, average gain {:.2} %, max {:.2} %; crashed flights: {baseline} {} of {}, {other} {} of {} (paper, lol vs standard: better in 18 of 18, average {PAPER_AVERAGE_GAIN} %, max {PAPER_MAX_GAIN} %)",
            t.better, t.cases, t.mean_gain, t.max_gain, t.baseline_crashed.0, t.baseline_crashed.1, t.crashed.0, t.crashed.1
        );
    }
    out
}

/// Compute time and robustness per controller over every tick of the study.
pub fn compute_table(results: &[FlightResult], controllers: &[String]) -> String {
    let mut out = String::from(
        "| controller | ticks | median (ms) | p99 (ms) | max (ms) | fallback ticks | solver failures | invariant violations | crashed flights | motor-saturated ticks |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for controller in controllers {
        let flights: Vec<&FlightResult> = results.iter().filter(|r| &r.controller == controller).collect();
        let mut times: Vec<f64> = flights.iter().flat_map(|r| r.tick_times_us.iter().copied()).collect();
        if times.is_empty() {
            continue;
        }
        times.sort_by(f64::total_cmp);
        let _ = writeln!(
            out,
            "| {controller} | {} | {:.2} | {:.2} | {:.2} | {} | {} | {} | {} | {} |",
            times.len(),
            percentile(&times, 0.5) / 1e3,
            percentile(&times, 0.99) / 1e3,
            times[times.len() - 1] / 1e3,
            flights.iter().map(|r| r.summary.fallback_ticks).sum::<u64>(),
            flights.iter().map(|r| r.summary.solver_failures).sum::<u64>(),
            flights.iter().map(|r| r.summary.invariant_violations).sum::<u64>(),
            flights.iter().filter(|r| r.summary.crash.is_some()).count(),
            flights.iter().map(|r| r.summary.saturated_ticks).sum::<u64>(),
        );
    }
    out
}

/// `Err` naming every flight whose commands broke an invariant
/// (`check_command`) and its first violation; `Ok` when none did.
pub fn check_invariants(results: &[FlightResult]) -> Result<(), String> {
    let broken: Vec<String> = results
        .iter()
        .filter(|r| r.summary.invariant_violations > 0)
        .map(|r| {
            format!(
                "{} {} seed {}: {} ticks, first {}",
                r.case,
                r.controller,
                r.seed,
                r.summary.invariant_violations,
                r.summary.first_violation.as_deref().unwrap_or("?")
            )
        })
        .collect();
    if broken.is_empty() {
        Ok(())
    } else {
        Err(format!("{} flights broke the command invariants:\n{}", broken.len(), broken.join("\n")))
    }
}

/// The JSON summary: one record per flight.
pub fn summary_json(results: &[FlightResult]) -> Value {
    let flights: Vec<Value> = results
        .iter()
        .map(|r| {
            let s = &r.summary;
            json!({
                "case": r.case.name(),
                "controller": r.controller,
                "seed": r.seed,
                "outcome": s.outcome.name(),
                "rmse_position_m": s.outcome.has_tracking_result().then_some(s.rmse_position_m),
                "max_speed_m_s": s.max_speed_m_s,
                "crash": s.crash,
                "completed_fraction": s.completed_fraction,
                "ticks": s.ticks,
                "tick_time_us": {"median": s.tick_time.median_us, "p99": s.tick_time.p99_us, "max": s.tick_time.max_us},
                "linearise_median_us": s.linearise_time.median_us,
                "assemble_median_us": s.assemble_time.median_us,
                "solve_median_us": s.solve_time.median_us,
                "fallback_ticks": s.fallback_ticks,
                "throttle_clipped_ticks": s.throttle_clipped_ticks,
                "solver_failures": s.solver_failures,
                "invariant_violations": s.invariant_violations,
                "first_violation": s.first_violation,
                "open_loop_estimate_ticks": s.open_loop_estimate_ticks,
                "predicted_estimate_ticks": s.predicted_estimate_ticks,
                "motor_saturated_ticks": s.saturated_ticks,
                "thrust_prediction_rmse_n": s.thrust_prediction_rmse,
            })
        })
        .collect();
    json!({ "flights": flights })
}
