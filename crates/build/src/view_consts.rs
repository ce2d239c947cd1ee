//! The `pub const` items of a generated model module: dimensions, names,
//! units, defaults, weights, bounds, Jacobian sparsity, the contract layouts
//! (`view_contract.rs`) and index constants.

use std::collections::HashMap;

use crate::ir::{IrError, ModelIr, Problem, Quantity};
use crate::literal::{array, bound, comment, float, slice, string};
use crate::view::ConstView;

fn item(doc: impl Into<String>, name: impl Into<String>, ty: &str, value: impl Into<String>) -> ConstView {
    ConstView { doc: doc.into(), name: name.into(), ty: ty.to_string(), value: value.into() }
}

fn names(list: &[Quantity]) -> String {
    slice(list.iter().map(|q| string(&q.name)))
}

fn units(list: &[Quantity]) -> String {
    slice(list.iter().map(|q| string(&q.unit)))
}

/// The `Sparsity` literal of output `output` of function `function`: its
/// compressed-column pattern as the IR declares it.
fn sparsity(ir: &ModelIr, file: &str, function: &str, output: &str) -> Result<String, IrError> {
    let missing = |field: String, expected: String| IrError {
        file: file.to_string(),
        field,
        problem: Problem::Invalid { expected, found: "none".to_string() },
    };
    let (index, f) = ir.functions.iter().enumerate().find(|(_, f)| f.name == function).ok_or_else(|| missing("functions".to_string(), format!("a function `{function}`")))?;
    let o = f.outputs.iter().find(|o| o.name == output).ok_or_else(|| missing(format!("functions[{index}].outputs"), format!("an output `{output}`")))?;
    let list = |values: &[usize]| slice(values.iter().map(|v| v.to_string()));
    Ok(format!("Sparsity {{ rows: {}, cols: {}, colind: {}, row: {} }}", o.rows, o.cols, list(&o.colind), list(&o.row)))
}

