//! PX4's gyro pipeline (`VehicleAngularVelocity.cpp` at v1.13.3): each gyro
//! sample is low-passed in place at IMU_GYRO_CUTOFF (`LowPassFilter2p`,
//! 869 via `FilterAngularVelocity` 746), and that *filtered* rate is
//! differentiated against the previous filtered sample and passed through a
//! first-order `AlphaFilter` at IMU_DGYRO_CUTOFF (`FilterAngularAcceleration`
//! 752-763) to give the D term's input. The difference quotient uses the
//! samples' own timestamps, `1 / clamp(dt, 20 us, 20 ms)` (855-856). In f32
//! like PX4; no notch filters (PX4's defaults leave them off).

use super::alpha_filter::AlphaFilter;
use super::butterworth::Butterworth2;

/// Shortest and longest gyro sample interval the derivative accepts (s), as PX4.
const MIN_SAMPLE_INTERVAL_S: f32 = 0.00002;
const MAX_SAMPLE_INTERVAL_S: f32 = 0.02;

/// The filtered body rate and its filtered derivative of one gyro sample (FRD).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct FilteredGyro {
    /// Low-passed body rate (rad/s).
    pub(crate) rate: [f32; 3],
    /// Filtered derivative of the low-passed rate (rad/s^2).
    pub(crate) angular_acceleration: [f32; 3],
}

/// The three axes' filters and the previous sample.
#[derive(Debug, Clone)]
pub(crate) struct GyroFilter {
    rate_filter: [Butterworth2; 3],
    derivative_filter: [AlphaFilter; 3],
    previous_rate: [f32; 3],
    previous_timestamp_us: Option<u64>,
    sample_period_us: u64,
}

impl GyroFilter {
    /// Filters for a gyro at `sample_hz`, reset (as PX4's `ResetFilters`) to
    /// the steady state of a constant body rate `gyro` with zero derivative.
    pub(crate) fn new(sample_hz: f32, gyro_cutoff_hz: f32, dgyro_cutoff_hz: f32, gyro: [f32; 3]) -> Self {
        let mut rate_filter = [Butterworth2::new(sample_hz, gyro_cutoff_hz); 3];
        let mut derivative_filter = [AlphaFilter::new(sample_hz, dgyro_cutoff_hz); 3];
        for axis in 0..3 {
            rate_filter[axis].reset(gyro[axis]);
            derivative_filter[axis].reset(0.0);
        }
        Self {
            rate_filter,
            derivative_filter,
            previous_rate: gyro,
            previous_timestamp_us: None,
            sample_period_us: (1e6 / f64::from(sample_hz)).round() as u64,
        }
    }

    /// Filters the gyro sample `gyro` (FRD, rad/s) taken at `timestamp_us`.
    /// The first sample, and one not later than its predecessor, is taken as
    /// one nominal period after it (PX4: 851-853).
    pub(crate) fn apply(&mut self, timestamp_us: u64, gyro: [f32; 3]) -> FilteredGyro {
        let elapsed_us = match self.previous_timestamp_us {
            Some(previous) if previous < timestamp_us => timestamp_us - previous,
            _ => self.sample_period_us,
        };
        self.previous_timestamp_us = Some(timestamp_us);
        let interval = (elapsed_us as f32 * 1e-6)
            .clamp(MIN_SAMPLE_INTERVAL_S, MAX_SAMPLE_INTERVAL_S);
        let inverse_dt = 1.0 / interval;
        let mut out = FilteredGyro::default();
        for axis in 0..3 {
            let rate = self.rate_filter[axis].apply(gyro[axis]);
            let derivative = (rate - self.previous_rate[axis]) * inverse_dt;
            out.rate[axis] = rate;
            out.angular_acceleration[axis] = self.derivative_filter[axis].update(derivative);
            self.previous_rate[axis] = rate;
        }
        out
    }
}
