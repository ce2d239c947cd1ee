//! Evaluating a model's functions by name, for tools that choose the function
//! at run time (`lolnmpc model eval`, the golden tests, the benchmarks).
//! Allocates its outputs; the controller calls the typed functions instead.
//! The function list itself is the IR's (`lolnmpc-ir`'s `SIGNATURES`, which
//! every loaded IR is checked against and a registry renders as
//! `FUNCTION_NAMES`); `tests/models_golden.rs` checks
//! that [`evaluate`] serves exactly those functions with their outputs.

use super::{DimensionError, Model};

/// Every argument any function takes. `command` reads `x` as `x0`, `u` as
/// `u0` and `x1` as the predicted state at node 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Arguments {
    /// State (NX).
    pub x: Vec<f64>,
    /// Predicted state at node 1 (NX), for `command`.
    pub x1: Vec<f64>,
    /// Input (NU).
    pub u: Vec<f64>,
    /// Parameters (NP).
    pub p: Vec<f64>,
    /// Step length (s).
    pub dt: f64,
    /// State reference (NX).
    pub xref: Vec<f64>,
    /// Input reference (NU).
    pub uref: Vec<f64>,
    /// Flat full-state reference (`Model::NREF`).
    pub r: Vec<f64>,
    /// Measurement (`Model::NMEAS`).
    pub meas: Vec<f64>,
}

/// One output of a function: its name and dense column-major values.
pub type Output = (&'static str, Vec<f64>);

/// Evaluates function `name` of model `M` at `args`: `Ok(None)` if no
/// function has that name, `Err` if an argument has the wrong length.
pub fn evaluate<M: Model>(name: &str, args: &Arguments) -> Result<Option<Vec<Output>>, DimensionError> {
    let (nx, nu, ny, nye, nh) = (M::NX, M::NU, M::NY, M::NYE, M::NH);
    let Arguments { x, x1, u, p, dt, xref, uref, r, meas } = args;
    let dt = *dt;
    let zeros = |n: usize| vec![0.0; n];
    let outputs = match name {
        "dynamics" => {
            let mut xdot = zeros(nx);
            M::dynamics(x, u, p, &mut xdot)?;
            vec![("xdot", xdot)]
        }
        "step" => {
            let mut x_next = zeros(nx);
            M::step(x, u, p, dt, &mut x_next)?;
            vec![("x_next", x_next)]
        }
        "step_sens" => {
            let (mut x_next, mut a, mut b) = (zeros(nx), zeros(nx * nx), zeros(nx * nu));
            M::step_sens(x, u, p, dt, &mut x_next, &mut a, &mut b)?;
            vec![("x_next", x_next), ("a", a), ("b", b)]
        }
        "residual" => {
            let mut y = zeros(ny);
            M::residual(x, u, p, xref, uref, &mut y)?;
            vec![("y", y)]
        }
        "residual_jac" => {
            let (mut y, mut jx, mut ju) = (zeros(ny), zeros(ny * nx), zeros(ny * nu));
            M::residual_jac(x, u, p, xref, uref, &mut y, &mut jx, &mut ju)?;
            vec![("y", y), ("jx", jx), ("ju", ju)]
        }
        "terminal_residual" => {
            let mut y = zeros(nye);
            M::terminal_residual(x, p, xref, &mut y)?;
            vec![("y", y)]
        }
        "terminal_residual_jac" => {
            let (mut y, mut jx) = (zeros(nye), zeros(nye * nx));
            M::terminal_residual_jac(x, p, xref, &mut y, &mut jx)?;
            vec![("y", y), ("jx", jx)]
        }
        "constraints" => {
            let mut h = zeros(nh);
            M::constraints(x, u, p, &mut h)?;
            vec![("h", h)]
        }
        "constraints_jac" => {
            let (mut h, mut jx, mut ju) = (zeros(nh), zeros(nh * nx), zeros(nh * nu));
            M::constraints_jac(x, u, p, &mut h, &mut jx, &mut ju)?;
            vec![("h", h), ("jx", jx), ("ju", ju)]
        }
        "command" => {
            let mut cmd = zeros(M::NCMD);
            M::command(x, u, x1, p, &mut cmd)?;
            vec![("cmd", cmd)]
        }
        "rotor_thrusts" => {
            let mut f = zeros(M::NROTORS);
            M::rotor_thrusts(x, u, p, &mut f)?;
            vec![("f", f)]
        }
        "reference" => {
            let (mut xref_out, mut uref_out) = (zeros(nx), zeros(nu));
            M::reference(r, p, &mut xref_out, &mut uref_out)?;
            vec![("xref", xref_out), ("uref", uref_out)]
        }
        "state_from_measurement" => {
            let mut x_out = zeros(nx);
            M::state_from_measurement(meas, p, &mut x_out)?;
            vec![("x", x_out)]
        }
        "bounds" => {
            let (mut lbu, mut ubu, mut lbh, mut ubh) = (zeros(nu), zeros(nu), zeros(nh), zeros(nh));
            M::bounds(p, &mut lbu, &mut ubu, &mut lbh, &mut ubh)?;
            vec![("lbu", lbu), ("ubu", ubu), ("lbh", lbh), ("ubh", ubh)]
        }
        _ => return Ok(None),
    };
    Ok(Some(outputs))
}
