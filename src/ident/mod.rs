//! Identification of the lol model's low-level parameters against the
//! simulated plant, the way the paper tuned its model to its vehicle's
//! body-rate step response: excite the plant from hover with body-rate steps
//! and doublets, then fit kp, ki and k_mot so the lol model's open-loop
//! prediction over an NMPC horizon matches the recorded rates and rotor
//! thrusts (least squares, Nelder-Mead).

mod excitation;
mod fit;
mod identify;
mod nelder_mead;
mod prediction;
mod px4_gains;
mod tuning_file;

pub use excitation::{record, Excitation, Recording, Shape, SAMPLE_DT, SETTLE_S, WINDOW_S};
pub use fit::{fit_error, predict, prediction_error, LowLevelParams, FITTED_NAMES};
pub use identify::{identify, Identification};
pub use nelder_mead::{minimise, Minimum};
pub use prediction::{lol_param_index, LolPrediction};
pub use px4_gains::px4_mapped_overrides;
pub use tuning_file::{parse_tuning_file, render_tuning_file};
