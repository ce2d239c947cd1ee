//! PX4's `LowPassFilter2p` (`src/lib/mathlib/math/filter/LowPassFilter2p.hpp`
//! at v1.13.3): a discrete 2nd-order Butterworth low-pass (bilinear transform
//! with pre-warping), direct form II, in single precision like PX4, with the
//! same operation order so that its outputs are PX4's bit for bit.

use std::f32::consts::PI;

/// One 2nd-order Butterworth low-pass filter channel (f32, as PX4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth2 {
    b0: f32,
    b1: f32,
    b2: f32,
    a1: f32,
    a2: f32,
    delay1: f32,
    delay2: f32,
}

impl Butterworth2 {
    /// A filter at `sample_hz` with cutoff `cutoff_hz`. As PX4's
    /// `set_cutoff_frequency`, a cutoff that is not in (0, sample / 2)
    /// disables the filter: it then passes its input through unchanged.
    pub fn new(sample_hz: f32, cutoff_hz: f32) -> Self {
        let pass_through = Self {
            b0: 1.0,
            b1: 0.0,
            b2: 0.0,
            a1: 0.0,
            a2: 0.0,
            delay1: 0.0,
            delay2: 0.0,
        };
        let valid = sample_hz > 0.0
            && cutoff_hz > 0.0
            && cutoff_hz < sample_hz / 2.0
            && sample_hz.is_finite()
            && cutoff_hz.is_finite();
        if !valid {
            return pass_through;
        }
        let cutoff = cutoff_hz.max(sample_hz * 0.001);
        let fr = sample_hz / cutoff;
        let ohm = (PI / fr).tan();
        let c = 1.0 + 2.0 * (PI / 4.0).cos() * ohm + ohm * ohm;
        let b0 = ohm * ohm / c;
        let filter = Self {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (ohm * ohm - 1.0) / c,
            a2: (1.0 - 2.0 * (PI / 4.0).cos() * ohm + ohm * ohm) / c,
            delay1: 0.0,
            delay2: 0.0,
        };
        let coefficients = [filter.b0, filter.b1, filter.b2, filter.a1, filter.a2];
        if coefficients.iter().all(|c| c.is_finite()) {
            filter
        } else {
            pass_through
        }
    }

    /// Filters one sample.
    pub fn apply(&mut self, sample: f32) -> f32 {
        let delay0 = sample - self.delay1 * self.a1 - self.delay2 * self.a2;
        let output = delay0 * self.b0 + self.delay1 * self.b1 + self.delay2 * self.b2;
        self.delay2 = self.delay1;
        self.delay1 = delay0;
        output
    }

    /// PX4's `reset`: sets the delay elements to the steady state of a
    /// constant input `sample` (non-finite: 0), then filters that sample once
    /// and returns the result.
    pub fn reset(&mut self, sample: f32) -> f32 {
        let input = if sample.is_finite() { sample } else { 0.0 };
        let dc = 1.0 + self.a1 + self.a2;
        let mut delay = input;
        if dc.abs() > f32::EPSILON {
            delay = input / dc;
            if !delay.is_finite() {
                delay = input;
            }
        }
        self.delay1 = delay;
        self.delay2 = delay;
        self.apply(input)
    }
}
