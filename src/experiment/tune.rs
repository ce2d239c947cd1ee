//! The fair tuning protocol (`lolnmpc tune`, docs/tuning.md): one automated
//! search, the same for every controller. The search space is the log10
//! multiplier of each of the controller's own effort groups (every residual
//! group but the tracked pose, velocity and integral states) over the same
//! range; the search a Nelder-Mead simplex from the base configuration with
//! the same steps and the same budget of evaluations; the objective the mean
//! position RMSE over the training set ([`super::training_set`]), a crashed
//! or mostly unsolved flight counting [`INELIGIBLE_RMSE_M`].

use rayon::prelude::*;

use crate::ident::minimise;
use crate::sim::{Faults, VehicleConfig};

use super::config_file::ModelNames;
use super::crash::CrashLimits;
use super::flight::{FlightProtocol, FlightSpec, Perturbation};
use super::metrics::FlightSummary;
use super::run::fly_model;
use super::training::TrainingTrajectory;
use super::tuning::Tuning;

/// Residual groups the search leaves at the base configuration: position,
/// attitude and velocity tracking, lol's PID integral state, and the tilt
/// residual (a soft upright constraint, not an effort term).
pub const TRACKED_GROUPS: [&str; 5] = ["p", "att", "v", "z", "tilt"];
/// Range of each group's log10 multiplier of its base weight.
pub const LOG10_RANGE: (f64, f64) = (-5.0, 1.0);
/// Initial simplex step of each log10 multiplier: a decade down.
pub const LOG10_STEP: f64 = -1.0;
/// What a crashed flight, a flight that cannot be set up, or a flight
/// whose controller fell back on more than [`MAX_FALLBACK_FRACTION`] of its
/// ticks counts in the objective (m).
pub const INELIGIBLE_RMSE_M: f64 = 10.0;
/// Share of fallback ticks above which a flight counts as never solved.
pub const MAX_FALLBACK_FRACTION: f64 = 0.1;

/// One searched group: residuals that share one multiplier.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchGroup {
    /// The group's name (`f`, `w`, `collective`, `w_c`).
    pub name: String,
    /// Its residuals.
    pub residuals: Vec<String>,
}

/// The effort groups of `model`: its residuals grouped by name without the
/// axis or rotor suffix (`w_x` -> `w`, `f_1` -> `f`, `w_c_z` -> `w_c`),
/// minus [`TRACKED_GROUPS`], in declaration order.
pub fn search_groups(model: &str) -> Result<Vec<SearchGroup>, String> {
    let names = ModelNames::of(model)?;
    let mut groups: Vec<SearchGroup> = Vec::new();
    for residual in names.residuals {
        let group = match residual.rsplit_once('_') {
            Some((stem, suffix)) if ["x", "y", "z", "1", "2", "3", "4"].contains(&suffix) => stem,
            _ => residual,
        };
        if TRACKED_GROUPS.contains(&group) {
            continue;
        }
        match groups.iter_mut().find(|g| g.name == group) {
            Some(g) => g.residuals.push(residual.to_string()),
            None => groups.push(SearchGroup { name: group.to_string(), residuals: vec![residual.to_string()] }),
        }
    }
    Ok(groups)
}

/// What to tune.
#[derive(Debug, Clone)]
pub struct TuneSpec<'a> {
    /// The configuration the search starts from and writes back (weights of
    /// the searched groups replaced).
    pub base: Tuning,
    /// The training set.
    pub training: &'a [TrainingTrajectory],
    /// Flight seed of each training flight (the same for every candidate and controller).
    pub seed: u64,
    /// Candidates flown at most (each one flight per training trajectory).
    pub budget: usize,
    /// The vehicle.
    pub vehicle: &'a VehicleConfig,
    /// The flight protocol.
    pub protocol: FlightProtocol,
}

/// One evaluated candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Log10 multiplier per group (clamped to [`LOG10_RANGE`]).
    pub log10: Vec<f64>,
    /// Mean RMSE of the flights that were eligible (m; NaN if none).
    pub mean_rmse_m: f64,
    /// Ineligible flights (crash, setup error, mostly unsolved).
    pub ineligible: usize,
    /// The objective: mean over flights, ineligible ones at [`INELIGIBLE_RMSE_M`].
    pub objective: f64,
}

/// The search's result.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    /// The groups, in the order of every `log10` vector.
    pub groups: Vec<SearchGroup>,
    /// Every evaluation, in order (the first is the base configuration).
    pub trace: Vec<Evaluation>,
    /// Index in `trace` of the best evaluation with no ineligible flight,
    /// if any.
    pub best: Option<usize>,
    /// The base configuration with the best candidate's weights (the base
    /// itself when no candidate was eligible).
    pub tuned: Tuning,
}

