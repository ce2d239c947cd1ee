//! Every generated function of `lol_d` agrees with CasADi's own evaluation
//! (`generated/lol_d.golden.json`, written by `python -m lolnmpc_codegen`) at
//! every golden point, within the root's golden tolerance
//! (tests/models_golden.rs).

use std::path::PathBuf;

use lolnmpc_custom_model::lol_d::LolD;
use lolnmpc_custom_model::{evaluate, Arguments, Model, FUNCTION_NAMES, MODEL_NAMES};
use serde_json::Value;

/// Relative tolerance against CasADi.
const RELATIVE: f64 = 1e-12;
/// Absolute tolerance for values near zero (|CasADi value| < 1e-2).
const ABSOLUTE_NEAR_ZERO: f64 = 1e-10;

fn agrees(found: f64, expected: f64) -> bool {
    let error = (found - expected).abs();
    error <= RELATIVE * expected.abs() || (expected.abs() < 1e-2 && error <= ABSOLUTE_NEAR_ZERO)
}

/// `generated/lol_d.golden.json`, parsed.
fn golden() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("generated/lol_d.golden.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let golden: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(golden["model"], "lol_d", "{}: model name", path.display());
    golden
}

fn numbers(value: &Value, what: &str) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array"))
        .iter()
        .map(|v| v.as_f64().unwrap_or_else(|| panic!("{what}: expected numbers, found {v}")))
        .collect()
}

/// The arguments of a golden point (`dt` is stored as a 1-vector).
fn arguments(point: &Value) -> Arguments {
    let field = |name: &str| numbers(&point[name], name);
    let dt = field("dt");
    assert_eq!(dt.len(), 1, "dt must have one entry");
    Arguments {
        x: field("x"),
        x1: field("x1"),
        u: field("u"),
        p: field("p"),
        dt: dt[0],
        xref: field("xref"),
        uref: field("uref"),
        r: field("r"),
        meas: field("meas"),
    }
}

#[test]
fn every_function_agrees_with_casadi_at_every_golden_point() {
    let golden = golden();
    let points = golden["points"].as_array().expect("points");
    assert!(points.len() >= 20, "{} golden points, the schema promises at least 20", points.len());
    let (mut failures, mut compared, mut largest) = (Vec::new(), 0, 0.0_f64);
    for point in points {
        let label = point["label"].as_str().expect("label");
        let args = arguments(point);
        let expected_functions = point["outputs"].as_object().expect("outputs");
        let mut golden_names: Vec<&str> = expected_functions.keys().map(String::as_str).collect();
        let mut all = FUNCTION_NAMES.to_vec();
        golden_names.sort_unstable();
        all.sort_unstable();
        assert_eq!(golden_names, all, "`{label}`: golden functions");
        for (function, expected_outputs) in expected_functions {
            let outputs = evaluate::<LolD>(function, &args)
                .unwrap_or_else(|e| panic!("`{label}`: {e}"))
                .unwrap_or_else(|| panic!("golden function `{function}` is not generated"));
            let expected_outputs = expected_outputs.as_object().expect("function outputs");
            let mut names: Vec<&str> = outputs.iter().map(|(name, _)| *name).collect();
            names.sort_unstable();
            let expected_names: Vec<&str> = expected_outputs.keys().map(String::as_str).collect();
            assert_eq!(names, expected_names, "{function}: output names");
            for (name, values) in &outputs {
                let expected = numbers(&expected_outputs[*name], name);
                assert_eq!(values.len(), expected.len(), "{function}.{name}: length");
                for (i, (&found, &wanted)) in values.iter().zip(&expected).enumerate() {
                    compared += 1;
                    if wanted != 0.0 {
                        largest = largest.max((found - wanted).abs() / wanted.abs());
                    }
                    if !agrees(found, wanted) {
                        failures.push(format!("{function}.{name}[{i}] at `{label}`: Rust {found:e}, CasADi {wanted:e}"));
                    }
                }
            }
        }
    }
    println!("lol_d: {compared} values compared, largest relative error {largest:e}, {} mismatches", failures.len());
    assert!(compared > 1000, "only {compared} golden values");
    assert!(failures.is_empty(), "{} mismatches, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
}

#[test]
fn the_crate_holds_exactly_the_declared_model() {
    assert_eq!(MODEL_NAMES, ["lol_d"]);
    assert_eq!((LolD::NX, LolD::NU), (23, 4), "p, q, v, w, z, r, dw; t_c, w_c");
    let groups: Vec<(&str, usize, usize)> = LolD::STATE_GROUPS.iter().map(|g| (g.name, g.start, g.len)).collect();
    assert_eq!(groups.last(), Some(&("dw", 20, 3)), "the filter state follows lol's states");
}
