//! Every class of bad IR gives the promised error: the file, the field and
//! what was expected; an unknown op names the op and its function; a schema
//! mismatch names the regeneration command. Bad inputs are built by
//! mutating a real IR (`generated/standard.ir.json`) one field at a time.

mod model_support;

use lolnmpc::ir::{load_ir, parse_ir, IrError, Problem, REGENERATE_COMMAND};
use model_support::generated;
use serde_json::{json, Value};

const LABEL: &str = "fixtures/bad.ir.json";

/// The valid IR every case starts from.
fn valid() -> Value {
    let path = generated("standard.ir.json");
    serde_json::from_str(&std::fs::read_to_string(&path).expect("generated/standard.ir.json")).expect("JSON")
}

/// The error for `ir` after `mutate`; fails if the loader accepts it.
fn error_after(mutate: impl FnOnce(&mut Value)) -> IrError {
    let mut ir = valid();
    mutate(&mut ir);
    let error = parse_ir(&ir.to_string(), LABEL).expect_err("the loader must reject this IR");
    assert_eq!(error.file, LABEL);
    error
}

/// Checks the error's field and that its message has `file: field ...` and every `part`.
fn assert_message(error: &IrError, field: &str, parts: &[&str]) {
    let message = error.to_string();
    assert_eq!(error.field, field, "{message}");
    assert!(message.starts_with(&format!("{LABEL}: field `{field}`")), "{message}");
    for part in parts {
        assert!(message.contains(part), "`{message}` should contain `{part}`");
    }
}

fn instructions(ir: &mut Value, function: usize) -> &mut Vec<Value> {
    ir["functions"][function]["instructions"].as_array_mut().unwrap()
}

#[test]
fn the_generated_ir_is_valid() {
    for name in lolnmpc::models::MODEL_NAMES {
        load_ir(&generated(&format!("{name}.ir.json"))).unwrap_or_else(|e| panic!("{e}"));
    }
    parse_ir(&valid().to_string(), LABEL).expect("unmodified IR parses");
}

#[test]
fn schema_version_mismatch_names_versions_and_the_regeneration_command() {
    let error = error_after(|ir| ir["schema_version"] = json!(1));
    assert!(matches!(error.problem, Problem::SchemaVersion { .. }));
    assert_message(&error, "schema_version", &["found schema version 1", "reads version 3", REGENERATE_COMMAND]);
    // A schema 2 file (before the contract layouts) is named as such.
    let error = error_after(|ir| ir["schema_version"] = json!(2));
    assert_message(&error, "schema_version", &["found schema version 2", "reads version 3"]);
    // Checked before anything else: a v4 file with another layout still gets this error.
    let error = error_after(|ir| *ir = json!({"schema_version": 4, "layout": "new"}));
    assert_message(&error, "schema_version", &["found schema version 4", REGENERATE_COMMAND]);
}

#[test]
fn missing_unknown_and_mistyped_fields_are_named() {
    let error = error_after(|ir| drop(ir["dims"].as_object_mut().unwrap().remove("nu")));
    assert_message(&error, "dims.nu", &["missing"]);
    let error = error_after(|ir| drop(ir["functions"][3].as_object_mut().unwrap().remove("work_size")));
    assert_message(&error, "functions[3].work_size", &["missing"]);
    let error = error_after(|ir| ir["dims"]["nx"] = json!("13"));
    assert_message(&error, "dims.nx", &["expected a non-negative integer", "found \"13\""]);
    let error = error_after(|ir| ir["params"][2]["default"] = json!(null));
    assert_message(&error, "params[2].default", &["expected a number", "found null"]);
    let error = error_after(|ir| ir["state_bounds"][0]["lower"] = json!("low"));
    assert_message(&error, "state_bounds[0].lower", &["expected a number or null"]);
    let error = error_after(|ir| ir["states"] = json!({}));
    assert_message(&error, "states", &["expected an array"]);
    let error = error_after(|ir| ir["colour"] = json!("blue"));
    assert_message(&error, "colour", &["not a field of the schema", "schema_version"]);
}

#[test]
fn dims_inconsistent_with_the_name_lists_are_named() {
    let error = error_after(|ir| ir["dims"]["nx"] = json!(12));
    assert_message(&error, "dims.nx", &["the length of `states` (13)", "found 12"]);
    let error = error_after(|ir| drop(ir["params"].as_array_mut().unwrap().pop()));
    assert_message(&error, "dims.np", &["the length of `params` (18)", "found 19"]);
    let error = error_after(|ir| ir["state_groups"][1]["len"] = json!(40));
    assert_message(&error, "state_groups[1]", &["inside the 13 states", "len 40"]);
    let error = error_after(|ir| ir["states"][1]["name"] = json!("p x"));
    assert_message(&error, "states[1].name", &["identifier", "\"p x\""]);
    let error = error_after(|ir| ir["states"][1]["name"] = json!("P_X"));
    assert_message(&error, "states[1].name", &["not used before"]);
}

