//! Property tests of the loaders and option parsers with random and extreme
//! values (seeded, so a failure replays): each call returns within a time
//! bound without panicking, with either an error that names the file, line
//! and field (or the option), or a result whose values lie in their
//! documented ranges.
#![cfg(feature = "cli")]

use std::path::Path;
use std::time::{Duration, Instant};

use lolnmpc::cli::ranges;
use lolnmpc::experiment::Tuning;
use lolnmpc::ident::parse_tuning_file;
use lolnmpc::models::{param_range, Model, WEIGHT_RANGE};
use lolnmpc::models::lol::Lol;
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::{parse_trajectory, MAX_DURATION_S};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How long one loader call may take (s): far above what any takes, far
/// below a hang.
const TIME_LIMIT: Duration = Duration::from_secs(5);

/// A number a careless or hostile user might type, as text.
fn extreme(rng: &mut ChaCha8Rng) -> String {
    const SPECIAL: &[&str] = &[
        "0", "-0", "1", "-1", "1e308", "-1e308", "1e-308", "5e-324", "1e309", "inf", "-inf", "nan", "NaN", "1e-9", "1e9",
        "18446744073709551615", "-18446744073709551616", "0x10", "1,5", "", " ", "1e", "--1", "+1", "1_000", "\u{feff}1",
    ];
    match rng.gen_range(0..4) {
        0 => SPECIAL[rng.gen_range(0..SPECIAL.len())].to_string(),
        1 => format!("{}", rng.gen_range(-1e3..1e3)),
        2 => format!("{:e}", rng.gen_range(-1.0..1.0) * 10f64.powi(rng.gen_range(-320..320))),
        _ => format!("{}", rng.gen::<i64>()),
    }
}

fn timed<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let result = f();
    assert!(start.elapsed() < TIME_LIMIT, "{what} took {:?}", start.elapsed());
    result
}

#[test]
fn trajectory_files_with_extreme_values_are_read_or_rejected_at_their_line() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let header = "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_z";
    let columns: Vec<&str> = header.split(',').collect();
    for case in 0..400 {
        let rows = rng.gen_range(0..6);
        let mut text = if rng.gen_bool(0.8) { format!("{header}\n") } else { String::new() };
        for k in 0..rows {
            let mut row: Vec<String> = (0..10).map(|c| if c == 0 { k.to_string() } else { "0.5".to_string() }).collect();
            for _ in 0..rng.gen_range(0..3) {
                row[rng.gen_range(0..10)] = extreme(&mut rng);
            }
            text.push_str(&row.join(","));
            text.push('\n');
        }
        let path = Path::new("prop.csv");
        match timed(&format!("case {case}"), || parse_trajectory(path, &text)) {
            Ok((traj, _)) => {
                assert!(traj.duration() > 0.0 && traj.duration() <= MAX_DURATION_S, "case {case}: {text}");
                for s in traj.samples() {
                    let values = [s.t, s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, s.a.x, s.a.y, s.a.z];
                    let limits = [1e6, 1e4, 1e4, 1e4, 100.0, 100.0, 100.0, 200.0, 200.0, 200.0];
                    for ((v, limit), name) in values.iter().zip(limits).zip(&columns) {
                        assert!(v.is_finite() && v.abs() <= limit, "case {case}: {name} = {v} accepted\n{text}");
                    }
                }
            }
            Err(e) => {
                let message = e.to_string();
                let location = e.location().unwrap_or_else(|| panic!("case {case}: no file location in `{message}`\n{text}"));
                assert_eq!(location.file, path, "case {case}");
                assert!(location.line >= 1 && location.line <= rows + 1, "case {case}: line {} in `{message}`", location.line);
                assert!(message.starts_with(&format!("prop.csv:{}:", location.line)), "case {case}: {message}");
                assert!(message.contains("found ") && message.contains(", expected "), "case {case}: {message}");
            }
        }
    }
}

