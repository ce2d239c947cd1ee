//! The emitter's op table against CasADi: the fixture model
//! `crates/build/tests/fixtures/emitter_ops.ir.json` applies every op of the
//! IR schema (CasADi's own instruction walk, edge operands included); this
//! crate's build.rs renders it like a generated model and every function must
//! reproduce CasADi's values in `emitter_ops.golden.json` beside it
//! (regenerate both with `crates/build/tests/fixtures/make_emitter_ops.py`).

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
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../build/tests/fixtures/emitter_ops.golden.json");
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

/// The lane form of every op (`step_sens_x4`, `lolnmpc-core`'s `model/lanes.rs`): the
/// fixture's `step_sens` applies every op of the schema but INV and TWICE,
/// which the vehicle models' `step_sens` cover (`tests/models_lanes.rs`).
/// Each lane must equal the scalar function bit for bit at the golden
/// points, edge operands (infinities, NaN, signed zeros) included, both
/// builds, with a different point in every lane.
#[test]
fn every_op_on_four_lanes_equals_the_scalar_op_bit_for_bit() {
    use fixture::{NP, NU, NX};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../build/tests/fixtures/emitter_ops.golden.json");
    let golden: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("JSON");
    let points = golden["points"].as_array().expect("points");
    let point = |i: usize| {
        let point = &points[i % points.len()];
        let x: [f64; NX] = numbers(&point["x"]).try_into().expect("x");
        let u: [f64; NU] = numbers(&point["u"]).try_into().expect("u");
        let p: [f64; NP] = numbers(&point["p"]).try_into().expect("p");
        (x, u, p, numbers(&point["dt"])[0])
    };
    let bits = |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let mut compared = 0;
    for i in 0..points.len() {
        let lanes: [_; 4] = std::array::from_fn(|l| point(i + l));
        let mut x_next = [[f64::NAN; NX]; 4];
        let mut a = [[f64::NAN; NX * NX]; 4];
        let mut b = [[f64::NAN; NX * NU]; 4];
        type Build = fn(
            [&[f64; NX]; 4],
            [&[f64; NU]; 4],
            [&[f64; NP]; 4],
            [f64; 4],
            [&mut [f64; NX]; 4],
            [&mut [f64; NX * NX]; 4],
            [&mut [f64; NX * NU]; 4],
        );
        let builds: [(&str, Build); 2] =
            [("step_sens_x4", fixture::step_sens_x4), ("step_sens_x4_portable", fixture::step_sens_x4_portable)];
        for (build, function) in builds {
            let [x0, x1, x2, x3] = &mut x_next;
            let [a0, a1, a2, a3] = &mut a;
            let [b0, b1, b2, b3] = &mut b;
            function(
                lanes.each_ref().map(|l| &l.0),
                lanes.each_ref().map(|l| &l.1),
                lanes.each_ref().map(|l| &l.2),
                lanes.map(|l| l.3),
                [x0, x1, x2, x3],
                [a0, a1, a2, a3],
                [b0, b1, b2, b3],
            );
            for (l, (x, u, p, dt)) in lanes.iter().enumerate() {
                let (mut x_scalar, mut a_scalar, mut b_scalar) = ([0.0; NX], [0.0; NX * NX], [0.0; NX * NU]);
                fixture::step_sens(x, u, p, *dt, &mut x_scalar, &mut a_scalar, &mut b_scalar);
                let at = format!("{build} lane {l} at point {}", (i + l) % points.len());
                assert_eq!(bits(&x_next[l]), bits(&x_scalar), "x_next, {at}");
                assert_eq!(bits(&a[l]), bits(&a_scalar), "a, {at}");
                assert_eq!(bits(&b[l]), bits(&b_scalar), "b, {at}");
                compared += NX + NX * NX + NX * NU;
            }
        }
    }
    println!("emitter_ops step_sens_x4: {compared} values compared");
    assert!(compared > 1000, "only {compared} values compared");
}
