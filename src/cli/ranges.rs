//! The valid range of every numeric option of the `lolnmpc` command, checked
//! by clap while it parses the command line (before any work starts); each
//! option's `--help` states the same range. A value outside its range is an
//! error naming the option, the value found and the range expected.

use std::ops::RangeInclusive;

/// Parses `text` as a finite number within `range` (`unit` names its unit in the message).
fn float_in(text: &str, range: RangeInclusive<f64>, unit: &str) -> Result<f64, String> {
    let expected = format!("a number in [{}, {}]{unit}", range.start(), range.end());
    match text.trim().parse::<f64>() {
        Ok(value) if value.is_finite() && range.contains(&value) => Ok(value),
        Ok(value) => Err(format!("found {value}, expected {expected}")),
        Err(_) => Err(format!("found `{text}`, expected {expected}")),
    }
}

/// Parses `text` as a whole number within `range`.
fn count_in(text: &str, range: RangeInclusive<u64>) -> Result<u64, String> {
    let expected = format!("a whole number in [{}, {}]", range.start(), range.end());
    match text.trim().parse::<u64>() {
        Ok(value) if range.contains(&value) => Ok(value),
        Ok(value) => Err(format!("found {value}, expected {expected}")),
        Err(_) => Err(format!("found `{text}`, expected {expected}")),
    }
}

/// The thrust-to-weight limit `n` of `traj generate --g`: above 1 (the
/// vehicle must out-lift gravity), at most 10 (beyond any quadrotor's).
pub const THRUST_G: RangeInclusive<f64> = 1.1..=10.0;
/// `traj generate --g`.
pub fn thrust_g(text: &str) -> Result<f64, String> {
    float_in(text, THRUST_G, " (thrust-to-weight n)")
}

/// The PMM speed cap of `traj generate --vmax` (m/s).
pub const VMAX_M_S: RangeInclusive<f64> = 1.0..=100.0;
/// `traj generate --vmax`.
pub fn vmax(text: &str) -> Result<f64, String> {
    float_in(text, VMAX_M_S, " m/s")
}

/// The sample period of a written trajectory, `traj generate --dt` (s).
pub const SAMPLE_DT_S: RangeInclusive<f64> = 1e-4..=1.0;
/// `traj generate --dt`.
pub fn sample_dt(text: &str) -> Result<f64, String> {
    float_in(text, SAMPLE_DT_S, " s")
}

/// Loops or tips of a generated shape, `traj generate --count`.
pub const SHAPE_COUNT: RangeInclusive<u64> = 1..=50;
/// `traj generate --count`.
pub fn shape_count(text: &str) -> Result<usize, String> {
    count_in(text, SHAPE_COUNT).map(|n| n as usize)
}

/// A body-rate limit of `traj generate --max-body-rate` (rad/s).
pub const BODY_RATE_LIMIT_RAD_S: RangeInclusive<f64> = 0.1..=50.0;
/// `traj generate --max-body-rate`.
pub fn body_rate_limit(text: &str) -> Result<f64, String> {
    float_in(text, BODY_RATE_LIMIT_RAD_S, " rad/s")
}

/// The step of `step-response --magnitude` (rad/s; 0 excluded by the command).
pub const STEP_MAGNITUDE_RAD_S: RangeInclusive<f64> = -20.0..=20.0;
/// `step-response --magnitude`.
pub fn step_magnitude(text: &str) -> Result<f64, String> {
    float_in(text, STEP_MAGNITUDE_RAD_S, " rad/s")
}

/// The phases of `step-response --lead`, `--duration`, `--tail` (s).
pub const STEP_PHASE_S: RangeInclusive<f64> = 0.0..=60.0;
/// `step-response --lead`, `--duration`, `--tail`.
pub fn step_phase(text: &str) -> Result<f64, String> {
    float_in(text, STEP_PHASE_S, " s")
}

/// Shooting intervals of `bench-tick --horizon`.
pub const HORIZON: RangeInclusive<u64> = 2..=200;
/// `bench-tick --horizon`.
pub fn horizon(text: &str) -> Result<usize, String> {
    count_in(text, HORIZON).map(|n| n as usize)
}

/// Timed ticks per formulation, `bench-tick --ticks`.
pub const BENCH_TICKS: RangeInclusive<u64> = 1..=1_000_000;
/// `bench-tick --ticks`.
pub fn bench_ticks(text: &str) -> Result<usize, String> {
    count_in(text, BENCH_TICKS).map(|n| n as usize)
}

