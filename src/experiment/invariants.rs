//! What must hold of the command on every tick of every flight, whatever the
//! solver returned: finite, a collective thrust whose throttle lies in
//! PX4's [0, 1], and body rates within the limits the low-level controller
//! is flown with: the command bounds the models declare
//! ([`crate::models::COMMAND`]; the paper's 6 rad/s on roll and pitch, 3 on yaw).

use crate::models::COMMAND;

/// Slack on the limits (absolute): the controller projects planned values
/// within `BOUND_TOLERANCE` of a bound onto it, this only absorbs rounding.
const SLACK: f64 = 1e-6;

/// `Err` with what is wrong when `command` (`[thrust N, w_x, w_y, w_z]`) with
/// the throttle it maps to, `raw_throttle` (before any clipping), breaks an
/// invariant.
pub fn check_command(command: &[f64; 4], raw_throttle: f64) -> Result<(), String> {
    if let Some(i) = command.iter().position(|v| !v.is_finite()) {
        return Err(format!("command component {i} = {}: expected a finite value", command[i]));
    }
    if !(raw_throttle.is_finite() && (-SLACK..=1.0 + SLACK).contains(&raw_throttle)) {
        return Err(format!("throttle {raw_throttle} (thrust {} N): expected a value in [0, 1]", command[0]));
    }
    let rates = COMMAND.w_c.range();
    for (axis, (w, bound)) in command[rates.clone()].iter().zip(&COMMAND.bounds[rates]).enumerate() {
        if *w < bound.lower - SLACK || *w > bound.upper + SLACK {
            return Err(format!("body-rate command {w} rad/s on axis {axis}: expected a rate in [{}, {}]", bound.lower, bound.upper));
        }
    }
    Ok(())
}
