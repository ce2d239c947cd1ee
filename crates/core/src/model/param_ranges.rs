//! The physical range of every model parameter, by name: what a tuning file
//! (`config/tuning/*.toml`) or a `--set p.<param>=<value>` override may set.
//! Every parameter of every generated model has a range here
//! (`tests/param_ranges.rs` checks it, and that every default lies in it).

use std::ops::RangeInclusive;

/// A parameter's physical range and its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamRange {
    /// Smallest physical value.
    pub lower: f64,
    /// Largest physical value.
    pub upper: f64,
    /// The unit, as the IR declares it.
    pub unit: &'static str,
}

impl ParamRange {
    /// `lower..=upper`.
    pub fn range(&self) -> RangeInclusive<f64> {
        self.lower..=self.upper
    }
}

/// `(name prefix or name, lower, upper, unit)`; a prefix ends in `_`.
const RANGES: &[(&str, f64, f64, &str)] = &[
    // A 10 g micro quadrotor to a 100 kg heavy-lift one.
    ("mass", 0.01, 100.0, "kg"),
    ("inertia_", 1e-6, 100.0, "kg m^2"),
    ("drag_", 0.0, 100.0, "N s/m"),
    ("arm_", 0.01, 5.0, "m"),
    ("kappa", 0.0, 1.0, "m"),
    // Between the Moon's 1.6 and well beyond Jupiter's 24.8.
    ("gravity", 0.1, 30.0, "m/s^2"),
    ("dist_torque_", -100.0, 100.0, "N m"),
    // PX4's normalised rate gains: MC_ROLLRATE_P is at most 0.5, I at most ~1.
    ("kp_", 0.0, 10.0, "1/(rad/s)"),
    ("ki_", 0.0, 10.0, "1/rad"),
    // Motor time constants from 1 ms (no real motor is faster) to 1 s.
    ("k_mot", 0.001, 1.0, "s"),
    ("k_mot_f", 0.001, 1.0, "s"),
    ("f_max", 0.1, 1000.0, "N"),
    // A rotor's least thrust (per rotor) and the collective thrust limits.
    ("f_min", 0.0, 1000.0, "N"),
    ("collective_", 0.0, 4000.0, "N"),
    // PX4's MC_ROLLRATE_D is at most 0.01; the model's D in its own units ~0.001.
    ("kd_", 0.0, 1.0, "1/(rad/s^2)"),
    // PX4 torque into the model's rotor speeds: ~0.6-0.9 for the paper's vehicle.
    ("torque_gain_", 0.01, 100.0, "1"),
    // The tilt residual's limit: upright (0) to inverted (pi).
    ("max_tilt", 0.0, std::f64::consts::PI, "rad"),
    ("tilt_margin", 0.0, std::f64::consts::PI, "rad"),
    // How far ahead the tilt residual looks: none to a second.
    ("tilt_lookahead", 0.0, 1.0, "s"),
];

/// The physical range of parameter `name`, if it is a known parameter.
pub fn param_range(name: &str) -> Option<ParamRange> {
    RANGES
        .iter()
        .find(|(key, ..)| if key.ends_with('_') { name.starts_with(key) && name.len() > key.len() } else { name == *key })
        .map(|&(_, lower, upper, unit)| ParamRange { lower, upper, unit })
}

/// `Ok` when `value` lies in the physical range of parameter `name`; else
/// `name = value: expected ...` (also for a parameter with no known range).
pub fn check_param(name: &str, value: f64) -> Result<(), String> {
    match param_range(name) {
        Some(r) if value.is_finite() && r.range().contains(&value) => Ok(()),
        Some(r) => Err(format!("{name} = {value}: expected a value in [{}, {}] {}", r.lower, r.upper, r.unit)),
        None => Err(format!("{name} = {value}: not a model parameter with a known physical range")),
    }
}

/// The range of a stage or terminal cost weight a tuning override may set:
/// 10^4 times the largest declared weight (100, position) at most, beyond
/// which the QP loses its conditioning.
pub const WEIGHT_RANGE: RangeInclusive<f64> = 0.0..=1e6;

/// `Ok` when `value` lies in [`WEIGHT_RANGE`]; else `name = value: expected ...`.
pub fn check_weight(name: &str, value: f64) -> Result<(), String> {
    if value.is_finite() && WEIGHT_RANGE.contains(&value) {
        Ok(())
    } else {
        Err(format!("{name} = {value}: expected a weight in [{}, {}]", WEIGHT_RANGE.start(), WEIGHT_RANGE.end()))
    }
}
