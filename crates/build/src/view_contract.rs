//! The contract constants of a generated model (`lolnmpc-core`'s
//! `model/contract.rs`): the reference, measurement and command layouts and
//! the parameter roles, each found by name in the IR here, at build time, so
//! the code around the model reads typed constants instead of offsets or
//! parameter names.

use crate::ir::{GroupIr, IrError, ModelIr, Problem};
use crate::literal::{bound, slice, string};
use crate::view::ConstView;

/// The reference groups the runtime fills, in `ReferenceLayout`'s field order.
const REFERENCE_GROUPS: &[&str] = &["p", "q", "v", "w", "f"];
/// The measurement groups the vehicle fills, in `MeasurementLayout`'s field order.
const MEASUREMENT_GROUPS: &[&str] = &["p", "q", "v", "w", "f_esc", "i_rate"];
/// The command groups the vehicle reads, in `CommandLayout`'s field order.
const COMMAND_GROUPS: &[&str] = &["collective", "w_c"];
/// The parameters the controller's torque observer writes, in axis order.
const DIST_TORQUE_PARAMS: [&str; 3] = ["dist_torque_x", "dist_torque_y", "dist_torque_z"];
/// The hover thrust's parameters, in `HoverParams`' field order.
const HOVER_PARAMS: &[(&str, &[&str])] = &[("mass", &["mass"]), ("gravity", &["gravity"])];
/// The rigid-body parameters, in `RigidBodyParams`' field order (the
/// vectors' components in axis order).
const RIGID_BODY_PARAMS: &[(&str, &[&str])] = &[
    ("inertia", &["inertia_x", "inertia_y", "inertia_z"]),
    ("drag", &["drag_x", "drag_y", "drag_z"]),
    ("arm_x", &["arm_x"]),
    ("arm_y", &["arm_y"]),
    ("kappa", &["kappa"]),
];
/// The rate integrator's gains, in axis order, and its state group.
const RATE_INTEGRATOR_GAINS: [&str; 3] = ["ki_x", "ki_y", "ki_z"];
const RATE_INTEGRATOR_GROUP: &str = "z";

/// The names of the layout constants and lengths, which the registry
/// compares across models.
pub const LAYOUTS: [&str; 7] = ["REFERENCE", "MEASUREMENT", "COMMAND", "NREF", "NMEAS", "NCMD", "NROTORS"];

/// `Err(MissingParam { .. })` naming what the model lacks.
fn missing(what: String) -> String {
    format!("Err(MissingParam {{ model: NAME, missing: {} }})", string(&what))
}

/// `Ok(<type_name> { .. })` with the indices of `roles` (field, parameter
/// names) in `ir`, or the first parameter `ir` lacks.
fn param_roles(ir: &ModelIr, type_name: &str, roles: &[(&str, &[&str])]) -> String {
    let mut fields = Vec::new();
    for (field, names) in roles {
        let mut indices = Vec::new();
        for name in *names {
            match ir.params.iter().position(|p| p.name == *name) {
                Some(i) => indices.push(i.to_string()),
                None => return missing(format!("parameter `{name}`")),
            }
        }
        let value = if names.len() == 1 { indices.remove(0) } else { format!("[{}]", indices.join(", ")) };
        fields.push(format!("{field}: {value}"));
    }
    format!("Ok({type_name} {{ {} }})", fields.join(", "))
}

/// The spans of the state groups measurement group `group` sets in `ir`
/// (`measurement.sets`), as a slice literal.
fn set_by(ir: &ModelIr, file: &str, group: &str) -> Result<String, IrError> {
    let names = ir.measurement.sets.iter().find(|s| s.group == group).map_or(&[][..], |s| &s.states[..]);
    let mut spans = Vec::new();
    for name in names {
        let g = ir.state_groups.iter().find(|g| g.name == *name).ok_or_else(|| IrError {
            file: file.to_string(),
            field: "measurement.sets".to_string(),
            problem: Problem::Invalid { expected: "state groups of `state_groups`".to_string(), found: format!("`{name}` (set by `{group}`)") },
        })?;
        spans.push(format!("Span {{ start: {}, len: {} }}", g.start, g.len));
    }
    Ok(slice(spans))
}