/// The documented range of vehicle key `key` (the shipped file's comment
/// says `in [lo, hi]`), if the comment states a plain numeric range.
fn documented_range(comment: &str) -> Option<(f64, f64)> {
    let inside = comment.split("in [").nth(1)?.split(']').next()?;
    let (lo, hi) = inside.split_once(", ")?;
    Some((lo.parse().ok()?, hi.parse().ok()?))
}

#[test]
fn vehicle_files_with_extreme_values_are_accepted_only_within_the_documented_ranges() {
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/vehicle/paper.toml")).unwrap();
    let lines: Vec<&str> = shipped.lines().collect();
    // The numeric keys (scalars and the body's arrays), with their documented range.
    let keys: Vec<(usize, &str, Option<(f64, f64)>)> = lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| {
            let (code, comment) = l.split_once('#').unwrap_or((l, ""));
            let (key, value) = code.split_once(" = ")?;
            let numeric = !value.contains('"') && (!value.contains('[') || key == "inertia_kg_m2" || key == "drag_n_s_m");
            (!l.starts_with('#') && numeric).then(|| (i, key.trim(), documented_range(comment)))
        })
        .collect();
    assert!(keys.len() >= 25, "{keys:?}");
    let mut rng = ChaCha8Rng::seed_from_u64(2121);
    let mut accepted_outside = Vec::new();
    for case in 0..300 {
        let (index, key, range) = keys[rng.gen_range(0..keys.len())];
        let value = extreme(&mut rng);
        let mut text: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        let is_array = lines[index].contains('[');
        text[index] = if is_array { format!("{key} = [{value}, 0.007, 0.01]") } else { format!("{key} = {value}") };
        let text = text.join("\n");
        match timed(&format!("case {case}"), || VehicleConfig::from_toml_str(&text, "prop.toml")) {
            Ok(config) => {
                if let (Some((lo, hi)), Ok(v)) = (range, value.trim().parse::<f64>()) {
                    if !is_array && !(lo..=hi).contains(&v) {
                        accepted_outside.push(format!("{key} = {value}"));
                    }
                }
                let hover = lolnmpc::sim::VehicleState::hover(&config, Default::default(), 0.0);
                let mut sim = lolnmpc::sim::Simulator::new(&config, 0, hover).unwrap();
                sim.advance(1.0 / config.px4.rate_loop_hz).unwrap();
            }
            Err(e) => {
                let message = e.to_string();
                let line = index + 1;
                // A range error names `file:line: key = found: expected ...` (the line
                // of the key at fault, which a rate or the lift may make another
                // key); a TOML error names the line of the bad value.
                let range_error = message
                    .strip_prefix("prop.toml:")
                    .and_then(|m| m.split_once(": "))
                    .is_some_and(|(at, rest)| at.parse::<usize>().is_ok() && rest.contains(" = ") && rest.contains(": expected "));
                let own_line = message.starts_with(&format!("prop.toml:{line}: "));
                let toml_error = message.starts_with("prop.toml: TOML parse error at line ") && message.contains(&format!("line {line},"));
                assert!(range_error || toml_error, "case {case}: {key} = {value}: {message}");
                assert!(!range_error || own_line || !message.contains(&format!("{key} =")), "case {case}: {key} = {value}: {message}");
            }
        }
    }
    assert!(accepted_outside.is_empty(), "accepted outside the documented range: {accepted_outside:?}");
}

#[test]
fn tuning_files_accept_a_parameter_exactly_within_its_range() {
    let mut rng = ChaCha8Rng::seed_from_u64(212121);
    for case in 0..400 {
        let name = Lol::PARAM_NAMES[rng.gen_range(0..Lol::NP)];
        let value = extreme(&mut rng);
        let text = format!("# header\n\n[params]\n{name} = {value}\n");
        let range = param_range(name).unwrap_or_else(|| panic!("{name} has no range"));
        match timed(&format!("case {case}"), || parse_tuning_file("prop.toml", &text)) {
            Ok(params) => {
                let (_, v) = params[0];
                assert!(v.is_finite() && range.range().contains(&v), "case {case}: {name} = {value} accepted");
            }
            Err(message) => assert!(
                message.starts_with("prop.toml:4: params.") && message.contains(name)
                    || message.starts_with("prop.toml: not valid TOML: TOML parse error at line 4"),
                "case {case}: {name} = {value}: {message}"
            ),
        }
    }
}

