//! `lolnmpc model list` / `model eval`: the eval output agrees with CasADi's
//! golden values, and bad input is rejected naming the field and the size.

mod model_support;

use std::io::Write;
use std::process::{Command, Stdio};

use lolnmpc::models::MODEL_NAMES;
use serde_json::{json, Value};

/// Runs `lolnmpc model <args>` with `stdin`; returns (success, stdout, stderr).
fn lolnmpc(args: &[&str], stdin: &str) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lolnmpc"))
        .arg("model")
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lolnmpc runs");
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    let output = child.wait_with_output().unwrap();
    (output.status.success(), String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

#[test]
fn list_shows_every_model_with_its_dimensions() {
    let (ok, stdout, _) = lolnmpc(&["list"], "");
    assert!(ok);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), MODEL_NAMES.len());
    for (line, name) in lines.iter().zip(MODEL_NAMES) {
        assert!(line.starts_with(name) && line.contains("nx=") && line.contains("nh="), "{line}");
    }
}

#[test]
fn eval_prints_casadis_values_for_every_function() {
    for name in MODEL_NAMES {
        let golden = model_support::golden(name);
        let point = &golden.points[golden.points.len() / 2];
        let args = point.arguments();
        let input = json!({
            "x": args.x, "x1": args.x1, "u": args.u, "p": args.p, "dt": args.dt,
            "xref": args.xref, "uref": args.uref, "r": args.r, "meas": args.meas,
        });
        let (ok, stdout, stderr) = lolnmpc(&["eval", name], &input.to_string());
        assert!(ok, "{stderr}");
        let printed: Value = serde_json::from_str(&stdout).expect("JSON on stdout");
        assert_eq!(printed["model"], json!(name));
        for (function, outputs) in &point.outputs {
            for (output, expected) in outputs {
                let found: Vec<f64> = serde_json::from_value(printed["outputs"][function][output].clone())
                    .unwrap_or_else(|e| panic!("{name}::{function}.{output}: {e}"));
                for (f, e) in found.iter().zip(expected) {
                    assert!((f - e).abs() <= 1e-12 * e.abs().max(1.0), "{name}::{function}.{output}: {f} vs CasADi {e}");
                }
                assert_eq!(found.len(), expected.len());
            }
        }
    }
}

#[test]
fn eval_defaults_and_errors_are_as_documented() {
    let name = MODEL_NAMES[0];
    let golden = model_support::golden(name);
    let args = golden.points[0].arguments();
    let (nx, nu) = (args.x.len(), args.u.len());
    let minimal = json!({"x": args.x, "u": args.u, "dt": args.dt}).to_string();
    let (ok, stdout, stderr) = lolnmpc(&["eval", name], &minimal);
    assert!(ok, "{stderr}");
    let printed: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(printed["outputs"]["reference"], Value::Null, "no `r`: reference is null");
    assert!(printed["outputs"]["step"]["x_next"].is_array());

    let short = json!({"x": [1.0, 2.0], "u": args.u, "dt": 0.01}).to_string();
    let (ok, _, stderr) = lolnmpc(&["eval", name], &short);
    assert!(!ok);
    assert!(stderr.contains("field `x`") && stderr.contains(&format!("expected {nx} numbers")), "{stderr}");
    let (ok, _, stderr) = lolnmpc(&["eval", name], &json!({"x": args.x, "dt": 0.01}).to_string());
    assert!(!ok && stderr.contains("missing field `u`") && stderr.contains(&format!("{nu} numbers")), "{stderr}");
    let (ok, _, stderr) = lolnmpc(&["eval", name], &json!({"x": args.x, "u": args.u, "dt": 0.01, "q": 1}).to_string());
    assert!(!ok && stderr.contains("unknown field `q`"), "{stderr}");
    let (ok, _, stderr) = lolnmpc(&["eval", "no_such_model"], &minimal);
    assert!(!ok && stderr.contains("unknown model `no_such_model`"), "{stderr}");
}

#[test]
fn eval_rejects_a_quaternion_that_is_not_unit() {
    for name in MODEL_NAMES {
        let golden = model_support::golden(name);
        let args = golden.points[0].arguments();
        let mut zero_attitude = args.x.clone();
        zero_attitude[3..7].fill(0.0);
        let input = json!({"x": zero_attitude, "u": args.u, "dt": args.dt}).to_string();
        let (ok, _, stderr) = lolnmpc(&["eval", name], &input);
        assert!(!ok, "{name}: a zero quaternion in x was accepted");
        assert!(stderr.contains("field `x` entries 3..7") && stderr.contains("norm 0"), "{name}: {stderr}");

        let mut doubled_reference = args.r.clone();
        doubled_reference[3..7].iter_mut().for_each(|q| *q *= 2.0);
        let input = json!({"x": args.x, "u": args.u, "dt": args.dt, "r": doubled_reference}).to_string();
        let (ok, _, stderr) = lolnmpc(&["eval", name], &input);
        assert!(!ok && stderr.contains("field `r` entries 3..7") && stderr.contains("norm 2"), "{name}: {stderr}");

        let mut nearly_unit = args.x.clone();
        nearly_unit[3..7].iter_mut().for_each(|q| *q *= 1.0 + 1e-4);
        let input = json!({"x": nearly_unit, "u": args.u, "dt": args.dt}).to_string();
        let (ok, _, stderr) = lolnmpc(&["eval", name], &input);
        assert!(ok, "{name}: a quaternion of norm 1 + 1e-4 was rejected: {stderr}");
    }
}