/// `RATE_INTEGRATOR`'s value: the gains and states, or the first part `ir` lacks.
fn rate_integrator(ir: &ModelIr) -> String {
    let mut gains = Vec::new();
    for name in RATE_INTEGRATOR_GAINS {
        match ir.params.iter().position(|p| p.name == name) {
            Some(i) => gains.push(i.to_string()),
            None => return missing(format!("parameter `{name}`")),
        }
    }
    match ir.state_groups.iter().find(|g| g.name == RATE_INTEGRATOR_GROUP) {
        Some(g) => format!("Ok(RateIntegrator {{ gains: [{}], states: Span {{ start: {}, len: {} }} }})", gains.join(", "), g.start, g.len),
        None => missing(format!("state group `{RATE_INTEGRATOR_GROUP}`")),
    }
}

/// `Name { group: Span { .. }, ... }` over `fields`, each found among `groups`
/// (field `field` of the IR), or an error naming the missing group.
fn layout(file: &str, field: &str, groups: &[GroupIr], type_name: &str, fields: &[&str], extra: &str) -> Result<String, IrError> {
    let mut parts = Vec::new();
    for name in fields {
        let group = groups.iter().find(|g| g.name == *name).ok_or_else(|| IrError {
            file: file.to_string(),
            field: field.to_string(),
            problem: Problem::Invalid {
                expected: format!("groups named {} (what the runtime fills or reads)", fields.join(", ")),
                found: format!("no group `{name}` among {}", groups.iter().map(|g| g.name.as_str()).collect::<Vec<_>>().join(", ")),
            },
        })?;
        parts.push(format!("{name}: Span {{ start: {}, len: {} }}", group.start, group.len));
    }
    Ok(format!("{type_name} {{ {}{extra} }}", parts.join(", ")))
}

/// The contract constants of `ir` (read from `file`).
pub fn contract_consts(ir: &ModelIr, file: &str) -> Result<Vec<ConstView>, IrError> {
    let item = |doc: &str, name: &str, ty: &str, value: String| ConstView { doc: doc.to_string(), name: name.to_string(), ty: ty.to_string(), value };
    let bounds = slice(ir.command.components.iter().map(|c| bound(c.bound.lower, c.bound.upper)));
    let index = |name: &str| ir.params.iter().position(|p| p.name == name);
    let torque = match DIST_TORQUE_PARAMS.map(index) {
        [Some(x), Some(y), Some(z)] => format!("Some([{x}, {y}, {z}])"),
        _ => "None".to_string(),
    };
    Ok(vec![
        item(
            "Where the trajectory's position, attitude, velocity, body rates and rotor thrusts sit in the flat reference.",
            "REFERENCE",
            "ReferenceLayout",
            layout(file, "reference.groups", &ir.reference.groups, "ReferenceLayout", REFERENCE_GROUPS, "")?,
        ),
        item(
            "Where the vehicle's position, attitude, velocity, body rates, ESC thrusts and rate integrator sit in the measurement.",
            "MEASUREMENT",
            "MeasurementLayout",
            layout(file, "measurement.groups", &ir.measurement.groups, "MeasurementLayout", MEASUREMENT_GROUPS, "")?,
        ),
        item(
            "Where the collective thrust and the body-rate command sit in the command, and what the vehicle accepts of each component.",
            "COMMAND",
            "CommandLayout",
            layout(file, "command.groups", &ir.command.groups, "CommandLayout", COMMAND_GROUPS, &format!(", bounds: {bounds}"))?,
        ),
        item(
            "Indices of the parameters `dist_torque_x`, `dist_torque_y`, `dist_torque_z` (the torque observer's estimate), if the model declares all three.",
            "DIST_TORQUE_PARAMS",
            "Option<[usize; 3]>",
            torque,
        ),
        item(
            "The state groups the measurement's ESC thrusts (`f_esc`) and rate integrator (`i_rate`) set.",
            "TELEMETRY_STATES",
            "TelemetryStates",
            format!("TelemetryStates {{ esc: {}, rate_integrator: {} }}", set_by(ir, file, "f_esc")?, set_by(ir, file, "i_rate")?),
        ),
        item(
            "Indices of `mass` and `gravity` (the hover thrust), or the first one the model lacks.",
            "HOVER_PARAMS",
            "Result<HoverParams, MissingParam>",
            param_roles(ir, "HoverParams", HOVER_PARAMS),
        ),
        item(
            "Indices of the rigid-body parameters (inertia, drag, arms, kappa), or the first one the model lacks.",
            "RIGID_BODY_PARAMS",
            "Result<RigidBodyParams, MissingParam>",
            param_roles(ir, "RigidBodyParams", RIGID_BODY_PARAMS),
        ),
        item(
            "The rate integrator's gains `ki_x`, `ki_y`, `ki_z` and states (group `z`), or the first part the model lacks.",
            "RATE_INTEGRATOR",
            "Result<RateIntegrator, MissingParam>",
            rate_integrator(ir),
        ),
    ])
}