/// `base` with every group's weights multiplied by 10^log10.
fn candidate(base: &Tuning, groups: &[SearchGroup], log10: &[f64]) -> Result<Tuning, String> {
    let mut tuning = base.clone();
    for (group, l) in groups.iter().zip(log10) {
        for residual in &group.residuals {
            let weight = base.stage_weight(residual)? * 10f64.powf(*l);
            tuning.set_stage_weight(residual, weight);
        }
    }
    Ok(tuning)
}

/// Flies one candidate on the whole training set.
fn evaluate(spec: &TuneSpec, tuning: &Tuning, log10: Vec<f64>) -> Result<Evaluation, String> {
    let settings = tuning.settings()?;
    let faults = Faults::default();
    let scores: Vec<Option<f64>> = spec
        .training
        .par_iter()
        .map(|t| {
            let flight = FlightSpec {
                vehicle: spec.vehicle,
                faults: &faults,
                trajectory: &t.trajectory,
                label: t.name.clone(),
                seed: spec.seed,
                perturbation: Perturbation::default(),
                protocol: spec.protocol,
                crash: CrashLimits::default(),
            };
            let summary = fly_model(&tuning.model, &flight, &settings).ok().map(|log| FlightSummary::of(&log))?;
            let unsolved = summary.fallback_ticks as f64 > MAX_FALLBACK_FRACTION * summary.ticks as f64;
            (summary.crash.is_none() && !unsolved && summary.rmse_position_m.is_finite()).then_some(summary.rmse_position_m)
        })
        .collect();
    let eligible: Vec<f64> = scores.iter().flatten().copied().collect();
    let n = scores.len() as f64;
    let ineligible = scores.len() - eligible.len();
    Ok(Evaluation {
        log10,
        mean_rmse_m: if eligible.is_empty() { f64::NAN } else { eligible.iter().sum::<f64>() / eligible.len() as f64 },
        ineligible,
        objective: (eligible.iter().sum::<f64>() + ineligible as f64 * INELIGIBLE_RMSE_M) / n,
    })
}

/// Runs the search; `progress` is called after each evaluation. At most
/// `budget` candidates are flown (a point seen before is not flown again).
pub fn tune(spec: &TuneSpec, progress: &dyn Fn(&Evaluation, usize)) -> Result<TuneOutcome, String> {
    let groups = search_groups(&spec.base.model)?;
    if groups.is_empty() {
        return Err(format!("{}: no effort groups to search", spec.base.model));
    }
    if spec.training.is_empty() || spec.budget == 0 {
        return Err("tune: the training set and the budget must not be empty".to_string());
    }
    let clamp = |x: &[f64]| -> Vec<f64> { x.iter().map(|v| v.clamp(LOG10_RANGE.0, LOG10_RANGE.1)).collect() };
    let mut trace: Vec<Evaluation> = Vec::new();
    let start = vec![0.0; groups.len()];
    let step = vec![LOG10_STEP; groups.len()];
    // The simplex may ask for more points within an iteration than the budget
    // has left: the search stops at the first point past the budget.
    enum Stop {
        Budget,
        Failed(String),
    }
    let searched = minimise(
        |x| -> Result<f64, Stop> {
            let log10 = clamp(x);
            // Outside the range the simplex sees the clamped point's objective plus the distance, so it comes back.
            let outside: f64 = x.iter().zip(&log10).map(|(a, b)| (a - b).abs()).sum();
            let evaluation = match trace.iter().find(|e| e.log10 == log10) {
                Some(seen) => seen.clone(),
                None if trace.len() >= spec.budget => return Err(Stop::Budget),
                None => {
                    let tuning = candidate(&spec.base, &groups, &log10).map_err(Stop::Failed)?;
                    let e = evaluate(spec, &tuning, log10).map_err(Stop::Failed)?;
                    trace.push(e.clone());
                    progress(&e, trace.len());
                    e
                }
            };
            Ok(evaluation.objective + outside)
        },
        &start,
        &step,
        1e-5,
        spec.budget,
    );
    if let Err(Stop::Failed(message)) = searched {
        return Err(message);
    }
    let best = trace
        .iter()
        .enumerate()
        .filter(|(_, e)| e.ineligible == 0)
        .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective))
        .map(|(i, _)| i);
    let tuned = match best {
        Some(i) => candidate(&spec.base, &groups, &trace[i].log10)?,
        None => spec.base.clone(),
    };
    Ok(TuneOutcome { groups, trace, best, tuned })
}
