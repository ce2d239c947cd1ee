//! What a flight's outcome is, before any of its figures is read: a
//! tracking result, a crash during the trajectory, a crash before the
//! trajectory started, or a controller that never produced a solved command
//! (it fell back on every tick). Only the first two have a tracking error to
//! report; tables count the others and print no RMSE for them.

use std::fmt;

use super::log::FlightLog;

/// The outcome of one flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlightOutcome {
    /// The trajectory was flown to its end.
    Tracked,
    /// The vehicle crashed during the trajectory; its error up to the crash is scored.
    Crashed,
    /// The vehicle crashed in the hover before the trajectory started: no tick was scored.
    CrashedBeforeStart,
    /// No tick's command came from a solved QP: every tick fell back.
    NeverSolved,
}

impl FlightOutcome {
    /// The outcome of `log` (never solved first: it is why such a flight crashes).
    pub fn of(log: &FlightLog) -> Self {
        if log.stats.solved + log.stats.almost_solved == 0 {
            FlightOutcome::NeverSolved
        } else if log.crash.is_some() && log.ticks.is_empty() {
            FlightOutcome::CrashedBeforeStart
        } else if log.crash.is_some() {
            FlightOutcome::Crashed
        } else {
            FlightOutcome::Tracked
        }
    }

    /// Whether the flight has a tracking error to report (it flew some of the trajectory under control).
    pub fn has_tracking_result(self) -> bool {
        matches!(self, FlightOutcome::Tracked | FlightOutcome::Crashed)
    }

    /// The outcome's name in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            FlightOutcome::Tracked => "tracked",
            FlightOutcome::Crashed => "crashed",
            FlightOutcome::CrashedBeforeStart => "crashed_before_start",
            FlightOutcome::NeverSolved => "never_solved",
        }
    }
}

impl fmt::Display for FlightOutcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FlightOutcome::Tracked => "tracked the trajectory to its end",
            FlightOutcome::Crashed => "crashed during the trajectory",
            FlightOutcome::CrashedBeforeStart => "crashed before the trajectory started (in the hover before it)",
            FlightOutcome::NeverSolved => "the controller never produced a solved command (it fell back on every tick)",
        })
    }
}
