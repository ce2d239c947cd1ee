//! The paper's simulation study: flights of any generated controller on the
//! benchmark trajectories in the simulator, their metrics, batches over
//! cases, controllers and seeds, and the reports.

mod batch;
mod ablation;
mod case;
mod control_loop;
mod config_file;
mod crash;
mod drag_fit;
mod estimator;
mod feasible_reference;
mod flight;
mod input_history;
mod invariants;
mod log;
mod lookahead_calibration;
mod metrics;
mod outcome;
mod paper_table;
pub mod plots;
mod report;
mod robustness;
mod run;
mod safety_references;
mod scenario;
mod trajectories;
mod training;
mod vehicle_layout;
mod tune;
mod tuning;

pub use case::{Case, Method, SHAPES, THRUST_LIMITS};
pub use control_loop::{ControlLoop, PlantTick, TickCommand};
pub use crash::{Crash, CrashLimits};
pub use drag_fit::{drag_samples, fit_linear_drag, DragFit, DragSample};
pub use flight::{fly, FlightProtocol, ReferenceDrag, FlightSpec, Perturbation, CONTROL_DT, DEFAULT_REFERENCE_MAX_TILT_DEG, DEFAULT_SETTLE_S};
pub use log::{status_label, FlightLog, TickRecord, LOG_COLUMNS};
pub use metrics::{percentile, rate_prediction_rmse, thrust_prediction_rmse, FlightSummary, TimeStats, SATURATION_MARGIN};
pub use outcome::FlightOutcome;
pub use run::{fly_model, fly_model_reporting};
pub use scenario::Scenario;
pub use robustness::{robustness_json, robustness_table, RobustnessRow};
pub use feasible_reference::FeasibleReference;
pub use estimator::Estimator;
pub use vehicle_layout::{check_vehicle_layout, vehicle_command};
pub use input_history::{InputHistory, MAX_PREDICTION_S};
pub use invariants::check_command;
pub use trajectories::{
    case_trajectory, paper_files_beside_repo, pmm_speed_cap, TrajectorySource, PAPER_FILES_BESIDE_REPO, REFERENCE_DT,
};
pub use tuning::{config_dir, Tuning, SHIPPED_CONFIGS};
pub use config_file::{parse_config_file, render_config_file, ConfigFile, ModelNames};
pub use lookahead_calibration::{
    calibrate_tilt_lookahead, LookaheadCalibration, LookaheadFlight, HOLD_S, LOOKAHEAD_GRID_S, RECOVERED_ERROR_M, RECOVERY_S,
};
pub use safety_references::{
    infeasible_stop, inverted_push, safety_references, SafetyReference, TiltBound, PUSH_DURATION_S, PUSH_STRETCH_S,
    STOP_DURATION_S, STOP_SPEEDS_M_S, STOP_STRETCH_S,
};
pub use training::{training_set, TrainingTrajectory};
pub use tune::{search_groups, tune, Evaluation, SearchGroup, TuneOutcome, TuneSpec, INELIGIBLE_RMSE_M, LOG10_RANGE, LOG10_STEP, TRACKED_GROUPS};
pub use ablation::{ablation_table, ablation_variants, AblationRow, Variant};
pub use batch::{flight_seed, run_study, FlightResult, StudySpec};
pub use paper_table::{paper_row, PaperRow, PAPER_AVERAGE_GAIN, PAPER_MAX_GAIN, PAPER_TABLE};
pub use report::{
    cell, check_invariants, compute_table, gain_percent, markdown_table, summary_json, table_summary, CellStats, TableSummary,
};
