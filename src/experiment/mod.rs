//! The paper's simulation study: flights of any generated controller on the
//! benchmark trajectories in the simulator, their metrics, batches over
//! cases, controllers and seeds, and the reports.

mod batch;
mod case;
mod crash;
mod estimator;
mod flight;
mod input_history;
mod invariants;
mod log;
mod metrics;
mod outcome;
mod paper_table;
pub mod plots;
mod report;
mod robustness;
mod run;
mod scenario;
mod trajectories;
mod tuning;

pub use case::{Case, Method, SHAPES, THRUST_LIMITS};
pub use crash::{Crash, CrashLimits};
pub use flight::{fly, FlightProtocol, FlightSpec, Perturbation, CONTROL_DT, DEFAULT_SETTLE_S};
pub use log::{status_label, FlightLog, TickRecord, LOG_COLUMNS};
pub use metrics::{percentile, thrust_prediction_rmse, FlightSummary, TimeStats, SATURATION_MARGIN};
pub use outcome::FlightOutcome;
pub use run::fly_model;
pub use scenario::Scenario;
pub use robustness::{robustness_json, robustness_table, RobustnessRow};
pub use estimator::{Estimator, INTEGRATOR_GROUPS, ROTOR_GROUPS};
pub use input_history::{InputHistory, MAX_PREDICTION_S};
pub use invariants::{check_command, RATE_COMMAND_LIMITS};
pub use trajectories::{case_trajectory, pmm_speed_cap, TrajectorySource, REFERENCE_DT};
pub use tuning::{
    tuned_stage_weights, Tuning, BODY_RATE_WEIGHT, LOL_COLLECTIVE_WEIGHT, LOL_INTEGRAL_RELAXATION_NODE,
    LOL_RATE_COMMAND_WEIGHT, MODEL_DRAG_Z, ROTOR_THRUST_WEIGHT,
};
pub use batch::{flight_seed, run_study, FlightResult, StudySpec};
pub use paper_table::{paper_row, PaperRow, PAPER_AVERAGE_GAIN, PAPER_MAX_GAIN, PAPER_TABLE};
pub use report::{cell, check_invariants, compute_table, gain_percent, markdown_table, summary_json, CellStats};
