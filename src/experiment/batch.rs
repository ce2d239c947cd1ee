//! A study: every (case, controller, seed) flight, in parallel on all cores.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::sim::VehicleConfig;
use crate::traj::Trajectory;

use super::case::Case;
use super::crash::CrashLimits;
use super::flight::{FlightSpec, Perturbation, FlightProtocol};
use super::log::FlightLog;
use super::metrics::FlightSummary;
use super::run::fly_model;
use super::scenario::Scenario;
use super::trajectories::{case_trajectory, TrajectorySource};
use super::tuning::Tuning;

/// What to fly.
#[derive(Debug, Clone)]
pub struct StudySpec {
    /// The cases.
    pub cases: Vec<Case>,
    /// The controllers, each with its tuning.
    pub controllers: Vec<Tuning>,
    /// Seeds per case (the same seeds for every controller).
    pub seeds: u64,
    /// Where the trajectories come from.
    pub source: TrajectorySource,
    /// The vehicle file (nominal plant, reference generation).
    pub vehicle: VehicleConfig,
    /// The fault scenario every flight suffers.
    pub scenario: Scenario,
    /// Folder for every flight log (CSV), if any.
    pub log_dir: Option<PathBuf>,
    /// How every flight is flown (the same for every controller).
    pub protocol: FlightProtocol,
}

/// One flight of a study.
#[derive(Debug, Clone)]
pub struct FlightResult {
    /// The case flown.
    pub case: Case,
    /// The controller (model name).
    pub controller: String,
    /// The seed.
    pub seed: u64,
    /// Its metrics.
    pub summary: FlightSummary,
    /// Every tick's total compute time (us), for distributions.
    pub tick_times_us: Vec<f64>,
    /// The true path flown (x, y, z per tick), for plots.
    pub path: Vec<[f64; 3]>,
    /// The reference path (x, y, z per trajectory sample) for the first seed
    /// of each (case, controller) only, empty otherwise (for plots).
    pub reference_path: Vec<[f64; 3]>,
    /// Horizon node times (s from the tick), the abscissa of
    /// `summary.thrust_prediction_rmse`.
    pub node_times: Vec<f64>,
}

impl FlightResult {
    /// The result of `log`, a flight of `controller` on `case` with `seed`;
    /// `reference` (the first seed's) gives the reference path for plots.
    pub fn of(case: Case, controller: &str, seed: u64, log: &FlightLog, reference: Option<&Trajectory>) -> Self {
        FlightResult {
            case,
            controller: controller.to_string(),
            seed,
            summary: FlightSummary::of(log),
            tick_times_us: log.ticks.iter().map(|t| t.timing.total.as_secs_f64() * 1e6).collect(),
            path: log.ticks.iter().map(|t| [t.position.x, t.position.y, t.position.z]).collect(),
            reference_path: reference.map_or_else(Vec::new, |r| r.samples().iter().map(|x| [x.p.x, x.p.y, x.p.z]).collect()),
            node_times: log.node_times.clone(),
        }
    }
}

/// The seed of flight `index` of case `case_index`: distinct per case and per
/// index, shared by every controller.
pub fn flight_seed(case_index: usize, index: u64) -> u64 {
    1000 * case_index as u64 + index
}

/// Runs the study; `progress` is called after each flight with (done, total).
pub fn run_study(spec: &StudySpec, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<FlightResult>, String> {
    let trajectories: Vec<Trajectory> = spec
        .cases
        .par_iter()
        .map(|case| case_trajectory(case, &spec.source, &spec.vehicle))
        .collect::<Result<_, _>>()?;
    let settings: Vec<_> = spec.controllers.iter().map(Tuning::settings).collect::<Result<_, _>>()?;
    if let Some(dir) = &spec.log_dir {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let jobs: Vec<(usize, usize, u64)> = (0..spec.cases.len())
        .flat_map(|c| (0..spec.controllers.len()).flat_map(move |k| (0..spec.seeds).map(move |s| (c, k, s))))
        .collect();
    let done = AtomicUsize::new(0);
    let total = jobs.len();
    let results = jobs
        .par_iter()
        .map(|&(c, k, s)| {
            let case = spec.cases[c];
            let seed = flight_seed(c, s);
            let (plant, faults) = spec.scenario.plant(&spec.vehicle, seed);
            let flight = FlightSpec {
                vehicle: &plant,
                faults: &faults,
                trajectory: &trajectories[c],
                label: case.name(),
                seed,
                perturbation: Perturbation::default(),
                protocol: spec.protocol,
                crash: CrashLimits::default(),
            };
            let model = &spec.controllers[k].model;
            let log = fly_model(model, &flight, &settings[k]).map_err(|e| format!("{case} {model} seed {seed}: {e}"))?;
            if let Some(dir) = &spec.log_dir {
                let suffix = spec.scenario.file_suffix();
                let path = dir.join(format!("{}_{}{suffix}_seed{}.csv", case.name(), model, seed));
                log.write_csv(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(FlightResult::of(case, model, seed, &log, (s == 0).then_some(&trajectories[c])))
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(results)
}
