//! `lolnmpc identify-drag`: the models' linear drag identified from flights
//! of the tuning protocol's training set ([`crate::experiment::fit_linear_drag`]),
//! one fit for every controller; writes it as a parameter file
//! (`config/tuning/drag.toml` by default) that `lolnmpc tune --params` applies
//! to every model alike.

use std::path::PathBuf;

use rayon::prelude::*;

use super::protocol_args::ProtocolArgs;
use super::{output_paths, study_inputs, CliError};
use crate::experiment::{
    drag_samples, fit_linear_drag, fly_model, training_set, CrashLimits, FlightSpec, Perturbation, Tuning,
};
use crate::ident::render_tuning_file;
use crate::sim::Faults;

/// Arguments of `lolnmpc identify-drag`.
#[derive(clap::Args, Debug)]
pub struct IdentifyDragArgs {
    /// Vehicle file (default: the paper's vehicle).
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
    /// Seed of the training set and of every flight (the tuning protocol's).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Training trajectories flown.
    #[arg(long, default_value_t = 8)]
    pub trajectories: usize,
    /// The controller that flies the logged flights.
    #[arg(long, default_value = "standard")]
    pub model: String,
    /// Its configuration.
    #[arg(long, default_value = "paper")]
    pub config: String,
    /// The parameter file to write.
    #[arg(long, default_value = "config/tuning/drag.toml")]
    pub output: PathBuf,
    /// The hover before the trajectory and the torque observer.
    #[command(flatten)]
    pub protocol: ProtocolArgs,
}

/// Runs `lolnmpc identify-drag`.
pub fn run(args: IdentifyDragArgs) -> Result<(), CliError> {
    let vehicle = study_inputs::vehicle(&args.vehicle)?;
    let source = args.vehicle.as_ref().map_or("config/vehicle/paper.toml".to_string(), |p| p.display().to_string());
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("--output {}: cannot create its folder: {e}", args.output.display()))?;
    }
    output_paths::check_file("--output", &args.output)?;
    let tuning = Tuning::load(&args.config, &args.model)?;
    let settings = tuning.settings()?;
    let training = training_set(args.seed, args.trajectories, &vehicle)?;
    let protocol = args.protocol.protocol()?;
    let faults = Faults::default();
    let logs: Vec<_> = training
        .par_iter()
        .map(|t| {
            let spec = FlightSpec {
                vehicle: &vehicle,
                faults: &faults,
                trajectory: &t.trajectory,
                label: t.name.clone(),
                seed: args.seed,
                perturbation: Perturbation::default(),
                protocol,
                crash: CrashLimits::default(),
            };
            fly_model(&args.model, &spec, &settings).map_err(|e| format!("{}: {e}", t.name))
        })
        .collect::<Result<_, _>>()?;
    let mut samples = Vec::new();
    let mut used = Vec::new();
    for log in &logs {
        match &log.crash {
            Some(crash) => println!("{}: crashed ({crash}); not fitted", log.trajectory),
            None => {
                samples.extend(drag_samples(log));
                used.push(log.trajectory.as_str());
            }
        }
    }
    let fit = fit_linear_drag(&samples, vehicle.body.mass_kg, vehicle.simulation.gravity_m_s2)?;
    let body = vehicle.body.drag_n_s_m;
    let rotors = vehicle.rotors.len() as f64;
    let hover_speed = (vehicle.body.mass_kg * vehicle.simulation.gravity_m_s2 / (rotors * vehicle.propulsion.max_thrust_n)).sqrt();
    let rotor_at_hover = rotors * vehicle.propulsion.rotor_drag_n_s_m * hover_speed;
    println!(
        "{} samples from {} of {} training flights ({} `{}`, {source}), seed {}",
        fit.samples,
        used.len(),
        logs.len(),
        args.model,
        args.config,
        args.seed
    );
    println!("{:<5} {:>10} {:>10} {:>16} {:>14} {:>14}", "axis", "fitted", "body", "body+rotor@hover", "explained RMS", "residual RMS");
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let linearised = body[axis] + if axis < 2 { rotor_at_hover } else { 0.0 };
        println!(
            "{name:<5} {:>10.4} {:>10.4} {:>16.4} {:>12.3} N {:>12.3} N",
            fit.drag[axis], body[axis], linearised, fit.explained_rms_n[axis], fit.residual_rms_n[axis]
        );
    }
    let header = vec![
        format!("The models' linear drag identified against {source} by `lolnmpc identify-drag --seed {} --trajectories {}`", args.seed, args.trajectories),
        format!(
            "(docs/tuning.md): least squares of the body-frame force residual on -v_B over {} samples of {} training flights ({} `{}`).",
            fit.samples,
            used.len(),
            args.model,
            args.config
        ),
        format!(
            "Plant: body drag {body:?} N s/m plus rotor drag {} |w| per rotor (x, y; {rotor_at_hover:.3} N s/m at the hover speed {hover_speed:.3}).",
            vehicle.propulsion.rotor_drag_n_s_m
        ),
        format!(
            "Residual force RMS after the fit {:.3} / {:.3} / {:.3} N (explained {:.3} / {:.3} / {:.3} N).",
            fit.residual_rms_n[0], fit.residual_rms_n[1], fit.residual_rms_n[2], fit.explained_rms_n[0], fit.explained_rms_n[1], fit.explained_rms_n[2]
        ),
        "`lolnmpc tune --params config/tuning/drag.toml` applies it to every model alike; regenerate with the command above.".to_string(),
    ];
    let params = [("drag_x", fit.drag[0]), ("drag_y", fit.drag[1]), ("drag_z", fit.drag[2])];
    std::fs::write(&args.output, render_tuning_file(&header, &params)).map_err(|e| format!("{}: {e}", args.output.display()))?;
    println!("wrote {}", args.output.display());
    Ok(())
}
