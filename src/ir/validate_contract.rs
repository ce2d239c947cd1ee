//! Consistency of the contract layouts (schema 3): the input, residual,
//! reference, measurement and command layouts against the dims, their groups
//! tiling them, and the reference and measurement maps naming declared groups.

use super::error::IrError;
use super::schema::{GroupIr, ModelIr};
use super::validate::{check_bound, unique_identifiers};

/// Checks the contract fields of `ir` (after `validate::check_model`).
pub(crate) fn check_contract(ir: &ModelIr) -> Result<(), IrError> {
    let dims = &ir.dims;
    let counts = [
        ("dims.nref", dims.nref, "reference.components", ir.reference.components.len()),
        ("dims.nmeas", dims.nmeas, "measurement.components", ir.measurement.components.len()),
        ("dims.ncmd", dims.ncmd, "command.components", ir.command.components.len()),
    ];
    for (field, dim, list, len) in counts {
        if dim != len {
            return Err(IrError::invalid(field, format!("the length of `{list}` ({len})"), dim.to_string()));
        }
        if dim == 0 {
            return Err(IrError::invalid(field, "a positive length", "0"));
        }
    }
    if dims.nrotors == 0 {
        return Err(IrError::invalid("dims.nrotors", "a positive number of rotors", "0"));
    }
    unique_identifiers("reference.components", ir.reference.components.iter().map(|c| c.name.as_str()))?;
    unique_identifiers("measurement.components", ir.measurement.components.iter().map(|c| c.name.as_str()))?;
    unique_identifiers("command.components", ir.command.components.iter().map(|c| c.name.as_str()))?;
    let layouts = [
        ("input_groups", &ir.input_groups, dims.nu),
        ("residual_groups", &ir.residual_groups, dims.ny),
        ("terminal_residual_groups", &ir.terminal_residual_groups, dims.nye),
        ("reference.groups", &ir.reference.groups, dims.nref),
        ("measurement.groups", &ir.measurement.groups, dims.nmeas),
        ("command.groups", &ir.command.groups, dims.ncmd),
    ];
    for (field, groups, size) in layouts {
        check_tiling(field, groups, size)?;
    }
    for (i, component) in ir.command.components.iter().enumerate() {
        check_bound(&format!("command.components[{i}]"), &component.bound)?;
    }

    let feeds = &ir.reference.feeds;
    check_one_per_group("reference.feeds", feeds.iter().map(|f| f.group.as_str()), &ir.reference.groups)?;
    for (i, feed) in feeds.iter().enumerate() {
        check_names(&format!("reference.feeds[{i}].residual"), &feed.residual, &ir.residual_groups, "residual_groups")?;
        check_names(
            &format!("reference.feeds[{i}].terminal_residual"),
            &feed.terminal_residual,
            &ir.terminal_residual_groups,
            "terminal_residual_groups",
        )?;
    }
    let sets = &ir.measurement.sets;
    check_one_per_group("measurement.sets", sets.iter().map(|s| s.group.as_str()), &ir.measurement.groups)?;
    for (i, set) in sets.iter().enumerate() {
        check_names(&format!("measurement.sets[{i}].states"), &set.states, &ir.state_groups, "state_groups")?;
    }
    Ok(())
}

/// Groups with identifier names that follow each other from 0 and cover `size`.
fn check_tiling(field: &str, groups: &[GroupIr], size: usize) -> Result<(), IrError> {
    unique_identifiers(field, groups.iter().map(|g| g.name.as_str()))?;
    let mut next = 0;
    for (i, group) in groups.iter().enumerate() {
        if group.start != next || group.len == 0 {
            return Err(IrError::invalid(
                format!("{field}[{i}]"),
                format!("a non-empty group starting at {next} (groups follow each other)"),
                format!("start {}, len {}", group.start, group.len),
            ));
        }
        next = group.start.saturating_add(group.len);
    }
    if next != size {
        return Err(IrError::invalid(field, format!("groups covering all {size} components"), format!("groups covering {next}")));
    }
    Ok(())
}

/// One map entry per declared group, in the groups' order.
fn check_one_per_group<'a>(field: &str, entries: impl Iterator<Item = &'a str>, groups: &[GroupIr]) -> Result<(), IrError> {
    let found: Vec<&str> = entries.collect();
    let expected: Vec<&str> = groups.iter().map(|g| g.name.as_str()).collect();
    if found != expected {
        return Err(IrError::invalid(
            field,
            format!("one entry per group, in order: [{}]", expected.join(", ")),
            format!("[{}]", found.join(", ")),
        ));
    }
    Ok(())
}

/// Every name is a group of `groups` (called `list` in the IR).
fn check_names(field: &str, names: &[String], groups: &[GroupIr], list: &str) -> Result<(), IrError> {
    for (i, name) in names.iter().enumerate() {
        if !groups.iter().any(|g| &g.name == name) {
            return Err(IrError::invalid(format!("{field}[{i}]"), format!("a group of `{list}`"), format!("{name:?}")));
        }
    }
    Ok(())
}
