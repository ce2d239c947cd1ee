//! The fuzzed entry points: one function per loader, shared by the cargo-fuzz
//! targets (`fuzz_targets/<name>.rs`) and by the stable corpus replay
//! (`tests/fuzz_corpus.rs` includes this file), so CI replays every corpus
//! file through exactly what the fuzzers ran.
//!
//! Each function feeds one input to a loader the way the program does (a file
//! that is not UTF-8 is rejected, as `read_to_string` does) and then uses what
//! was accepted the way the program does next. It returns the loader's error
//! message for rejected input and panics only when an invariant breaks: a
//! panic inside the library, or an accepted input the program cannot use.

use std::path::Path;

use lolnmpc::controller::Nmpc;
use lolnmpc::experiment::{Tuning, REFERENCE_DT};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::{Model, MODEL_NAMES, NMEAS, NREF};
use lolnmpc::sim::{Simulator, VehicleConfig, VehicleState};
use lolnmpc::traj::{
    full_state_reference, parse_cpc, parse_headerless, parse_native_csv, parse_trajectory,
    FlatnessParams, TrajStats, Trajectory,
};

/// The label the loaders name in their errors.
pub const LABEL: &str = "fuzz-input";

fn text(data: &[u8]) -> Result<&str, String> {
    std::str::from_utf8(data).map_err(|e| format!("{LABEL}: not UTF-8: {e}"))
}

/// The IR loader `build.rs` and the library share (`lolnmpc::ir::parse_ir`).
pub fn ir(data: &[u8]) -> Result<(), String> {
    lolnmpc::ir::parse_ir(text(data)?, LABEL).map(|_| ()).map_err(|e| e.to_string())
}

/// The trajectory CSV importers: auto-detection (`parse_trajectory`, what
/// `lolnmpc fly` / `traj info` read files with) and each format's parser on
/// the same text; every accepted trajectory is then sampled, summarised,
/// turned into the controller's reference and resampled as the experiments do.
pub fn traj_csv(data: &[u8]) -> Result<(), String> {
    let text = text(data)?;
    let path = Path::new(LABEL);
    let each_format = [
        parse_native_csv(path, text),
        parse_cpc(path, text),
        parse_headerless(path, text, false),
        parse_headerless(path, text, true),
    ];
    for traj in each_format.into_iter().flatten() {
        use_trajectory(&traj);
    }
    let (traj, _) = parse_trajectory(path, text).map_err(|e| e.to_string())?;
    use_trajectory(&traj);
    Ok(())
}

fn use_trajectory(traj: &Trajectory) {
    let stats = TrajStats::of(traj);
    assert!(stats.duration.is_finite() && stats.duration > 0.0, "{stats:?}");
    let flatness = FlatnessParams::new(1.21).expect("a positive mass");
    let (t0, t1) = (traj.start_time(), traj.end_time());
    for t in [t0 - 1.0, t0, 0.5 * (t0 + t1), t1, t1 + 1.0] {
        let _ = full_state_reference(traj, t, &flatness);
    }
    if let Ok(resampled) = traj.resample(REFERENCE_DT) {
        assert_eq!(resampled.start_time(), t0);
    }
}

/// The vehicle TOML loader (`VehicleConfig::from_toml_str`, what
/// `VehicleConfig::from_file` calls); an accepted vehicle is simulated for
/// one rate-loop period from hover.
pub fn vehicle_toml(data: &[u8]) -> Result<(), String> {
    let config = VehicleConfig::from_toml_str(text(data)?, LABEL).map_err(|e| e.to_string())?;
    let hover = VehicleState::hover(&config, Default::default(), 0.0);
    let mut sim = Simulator::new(&config, 0, hover).map_err(|e| e.to_string())?;
    sim.advance(1.0 / config.px4.rate_loop_hz).map_err(|e| e.to_string())
}

/// The parameter file loader (`lolnmpc::ident::parse_tuning_file`, how
/// `lolnmpc tune --params` reads `config/tuning/lol.toml`); the parameters
/// replace those of the shipped `paper` configuration of lol, the controller is built and ticks once at hover,
/// and its command must be finite with its collective in range.
pub fn tuning_toml(data: &[u8]) -> Result<(), String> {
    let params = lolnmpc::ident::parse_tuning_file(LABEL, text(data)?)?;
    let tuning = Tuning { params, ..Tuning::load("paper", "lol")? };
    let settings = tuning.settings()?;
    let mut nmpc = Nmpc::<Lol>::new(&settings).map_err(|e| e.to_string())?;
    let thrust = 1.21 * 9.8066 / 4.0;
    let mut measurement = [0.0; NMEAS];
    measurement[3] = 1.0;
    measurement[13..17].fill(thrust);
    let mut x = vec![0.0; Lol::NX];
    Lol::state_from_measurement(&measurement, &nmpc.config().params, &mut x).map_err(|e| e.to_string())?;
    let mut row = [0.0; NREF];
    row[3] = 1.0;
    row[13..17].fill(thrust);
    let reference = row.repeat(settings.grid().node_times().len());
    let out = nmpc.tick(&x, &reference, 0.0).map_err(|e| e.to_string())?;
    assert!(out.command.iter().all(|c| c.is_finite()), "non-finite command {out:?}");
    assert!(nmpc.collective_range().contains(out.command[0]), "collective outside {:?}: {out:?}", nmpc.collective_range());
    Ok(())
}

/// The `lolnmpc model eval <name>` input (`lolnmpc::cli::model::eval_json`),
/// for every generated model; the printed output must be JSON.
pub fn model_eval(data: &[u8]) -> Result<(), String> {
    let text = text(data)?;
    let mut errors = Vec::new();
    for name in MODEL_NAMES {
        match lolnmpc::cli::model::eval_json(name, text) {
            Ok(output) => {
                let parsed: Result<serde_json::Value, _> = serde_json::from_str(&output);
                assert!(parsed.is_ok(), "{name}: output is not JSON: {output}");
            }
            Err(error) => errors.push(format!("{name}: {error}")),
        }
    }
    if errors.len() == MODEL_NAMES.len() {
        Err(errors.join("; "))
    } else {
        Ok(())
    }
}
