//! The range of the collective thrust a model's command can take: the
//! command at the input lower bounds and at the input upper bounds (every
//! model's collective grows with each of its inputs), with the resolved
//! parameters. The tick never returns a collective outside it, and the safe
//! command's hover thrust is held within it: parameters that put the hover
//! thrust outside (a mass of 1e-9 kg) give the safe command at the range's
//! edge and a fallback status, never an out-of-range command.

use crate::model::{Bound, CommandVector, Model};
use crate::ocp::OcpConfig;

use super::NmpcError;

/// The collective thrust range (N) of `M`'s command over its input bounds
/// under the parameters of `cfg` (unbounded where an input is); an error
/// naming the parameters when bounded inputs give a range that is not finite
/// (4 f_max t_c^2 overflowing).
pub(crate) fn collective_range<M: Model>(cfg: &OcpConfig) -> Result<Bound, NmpcError> {
    let mut x = vec![0.0; cfg.nx];
    for &q in &cfg.quaternion_starts {
        x[q] = 1.0;
    }
    let at = |pick: fn(&Bound) -> f64| -> f64 {
        let u: Vec<f64> = cfg.input_bounds.iter().map(pick).collect();
        let mut command = M::Command::ZERO;
        match M::command(&x, &u, &x, &cfg.params, command.as_mut()) {
            Ok(()) => command.as_ref()[M::COMMAND.collective.start],
            Err(_) => f64::NAN,
        }
    };
    let bounded = cfg.input_bounds.iter().all(|b| b.lower.is_finite() && b.upper.is_finite());
    let (a, b) = (at(|b| b.lower), at(|b| b.upper));
    if !bounded {
        let (lower, upper) = if a.is_nan() || b.is_nan() { (f64::NEG_INFINITY, f64::INFINITY) } else { (a.min(b), a.max(b)) };
        return Ok(Bound { lower, upper });
    }
    if a.is_finite() && b.is_finite() {
        Ok(Bound { lower: a.min(b), upper: a.max(b) })
    } else {
        Err(NmpcError::setting(
            "param",
            format!("a collective thrust range [{a}, {b}] N over the input bounds"),
            "parameters giving a finite collective thrust range",
        ))
    }
}

/// The collective component of `command` (`M::COMMAND.collective`) projected
/// onto `range` when it lies within the tick's bound tolerance of it; false
/// (command unchanged) when it is further out or not finite.
pub(crate) fn project_collective<M: Model>(command: &mut [f64], range: &Bound, tolerance: f64) -> bool {
    let at = M::COMMAND.collective.start;
    let c = command[at];
    let tol_lo = tolerance * (1.0 + range.lower.abs());
    let tol_hi = tolerance * (1.0 + range.upper.abs());
    if !(c.is_finite() && c >= range.lower - tol_lo && c <= range.upper + tol_hi) {
        return false;
    }
    command[at] = c.clamp(range.lower, range.upper);
    true
}
