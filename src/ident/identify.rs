//! The fit: Nelder-Mead on the logarithms of the fitted parameters (they are
//! positive and span decades), restarted from its own result until a restart
//! no longer improves it.

use super::excitation::Recording;
use super::fit::{fit_error, LowLevelParams};
use super::nelder_mead::minimise;

/// Result of an identification.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// The start point (before).
    pub start: LowLevelParams,
    /// Fit error at the start point.
    pub start_error: f64,
    /// The fitted parameters (after).
    pub fitted: LowLevelParams,
    /// Fit error of the fitted parameters.
    pub fitted_error: f64,
    /// Objective evaluations used.
    pub evaluations: usize,
}

/// Most Nelder-Mead restarts.
const MAX_RESTARTS: usize = 6;
/// Evaluations per Nelder-Mead run.
const EVALUATIONS_PER_RUN: usize = 1500;

/// Fits the low-level parameters marked `free` (see `FITTED_NAMES`) to
/// `recordings` from `start`; the others and `f_max` stay at `start`.
pub fn identify(
    recordings: &[Recording],
    start: LowLevelParams,
    free: [bool; 5],
) -> Result<Identification, String> {
    let indices: Vec<usize> = (0..5).filter(|&i| free[i]).collect();
    let params_at = |z: &[f64]| {
        let mut v = start.to_vector();
        for (&i, l) in indices.iter().zip(z) {
            v[i] = l.exp();
        }
        start.with_vector(&v)
    };
    let objective = |z: &[f64]| -> Result<f64, String> { fit_error(recordings, &params_at(z)) };
    let start_error = fit_error(recordings, &start)?;
    let mut point: Vec<f64> = indices.iter().map(|&i| start.to_vector()[i].ln()).collect();
    let mut best = start_error;
    let mut evaluations = 0;
    for _ in 0..MAX_RESTARTS {
        // Initial steps of a factor e^0.5 ~ 1.65 on every parameter.
        let m = minimise(
            objective,
            &point,
            &vec![0.5; point.len()],
            1e-12,
            EVALUATIONS_PER_RUN,
        )?;
        evaluations += m.evaluations;
        let improved = m.value < best * (1.0 - 1e-6);
        if m.value < best {
            best = m.value;
            point = m.x;
        }
        if !improved {
            break;
        }
    }
    let fitted = params_at(&point);
    Ok(Identification {
        start,
        start_error,
        fitted,
        fitted_error: best,
        evaluations,
    })
}
