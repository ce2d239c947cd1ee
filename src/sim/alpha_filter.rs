//! PX4's `AlphaFilter` (`src/lib/mathlib/math/filter/AlphaFilter.hpp` at
//! v1.13.3): the first-order low-pass `y <- (1 - alpha) y + alpha x` that
//! filters the rate derivative at IMU_DGYRO_CUTOFF, in f32 like PX4.

use std::f32::consts::PI;

/// One first-order low-pass channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaFilter {
    alpha: f32,
    state: f32,
}

impl AlphaFilter {
    /// PX4's `setCutoffFreq(sample_hz, cutoff_hz)`: `alpha = dt / (tau + dt)`
    /// with `dt = 1 / sample_hz` and `tau = 1 / (2 pi cutoff_hz)`. A cutoff
    /// that is not in (0, sample / 2) gives `alpha = 1`, no filtering (what
    /// `VehicleAngularVelocity::ResetFilters` sets for IMU_DGYRO_CUTOFF <= 0).
    pub fn new(sample_hz: f32, cutoff_hz: f32) -> Self {
        let valid = sample_hz > 0.0
            && cutoff_hz > 0.0
            && cutoff_hz < sample_hz / 2.0
            && sample_hz.is_finite()
            && cutoff_hz.is_finite();
        let mut alpha = 1.0;
        if valid {
            let interval = 1.0 / sample_hz;
            let time_constant = 1.0 / (2.0 * PI * cutoff_hz);
            let denominator = time_constant + interval;
            if denominator > f32::EPSILON {
                alpha = interval / denominator;
            }
        }
        Self { alpha, state: 0.0 }
    }

    /// Sets the filter state.
    pub fn reset(&mut self, sample: f32) {
        self.state = sample;
    }

    /// Filters one sample.
    pub fn update(&mut self, sample: f32) -> f32 {
        self.state = (1.0 - self.alpha) * self.state + self.alpha * sample;
        self.state
    }
}
