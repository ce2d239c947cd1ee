//! `lolnmpc tune`: the fair tuning protocol for one controller (docs/tuning.md):
//! searches the controller's effort weights on a seeded training set disjoint
//! from the study, calibrates the tilt look-ahead of the result
//! ([`super::tune_lookahead`]) and writes `config/tuning/tuned/<model>.toml`
//! with a provenance header, and the search trace beside the report.

use std::path::PathBuf;
use std::time::Instant;

use super::protocol_args::ProtocolArgs;
use super::{output_paths, ranges, study_inputs, tune_lookahead, CliError};
use crate::controller::{Nmpc, NmpcSettings};
use crate::experiment::{
    config_dir, render_config_file, training_set, tune, Evaluation, Tuning, TuneSpec, LOG10_RANGE, LOG10_STEP,
    INELIGIBLE_RMSE_M,
};
use crate::ident::{lol_param_index, parse_tuning_file, px4_mapped_overrides};
use crate::models::{lol::Lol, visit_model, Model, ModelVisitor};

/// Arguments of `lolnmpc tune`.
#[derive(clap::Args, Debug)]
pub struct TuneArgs {
    /// Controller: any generated model.
    #[arg(long)]
    pub model: String,
    /// Evaluations of the search (each one flight per training trajectory), in [1, 1000].
    #[arg(long, default_value_t = 36, value_parser = ranges::tune_budget)]
    pub budget: usize,
    /// Seed of the training set and of every training flight.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Training trajectories (alternately Poly and PMM), in [1, 64].
    #[arg(long, default_value_t = 8, value_parser = ranges::training_trajectories)]
    pub trajectories: usize,
    /// The configuration the search starts from.
    #[arg(long, default_value = "paper")]
    pub base: String,
    /// Parameter files (`[params]`: `config/tuning/drag.toml` from `lolnmpc identify-drag`,
    /// `config/tuning/lol.toml` from `lolnmpc identify`) applied to the base in order; repeatable.
    #[arg(long)]
    pub params: Vec<PathBuf>,
    /// lol only: its low-level parameters read off the vehicle's PX4 rate loop
    /// (`src/ident/px4_gains.rs`), applied after the parameter files.
    #[arg(long)]
    pub px4_gains: bool,
    /// Overrides applied to the base (`w.<residual>=`, `we.<residual>=`, `p.<param>=`, `relax=`).
    #[arg(long = "set")]
    pub overrides: Vec<String>,
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// The configuration file to write (default `config/tuning/tuned/<model>.toml`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The search trace (Markdown) to write.
    #[arg(long, default_value = "results/tune")]
    pub trace_dir: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc tune`.
pub fn run(args: TuneArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let out = args.out.clone().unwrap_or_else(|| config_dir("tuned").join(format!("{}.toml", args.model)));
    output_paths::prepare_dir("--trace-dir", &args.trace_dir)?;
    output_paths::check_file("--out", &out)?;
    let mut base = Tuning::load(&args.base, &args.model).map_err(|e| format!("--base / --model: {e}"))?;
    for path in &args.params {
        let text = std::fs::read_to_string(path).map_err(|e| format!("--params {}: cannot read the file: {e}", path.display()))?;
        let overrides: Vec<String> =
            parse_tuning_file(&path.display().to_string(), &text)?.iter().map(|(n, v)| format!("p.{n}={v}")).collect();
        base = base.with_overrides(&overrides)?;
    }
    if args.px4_gains {
        if args.model != Lol::NAME {
            return Err(format!("--px4-gains: applies to the lol model only, found --model {}", args.model).into());
        }
        let mut params = Lol::PARAM_DEFAULTS.to_vec();
        for (name, value) in &base.params {
            params[lol_param_index(name)?] = *value;
        }
        let overrides: Vec<String> =
            px4_mapped_overrides(&vehicle, &params)?.into_iter().map(|(n, v)| format!("p.{n}={v:e}")).collect();
        base = base.with_overrides(&overrides)?;
    }
    base = base.with_overrides(&args.overrides)?;
    builds_a_controller(&args.model, &base.settings()?)
        .map_err(|e| format!("--base / --params / --set: the base configuration gives no {} controller: {e}", args.model))?;
    let training = training_set(args.seed, args.trajectories, &vehicle)
        .map_err(|e| format!("--trajectories {} (seed {}): {e}", args.trajectories, args.seed))?;
    let protocol = args.protocol.protocol()?;
    let spec = TuneSpec { base, training: &training, seed: args.seed, budget: args.budget, vehicle: &vehicle, protocol };
    let outcome = tune(&spec, &|e: &Evaluation, n| {
        eprintln!("{n:>3}: log10 {:?} -> objective {:.4} m ({} ineligible)", rounded(&e.log10), e.objective, e.ineligible)
    })?;
    let minutes = started.elapsed().as_secs_f64() / 60.0;
    let flights = outcome.trace.len() * training.len();
    let groups: Vec<String> =
        outcome.groups.iter().map(|g| format!("{} ({})", g.name, g.residuals.join(", "))).collect();

    let mut trace = format!(
        "# lolnmpc tune --model {}\n\nGroups: {}. Start: the base configuration `{}` (log10 0); steps {LOG10_STEP}; range [{}, {}]; budget {} evaluations ({} distinct flown, {flights} flights, {minutes:.1} min).\n\nTraining set (seed {}):\n\n",
        args.model,
        groups.join("; "),
        args.base,
        LOG10_RANGE.0,
        LOG10_RANGE.1,
        args.budget,
        outcome.trace.len(),
        args.seed
    );
    for t in &training {
        trace.push_str(&format!("- {} ({:.1} s, {} waypoints)\n", t.name, t.trajectory.duration(), t.waypoints.len()));
    }
    trace.push_str(&format!(
        "\n| # | {} | mean RMSE eligible (m) | ineligible | objective (m) |\n|---:|{}---:|---:|---:|\n",
        outcome.groups.iter().map(|g| format!("log10 {}", g.name)).collect::<Vec<_>>().join(" | "),
        "---:|".repeat(outcome.groups.len())
    ));
    for (i, e) in outcome.trace.iter().enumerate() {
        let mark = if Some(i) == outcome.best { " **best**" } else { "" };
        trace.push_str(&format!(
            "| {}{mark} | {} | {:.4} | {} | {:.4} |\n",
            i + 1,
            e.log10.iter().map(|l| format!("{l:.3}")).collect::<Vec<_>>().join(" | "),
            e.mean_rmse_m,
            e.ineligible,
            e.objective
        ));
    }
    let first = &outcome.trace[0];
    let summary = match outcome.best {
        Some(i) => {
            let best = &outcome.trace[i];
            format!(
                "best: evaluation {} of {}, log10 multipliers {:?} (groups {}), objective {:.4} m; the base scored {:.4} m ({} ineligible)",
                i + 1,
                outcome.trace.len(),
                rounded(&best.log10),
                outcome.groups.iter().map(|g| g.name.as_str()).collect::<Vec<_>>().join(", "),
                best.objective,
                first.objective,
                first.ineligible
            )
        }
        None => format!("no eligible candidate (every one had a crashed or unsolved flight, counted {INELIGIBLE_RMSE_M} m): the base is written unchanged"),
    };
    trace.push_str(&format!("\n{summary}\n"));

    let command = std::iter::once("lolnmpc".to_string()).chain(std::env::args().skip(1)).collect::<Vec<_>>().join(" ");
    let mut header = vec![
        format!("{} as the fair tuning protocol leaves it (docs/tuning.md), written by `lolnmpc tune`.", args.model),
        format!("Command: {command}"),
        format!(
            "Base: configuration `{}`{}{}; searched: the log10 multipliers of the effort groups {}.",
            args.base,
            params_description(&args),
            if args.overrides.is_empty() { String::new() } else { format!(" and {}", args.overrides.join(" ")) },
            groups.join("; ")
        ),
        format!(
            "Training set: {} trajectories from seed {} ({}), flight seed {}; {} evaluations, {flights} flights, {minutes:.1} min.",
            training.len(),
            args.seed,
            training.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", "),
            args.seed,
            outcome.trace.len()
        ),
        format!("Result: {summary}."),
    ];
    let (tuned, lookahead_line, lookahead_table) =
        tune_lookahead::calibrated(outcome.tuned, &vehicle, protocol, args.seed, &command)?;
    header.push(lookahead_line);
    trace.push_str(&format!("\n{lookahead_table}"));
    let file = tuned.to_file(header.clone());
    std::fs::write(&out, render_config_file(&header, &args.model, &file))?;
    let stem = out.file_stem().map_or(args.model.clone(), |s| s.to_string_lossy().into_owned());
    let trace_path = args.trace_dir.join(format!("{stem}_trace.md"));
    std::fs::write(&trace_path, &trace)?;
    print!("{trace}");
    eprintln!("wrote {} and {}", out.display(), trace_path.display());
    Ok(())
}

/// ` with the parameters of <files>[ and PX4's rate loop]` for the header.
fn params_description(args: &TuneArgs) -> String {
    let files: Vec<String> = args.params.iter().map(|p| p.display().to_string()).collect();
    let mut text = if files.is_empty() { String::new() } else { format!(" with the parameters of {}", files.join(", ")) };
    if args.px4_gains {
        text.push_str(if files.is_empty() { " with" } else { " and" });
        text.push_str(" the low-level parameters of the vehicle's PX4 rate loop (--px4-gains)");
    }
    text
}

fn rounded(values: &[f64]) -> Vec<f64> {
    values.iter().map(|v| (v * 1000.0).round() / 1000.0).collect()
}

/// `Ok` when `settings` build an NMPC for the generated model `model`: the
/// names of the weights and parameters it sets exist and its bounds are not
/// empty, checked once before the search instead of failing every candidate.
fn builds_a_controller(model: &str, settings: &NmpcSettings) -> Result<(), String> {
    struct Builds<'a>(&'a NmpcSettings);
    impl ModelVisitor for Builds<'_> {
        type Output = Result<(), String>;
        fn visit<M: Model>(self) -> Result<(), String> {
            Nmpc::<M>::new(self.0).map(|_| ()).map_err(|e| e.to_string())
        }
    }
    visit_model(model, Builds(settings)).ok_or_else(|| format!("unknown model `{model}`"))?
}
