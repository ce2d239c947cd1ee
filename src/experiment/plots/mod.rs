//! The figures of `lolnmpc fly` and `lolnmpc paper`, drawn with plotters'
//! bitmap backend (PNG), one file per figure; text only when a system font
//! loads.

mod compute_time;
mod density;
mod flight_error;
mod font;
mod path;
mod rmse_bars;
mod step_response;
mod style;
mod thrust_prediction;

pub use compute_time::{plot_compute_time, TickTimes, BUDGET_MS};
pub use density::{gaussian_kde, silverman_bandwidth};
pub use flight_error::{plot_flight_error, ErrorSeries};
pub use font::register_system_font;
pub use path::{plot_paths, FlownPath};
pub use rmse_bars::{plot_rmse_bars, rmse_bars_size, MeanStd};
pub use step_response::{plot_step_response, StepSeries};
pub use style::{padded, PlotError, AXIS_LIMIT, SINGLE, TALL, WIDE};
pub use thrust_prediction::{mean_curve, plot_thrust_prediction, PredictionCurve};