/// Every constant of the module for `ir`; fails (naming the IR field) if two
/// would get the same name, e.g. a parameter called `defaults`.
pub fn consts(ir: &ModelIr, file: &str) -> Result<Vec<ConstView>, IrError> {
    let d = &ir.dims;
    let mut items = vec![
        item("The model's name.", "NAME", "&str", string(&ir.model)),
        item("One line describing the model.", "DESCRIPTION", "&str", string(&ir.description)),
        item("State dimension.", "NX", "usize", d.nx.to_string()),
        item("Input dimension.", "NU", "usize", d.nu.to_string()),
        item("Parameter dimension.", "NP", "usize", d.np.to_string()),
        item("Stage residual dimension.", "NY", "usize", d.ny.to_string()),
        item("Terminal residual dimension.", "NYE", "usize", d.nye.to_string()),
        item("Number of path constraints.", "NH", "usize", d.nh.to_string()),
        item("Length of the flat reference `reference` reads.", "NREF", "usize", d.nref.to_string()),
        item("Length of the measurement `state_from_measurement` reads.", "NMEAS", "usize", d.nmeas.to_string()),
        item("Length of the command `command` writes.", "NCMD", "usize", d.ncmd.to_string()),
        item("Number of rotors (`rotor_thrusts`' output).", "NROTORS", "usize", d.nrotors.to_string()),
        item("State names, in state order.", "STATE_NAMES", "&[&str]", names(&ir.states)),
        item("State units.", "STATE_UNITS", "&[&str]", units(&ir.states)),
        item(
            "Named contiguous state groups.",
            "STATE_GROUPS",
            "&[StateGroup]",
            slice(ir.state_groups.iter().map(|g| {
                format!("StateGroup {{ name: {}, start: {}, len: {} }}", string(&g.name), g.start, g.len)
            })),
        ),
        item("Input names.", "INPUT_NAMES", "&[&str]", names(&ir.inputs)),
        item("Input units.", "INPUT_UNITS", "&[&str]", units(&ir.inputs)),
        item("Parameter names.", "PARAM_NAMES", "&[&str]", slice(ir.params.iter().map(|p| string(&p.name)))),
        item("Parameter units.", "PARAM_UNITS", "&[&str]", slice(ir.params.iter().map(|p| string(&p.unit)))),
        item("Parameter defaults (the paper's NMPC configuration).", "PARAM_DEFAULTS", "[f64; NP]", array(ir.params.iter().map(|p| float(p.default)))),
        item("Parameter descriptions.", "PARAM_DESCRIPTIONS", "&[&str]", slice(ir.params.iter().map(|p| string(&p.description)))),
        item("Stage residual component names.", "RESIDUAL_NAMES", "&[&str]", slice(ir.residual.iter().map(|r| string(&r.name)))),
        item("Default stage weights.", "RESIDUAL_WEIGHTS", "[f64; NY]", array(ir.residual.iter().map(|r| float(r.weight)))),
        item("Terminal residual component names.", "TERMINAL_RESIDUAL_NAMES", "&[&str]", slice(ir.terminal_residual.iter().map(|r| string(&r.name)))),
        item("Default terminal weights.", "TERMINAL_WEIGHTS", "[f64; NYE]", array(ir.terminal_residual.iter().map(|r| float(r.weight)))),
        item(
            "Default state bounds (state index, bound).",
            "STATE_BOUNDS",
            "&[(usize, Bound)]",
            slice(ir.state_bounds.iter().map(|s| format!("({}, {})", s.index, bound(s.bound.lower, s.bound.upper)))),
        ),
        item("Longest RK4 substep declared stable over the whole input range (s).", "MAX_SUBSTEP", "f64", float(ir.max_substep)),
        item("Structural sparsity of `residual_jac`'s `jx` (NY x NX).", "RESIDUAL_JX_SPARSITY", "Sparsity", sparsity(ir, file, "residual_jac", "jx")?),
        item("Structural sparsity of `residual_jac`'s `ju` (NY x NU).", "RESIDUAL_JU_SPARSITY", "Sparsity", sparsity(ir, file, "residual_jac", "ju")?),
        item("Structural sparsity of `terminal_residual_jac`'s `jx` (NYE x NX).", "TERMINAL_JX_SPARSITY", "Sparsity", sparsity(ir, file, "terminal_residual_jac", "jx")?),
        item("Structural sparsity of `step_sens`'s `a` (NX x NX).", "STEP_SENS_A_SPARSITY", "Sparsity", sparsity(ir, file, "step_sens", "a")?),
        item("Structural sparsity of `step_sens`'s `b` (NX x NU).", "STEP_SENS_B_SPARSITY", "Sparsity", sparsity(ir, file, "step_sens", "b")?),
    ];
    items.extend(crate::view_contract::contract_consts(ir, file)?);
    let mut fields: HashMap<String, String> = items.iter().map(|c| (c.name.clone(), String::new())).collect();
    let mut indexed = Vec::new();
    for (i, state) in ir.states.iter().enumerate() {
        indexed.push((format!("states[{i}].name"), item(format!("Index of state `{}` ({}).", comment(&state.name), comment(&state.unit)), format!("STATE_{}", state.name.to_ascii_uppercase()), "usize", i.to_string())));
    }
    for (i, group) in ir.state_groups.iter().enumerate() {
        indexed.push((format!("state_groups[{i}].name"), item(format!("The states of group `{}`.", comment(&group.name)), format!("GROUP_{}", group.name.to_ascii_uppercase()), "core::ops::Range<usize>", format!("{}..{}", group.start, group.start + group.len))));
    }
    for (i, input) in ir.inputs.iter().enumerate() {
        indexed.push((format!("inputs[{i}].name"), item(format!("Index of input `{}` ({}).", comment(&input.name), comment(&input.unit)), format!("INPUT_{}", input.name.to_ascii_uppercase()), "usize", i.to_string())));
    }
    for (i, param) in ir.params.iter().enumerate() {
        indexed.push((format!("params[{i}].name"), item(format!("Index of parameter `{}` ({}): {}.", comment(&param.name), comment(&param.unit), comment(&param.description)), format!("PARAM_{}", param.name.to_ascii_uppercase()), "usize", i.to_string())));
    }
    for (field, constant) in indexed {
        if let Some(previous) = fields.insert(constant.name.clone(), field.clone()) {
            let other = if previous.is_empty() { "a fixed constant of every model".to_string() } else { format!("`{previous}`") };
            return Err(IrError {
                file: file.to_string(),
                field,
                problem: Problem::Invalid {
                    expected: "a name whose constant does not clash".to_string(),
                    found: format!("constant `{}`, already defined by {other}", constant.name),
                },
            });
        }
        items.push(constant);
    }
    Ok(items)
}
