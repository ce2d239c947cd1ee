//! `lolnmpc paper`: the paper's simulation study (18 cases x controllers x
//! seeds) with a report laid out like its Table I, on our trajectories and,
//! beside them, on the paper's own trajectory files where they are present.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::config_arg::config_names;
use super::step_response::{step_series, Axis};
use super::protocol_args::ProtocolArgs;
use super::{study_inputs, output_paths, ranges, CliError};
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
    /// Seeds per case and controller (the paper used 10), in [1, 100].
    #[arg(long, default_value_t = 2, value_parser = ranges::seeds)]
    pub seeds: u64,
    /// Also fly the motor_speed and motor_force models.
    #[arg(long)]
    pub all_models: bool,
    /// Only these cases (comma-separated names such as `cpc_fig8_3.5g`, each at most once); default all 18.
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
    /// Controller configurations (`config/tuning/<config>/<model>.toml`), one
    /// table each, side by side in the report: `paper`, `tuned`,
    /// `tuned_ekf2`, a folder of configuration files, `both` (`paper` and
    /// `tuned`), `all` (the three), or a comma-separated list.
    #[arg(long, default_value = "both")]
    pub config: String,
    /// Output folder: flight logs, summary.json, report.md, plots/ (one
    /// `<config>/` subfolder of flights/ and plots/ per configuration when
    /// there are several).
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// The PX4 leg: also fly the Poly and PMM cases (or every `--cases` case) with every
    /// controller through PX4 v1.13 SITL (`<build>/bin/px4` of `make px4_sitl_default`),
    /// one PX4 at a time, and put its table beside our plant's; the leg is skipped,
    /// saying so, where PATH holds no SITL build.
    #[cfg(feature = "px4")]
    #[arg(long, value_name = "PATH")]
    pub px4_bin: Option<PathBuf>,
    /// Seeds per case of the PX4 leg (the study's first ones), in [1, 100].
    #[cfg(feature = "px4")]
    #[arg(long, default_value_t = 1, value_parser = ranges::seeds)]
    pub px4_seeds: u64,
    /// The configuration the PX4 leg flies (added to `--config`'s when not
    /// among them): by default the one tuned on the state PX4's EKF2 gives.
    #[cfg(feature = "px4")]
    #[arg(long, default_value = "tuned_ekf2")]
    pub px4_config: String,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc paper`.
pub fn run(args: PaperArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let cases = study_inputs::cases(&args.cases, || Ok(Case::paper_cases()))?;
    let mut models = vec!["standard".to_string(), "lol".to_string()];
    if args.all_models {
        models.extend(["motor_speed".to_string(), "motor_force".to_string()]);
    }
    let scenario = Scenario::from_name(&args.scenario).map_err(|e| format!("--scenario: {e}"))?;
    let configs = config_names(&args.config).map_err(|e| format!("--config: {e}"))?;
    #[cfg(feature = "px4")]
    let configs = with_px4_config(configs, &args);
    let several = configs.len() > 1;
    let sub = |dir: &str, config: &str| if several { args.out.join(dir).join(config) } else { args.out.join(dir) };
    let protocol = args.protocol.protocol()?;
    let mut studies = Vec::new();
    for config in &configs {
        let ours = StudySpec {
            scenario,
            cases: cases.clone(),
            controllers: models.iter().map(|m| Tuning::load(config, m)).collect::<Result<_, _>>()?,
            seeds: args.seeds,
            source: TrajectorySource::generated(),
            vehicle: vehicle.clone(),
            log_dir: Some(sub("flights", config)),
            protocol,
        };
        let paper = paper_files_study(&args, &ours)?;
        studies.push((config.clone(), ours, paper));
    }
    #[cfg(feature = "px4")]
    let px4 = px4_leg(&args, &studies, &cases, &vehicle, protocol, scenario)?;
    let flights = |spec: &StudySpec| spec.cases.len() * spec.controllers.len() * spec.seeds as usize;
    let total: usize = studies.iter().map(|(_, ours, paper)| flights(ours) + paper.as_ref().map_or(0, |p| flights(&p.spec))).sum();
    #[cfg(feature = "px4")]
    let total = total + px4.as_ref().ok().map_or(0, |(leg, _)| leg.flights());
    output_paths::prepare_dir("--out", &args.out)?;
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} flights ({eta} left)")
            .map_err(|e| e.to_string())?,
    );
    let mut flown = Vec::new();
    let mut offset = 0;
    for (_, ours, paper) in &studies {
        let results = run_study(ours, &|done, _| bar.set_position((offset + done) as u64))?;
        offset += flights(ours);
        let paper_results = match paper {
            Some(p) => run_study(&p.spec, &|done, _| bar.set_position((offset + done) as u64))?,
            None => Vec::new(),
        };
        offset += paper.as_ref().map_or(0, |p| flights(&p.spec));
        flown.push((results, paper_results));
    }
    #[cfg(feature = "px4")]
    let px4 = match px4 {
        Ok((leg, index)) => Ok((leg.fly(&|done| bar.set_position((offset + done) as u64))?, leg, index)),
        Err(skipped) => Err(skipped),
    };
    bar.finish_and_clear();

    let first_paper = studies[0].2.as_ref();
    let mut report = String::new();
    report.push_str(&format!(
        "# lolnmpc paper study\n\nTrajectories: ours, {}; the paper's own files: {}. Seeds per case: {}. Plant: the paper's vehicle under PX4 v1.13.3's low-level controller (src/sim). Scenario: {scenario} ({}). Protocol: {protocol}. Configurations: {}.\n\n",
        TrajectorySource::generated().label(),
        first_paper.map_or_else(|| paper_files_absent(&args), |p| p.description()),
        args.seeds,
        scenario.description(),
        configs.join(", ")
    ));
    let mut every_flight = Vec::new();
    let mut summaries = serde_json::Map::new();
    for ((config, ours, paper), (results, paper_results)) in studies.iter().zip(&flown) {
        let title = if several { format!(", configuration `{config}`") } else { String::new() };
        report.push_str(&format!("## RMSE of position (m), mean ± std over seeds: our trajectories{title}\n\n"));
        report.push_str(&markdown_table(results, &cases, "standard", &models[1..]));
        if let Some(p) = paper {
            report.push_str(&format!(
                "\n## RMSE of position (m), mean ± std over seeds: the paper's own trajectory files{title}\n\n"
            ));
            report.push_str(
                "Each file `<type>_<shape>_<drag|nodrag>_<n>g.csv` flies as the Table I case it was planned for; the paper columns are its Table I.\n\n",
            );
            report.push_str(&markdown_table(paper_results, &p.spec.cases, "standard", &models[1..]));
        }
        let all: Vec<FlightResult> = results.iter().chain(paper_results).cloned().collect();
        report.push_str(&format!("\n## Compute time per tick and robustness (every flight){title}\n\n"));
        report.push_str(&compute_table(&all, &models));
        report.push_str(&format!("\n## Tuning{title}\n\n"));
        for tuning in &ours.controllers {
            report.push_str(&format!("- {}\n", tuning.describe()));
        }
        report.push('\n');
        let mut summary = summary_json(results);
        summary["table"] = table_json(results, &cases, &models);
        if let Some(p) = paper {
            let mut files = summary_json(paper_results);
            files["dir"] = p.dir.display().to_string().into();
            files["missing_cases"] = p.missing.iter().map(Case::name).collect::<Vec<_>>().into();
            files["table"] = table_json(paper_results, &p.spec.cases, &models);
            summary["paper_files"] = files;
        }
        summaries.insert(config.clone(), summary);
        every_flight.push((config.clone(), all));
    }
    #[cfg(feature = "px4")]
    match &px4 {
        Ok((flown_px4, leg, index)) => {
            report.push_str(&leg.report(flown_px4, &flown[*index].0, &models));
            let px4_cases: Vec<Case> = leg.cases.iter().map(|&(_, c)| c).collect();
            let mut px4_summary = summary_json(&flown_px4.results);
            px4_summary["configuration"] = leg.config.clone().into();
            px4_summary["table"] = table_json(&flown_px4.results, &px4_cases, &models);
            px4_summary["failures"] = flown_px4.failures.clone().into();
            summaries.insert("px4".into(), px4_summary);
            every_flight.push(("px4".into(), flown_px4.results.clone()));
        }
        Err(skipped) => report.push_str(&format!("## Through PX4 v1.13 SITL\n\nNot flown: {skipped}.\n\n")),
    }
    report.push_str(MISMATCHES);
    print!("{report}");
    std::fs::create_dir_all(&args.out)?;
    std::fs::write(args.out.join("report.md"), &report)?;
    let summary = if several { serde_json::Value::Object(summaries) } else { single_summary(summaries, &configs[0]) };
    std::fs::write(args.out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    let started = std::time::Instant::now();
    for ((config, ours, paper), (results, paper_results)) in studies.iter().zip(&flown) {
        let plots = sub("plots", config);
        write_case_plots(&plots, results, &cases, &models)?;
        if let Some(p) = paper {
            write_case_plots(&plots.join("paper_files"), paper_results, &p.spec.cases, &models)?;
        }
        write_study_plots(&plots, results, &models, &ours.vehicle)?;
    }
    #[cfg(feature = "px4")]
    if let Ok((flown_px4, leg, _)) = &px4 {
        let cases: Vec<Case> = leg.cases.iter().map(|&(_, c)| c).collect();
        write_case_plots(&args.out.join("plots").join("px4"), &flown_px4.results, &cases, &models)?;
    }
    eprintln!(
        "wrote {}/report.md, summary.json{}, flights/ and plots/ (plots took {:.2} s)",
        args.out.display(),
        if several { " (one object per configuration)" } else { "" },
        started.elapsed().as_secs_f64()
    );
    let broken: Vec<String> =
        every_flight.iter().filter_map(|(c, all)| check_invariants(all).err().map(|e| format!("{c}: {e}"))).collect();
    if broken.is_empty() {
        Ok(())
    } else {
        Err(broken.join("\n").into())
    }
}

/// The study's configurations with the PX4 leg's joined (when the leg is
/// asked for), so that its table sits beside our plant's for the same one.
#[cfg(feature = "px4")]
fn with_px4_config(mut configs: Vec<String>, args: &PaperArgs) -> Vec<String> {
    if args.px4_bin.is_some() && !configs.contains(&args.px4_config) {
        configs.push(args.px4_config.clone());
    }
    configs
}

/// summary.json of a one-configuration study: that configuration's object,
/// with the PX4 leg's (if flown) under `px4`.
fn single_summary(mut summaries: serde_json::Map<String, serde_json::Value>, config: &str) -> serde_json::Value {
    let mut summary = summaries.remove(config).unwrap_or_default();
    if let Some(leg) = summaries.remove("px4") {
        summary["px4"] = leg;
    }
    summary
}

/// The PX4 leg `args` ask for, with the index of its configuration among the
/// studies; `Err` says why it is not flown (no `--px4-bin`, or no SITL build there).
#[cfg(feature = "px4")]
fn px4_leg(
    args: &PaperArgs,
    studies: &[(String, StudySpec, Option<PaperFilesStudy>)],
    cases: &[Case],
    vehicle: &VehicleConfig,
    protocol: crate::experiment::FlightProtocol,
    scenario: Scenario,
) -> Result<Result<(super::paper_px4::Px4Leg, usize), String>, CliError> {
    use super::paper_px4::{default_cases, unavailable, Px4Leg};
    let Some(px4_bin) = &args.px4_bin else {
        return Ok(Err("`--px4-bin PATH` (a PX4 v1.13 SITL build's bin/px4) flies it".into()));
    };
    let Some(index) = studies.iter().position(|(config, _, _)| config == &args.px4_config) else {
        return Err(format!("--px4-config: `{}` has no study on our plant (with_px4_config joins it)", args.px4_config).into());
    };
    if scenario != Scenario::Nominal {
        return Err(format!("--px4-bin: the PX4 leg flies the nominal plant only; found --scenario {scenario}, expected nominal (or no --px4-bin)").into());
    }
    if let Some(why) = unavailable(px4_bin) {
        eprintln!("paper: {why}");
        return Ok(Err(why));
    }
    let several = studies.len() > 1;
    let flights = if several { args.out.join("flights").join(&args.px4_config) } else { args.out.join("flights") };
    Ok(Ok((
        Px4Leg {
            px4_bin: px4_bin.clone(),
            cases: default_cases(cases, &args.cases),
            controllers: studies[index].1.controllers.clone(),
            config: args.px4_config.clone(),
            seeds: args.px4_seeds,
            vehicle: vehicle.clone(),
            protocol,
            out: flights.join("px4"),
        },
        index,
    )))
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
        let selected: Vec<String> = missing.iter().map(Case::name).collect();
        let files: Vec<String> = missing.iter().map(Case::paper_file_name).collect();
        return Err(format!(
            "--cases: none of the selected cases ({}) has a paper file in {} (looked for {}); \
             `--no-paper-trajectories` flies our cases only",
            selected.join(", "),
            dir.display(),
            files.join(", ")
        )
        .into());
    }
    let spec = StudySpec { cases, source, log_dir: ours.log_dir.as_ref().map(|dir| dir.join("paper_files")), ..ours.clone() };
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
        .map(|case| models.iter().map(|m| cell(results, case, m).filter(|c| c.scored > 0).map(|c| (c.mean, c.std))).collect())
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
  drag as their configuration sets it (`paper`: the paper NMPC's (0.38, 0.47, 1.5); `tuned`: the plant's z, 0.70).
- Low-level controller: plant PX4 rate PID with D term, filters, integrator limits and airmode-2 mixer;
  lol models a PI loop without D or filters; the other models assume the body rates follow the command.
- Sensing: noise as configured in the vehicle file, rotor speeds from 65 Hz RPM telemetry.
";

#[cfg(test)]
mod tests {
    use super::single_summary;

    #[test]
    fn a_single_configuration_keeps_its_summary_at_the_top_with_the_px4_leg_inside() {
        // The map sorts its keys: "px4" comes before "tuned", which must not decide the nesting.
        let mut summaries = serde_json::Map::new();
        summaries.insert("tuned".into(), serde_json::json!({ "table": [1] }));
        summaries.insert("px4".into(), serde_json::json!({ "configuration": "tuned" }));
        let summary = single_summary(summaries, "tuned");
        assert_eq!(summary["table"], serde_json::json!([1]));
        assert_eq!(summary["px4"]["configuration"], "tuned");
        let alone = single_summary(serde_json::Map::from_iter([("paper".to_string(), serde_json::json!({ "table": [] }))]), "paper");
        assert!(alone.get("px4").is_none() && alone["table"].is_array());
    }
}
