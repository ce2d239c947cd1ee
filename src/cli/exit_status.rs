//! The exit status of the `lolnmpc` command: 0 on success, 2 for an error
//! (bad input, a broken invariant), and for `fly` a distinct status for each
//! flight that has no tracking result to report.

use std::fmt;

/// Bad input or any other error (the message says what).
pub const ERROR: u8 = 2;
/// `fly`: the vehicle crashed (during the trajectory or in the hover before it).
pub const CRASHED: u8 = 3;
/// `fly`: the controller never produced a solved command (it fell back on every tick).
pub const NEVER_SOLVED: u8 = 4;

/// An error that ends the command with a given exit status.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExitStatusError {
    /// The exit status.
    pub status: u8,
    /// The message printed on stderr.
    pub message: String,
}

impl fmt::Display for ExitStatusError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExitStatusError {}

/// The exit status of a command that ended with `error`.
pub fn status_of(error: &(dyn std::error::Error + 'static)) -> u8 {
    error.downcast_ref::<ExitStatusError>().map_or(ERROR, |e| e.status)
}
