//! The subcommands of the `lolnmpc` binary, one file each.

pub mod ablation;
pub mod bench_tick;
pub mod diagnose;
pub mod config_arg;
pub mod exit_status;
pub mod fly;
pub mod identify;
pub mod identify_drag;
pub mod model;
pub mod output_paths;
pub mod paper;
pub mod protocol_args;
#[cfg(feature = "px4")]
pub mod px4_fly;
#[cfg(feature = "px4")]
pub mod paper_px4;
#[cfg(feature = "px4")]
pub mod px4_offboard;
#[cfg(feature = "px4")]
pub mod px4_sim;
pub mod ranges;
pub mod robustness;
pub mod step_response;
pub mod study_inputs;
pub mod traj;
pub mod tune;
pub mod tune_lookahead;

/// An error a subcommand reports to the user (printed as one line, exit code 2).
pub type CliError = Box<dyn std::error::Error + Send + Sync>;
