//! What the motors get from PX4's mixer outputs: PX4 v1.13.3's PWM output
//! (`mixer_module.cpp` 849-864, `output_limit_calc_single`) truncated to whole
//! microseconds within [PWM_MAIN_MIN, PWM_MAIN_MAX], and the ESC input
//! `(pwm - 1000) / 1000` in [0, 1]: what SITL sends the simulator
//! (`simulator_mavlink.cpp` 179-181, PWM_DEFAULT_MIN/MAX = 1000/2000 us),
//! and what an ESC calibrated to 1000-2000 us receives. With SITL's
//! 1000-2000 us range the ESC input moves in steps of 0.001.

/// The ESC's calibrated input range (us): PWM_DEFAULT_MIN, PWM_DEFAULT_MAX.
const ESC_MIN_US: u16 = 1000;
const ESC_MAX_US: u16 = 2000;

/// PWM_MAIN_DISARM's default (us): the pulse of a disarmed or invalid channel.
pub(crate) const DISARMED_US: u16 = 900;

/// PX4's PWM output stage for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PwmOutput {
    min_us: u16,
    max_us: u16,
}

impl PwmOutput {
    /// Outputs between `min_us` (mixer output -1) and `max_us` (+1), `min_us < max_us`.
    pub fn new(min_us: u16, max_us: u16) -> Self {
        Self { min_us, max_us }
    }

    /// The pulse width (us) for a mixer output in [-1, 1], as PX4 computes it
    /// in f32: `value (max - min) / 2 + (max + min) / 2` (the second term in
    /// integer arithmetic), truncated to whole microseconds, then constrained;
    /// a non-finite output gives the disarmed pulse (ESC input 0).
    pub fn pulse_us(&self, value: f32) -> u16 {
        if !value.is_finite() {
            return DISARMED_US;
        }
        let (min, max) = (i32::from(self.min_us), i32::from(self.max_us));
        let half_range = value * (max - min) as f32 / 2.0;
        let effective = (half_range + ((max + min) / 2) as f32) as u16;
        effective.clamp(self.min_us, self.max_us)
    }

    /// The normalised ESC input in [0, 1] for a pulse width, in f32 as SITL.
    pub fn esc_input(pulse_us: u16) -> f32 {
        let span = f32::from(ESC_MAX_US - ESC_MIN_US);
        ((f32::from(pulse_us) - f32::from(ESC_MIN_US)) / span).clamp(0.0, 1.0)
    }
}
