//! `lolnmpc paper`: the paper's simulation study (18 cases x controllers x
//! seeds) with a report laid out like its Table I, on our trajectories and,
//! beside them, on the paper's own trajectory files where they are present.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::step_response::{step_series, Axis};
use super::protocol_args::ProtocolArgs;
use super::CliError;
use crate::experiment::plots::{
    mean_curve, plot_compute_time, plot_paths, plot_rmse_bars, plot_step_response, plot_thrust_prediction, FlownPath,
    MeanStd, PredictionCurve, TickTimes,
};
use crate::experiment::{
    cell, check_invariants, compute_table, markdown_table, paper_files_beside_repo, run_study, summary_json, table_summary,
    Case, FlightResult, Scenario, StudySpec, TrajectorySource, Tuning, PAPER_FILES_BESIDE_REPO,
};
use crate::sim::VehicleConfig;

/// Arguments of `lolnmpc paper`.
#[derive(clap::Args, Debug)]
pub struct PaperArgs {
    /// Seeds per case and controller (the paper used 10).
    #[arg(long, default_value_t = 2)]
    pub seeds: u64,
    /// Also fly the motor_speed and motor_force models.
    #[arg(long)]
    pub all_models: bool,
    /// Only these cases (comma-separated names such as `cpc_fig8_3.5g`); default all 18.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Also fly the paper's own trajectory files from this folder (default:
    /// `../shared/reference/trajectories` beside the repository, where it exists).
    #[arg(long, conflicts_with = "no_paper_trajectories")]
    pub paper_trajectories: Option<PathBuf>,
    /// Fly our trajectories only, leaving the paper's files out.
    #[arg(long)]
    pub no_paper_trajectories: bool,
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Fault scenario every flight suffers (see `lolnmpc robustness --list`).
    #[arg(long, default_value = "nominal")]
    pub scenario: String,
    /// Output folder: flight logs, summary.json, report.md, plots/.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc paper`.
pub fn run(args: PaperArgs) -> Result<(), CliError> {
    let vehicle = match &args.vehicle {
        Some(path) => VehicleConfig::from_file(path)?,
        None => VehicleConfig::paper(),
    };
    let cases = if args.cases.is_empty() {
        Case::paper_cases()
    } else {
        args.cases.iter().map(|name| Case::parse(name)).collect::<Result<_, _>>()?
    };
    let mut models = vec!["standard".to_string(), "lol".to_string()];
    if args.all_models {
        models.extend(["motor_speed".to_string(), "motor_force".to_string()]);
    }
    let scenario = Scenario::from_name(&args.scenario).map_err(|e| format!("--scenario: {e}"))?;
    let ours = StudySpec {
        scenario,
        cases: cases.clone(),
        controllers: models.iter().map(|m| Tuning::paper(m)).collect(),
        seeds: args.seeds,
        source: TrajectorySource::generated(),
        vehicle,
        log_dir: Some(args.out.join("flights")),
        protocol: args.protocol.protocol()?,
    };
    let paper = paper_files_study(&args, &ours)?;
    let flights = |spec: &StudySpec| spec.cases.len() * spec.controllers.len() * spec.seeds as usize;
    let ours_flights = flights(&ours);
    let bar = ProgressBar::new((ours_flights + paper.as_ref().map_or(0, |p| flights(&p.spec))) as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} flights ({eta} left)")
            .map_err(|e| e.to_string())?,
    );
    let results = run_study(&ours, &|done, _| bar.set_position(done as u64))?;
    let paper_results = match &paper {
        Some(p) => run_study(&p.spec, &|done, _| bar.set_position((ours_flights + done) as u64))?,
        None => Vec::new(),
    };
    bar.finish_and_clear();