/// Untimed ticks, `bench-tick --warmup`.
pub const WARMUP_TICKS: RangeInclusive<u64> = 0..=100_000;
/// `bench-tick --warmup`.
pub fn warmup_ticks(text: &str) -> Result<usize, String> {
    count_in(text, WARMUP_TICKS).map(|n| n as usize)
}

/// The smallest slack and multiplier of a warm start, `bench-tick --warm-start-floor`.
pub const WARM_START_FLOOR: RangeInclusive<f64> = 1e-12..=1.0;
/// `bench-tick --warm-start-floor`.
pub fn warm_start_floor(text: &str) -> Result<f64, String> {
    float_in(text, WARM_START_FLOOR, "")
}

/// Seeds per case of `paper --seeds` and `robustness --seeds`.
pub const SEEDS: RangeInclusive<u64> = 1..=100;
/// `paper --seeds`, `robustness --seeds`.
pub fn seeds(text: &str) -> Result<u64, String> {
    count_in(text, SEEDS)
}

/// Evaluations of the search, `tune --budget` (each flies the whole training set).
pub const TUNE_BUDGET: RangeInclusive<u64> = 1..=1000;
/// `tune --budget`.
pub fn tune_budget(text: &str) -> Result<usize, String> {
    count_in(text, TUNE_BUDGET).map(|n| n as usize)
}

/// Training trajectories, `tune --trajectories` (and `identify-drag`).
pub const TRAINING_TRAJECTORIES: RangeInclusive<u64> = 1..=64;
/// `tune --trajectories`.
pub fn training_trajectories(text: &str) -> Result<usize, String> {
    count_in(text, TRAINING_TRAJECTORIES).map(|n| n as usize)
}

/// The time windows of `diagnose --window` (s): from a few control ticks to
/// the longest trajectory (`traj::MAX_DURATION_S`).
pub const DIAGNOSE_WINDOW_S: RangeInclusive<f64> = 0.1..=3600.0;
/// `diagnose --window`.
pub fn diagnose_window(text: &str) -> Result<f64, String> {
    float_in(text, DIAGNOSE_WINDOW_S, " s")
}

/// The windows `diagnose --worst` prints.
pub const DIAGNOSE_WORST: RangeInclusive<u64> = 1..=1000;
/// `diagnose --worst`.
pub fn diagnose_worst(text: &str) -> Result<usize, String> {
    count_in(text, DIAGNOSE_WORST).map(|n| n as usize)
}

/// The model's thrust per rotor held by `identify --f-max` (N), the range of
/// the `f_max` parameter.
pub fn f_max(text: &str) -> Result<f64, String> {
    let range = crate::models::param_range("f_max").map_or(0.1..=1000.0, |r| r.range());
    float_in(text, range, " N")
}

/// The external-torque observer's time constant of `--torque-observer` (s).
pub const TORQUE_OBSERVER_S: RangeInclusive<f64> = 0.001..=10.0;

/// `names` if no name occurs in it twice, else an error naming `option` and
/// the first repeated name.
pub fn unique<'a>(option: &str, names: &'a [String]) -> Result<&'a [String], String> {
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(format!("{option}: `{name}` is given twice; expected each at most once"));
        }
    }
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_outside_their_range_name_what_was_found_and_expected() {
        assert_eq!(thrust_g("1e10"), Err("found 10000000000, expected a number in [1.1, 10] (thrust-to-weight n)".into()));
        assert_eq!(thrust_g("nan"), Err("found NaN, expected a number in [1.1, 10] (thrust-to-weight n)".into()));
        assert_eq!(horizon("18446744073709551616"), Err("found `18446744073709551616`, expected a whole number in [2, 200]".into()));
        assert_eq!(seeds("0"), Err("found 0, expected a whole number in [1, 100]".into()));
        assert_eq!(vmax("13"), Ok(13.0));
        assert_eq!(step_magnitude("-3"), Ok(-3.0));
    }

    #[test]
    fn a_repeated_name_is_named() {
        let names = vec!["a".to_string(), "b".to_string(), "a".to_string()];
        assert_eq!(unique("--cases", &names), Err("--cases: `a` is given twice; expected each at most once".into()));
    }
}
