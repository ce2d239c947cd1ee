//! `lolnmpc robustness`: every controller on a representative subset of the
//! paper's cases under every fault scenario, the same seeds for all; prints
//! the robustness table and writes `report.md`, `summary.json` and the flight
//! logs.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use super::config_arg::config_names;
use super::protocol_args::ProtocolArgs;
use super::{study_inputs, output_paths, ranges, CliError};
use crate::experiment::{
    check_invariants, robustness_json, robustness_table, run_study, Case, RobustnessRow, Scenario, StudySpec, TrajectorySource, Tuning,
};

/// The default cases: one per trajectory type, both shapes of figure 8 and
/// the hypotrochoid, both acceleration levels.
pub const DEFAULT_CASES: [&str; 3] = ["poly_fig8_2.5g", "pmm_hypotrochoid_3.5g", "cpc_fig8_slanted_3.5g"];

/// Arguments of `lolnmpc robustness`.
#[derive(clap::Args, Debug)]
pub struct RobustnessArgs {
    /// Print the scenarios with what each does, and exit.
    #[arg(long)]
    pub list: bool,
    /// Seeds per case, scenario and controller, in [1, 100].
    #[arg(long, default_value_t = 1, value_parser = ranges::seeds)]
    pub seeds: u64,
    /// Cases (comma-separated names, each at most once); default poly_fig8_2.5g, pmm_hypotrochoid_3.5g, cpc_fig8_slanted_3.5g.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Scenarios (comma-separated names, each at most once); default all.
    #[arg(long, value_delimiter = ',')]
    pub scenarios: Vec<String>,
    /// Controllers (comma-separated model names, each at most once).
    #[arg(long, value_delimiter = ',', default_value = "standard,lol")]
    pub models: Vec<String>,
    /// Controller configurations (`config/tuning/<config>/<model>.toml`),
    /// every controller once per configuration, its rows labelled `<model>
    /// (<config>)`: `tuned`, `paper`, `tuned_ekf2`, a folder, `both` (`paper`
    /// and `tuned`), `all`, or a comma-separated list.
    #[arg(long, default_value = "tuned")]
    pub config: String,
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Output folder: report.md, summary.json, flights/.
    #[arg(long, default_value = "results/robustness")]
    pub out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc robustness`.
pub fn run(args: RobustnessArgs) -> Result<(), CliError> {
    if args.list {
        for scenario in Scenario::ALL {
            println!("{:<24} {}", scenario.name(), scenario.description());
        }
        return Ok(());
    }
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let cases = study_inputs::cases(&args.cases, || DEFAULT_CASES.iter().map(|name| Case::parse(name)).collect())?;
    let scenarios: Vec<Scenario> = if args.scenarios.is_empty() {
        Scenario::ALL.to_vec()
    } else {
        let parse = |name: &String| Scenario::from_name(name).map_err(|e| format!("--scenarios: {e}"));
        ranges::unique("--scenarios", &args.scenarios)?.iter().map(parse).collect::<Result<_, _>>()?
    };
    let configs = config_names(&args.config).map_err(|e| format!("--config: {e}"))?;
    let several = configs.len() > 1;
    let mut tunings: Vec<(String, Vec<Tuning>)> = Vec::new();
    for config in &configs {
        let controllers = ranges::unique("--models", &args.models)?.iter().map(|m| Tuning::load(config, m)).collect::<Result<_, _>>()?;
        tunings.push((config.clone(), controllers));
    }
    let protocol = args.protocol.protocol()?;
    output_paths::prepare_dir("--out", &args.out)?;
    let per_study = cases.len() * args.models.len() * args.seeds as usize;
    let per_scenario = per_study * configs.len();
    let bar = ProgressBar::new((per_scenario * scenarios.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} flights ({eta} left) {msg}")
            .map_err(|e| e.to_string())?,
    );
    let mut rows = Vec::new();
    let mut broken = Vec::new();
    for (i, scenario) in scenarios.iter().enumerate() {
        bar.set_message(scenario.name());
        for (j, (config, controllers)) in tunings.iter().enumerate() {
            let spec = StudySpec {
                cases: cases.clone(),
                controllers: controllers.clone(),
                seeds: args.seeds,
                source: TrajectorySource::generated(),
                vehicle: vehicle.clone(),
                scenario: *scenario,
                log_dir: Some(if several { args.out.join("flights").join(config) } else { args.out.join("flights") }),
                protocol,
            };
            let offset = i * per_scenario + j * per_study;
            let results = run_study(&spec, &|done, _| bar.set_position((offset + done) as u64))?;
            for m in &args.models {
                let mut row = RobustnessRow::of(*scenario, m, &results);
                if several {
                    row.controller = format!("{m} ({config})");
                }
                rows.push(row);
            }
            if let Err(message) = check_invariants(&results) {
                broken.push(format!("{scenario} ({config}): {message}"));
            }
        }
    }
    bar.finish_and_clear();

    let mut report = format!(
        "# lolnmpc robustness study\n\nCases: {}. Seeds per case: {} (the same for every controller and scenario). \
         Protocol: {protocol}. RMSE is the mean over the flights with a tracking result; a flight that crashed \
         during the trajectory counts up to its crash; flights that crashed before the trajectory started or whose \
         controller never solved have none (column `no tracking result`, listed below).\n\n",
        cases.iter().map(Case::name).collect::<Vec<_>>().join(", "),
        args.seeds
    );
    report.push_str(&robustness_table(&rows));
    report.push_str("\n## Scenarios\n\n");
    for scenario in &scenarios {
        report.push_str(&format!("- `{}`: {}\n", scenario.name(), scenario.description()));
    }
    report.push_str("\n## Crashes\n\n");
    let crashes: Vec<String> =
        rows.iter().flat_map(|r| r.crashes.iter().map(move |c| format!("- {} {}: {c}\n", r.scenario, r.controller))).collect();
    report.push_str(&if crashes.is_empty() { "none\n".to_string() } else { crashes.concat() });
    report.push_str("\n## Flights without a tracking result\n\n");
    let no_result: Vec<String> =
        rows.iter().flat_map(|r| r.no_result.iter().map(move |c| format!("- {} {}: {c}\n", r.scenario, r.controller))).collect();
    report.push_str(&if no_result.is_empty() { "none\n".to_string() } else { no_result.concat() });
    report.push_str("\n## Tuning\n\n");
    for tuning in tunings.iter().flat_map(|(_, controllers)| controllers) {
        report.push_str(&format!("- {}\n", tuning.describe()));
    }
    print!("{report}");
    std::fs::create_dir_all(&args.out)?;
    std::fs::write(args.out.join("report.md"), &report)?;
    std::fs::write(args.out.join("summary.json"), serde_json::to_string_pretty(&robustness_json(&rows))?)?;
    eprintln!("wrote {}/report.md, summary.json and flights/", args.out.display());
    if broken.is_empty() {
        Ok(())
    } else {
        Err(broken.join("\n").into())
    }
}
