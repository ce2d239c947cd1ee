//! `lolnmpc paper`: the paper's simulation study (18 cases x controllers x
//! seeds) with a report laid out like its Table I.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use super::step_response::{step_series, Axis};
use super::protocol_args::ProtocolArgs;
use super::{output_paths, ranges, CliError};
use crate::experiment::plots::{
    mean_curve, plot_compute_time, plot_paths, plot_rmse_bars, plot_step_response, plot_thrust_prediction, FlownPath,
    MeanStd, PredictionCurve, TickTimes,
};
use crate::experiment::{
    cell, check_invariants, compute_table, markdown_table, run_study, summary_json, Case, FlightResult, Scenario, StudySpec,
    TrajectorySource, Tuning,
};
use crate::sim::VehicleConfig;

/// Arguments of `lolnmpc paper`.
#[derive(clap::Args, Debug)]
pub struct PaperArgs {
    /// Seeds per case and controller (the paper used 10), in [1, 100].
    #[arg(long, default_value_t = 2, value_parser = ranges::seeds)]
    pub seeds: u64,
    /// Also fly the motor_speed and motor_force models.
    #[arg(long)]
    pub all_models: bool,
    /// Only these cases (comma-separated names such as `cpc_fig8_3.5g`, each at most once); default all 18.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Fly the paper's own trajectory files from this folder instead of ours.
    #[arg(long)]
    pub paper_trajectories: Option<PathBuf>,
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
        let parse = |name: &String| Case::parse(name).map_err(|e| format!("--cases: {e}"));
        ranges::unique("--cases", &args.cases)?.iter().map(parse).collect::<Result<_, _>>()?
    };
    let mut models = vec!["standard".to_string(), "lol".to_string()];
    if args.all_models {
        models.extend(["motor_speed".to_string(), "motor_force".to_string()]);
    }
    let source = match &args.paper_trajectories {
        Some(dir) => TrajectorySource::PaperFiles { dir: dir.clone() },
        None => TrajectorySource::generated(),
    };
    let scenario = Scenario::from_name(&args.scenario).map_err(|e| format!("--scenario: {e}"))?;
    let spec = StudySpec {
        scenario,
        cases: cases.clone(),
        controllers: models.iter().map(|m| Tuning::paper(m)).collect(),
        seeds: args.seeds,
        source,
        vehicle,
        log_dir: Some(args.out.join("flights")),
        protocol: args.protocol.protocol()?,
    };
    output_paths::prepare_dir("--out", &args.out)?;
    let bar = ProgressBar::new((cases.len() * models.len()) as u64 * args.seeds);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} flights ({eta} left)")
            .map_err(|e| e.to_string())?,
    );
    let results = run_study(&spec, &|done, _| bar.set_position(done as u64))?;
    bar.finish_and_clear();

    let mut report = String::new();
    report.push_str(&format!(
        "# lolnmpc paper study\n\nTrajectories: {}. Seeds per case: {}. Plant: the paper's vehicle under the PX4 1.13-style low-level controller (src/sim). Scenario: {scenario} ({}). Protocol: {}.\n\n",
        spec.source.label(),
        args.seeds,
        scenario.description(),
        spec.protocol
    ));
    report.push_str("## RMSE of position (m), mean ± std over seeds\n\n");
    report.push_str(&markdown_table(&results, &cases, "standard", &models[1..]));
    report.push_str("\n## Compute time per tick and robustness\n\n");
    report.push_str(&compute_table(&results, &models));
    report.push_str("\n## Tuning\n\n");
    for tuning in &spec.controllers {
        report.push_str(&format!("- {}\n", tuning.describe()));
    }
    report.push_str(MISMATCHES);
    print!("{report}");
    std::fs::create_dir_all(&args.out)?;
    std::fs::write(args.out.join("report.md"), &report)?;
    std::fs::write(args.out.join("summary.json"), serde_json::to_string_pretty(&summary_json(&results))?)?;
    let started = std::time::Instant::now();
    write_plots(&args.out.join("plots"), &results, &cases, &models, &spec.vehicle)?;
    eprintln!(
        "wrote {}/report.md, summary.json, flights/ and plots/ (plots took {:.2} s)",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    check_invariants(&results).map_err(Into::into)
}

/// The study's figures into `dir`: a path per case, the RMSE bars, the
/// compute-time violins, the thrust prediction RMSE (Fig. 6) and the roll
/// step response (Fig. 7).
fn write_plots(
    dir: &std::path::Path,
    results: &[FlightResult],
    cases: &[Case],
    models: &[String],
    vehicle: &VehicleConfig,
) -> Result<(), CliError> {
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
        .map(|case| models.iter().map(|m| cell(results, case, m).filter(|c| c.scored > 0).map(|c| (c.mean, c.std))).collect())
        .collect();
    plot_rmse_bars(&dir.join("rmse_bars.png"), "Position RMSE per case", &names, models, &cells)?;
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
