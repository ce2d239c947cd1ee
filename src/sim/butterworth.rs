//! PX4's `LowPassFilter2p`: a discrete 2nd-order Butterworth low-pass
//! (bilinear transform with pre-warping), direct form II.

use std::f64::consts::{FRAC_PI_4, PI};

/// One 2nd-order Butterworth low-pass filter channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth2 {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
    delay1: f64,
    delay2: f64,
}

impl Butterworth2 {
    /// A filter at `sample_hz` with cutoff `cutoff_hz` (0 < cutoff < sample / 2).
    pub fn new(sample_hz: f64, cutoff_hz: f64) -> Self {
        let ohm = (PI * cutoff_hz / sample_hz).tan();
        let c = 1.0 + 2.0 * FRAC_PI_4.cos() * ohm + ohm * ohm;
        let b0 = ohm * ohm / c;
        Self {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (ohm * ohm - 1.0) / c,
            a2: (1.0 - 2.0 * FRAC_PI_4.cos() * ohm + ohm * ohm) / c,
            delay1: 0.0,
            delay2: 0.0,
        }
    }

    /// Filters one sample.
    pub fn apply(&mut self, sample: f64) -> f64 {
        let delay0 = sample - self.delay1 * self.a1 - self.delay2 * self.a2;
        let output = delay0 * self.b0 + self.delay1 * self.b1 + self.delay2 * self.b2;
        self.delay2 = self.delay1;
        self.delay1 = delay0;
        output
    }

    /// Sets the filter to the steady state of a constant input `sample`.
    pub fn reset(&mut self, sample: f64) {
        let value = sample / (self.b0 + self.b1 + self.b2);
        self.delay1 = value;
        self.delay2 = value;
    }
}