#[test]
fn contract_layouts_inconsistent_with_the_dims_are_named() {
    let error = error_after(|ir| ir["dims"]["nmeas"] = json!(19));
    assert_message(&error, "dims.nmeas", &["the length of `measurement.components` (20)", "found 19"]);
    let error = error_after(|ir| drop(ir["reference"]["components"].as_array_mut().unwrap().pop()));
    assert_message(&error, "dims.nref", &["the length of `reference.components` (16)", "found 17"]);
    let error = error_after(|ir| ir["command"]["components"][1]["name"] = json!("w c"));
    assert_message(&error, "command.components[1].name", &["an identifier"]);
    let error = error_after(|ir| drop(ir["reference"].as_object_mut().unwrap().remove("feeds")));
    assert_message(&error, "reference.feeds", &["missing"]);
}

#[test]
fn contract_groups_must_tile_their_vector() {
    // The measurement's f_esc group moved one channel: it no longer follows w.
    let error = error_after(|ir| ir["measurement"]["groups"][4]["start"] = json!(14));
    assert_message(&error, "measurement.groups[4]", &["starting at 13", "start 14, len 4"]);
    let error = error_after(|ir| ir["residual_groups"][5]["len"] = json!(3));
    assert_message(&error, "residual_groups", &["covering all 17 components", "covering 16"]);
    let error = error_after(|ir| ir["input_groups"][0]["name"] = json!("1f"));
    assert_message(&error, "input_groups[0].name", &["an identifier"]);
    let error = error_after(|ir| ir["command"]["groups"] = json!([{"name": "collective", "start": 0, "len": 1}, {"name": "w_c", "start": 1, "len": 0}]));
    assert_message(&error, "command.groups[1]", &["a non-empty group", "len 0"]);
}

#[test]
fn contract_maps_name_declared_groups() {
    let error = error_after(|ir| ir["reference"]["feeds"][0]["residual"] = json!(["p", "position"]));
    assert_message(&error, "reference.feeds[0].residual[1]", &["a group of `residual_groups`", "\"position\""]);
    let error = error_after(|ir| ir["reference"]["feeds"][4]["terminal_residual"] = json!(["f"]));
    assert_message(&error, "reference.feeds[4].terminal_residual[0]", &["terminal_residual_groups", "\"f\""]);
    let error = error_after(|ir| ir["measurement"]["sets"][5]["states"] = json!(["z"]));
    assert_message(&error, "measurement.sets[5].states[0]", &["a group of `state_groups`", "\"z\""]);
    let error = error_after(|ir| drop(ir["measurement"]["sets"].as_array_mut().unwrap().remove(0)));
    assert_message(&error, "measurement.sets", &["one entry per group, in order: [p, q, v, w, f_esc, i_rate]"]);
    let error = error_after(|ir| ir["command"]["components"][1]["lower"] = json!(7.0));
    assert_message(&error, "command.components[1]", &["lower <= upper", "lower 7, upper 6"]);
}

#[test]
fn function_sizes_follow_the_contract_dims() {
    // `reference` reads r of nref entries; the measurement of nmeas.
    let error = error_after(|ir| ir["functions"][11]["inputs"][0]["size"] = json!(18));
    assert_message(&error, "functions[11].inputs[0].size", &["expected 17", "found 18"]);
    let error = error_after(|ir| ir["functions"][9]["outputs"][0]["rows"] = json!(5));
    assert_message(&error, "functions[9].outputs[0].rows", &["expected 4", "found 5"]);
}

#[test]
fn function_list_and_signatures_are_checked() {
    let error = error_after(|ir| drop(ir["functions"].as_array_mut().unwrap().remove(4)));
    assert_message(&error, "functions", &["residual_jac", "found"]);
    let error = error_after(|ir| ir["functions"][1]["name"] = json!("stepp"));
    assert_message(&error, "functions[1].name", &["`step`", "`stepp`"]);
    let error = error_after(|ir| ir["functions"][1]["inputs"][3]["name"] = json!("h"));
    assert_message(&error, "functions[1].inputs", &["x, u, p, dt", "[x, u, p, h]"]);
    let error = error_after(|ir| ir["functions"][2]["outputs"][1]["cols"] = json!(12));
    assert_message(&error, "functions[2].outputs[1].cols", &["expected 13", "found 12"]);
}

#[test]
fn inconsistent_sparsity_is_named() {
    let error = error_after(|ir| drop(ir["functions"][2]["outputs"][1]["colind"].as_array_mut().unwrap().pop()));
    assert_message(&error, "functions[2].outputs[1].colind", &["14 entries (cols + 1)", "13 entries"]);
    let error = error_after(|ir| ir["functions"][0]["outputs"][0]["row"][5] = json!(13));
    assert_message(&error, "functions[0].outputs[0].row[5]", &["a row index < 13", "found 13"]);
    let error = error_after(|ir| ir["functions"][0]["outputs"][0]["row"][5] = json!(4));
    assert_message(&error, "functions[0].outputs[0].row[5]", &["sorted within column 0"]);
}