    let mut report = String::new();
    report.push_str(&format!(
        "# lolnmpc paper study\n\nTrajectories: ours, {}; the paper's own files: {}. Seeds per case: {}. Plant: the paper's vehicle under the PX4 1.13-style low-level controller (src/sim). Scenario: {scenario} ({}). Protocol: {}.\n\n",
        ours.source.label(),
        paper.as_ref().map_or_else(|| paper_files_absent(&args), |p| p.description()),
        args.seeds,
        scenario.description(),
        ours.protocol
    ));
    report.push_str("## RMSE of position (m), mean ± std over seeds: our trajectories\n\n");
    report.push_str(&markdown_table(&results, &cases, "standard", &models[1..]));
    if let Some(p) = &paper {
        report.push_str("\n## RMSE of position (m), mean ± std over seeds: the paper's own trajectory files\n\n");
        report.push_str(
            "Each file `<type>_<shape>_<drag|nodrag>_<n>g.csv` flies as the Table I case it was planned for; the paper columns are its Table I.\n\n",
        );
        report.push_str(&markdown_table(&paper_results, &p.spec.cases, "standard", &models[1..]));
    }
    let all: Vec<FlightResult> = results.iter().chain(&paper_results).cloned().collect();
    report.push_str("\n## Compute time per tick and robustness (every flight)\n\n");
    report.push_str(&compute_table(&all, &models));
    report.push_str("\n## Tuning\n\n");
    for tuning in &ours.controllers {
        report.push_str(&format!("- {}\n", tuning.describe()));
    }
    report.push_str(MISMATCHES);
    print!("{report}");
    std::fs::create_dir_all(&args.out)?;
    std::fs::write(args.out.join("report.md"), &report)?;
    let mut summary = summary_json(&results);
    summary["table"] = table_json(&results, &cases, &models);
    if let Some(p) = &paper {
        let mut files = summary_json(&paper_results);
        files["dir"] = p.dir.display().to_string().into();
        files["missing_cases"] = p.missing.iter().map(Case::name).collect::<Vec<_>>().into();
        files["table"] = table_json(&paper_results, &p.spec.cases, &models);
        summary["paper_files"] = files;
    }
    std::fs::write(args.out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    let started = std::time::Instant::now();
    let plots = args.out.join("plots");
    write_case_plots(&plots, &results, &cases, &models)?;
    if let Some(p) = &paper {
        write_case_plots(&plots.join("paper_files"), &paper_results, &p.spec.cases, &models)?;
    }
    write_study_plots(&plots, &results, &models, &ours.vehicle)?;
    eprintln!(
        "wrote {}/report.md, summary.json, flights/ and plots/ (plots took {:.2} s)",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    check_invariants(&all).map_err(Into::into)
}

/// The study on the paper's own files: the requested cases whose file the folder holds.
struct PaperFilesStudy {
    spec: StudySpec,
    /// The folder of the files.
    dir: PathBuf,
    /// Requested cases without a file there.
    missing: Vec<Case>,
}

impl PaperFilesStudy {

    fn description(&self) -> String {
        let missing: Vec<String> = self.missing.iter().map(Case::name).collect();
        let missing = if missing.is_empty() { String::new() } else { format!("; no file for {}", missing.join(", ")) };
        format!("{} ({} cases{missing}; `--no-paper-trajectories` leaves them out)", self.spec.source.label(), self.spec.cases.len())
    }
}

/// The paper-files study `args` ask for: `--paper-trajectories DIR`, else the
/// folder beside the repository where it exists, none with `--no-paper-trajectories`.
fn paper_files_study(args: &PaperArgs, ours: &StudySpec) -> Result<Option<PaperFilesStudy>, CliError> {
    if args.no_paper_trajectories {
        return Ok(None);
    }
    let dir = match &args.paper_trajectories {
        Some(dir) if !dir.is_dir() => {
            return Err(format!("--paper-trajectories: {}: no such folder, expected the paper's trajectory files", dir.display()).into())
        }
        Some(dir) => dir.clone(),
        None => match paper_files_beside_repo() {
            Some(dir) => dir,
            None => return Ok(None),
        },
    };
    let source = TrajectorySource::PaperFiles { dir: dir.clone() };
    let (cases, missing): (Vec<Case>, Vec<Case>) = ours.cases.iter().partition(|case| source.has(case));
    if cases.is_empty() {
        let names: Vec<String> = missing.iter().map(Case::paper_file_name).collect();
        return Err(format!("--paper-trajectories: {}: none of {} found", dir.display(), names.join(", ")).into());
    }
    let spec = StudySpec { cases, source, log_dir: Some(args.out.join("flights").join("paper_files")), ..ours.clone() };
    Ok(Some(PaperFilesStudy { spec, dir, missing }))
}

/// Why the paper's files were not flown.
fn paper_files_absent(args: &PaperArgs) -> String {
    if args.no_paper_trajectories {
        "left out (`--no-paper-trajectories`)".into()
    } else {
        format!("not flown (no folder {PAPER_FILES_BESIDE_REPO} beside the repository; `--paper-trajectories DIR` names one)")
    }
}

/// Each other controller against standard over `cases`, as JSON.
fn table_json(results: &[FlightResult], cases: &[Case], models: &[String]) -> serde_json::Value {
    models[1..].iter().filter_map(|m| table_summary(results, cases, "standard", m)).map(|t| t.to_json()).collect()
}

/// A table's figures into `dir`: a path per case and the RMSE bars.
fn write_case_plots(dir: &Path, results: &[FlightResult], cases: &[Case], models: &[String]) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)?;
    for case in cases {
        let first: Vec<&FlightResult> =
            results.iter().filter(|r| r.case == *case && !r.reference_path.is_empty()).collect();
        let Some(reference) = first.first().map(|r| &r.reference_path) else { continue };
        let flown: Vec<FlownPath> = first.iter().map(|r| FlownPath { label: &r.controller, points: &r.path }).collect();
        let title = format!("{}: flown paths (first seed) vs reference", case.name());
        plot_paths(&dir.join(format!("path_{}.png", case.name())), &title, reference, &flown)?;
    }
    let names: Vec<String> = cases.iter().map(Case::name).collect();
    let cells: Vec<Vec<MeanStd>> = cases
        .iter()
        .map(|case| models.iter().map(|m| cell(results, case, m).map(|c| (c.mean, c.std))).collect())
        .collect();
    plot_rmse_bars(&dir.join("rmse_bars.png"), "Position RMSE per case", &names, models, &cells)?;
    Ok(())
}

