//! Every generated function of every model agrees with CasADi's own
//! evaluation (`generated/<model>.golden.json`) at every golden point.

mod model_support;

use lolnmpc::ir::{load_ir, SIGNATURES};
use lolnmpc::models::{evaluate, visit_model, Model, ModelVisitor, FUNCTION_NAMES, MODEL_NAMES};
use model_support::{generated, golden};

/// Relative tolerance against CasADi.
const RELATIVE: f64 = 1e-12;
/// Absolute tolerance for values near zero (|CasADi value| < 1e-2).
const ABSOLUTE_NEAR_ZERO: f64 = 1e-10;

fn agrees(found: f64, expected: f64) -> bool {
    let error = (found - expected).abs();
    error <= RELATIVE * expected.abs() || (expected.abs() < 1e-2 && error <= ABSOLUTE_NEAR_ZERO)
}

/// Compares every function at every golden point; returns the mismatches,
/// the number of values compared and the largest relative error.
struct GoldenCheck;

impl ModelVisitor for GoldenCheck {
    type Output = (Vec<String>, usize, f64);

    fn visit<M: Model>(self) -> (Vec<String>, usize, f64) {
        let golden = golden(M::NAME);
        let mut failures = Vec::new();
        let mut compared = 0;
        let mut largest = 0.0_f64;
        for point in &golden.points {
            let args = point.arguments();
            for (function, expected_outputs) in &point.outputs {
                let outputs = evaluate::<M>(function, &args)
                    .unwrap_or_else(|e| panic!("{} `{}`: {e}", M::NAME, point.label))
                    .unwrap_or_else(|| panic!("{}: golden function `{function}` is not generated", M::NAME));
                let names: Vec<&str> = outputs.iter().map(|(name, _)| *name).collect();
                let expected_names: Vec<&str> = expected_outputs.keys().map(String::as_str).collect();
                let mut sorted = names.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, expected_names, "{}::{function}: output names", M::NAME);
                for (name, values) in &outputs {
                    let expected = &expected_outputs[*name];
                    assert_eq!(values.len(), expected.len(), "{}::{function}.{name}: length", M::NAME);
                    for (i, (&found, &wanted)) in values.iter().zip(expected).enumerate() {
                        compared += 1;
                        if wanted != 0.0 {
                            largest = largest.max((found - wanted).abs() / wanted.abs());
                        }
                        if !agrees(found, wanted) {
                            failures.push(format!(
                                "{}::{function}.{name}[{i}] at `{}`: Rust {found:e}, CasADi {wanted:e}",
                                M::NAME,
                                point.label
                            ));
                        }
                    }
                }
            }
        }
        (failures, compared, largest)
    }
}

#[test]
fn every_function_agrees_with_casadi_at_every_golden_point() {
    assert!(!MODEL_NAMES.is_empty(), "no generated models: generated/*.ir.json missing");
    let mut failures = Vec::new();
    for name in MODEL_NAMES {
        let (model_failures, compared, largest) = visit_model(name, GoldenCheck).expect("registered model");
        println!("{name}: {compared} values compared, largest relative error {largest:e}, {} mismatches", model_failures.len());
        assert!(compared > 1000, "{name}: only {compared} golden values");
        failures.extend(model_failures);
    }
    assert!(failures.is_empty(), "{} mismatches, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
}

/// The function list of every model: the IR, the IR schema's signature
/// table (`SIGNATURES`, the one list), the golden file and the by-name
/// evaluator all carry the same functions, and each `Model` method writes the
/// outputs its signature names, in the sizes the IR's dimensions give.
struct FunctionList;

impl ModelVisitor for FunctionList {
    type Output = ();

    fn visit<M: Model>(self) {
        let ir = load_ir(&generated(&format!("{}.ir.json", M::NAME))).expect("valid IR");
        let ir_names: Vec<&str> = ir.functions.iter().map(|f| f.name.as_str()).collect();
        let listed: Vec<&str> = SIGNATURES.iter().map(|s| s.name).collect();
        assert_eq!(ir_names, listed, "{}: IR functions", M::NAME);
        let golden = golden(M::NAME);
        assert!(golden.points.len() >= 20, "{}: {} golden points, the schema promises at least 20", M::NAME, golden.points.len());
        for point in &golden.points {
            let mut golden_names: Vec<&str> = point.outputs.keys().map(String::as_str).collect();
            let mut all = listed.clone();
            golden_names.sort_unstable();
            all.sort_unstable();
            assert_eq!(golden_names, all, "{} `{}`: golden functions", M::NAME, point.label);
            for signature in SIGNATURES {
                let outputs = evaluate::<M>(signature.name, &point.arguments()).expect("golden sizes");
                let outputs = outputs.unwrap_or_else(|| panic!("{}: evaluate does not know `{}`", M::NAME, signature.name));
                let found: Vec<(&str, usize)> = outputs.iter().map(|(name, values)| (*name, values.len())).collect();
                let expected: Vec<(&str, usize)> =
                    signature.outputs.iter().map(|(name, rows, cols)| (*name, rows.resolve(&ir.dims) * cols.resolve(&ir.dims))).collect();
                assert_eq!(found, expected, "{}::{}: the Model method's outputs against the signature", M::NAME, signature.name);
            }
            assert!(evaluate::<M>("no_such_function", &point.arguments()).expect("golden sizes").is_none(), "{}: evaluates an unlisted function", M::NAME);
        }
    }
}

#[test]
fn every_model_has_all_fourteen_functions() {
    let signature_names: Vec<&str> = SIGNATURES.iter().map(|s| s.name).collect();
    assert_eq!(signature_names, FUNCTION_NAMES);
    let mut ir_files: Vec<String> = std::fs::read_dir(generated(""))
        .expect("generated/")
        .filter_map(|entry| entry.ok()?.file_name().to_str()?.strip_suffix(".ir.json").map(str::to_string))
        .collect();
    ir_files.sort();
    assert_eq!(ir_files, MODEL_NAMES, "every generated/*.ir.json is a registered model");
    for name in MODEL_NAMES {
        visit_model(name, FunctionList).expect("registered model");
    }
    assert!(visit_model("no_such_model", FunctionList).is_none());
}
