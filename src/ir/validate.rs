//! Consistency of the model-level fields: dims against the name lists,
//! names usable as Rust identifiers, groups and bounds inside the state.

use std::collections::HashSet;

use super::error::IrError;
use super::schema::{BoundIr, ModelIr};

/// Rust keywords a model name (a module name) must avoid.
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub",
    "ref", "return", "self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use",
    "where", "while", "abstract", "become", "box", "do", "final", "macro", "override", "priv", "try",
    "typeof", "unsized", "virtual", "yield",
];

/// Whether `name` is an ASCII identifier (`[A-Za-z_][A-Za-z0-9_]*`, not `_`).
pub(crate) fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    match chars.next() {
        Some(first) if first.is_ascii_alphabetic() || first == '_' => {
            name != "_" && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        }
        _ => false,
    }
}

/// Checks the model-level fields of `ir` (functions are checked by
/// `validate_function`).
pub(crate) fn check_model(ir: &ModelIr) -> Result<(), IrError> {
    if !is_identifier(&ir.model) || KEYWORDS.contains(&ir.model.as_str()) || ir.model.to_lowercase() != ir.model {
        return Err(IrError::invalid("model", "a lower-case Rust identifier that is not a keyword", format!("{:?}", ir.model)));
    }
    let dims = &ir.dims;
    let counts = [
        ("dims.nx", dims.nx, "states", ir.states.len()),
        ("dims.nu", dims.nu, "inputs", ir.inputs.len()),
        ("dims.np", dims.np, "params", ir.params.len()),
        ("dims.ny", dims.ny, "residual", ir.residual.len()),
        ("dims.nye", dims.nye, "terminal_residual", ir.terminal_residual.len()),
    ];
    for (field, dim, list, len) in counts {
        if dim != len {
            return Err(IrError::invalid(field, format!("the length of `{list}` ({len})"), dim.to_string()));
        }
    }
    if dims.nx == 0 || dims.nu == 0 {
        return Err(IrError::invalid("dims", "nx > 0 and nu > 0", format!("nx = {}, nu = {}", dims.nx, dims.nu)));
    }
    unique_identifiers("states", ir.states.iter().map(|s| s.name.as_str()))?;
    unique_identifiers("inputs", ir.inputs.iter().map(|s| s.name.as_str()))?;
    unique_identifiers("params", ir.params.iter().map(|s| s.name.as_str()))?;
    unique_identifiers("state_groups", ir.state_groups.iter().map(|s| s.name.as_str()))?;
    unique_identifiers("residual", ir.residual.iter().map(|s| s.name.as_str()))?;
    unique_identifiers("terminal_residual", ir.terminal_residual.iter().map(|s| s.name.as_str()))?;
    for (i, group) in ir.state_groups.iter().enumerate() {
        let end = group.start.checked_add(group.len);
        if group.len == 0 || end.map_or(true, |end| end > dims.nx) {
            return Err(IrError::invalid(
                format!("state_groups[{i}]"),
                format!("a non-empty range inside the {} states", dims.nx),
                format!("start {}, len {}", group.start, group.len),
            ));
        }
    }
    for (list, components) in [("residual", &ir.residual), ("terminal_residual", &ir.terminal_residual)] {
        if let Some(i) = components.iter().position(|c| c.weight < 0.0) {
            let found = components[i].weight.to_string();
            return Err(IrError::invalid(format!("{list}[{i}].weight"), "a weight >= 0", found));
        }
    }
    for (i, state_bound) in ir.state_bounds.iter().enumerate() {
        if state_bound.index >= dims.nx {
            return Err(IrError::invalid(
                format!("state_bounds[{i}].index"),
                format!("a state index < {}", dims.nx),
                state_bound.index.to_string(),
            ));
        }
        check_bound(&format!("state_bounds[{i}]"), &state_bound.bound)?;
    }
    if ir.max_substep <= 0.0 {
        return Err(IrError::invalid("max_substep", "a positive number of seconds", ir.max_substep.to_string()));
    }
    Ok(())
}

/// Names that become constants (`STATE_P_X`): identifiers, unique even
/// after upper-casing.
pub(crate) fn unique_identifiers<'a>(list: &str, names: impl Iterator<Item = &'a str>) -> Result<(), IrError> {
    let mut seen = HashSet::new();
    for (i, name) in names.enumerate() {
        if !is_identifier(name) {
            return Err(IrError::invalid(format!("{list}[{i}].name"), "an identifier ([A-Za-z_][A-Za-z0-9_]*)", format!("{name:?}")));
        }
        if !seen.insert(name.to_ascii_uppercase()) {
            return Err(IrError::invalid(format!("{list}[{i}].name"), "a name not used before in the list (case-insensitive)", format!("{name:?} again")));
        }
    }
    Ok(())
}

pub(crate) fn check_bound(field: &str, bound: &BoundIr) -> Result<(), IrError> {
    if let (Some(lower), Some(upper)) = (bound.lower, bound.upper) {
        if lower > upper {
            return Err(IrError::invalid(field, "lower <= upper", format!("lower {lower}, upper {upper}")));
        }
    }
    Ok(())
}
