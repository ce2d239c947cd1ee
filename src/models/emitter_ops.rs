//! The emitter's op table against CasADi: the fixture model
//! `tests/fixtures/emitter_ops.ir.json` applies every op of the IR schema
//! (CasADi's own instruction walk, edge operands included); build.rs renders
//! it like a generated model and every function must reproduce CasADi's
//! values in `tests/fixtures/emitter_ops.golden.json` (regenerate both with
//! `tests/fixtures/make_emitter_ops.py`).

use super::*;

#[allow(
    dead_code,
    unused_variables,
    unused_assignments,
    clippy::needless_late_init,
    clippy::approx_constant,
    clippy::excessive_precision,
    clippy::too_many_arguments
)]
mod fixture {
    include!(concat!(env!("OUT_DIR"), "/fixtures/emitter_ops.rs"));
}

use fixture::EmitterOps;
use serde_json::Value;

/// A golden number: a JSON number, or `"inf"`, `"-inf"`, `"nan"`.
fn number(value: &Value) -> f64 {
    match value.as_str() {
        Some("inf") => f64::INFINITY,
        Some("-inf") => f64::NEG_INFINITY,
        Some("nan") => f64::NAN,
        _ => value.as_f64().unwrap_or_else(|| panic!("golden value {value}")),
    }
}

fn numbers(value: &Value) -> Vec<f64> {
    value.as_array().unwrap_or_else(|| panic!("golden array {value}")).iter().map(number).collect()
}

/// Same value: both NaN, equal (infinities and signed zeros by value), or
/// within 1e-12 relative / 1e-10 absolute near zero.
fn agrees(found: f64, expected: f64) -> bool {
    if expected.is_nan() || found.is_nan() {
        return expected.is_nan() && found.is_nan();
    }
    if found == expected {
        return true;
    }
    let error = (found - expected).abs();
    error <= 1e-12 * expected.abs() || (expected.abs() < 1e-2 && error <= 1e-10)
}

#[test]
fn every_op_agrees_with_casadi() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/emitter_ops.golden.json");
    let golden: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("JSON");
    let points = golden["points"].as_array().expect("points");
    assert!(points.len() >= 10);
    let mut failures = Vec::new();
    let (mut compared, mut exact) = (0, 0);
    for point in points {
        let label = point["label"].as_str().unwrap_or("?");
        let args = Arguments {
            x: numbers(&point["x"]),
            x1: numbers(&point["x1"]),
            u: numbers(&point["u"]),
            p: numbers(&point["p"]),
            dt: numbers(&point["dt"])[0],
            xref: numbers(&point["xref"]),
            uref: numbers(&point["uref"]),
            r: numbers(&point["r"]),
            meas: numbers(&point["meas"]),
        };
        for function in FUNCTION_NAMES {
            let outputs = evaluate::<EmitterOps>(function, &args).expect("fixture sizes").expect("function");
            for (name, values) in outputs {
                let expected = numbers(&point["outputs"][function][name]);
                assert_eq!(values.len(), expected.len(), "{function}.{name}");
                for (i, (&found, &wanted)) in values.iter().zip(&expected).enumerate() {
                    compared += 1;
                    exact += usize::from(found.to_bits() == wanted.to_bits() || (found.is_nan() && wanted.is_nan()));
                    if !agrees(found, wanted) {
                        failures.push(format!("{function}.{name}[{i}] at `{label}`: Rust {found:e}, CasADi {wanted:e}"));
                    }
                }
            }
        }
    }
    println!("emitter_ops: {compared} values compared, {exact} bit-identical");
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures[..failures.len().min(30)].join("\n"));
}