#[test]
fn instruction_operands_out_of_range_are_named() {
    // dynamics starts ["INPUT", 0, 0, 7], ["OUTPUT", 0, 0, 0], ...; work_size 28.
    let error = error_after(|ir| instructions(ir, 0)[0] = json!(["INPUT", 28, 0, 7]));
    assert_message(&error, "functions[0].instructions[0]", &["work index < work_size 28", "found 28"]);
    let error = error_after(|ir| instructions(ir, 0)[0] = json!(["INPUT", 0, 3, 7]));
    assert_message(&error, "functions[0].instructions[0]", &["an input index < 3", "found 3"]);
    let error = error_after(|ir| instructions(ir, 0)[0] = json!(["INPUT", 0, 0, 13]));
    assert_message(&error, "functions[0].instructions[0]", &["a nonzero < 13 of input `x`", "found 13"]);
    let error = error_after(|ir| instructions(ir, 0)[1] = json!(["OUTPUT", 0, 0, 13]));
    assert_message(&error, "functions[0].instructions[1]", &["a nonzero < 13 of output `xdot`"]);
    let error = error_after(|ir| instructions(ir, 0)[1] = json!(["OUTPUT", 0, 1, 0]));
    assert_message(&error, "functions[0].instructions[1]", &["an output index < 1"]);
    let error = error_after(|ir| instructions(ir, 0)[1] = json!(["OUTPUT", 27, 0, 0]));
    assert_message(&error, "functions[0].instructions[1]", &["work slot 27 read before it is written"]);
    let error = error_after(|ir| instructions(ir, 0)[3] = json!(["OUTPUT", 1, 0, 0]));
    assert_message(&error, "functions[0].instructions[3]", &["one write of output `xdot` nonzero 0"]);
    let error = error_after(|ir| drop(instructions(ir, 0).remove(1)));
    assert_message(&error, "functions[0].outputs[0]", &["nonzero 0 never written"]);
    let error = error_after(|ir| instructions(ir, 0)[0] = json!(["INPUT", 0, 0]));
    assert_message(&error, "functions[0].instructions[0]", &["`INPUT` with 3 operands", "found 2 operands"]);
    let error = error_after(|ir| instructions(ir, 0)[6] = json!(["CONST", 3, "huge"]));
    assert_message(&error, "functions[0].instructions[6][2]", &["\"inf\", \"-inf\" or \"nan\""]);
}

#[test]
fn unknown_op_names_the_op_and_the_function() {
    let error = error_after(|ir| instructions(ir, 2)[9] = json!(["ERFINV", 6, 4]));
    assert!(matches!(&error.problem, Problem::UnknownOp { op, function } if op == "ERFINV" && function == "step_sens"));
    assert_message(&error, "functions[2].instructions[9][0]", &["unknown op `ERFINV`", "function `step_sens`"]);
}

#[test]
fn files_that_cannot_be_read_or_parsed_name_the_file() {
    let missing = generated("no_such_model.ir.json");
    let error = load_ir(&missing).expect_err("missing file");
    assert!(matches!(error.problem, Problem::Io(_)));
    assert!(error.to_string().starts_with(&format!("{}: cannot read", missing.display())), "{error}");
    let error = parse_ir("{\"schema_version\": 1,", LABEL).expect_err("truncated JSON");
    assert!(matches!(error.problem, Problem::Syntax { line: 1, .. }), "{error}");
    assert!(error.to_string().starts_with(&format!("{LABEL}: not valid JSON")), "{error}");
    let error = parse_ir("[1, 2]", LABEL).expect_err("not an object");
    assert!(error.to_string().contains("expected a JSON object"), "{error}");
}

#[test]
fn file_name_and_model_name_must_agree() {
    let dir = std::env::temp_dir().join(format!("lolnmpc-ir-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lol.ir.json");
    std::fs::write(&path, valid().to_string()).unwrap();
    let error = load_ir(&path).expect_err("standard IR in lol.ir.json");
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(error.field, "model");
    assert!(error.to_string().contains("\"lol\" (the file name)"), "{error}");
}

/// The loader returns an error, never panics, on damaged text: every 997th
/// prefix of the IR and 600 seeded single-byte corruptions.
#[test]
fn damaged_text_gives_errors_not_panics() {
    let text = valid().to_string();
    let bytes = text.as_bytes();
    for end in (0..bytes.len()).step_by(997) {
        let prefix = String::from_utf8_lossy(&bytes[..end]);
        assert!(parse_ir(&prefix, LABEL).is_err());
    }
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let replacements = b"0123456789-.,:[]{}\"eE aZ";
    for _ in 0..600 {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let position = (state >> 33) as usize % bytes.len();
        let byte = replacements[(state >> 20) as usize % replacements.len()];
        let mut damaged = bytes.to_vec();
        damaged[position] = byte;
        let _ = parse_ir(&String::from_utf8_lossy(&damaged), LABEL);
    }
}
