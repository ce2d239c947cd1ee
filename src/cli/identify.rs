//! `lolnmpc identify`: fits the lol model's low-level parameters (rate P and
//! I gains, rotor time constant) to the simulated plant's body-rate and
//! rotor-thrust responses to steps and doublets from hover (see
//! [`crate::ident`]), prints the fit and the step-response figures before and
//! after, and writes the parameters as a tuning file (`config/tuning/lol.toml`
//! by default, which `lolnmpc tune` copies into the `tuned` configuration).

use std::path::PathBuf;

use super::step_response::metrics::StepMetrics;
use super::{output_paths, ranges, CliError};
use crate::ident::{
    fit_error, identify, predict, record, render_tuning_file, Excitation, LowLevelParams,
    Recording, Shape, FITTED_NAMES, SAMPLE_DT,
};
use crate::sim::VehicleConfig;

/// Arguments of `lolnmpc identify`.
#[derive(clap::Args, Debug)]
pub struct IdentifyArgs {
    /// Vehicle file (default: the paper's vehicle, config/vehicle/paper.toml).
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Seed of the plant's sensing noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Model f_max held during the fit (N; default: the paper's 17 N). The
    /// responses cannot identify it (the gains absorb sqrt(f_max)); it sets
    /// the model's rotor-speed constraints; in [0.1, 1000].
    #[arg(long, value_parser = ranges::f_max)]
    f_max: Option<f64>,
    /// Hold the I gains (ki_xy, ki_z) at the paper's values instead of fitting them.
    #[arg(long)]
    hold_ki: bool,
    /// Tuning file to write.
    #[arg(long, default_value = "config/tuning/lol.toml")]
    output: PathBuf,
}

/// The step-response figures of the plant and of the model with `params`
/// for the step recording `recording`.
fn step_metrics(
    recording: &Recording,
    params: &LowLevelParams,
) -> Result<(StepMetrics, StepMetrics), CliError> {
    let axis = recording.excitation.axis;
    let magnitude = recording.excitation.magnitude;
    let series = |rates: &[[f64; 3]]| -> Vec<(f64, f64)> {
        rates
            .iter()
            .enumerate()
            .map(|(k, w)| ((k + 1) as f64 * SAMPLE_DT, w[axis]))
            .collect()
    };
    let (model_rates, _) = predict(recording, &params.model_params())?;
    Ok((
        StepMetrics::of(&series(&recording.rates), magnitude),
        StepMetrics::of(&series(&model_rates), magnitude),
    ))
}

/// `YYYY-MM-DD HH:MM UTC` of now (civil-from-days, proleptic Gregorian).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60
    )
}

/// Runs `lolnmpc identify`.
pub fn run(args: IdentifyArgs) -> Result<(), CliError> {
    let (vehicle, source) = match &args.vehicle {
        Some(path) => (VehicleConfig::from_file(path)?, path.display().to_string()),
        None => (
            VehicleConfig::paper(),
            "config/vehicle/paper.toml".to_string(),
        ),
    };
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("--output {}: cannot create its folder: {e}", args.output.display()))?;
    }
    output_paths::check_file("--output", &args.output)?;
    let mut start = LowLevelParams::paper();
    if let Some(f_max) = args.f_max {
        start.f_max = f_max;
    }
    let excitations = Excitation::default_set();
    let recordings = excitations
        .iter()
        .map(|e| record(&vehicle, args.seed, *e))
        .collect::<Result<Vec<_>, _>>()?;
    println!(
        "{} recordings of {:.1} s ({source}): steps and doublets, every axis, 3 magnitudes, thrust 10/20/30/40 N",
        recordings.len(),
        crate::ident::WINDOW_S
    );
    let free = [true, true, !args.hold_ki, !args.hold_ki, true];
    let result = identify(&recordings, start, free)?;
    println!(
        "fit error (mean squared, normalised): paper {:.5} -> identified {:.5} ({} evaluations)",
        result.start_error, result.fitted_error, result.evaluations
    );
    println!("{:<8} {:>12} {:>12}", "param", "paper", "identified");
    for (i, name) in FITTED_NAMES.iter().enumerate() {
        let held = if free[i] { "" } else { " (held)" };
        println!(
            "{name:<8} {:>12.5} {:>12.5}{held}",
            result.start.to_vector()[i],
            result.fitted.to_vector()[i]
        );
    }
    println!(
        "{:<8} {:>12.5} {:>12.5} (held)",
        "f_max", result.start.f_max, result.fitted.f_max
    );

    // Step-response figures at hover-like thrust (20 N) on each axis.
    let names = ["roll", "pitch", "yaw"];
    for (axis, magnitude) in [(0, 3.0), (1, 3.0), (2, 1.5)] {
        let step = Excitation {
            axis,
            magnitude,
            thrust_n: 20.0,
            shape: Shape::Step,
        };
        let recording = record(&vehicle, args.seed, step)?;
        let (plant, before) = step_metrics(&recording, &result.start)?;
        let (_, after) = step_metrics(&recording, &result.fitted)?;
        println!("{} step {magnitude} rad/s at 20 N", names[axis]);
        println!("  plant       {}", plant.describe());
        println!(
            "  lol paper   {}   (fit error {:.5})",
            before.describe(),
            fit_error(&[recording.clone()], &result.start)?
        );
        println!(
            "  lol ident.  {}   (fit error {:.5})",
            after.describe(),
            fit_error(&[recording], &result.fitted)?
        );
    }

    let header = vec![
        format!("lol model low-level parameters identified against {source}"),
        format!("by `lolnmpc identify --seed {}{}` on {}.", args.seed,
            args.f_max.map_or(String::new(), |f| format!(" --f-max {f}")) + if args.hold_ki { " --hold-ki" } else { "" },
            utc_now()),
        format!("Fit error (normalised mean squared rate + rotor-thrust error over 0.8 s windows): paper {:.5}, identified {:.5}.",
            result.start_error, result.fitted_error),
        if args.hold_ki {
            "ki held at the paper's values: fitted freely, ki_x/ki_y go to ~1e-10, making the model's z = i_rate / ki unbounded."
        } else {
            "All of kp, ki and k_mot fitted."
        }
        .to_string(),
        "`lolnmpc tune --model lol --params config/tuning/lol.toml` copies these into config/tuning/tuned/lol.toml; regenerate with the command above.".to_string(),
    ];
    std::fs::write(
        &args.output,
        render_tuning_file(&header, &result.fitted.overrides()),
    )
    .map_err(|e| format!("{}: {e}", args.output.display()))?;
    println!("wrote {}", args.output.display());
    Ok(())
}
