//! `lolnmpc ablation`: the study's mean gain (lol vs standard, the same
//! configuration) with each plant and pipeline element switched to its
//! simplest form, one at a time; prints the table and writes `report.md`
//! and `summary.json` into the output folder.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use super::config_arg::config_names;
use super::protocol_args::ProtocolArgs;
use super::{ranges, study_inputs, CliError};
use crate::experiment::{
    ablation_table, ablation_variants, check_invariants, run_study, AblationRow, Case, Scenario, StudySpec, TrajectorySource,
    Tuning,
};
use crate::sim::VehicleConfig;

/// Arguments of `lolnmpc ablation`.
#[derive(clap::Args, Debug)]
pub struct AblationArgs {
    /// Seeds per case and controller, in [1, 100].
    #[arg(long, default_value_t = 1, value_parser = ranges::seeds)]
    pub seeds: u64,
    /// Only these cases (comma-separated names); default all 18.
    #[arg(long, value_delimiter = ',')]
    pub cases: Vec<String>,
    /// Only these variants (comma-separated names); default all.
    #[arg(long, value_delimiter = ',')]
    pub variants: Vec<String>,
    /// Controller configurations, one table each: `paper`, `tuned`,
    /// `tuned_ekf2`, a folder, `both` (`paper` and `tuned`, the default, like
    /// `paper`'s), `all`, or a comma-separated list.
    #[arg(long, default_value = "both")]
    pub config: String,
    /// Vehicle file the variants start from (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Output folder: report.md, summary.json.
    #[arg(long, default_value = "results/ablation")]
    pub out: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc ablation`.
pub fn run(args: AblationArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let cases = study_inputs::cases(&args.cases, || Ok(Case::paper_cases()))?;
    let all = ablation_variants();
    let variants: Vec<_> = if args.variants.is_empty() {
        all
    } else {
        args.variants
            .iter()
            .map(|name| {
                all.iter().find(|v| v.name == name).copied().ok_or_else(|| {
                    let names: Vec<_> = all.iter().map(|v| v.name).collect();
                    format!("--variants: unknown `{name}`, expected one of {}", names.join(", "))
                })
            })
            .collect::<Result<_, _>>()?
    };
    let protocol = args.protocol.protocol()?;
    let configs = config_names(&args.config).map_err(|e| format!("--config: {e}"))?;
    let flown: Vec<(&str, &str, VehicleConfig)> = variants
        .iter()
        .map(|v| (v.name, v.description, v.vehicle(&vehicle)))
        .collect();
    for (name, _, variant) in &flown {
        variant.validate().map_err(|e| format!("variant {name}: {e}"))?;
    }
    let per_study = (cases.len() * 2) as u64 * args.seeds;
    let studies = flown.iter().filter(|(_, _, v)| *v != vehicle).count() + 1;
    let bar = ProgressBar::new(per_study * (studies * configs.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} flights ({eta} left) {msg}")
            .map_err(|e| e.to_string())?,
    );
    let mut report = format!(
        "# lolnmpc ablation\n\nThe study's mean gain of lol over standard (both the same configuration) with one plant or pipeline element at a time in its simplest form. Cases: {} ({}), seeds per case: {}. Protocol: {protocol}.\n\n",
        cases.len(),
        cases.iter().map(Case::name).collect::<Vec<_>>().join(", "),
        args.seeds
    );
    let mut summary = serde_json::Map::new();
    let mut broken = Vec::new();
    let mut done_before = 0u64;
    for config in &configs {
        let controllers: Vec<Tuning> =
            ["standard", "lol"].iter().map(|m| Tuning::load(config, m)).collect::<Result<_, _>>()?;
        let mut rows: Vec<AblationRow> = Vec::new();
        let mut nominal: Option<AblationRow> = None;
        for (name, _, variant) in &flown {
            if *variant == vehicle {
                if let Some(row) = &nominal {
                    rows.push(AblationRow { variant: name.to_string(), unchanged: *name != "nominal", ..row.clone() });
                    continue;
                }
            }
            bar.set_message(format!("{config}: {name}"));
            let spec = StudySpec {
                cases: cases.clone(),
                controllers: controllers.clone(),
                seeds: args.seeds,
                source: TrajectorySource::generated(),
                vehicle: variant.clone(),
                scenario: Scenario::Nominal,
                log_dir: None,
                protocol,
            };
            let offset = done_before;
            let results = run_study(&spec, &|done, _| bar.set_position(offset + done as u64))?;
            done_before += per_study;
            if let Err(message) = check_invariants(&results) {
                broken.push(format!("{config} {name}: {message}"));
            }
            let row = AblationRow { unchanged: *variant == vehicle && *name != "nominal", ..AblationRow::of(name, &cases, &results) };
            if *variant == vehicle {
                nominal = Some(row.clone());
            }
            rows.push(row);
        }
        report.push_str(&format!("## Configuration `{config}`\n\n"));
        report.push_str(&ablation_table(&rows));
        report.push('\n');
        for tuning in &controllers {
            report.push_str(&format!("- {}\n", tuning.describe()));
        }
        report.push('\n');
        let json_rows: Vec<_> = rows
            .iter()
            .map(|r| {
                json!({
                    "variant": r.variant, "unchanged": r.unchanged, "mean_gain_percent": r.mean_gain,
                    "lol_better": r.lol_better, "cases": r.cases, "standard_mean_rmse_m": r.standard_rmse,
                    "lol_mean_rmse_m": r.lol_rmse, "standard_crashes": r.standard_crashes, "lol_crashes": r.lol_crashes,
                })
            })
            .collect();
        summary.insert(config.clone(), json_rows.into());
    }
    bar.finish_and_clear();
    report.push_str("## Variants\n\n");
    for (name, description, _) in &flown {
        report.push_str(&format!("- `{name}`: {description}\n"));
    }
    print!("{report}");
    std::fs::create_dir_all(&args.out)?;
    std::fs::write(args.out.join("report.md"), &report)?;
    std::fs::write(args.out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    eprintln!("wrote {}/report.md and summary.json", args.out.display());
    if broken.is_empty() {
        Ok(())
    } else {
        Err(broken.join("\n").into())
    }
}
