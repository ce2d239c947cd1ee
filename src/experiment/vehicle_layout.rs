//! The layout the quadrotor layers serve: the simulator's sensing and PX4
//! mixer, the trajectories' flat references, the PX4 bridge and the study
//! fill and read the reference, measurement and command the paper's models
//! declare (`models::REFERENCE`, `MEASUREMENT`, `COMMAND`, `NREF`, `NMEAS`,
//! `NCMD`, `NROTORS`: four rotors, quad-x). The runtime core serves any
//! layout; a model flown here must declare this one, and is refused with
//! what differs otherwise.

use crate::models::{Model, COMMAND, MEASUREMENT, NCMD, NMEAS, NREF, NROTORS, REFERENCE};

/// `Ok` if `M` declares the layout the quadrotor layers serve; else an error
/// naming the model and the first length or layout that differs.
pub fn check_vehicle_layout<M: Model>() -> Result<(), String> {
    let lengths = [("NROTORS", M::NROTORS, NROTORS), ("NREF", M::NREF, NREF), ("NMEAS", M::NMEAS, NMEAS), ("NCMD", M::NCMD, NCMD)];
    for (name, found, expected) in lengths {
        if found != expected {
            return Err(format!(
                "model `{}` declares {name} = {found}, but the simulator, trajectories and PX4 bridge serve the {NROTORS}-rotor quad-x layout with {name} = {expected}",
                M::NAME
            ));
        }
    }
    let differs = |name: &str, found: String, expected: String| {
        format!("model `{}` declares {name} `{found}`, but the simulator, trajectories and PX4 bridge serve `{expected}`", M::NAME)
    };
    if M::REFERENCE != REFERENCE {
        return Err(differs("REFERENCE", format!("{:?}", M::REFERENCE), format!("{REFERENCE:?}")));
    }
    if M::MEASUREMENT != MEASUREMENT {
        return Err(differs("MEASUREMENT", format!("{:?}", M::MEASUREMENT), format!("{MEASUREMENT:?}")));
    }
    if M::COMMAND.collective != COMMAND.collective || M::COMMAND.w_c != COMMAND.w_c {
        return Err(differs("COMMAND", format!("{:?}", M::COMMAND), format!("{COMMAND:?}")));
    }
    Ok(())
}

/// `command` (a tick's `M::Command`) as the quadrotor layers' command array,
/// for a model [`check_vehicle_layout`] accepted.
pub fn vehicle_command(command: &[f64]) -> Result<[f64; NCMD], String> {
    command.try_into().map_err(|_| format!("a command of {} values, expected {NCMD}", command.len()))
}
