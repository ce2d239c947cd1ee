//! The error a generated function returns when it is handed a slice of the wrong length.

use std::fmt;

/// A slice passed to a generated function has the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DimensionError {
    /// The generated function (`lol::step_sens`, ...).
    pub function: &'static str,
    /// The argument's name (`x`, `u`, `a`, ...).
    pub argument: &'static str,
    /// The length the function expects.
    pub expected: usize,
    /// The length it was given.
    pub found: usize,
}

impl fmt::Display for DimensionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: argument `{}` has length {}, expected {}",
            self.function, self.argument, self.found, self.expected
        )
    }
}

impl std::error::Error for DimensionError {}