#[test]
fn tuning_overrides_accept_exactly_the_values_within_range() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..400 {
        let (key, range) = if rng.gen_bool(0.5) {
            let name = Lol::PARAM_NAMES[rng.gen_range(0..Lol::NP)];
            (format!("p.{name}"), param_range(name).unwrap().range())
        } else {
            let name = Lol::RESIDUAL_NAMES[rng.gen_range(0..Lol::NY)];
            (format!("w.{name}"), WEIGHT_RANGE)
        };
        let value = extreme(&mut rng);
        let item = format!("{key}={value}");
        match Tuning::load("tuned", "lol").unwrap().with_overrides(std::slice::from_ref(&item)) {
            Ok(tuning) => {
                let v: f64 = value.parse().unwrap();
                assert!(range.contains(&v), "case {case}: {item} accepted");
                // What was accepted builds a controller, or is refused for the
                // empty bound it makes (e.g. collective_min above collective_max).
                if let Err(e) = lolnmpc::controller::Nmpc::<Lol>::new(&tuning.settings().unwrap()) {
                    assert!(e.to_string().contains("bound"), "case {case}: {item}: {e}");
                }
            }
            Err(message) => assert!(message.starts_with(&format!("--set `{item}`: ")), "case {case}: {message}"),
        }
    }
}

#[test]
fn numeric_option_parsers_accept_exactly_their_range() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    type Parser = fn(&str) -> Result<f64, String>;
    let floats: [(&str, Parser, std::ops::RangeInclusive<f64>); 7] = [
        ("--g", ranges::thrust_g, ranges::THRUST_G),
        ("--vmax", ranges::vmax, ranges::VMAX_M_S),
        ("--dt", ranges::sample_dt, ranges::SAMPLE_DT_S),
        ("--max-body-rate", ranges::body_rate_limit, ranges::BODY_RATE_LIMIT_RAD_S),
        ("--magnitude", ranges::step_magnitude, ranges::STEP_MAGNITUDE_RAD_S),
        ("--duration", ranges::step_phase, ranges::STEP_PHASE_S),
        ("--warm-start-floor", ranges::warm_start_floor, ranges::WARM_START_FLOOR),
    ];
    for case in 0..1000 {
        let text = extreme(&mut rng);
        let (option, parse, range) = &floats[case % floats.len()];
        match parse(&text) {
            Ok(v) => assert!(range.contains(&v) && text.trim().parse::<f64>() == Ok(v), "{option} {text} gave {v}"),
            Err(m) => {
                assert!(m.starts_with("found ") && m.contains(", expected a number in ["), "{option} {text}: {m}");
                assert!(text.trim().parse::<f64>().map_or(true, |v| !range.contains(&v)), "{option} {text} rejected: {m}");
            }
        }
        let (option, parse, range): (&str, fn(&str) -> Result<u64, String>, _) = match case % 2 {
            0 => ("--seeds", ranges::seeds, ranges::SEEDS),
            _ => ("--horizon", |t| ranges::horizon(t).map(|n| n as u64), ranges::HORIZON),
        };
        match parse(&text) {
            Ok(n) => assert!(range.contains(&n), "{option} {text} gave {n}"),
            Err(m) => {
                assert!(m.starts_with("found ") && m.contains(", expected a whole number in ["), "{option} {text}: {m}");
                assert!(text.trim().parse::<u64>().map_or(true, |n| !range.contains(&n)), "{option} {text} rejected: {m}");
            }
        }
    }
}
