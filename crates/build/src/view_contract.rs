//! The contract constants of a generated model (`lolnmpc-core`'s
//! `model/contract.rs`): the reference, measurement and command layouts and
//! the parameter roles, each found by name in the IR here, at build time, so
//! the code around the model reads typed constants instead of offsets or
//! parameter names.

use crate::ir::{GroupIr, IrError, ModelIr, Problem};
use crate::literal::{array, bound};
use crate::view::ConstView;

/// The reference groups the runtime fills, in `ReferenceLayout`'s field order.
const REFERENCE_GROUPS: &[&str] = &["p", "q", "v", "w", "f"];
/// The measurement groups the vehicle fills, in `MeasurementLayout`'s field order.
const MEASUREMENT_GROUPS: &[&str] = &["p", "q", "v", "w", "f_esc", "i_rate"];
/// The command groups the vehicle reads, in `CommandLayout`'s field order.
const COMMAND_GROUPS: &[&str] = &["collective", "w_c"];
/// The parameters the controller's torque observer writes, in axis order.
const DIST_TORQUE_PARAMS: [&str; 3] = ["dist_torque_x", "dist_torque_y", "dist_torque_z"];

/// The names of the layout constants, which the registry compares across models.
pub const LAYOUTS: [&str; 3] = ["REFERENCE", "MEASUREMENT", "COMMAND"];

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
    let bounds = array(ir.command.components.iter().map(|c| bound(c.bound.lower, c.bound.upper)));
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
    ])
}