/// The study's other figures into `dir`: the compute-time violins, the
/// thrust prediction RMSE (Fig. 6) and the roll step response (Fig. 7).
fn write_study_plots(dir: &Path, results: &[FlightResult], models: &[String], vehicle: &VehicleConfig) -> Result<(), CliError> {
    let times: Vec<Vec<f64>> = models
        .iter()
        .map(|m| results.iter().filter(|r| &r.controller == m).flat_map(|r| r.tick_times_us.iter().copied()).collect())
        .collect();
    let violins: Vec<TickTimes> =
        models.iter().zip(&times).map(|(m, t)| TickTimes { label: m, times_us: t }).collect();
    plot_compute_time(&dir.join("compute_time.png"), "Compute time per tick, all flights", &violins)?;
    let mut means = Vec::new();
    for m in models {
        // Flights with a prediction at every node (a crash on the first tick has none).
        let flights: Vec<&FlightResult> = results
            .iter()
            .filter(|r| &r.controller == m && r.summary.thrust_prediction_rmse.len() == r.node_times.len())
            .collect();
        let rmse: Vec<&[f64]> = flights.iter().map(|r| r.summary.thrust_prediction_rmse.as_slice()).collect();
        match mean_curve(&rmse) {
            Some(mean) => means.push((m, flights[0].node_times.clone(), mean)),
            None => eprintln!("thrust_prediction.png: {m} left out (no flight with a prediction at every node)"),
        }
    }
    let curves: Vec<PredictionCurve> = means
        .iter()
        .map(|(m, t, rmse)| PredictionCurve { label: m, node_times: t, rmse_n: rmse })
        .collect();
    let title = "Rotor thrust prediction RMSE over the horizon (mean over flights)";
    plot_thrust_prediction(&dir.join("thrust_prediction.png"), title, &curves)?;
    let step = step_series(vehicle, 0, Axis::Roll, 3.0, (0.1, 0.5, 0.5))?;
    let title = "Roll-rate step of 3 rad/s from hover: plant vs model predictions";
    plot_step_response(&dir.join("step_response.png"), title, "roll", &step)?;
    Ok(())
}

/// The plant/model mismatches every controller faces, stated in the report.
const MISMATCHES: &str = "
## Plant / model mismatches (the same for every controller)

- Rotor positions: plant (+-0.095, +-0.117) m, NMPC models (+-0.15, +-0.15) m (the paper's NMPC configuration).
- Thrust: plant f = 20.21 w|w| behind an ESC map w_ref = 0.15 + 0.85 u and asymmetric motor lag (48.6 / 54.5 ms);
  models f_max = 17 N (lol, motor_speed), no ESC offset, symmetric first-order lag 50 ms (lol, motor models), none (standard).
- Drag: plant body drag (0.28, 0.35, 0.70) N s/m plus rotor drag 0.1 |w| per rotor (x, y only); models linear body
  drag (0.38, 0.47, 0.70): the paper's x, y and the plant's z (the paper NMPC's z, 1.5, made lol's error 2-3x on CPC).
- Low-level controller: plant PX4 rate PID with D term, filters, integrator limits and airmode-2 mixer;
  lol models a PI loop without D or filters; the other models assume the body rates follow the command.
- Sensing: noise as configured in the vehicle file, rotor speeds from 65 Hz RPM telemetry.
";
