//! Periodic events on the physics clock, in integer nanoseconds so that the
//! same configuration fires on the same physics steps on every machine.

/// Nanoseconds per second.
pub(crate) const NS_PER_S: f64 = 1e9;

/// Converts a period in seconds to whole nanoseconds.
pub(crate) fn to_ns(seconds: f64) -> u64 {
    (seconds * NS_PER_S).round() as u64
}

/// An event that fires every `period` from time zero on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Schedule {
    period_ns: u64,
    next_ns: u64,
}

impl Schedule {
    /// Fires at 0, 1/rate, 2/rate, ... (`rate` in Hz).
    pub(crate) fn at_rate(rate_hz: f64) -> Self {
        Self {
            period_ns: to_ns(1.0 / rate_hz),
            next_ns: 0,
        }
    }

    /// Whether the event is due at `now_ns`; if so the next one is scheduled.
    pub(crate) fn due(&mut self, now_ns: u64) -> bool {
        if now_ns >= self.next_ns {
            self.next_ns += self.period_ns;
            true
        } else {
            false
        }
    }
}
