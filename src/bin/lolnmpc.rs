//! The `lolnmpc` command: inspect models, generate trajectories, run the
//! simulator and the paper's experiments.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use lolnmpc::cli;

/// lolnmpc: LoL-NMPC toolchain for agile quadrotor flight.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inspect the generated models (`model list`, `model eval <name>`).
    Model(cli::model::ModelArgs),
    /// Generate, convert and plot reference trajectories.
    Traj(cli::traj::TrajArgs),
    /// Body-rate step response of the plant versus each model's prediction.
    StepResponse(cli::step_response::StepResponseArgs),
    /// Time the controller tick on closed-loop data; prints JSON.
    BenchTick(cli::bench_tick::BenchTickArgs),
    /// Identify the lol model's low-level parameters against the plant; writes config/tuning/lol.toml.
    Identify(cli::identify::IdentifyArgs),
    /// Identify the models' linear drag from training flights; writes config/tuning/drag.toml.
    IdentifyDrag(cli::identify_drag::IdentifyDragArgs),
    /// Fly one controller on one trajectory in the simulator.
    ///
    /// Exit status: 0 when the trajectory was tracked to its end; 2 for an
    /// error (bad input, a command that broke an invariant); 3 when the
    /// vehicle crashed (during the trajectory, or in the hover before it);
    /// 4 when the controller never produced a solved command (it fell back
    /// on every tick). The log and figures are written in every case.
    Fly(cli::fly::FlyArgs),
    /// Standard vs lol on one trajectory: RMSE, prediction error over the horizon, where the error arises.
    Diagnose(cli::diagnose::DiagnoseArgs),
    /// The paper's simulation study: 18 cases, standard vs lol, seeds; Table I.
    Paper(cli::paper::PaperArgs),
    /// Every controller under every fault scenario on a subset of the cases; the robustness table.
    Robustness(cli::robustness::RobustnessArgs),
    /// The fair tuning protocol for one controller; writes config/tuning/tuned/<model>.toml.
    Tune(cli::tune::TuneArgs),
    /// The tilt look-ahead's calibration alone (tune's last step); rewrites the configuration file.
    TuneLookahead(cli::tune_lookahead::TuneLookaheadArgs),
    /// The study's mean gain with each plant and pipeline element in its simplest form.
    Ablation(cli::ablation::AblationArgs),
    /// Our plant as PX4 v1.13 SITL's simulator (`--px4 tcpin:127.0.0.1:4560`); PX4 closes the loop.
    #[cfg(feature = "px4")]
    Sim(cli::px4_sim::SimArgs),
    /// Fly PX4 v1.13 SITL with one controller through the offboard bridge, our plant as its simulator.
    ///
    /// Exit status as for `fly`: 0 tracked, 2 error, 3 crashed or no tracking result.
    #[cfg(feature = "px4")]
    Px4Fly(cli::px4_fly::Px4FlyArgs),
    /// Fly a PX4 v1.13 vehicle (or SITL in real time) with the NMPC over MAVLink, in real time;
    /// arms only with `--arm`.
    ///
    /// Exit status: 0 when the trajectory was flown to its end, 2 otherwise (the cause printed).
    #[cfg(feature = "px4")]
    Px4Offboard(cli::px4_offboard::Px4OffboardArgs),
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Model(args) => cli::model::run(args),
        Command::Traj(args) => cli::traj::run(args),
        Command::StepResponse(args) => cli::step_response::run(args),
        Command::BenchTick(args) => cli::bench_tick::run(args),
        Command::Identify(args) => cli::identify::run(args),
        Command::IdentifyDrag(args) => cli::identify_drag::run(args),
        Command::Fly(args) => cli::fly::run(args),
        Command::Diagnose(args) => cli::diagnose::run(args),
        Command::Paper(args) => cli::paper::run(args),
        Command::Robustness(args) => cli::robustness::run(args),
        Command::Tune(args) => cli::tune::run(args),
        Command::TuneLookahead(args) => cli::tune_lookahead::run(args),
        Command::Ablation(args) => cli::ablation::run(args),
        #[cfg(feature = "px4")]
        Command::Sim(args) => cli::px4_sim::run(args),
        #[cfg(feature = "px4")]
        Command::Px4Fly(args) => cli::px4_fly::run(args),
        #[cfg(feature = "px4")]
        Command::Px4Offboard(args) => cli::px4_offboard::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("lolnmpc: {error}");
            ExitCode::from(cli::exit_status::status_of(error.as_ref()))
        }
    }
}
