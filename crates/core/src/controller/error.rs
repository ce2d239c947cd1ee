//! Errors of controller construction and misuse (non-convergence is a status, not an error).

use std::fmt;

use crate::model::DimensionError;

/// Why a controller could not be built, or a call was misused.
#[derive(Debug, Clone, PartialEq)]
pub enum NmpcError {
    /// A settings field holds an invalid value.
    InvalidSetting {
        /// The field (`intervals[3]`, `stage_weight.pos_x`, `solver.tol_feas`, ...).
        field: String,
        /// What was given.
        found: String,
        /// What is expected.
        expected: String,
    },
    /// A slice handed to the controller has the wrong length.
    Dimension(DimensionError),
    /// The QP backend refused the problem at setup.
    Solver(String),
}

impl NmpcError {
    /// Shorthand for [`NmpcError::InvalidSetting`].
    pub(crate) fn setting(field: impl Into<String>, found: impl Into<String>, expected: impl Into<String>) -> Self {
        NmpcError::InvalidSetting { field: field.into(), found: found.into(), expected: expected.into() }
    }
}

impl fmt::Display for NmpcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NmpcError::InvalidSetting { field, found, expected } => {
                write!(f, "invalid NMPC setting `{field}`: found {found}, expected {expected}")
            }
            NmpcError::Dimension(e) => write!(f, "{e}"),
            NmpcError::Solver(msg) => write!(f, "QP solver setup failed: {msg}"),
        }
    }
}

impl std::error::Error for NmpcError {}

impl From<DimensionError> for NmpcError {
    fn from(e: DimensionError) -> Self {
        NmpcError::Dimension(e)
    }
}
