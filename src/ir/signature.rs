//! The fourteen functions every model's IR carries, with their input and
//! output names and sizes: the contract between the codegen and
//! `models::Model`, in the IR's fixed order.

/// A size in a function signature, in terms of the model's dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Size {
    /// `nx`.
    Nx,
    /// `nu`.
    Nu,
    /// `np`.
    Np,
    /// `ny`.
    Ny,
    /// `nye`.
    Nye,
    /// `nh`.
    Nh,
    /// `1` (a scalar, such as `dt`).
    One,
    /// `nref`, the flat reference.
    Reference,
    /// `nmeas`, the measurement vector.
    Measurement,
    /// `ncmd`, the command.
    Command,
    /// `nrotors`, the predicted rotor thrusts.
    Rotors,
}

/// One function of the contract.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Signature {
    /// The function's name.
    pub name: &'static str,
    /// What it computes (one line, used in the generated docs).
    pub doc: &'static str,
    /// Input names and sizes, in order.
    pub inputs: &'static [(&'static str, Size)],
    /// Output names, rows and columns, in order.
    pub outputs: &'static [(&'static str, Size, Size)],
    /// Whether the generated function writes the structural zeros of its
    /// outputs (as `0.0`). If not, it writes only the structural nonzeros
    /// (as CasADi's C does) and every other entry keeps what the caller's
    /// buffer held, so the buffer must be zero there: allocated zeroed and
    /// written only by this function of this model. Only the residual and
    /// constraint Jacobians do that: they are mostly structural zeros
    /// (`lol`: 432 of 460 in `residual_jac.jx`), and writing those took two
    /// thirds of the function's time.
    pub writes_zeros: bool,
}

use Size::*;

const X_U_P: &[(&str, Size)] = &[("x", Nx), ("u", Nu), ("p", Np)];
const STEP_INPUTS: &[(&str, Size)] = &[("x", Nx), ("u", Nu), ("p", Np), ("dt", One)];
const RESIDUAL_INPUTS: &[(&str, Size)] = &[("x", Nx), ("u", Nu), ("p", Np), ("xref", Nx), ("uref", Nu)];
const TERMINAL_INPUTS: &[(&str, Size)] = &[("x", Nx), ("p", Np), ("xref", Nx)];

/// The functions of every model, in the IR's order.
pub const SIGNATURES: &[Signature] = &[
    Signature {
        name: "dynamics",
        doc: "Continuous dynamics `xdot = f(x, u, p)`.",
        inputs: X_U_P,
        outputs: &[("xdot", Nx, One)],
        writes_zeros: true,
    },
    Signature {
        name: "step",
        doc: "One explicit RK4 step of length `dt`.",
        inputs: STEP_INPUTS,
        outputs: &[("x_next", Nx, One)],
        writes_zeros: true,
    },
    Signature {
        name: "step_sens",
        doc: "One RK4 step and its sensitivities `a = dx+/dx` (NX x NX), `b = dx+/du` (NX x NU).",
        inputs: STEP_INPUTS,
        outputs: &[("x_next", Nx, One), ("a", Nx, Nx), ("b", Nx, Nu)],
        writes_zeros: true,
    },
    Signature {
        name: "residual",
        doc: "Stage residual `y(x, u; xref, uref)` (NY); the cost is `sum w_i y_i^2`.",
        inputs: RESIDUAL_INPUTS,
        outputs: &[("y", Ny, One)],
        writes_zeros: true,
    },
    Signature {
        name: "residual_jac",
        doc: "Stage residual and its Jacobians `jx` (NY x NX), `ju` (NY x NU).",
        inputs: RESIDUAL_INPUTS,
        outputs: &[("y", Ny, One), ("jx", Ny, Nx), ("ju", Ny, Nu)],
        writes_zeros: false,
    },
    Signature {
        name: "terminal_residual",
        doc: "Terminal residual `y_e(x; xref)` (NYE).",
        inputs: TERMINAL_INPUTS,
        outputs: &[("y", Nye, One)],
        writes_zeros: true,
    },
    Signature {
        name: "terminal_residual_jac",
        doc: "Terminal residual and its Jacobian `jx` (NYE x NX).",
        inputs: TERMINAL_INPUTS,
        outputs: &[("y", Nye, One), ("jx", Nye, Nx)],
        writes_zeros: false,
    },
    Signature {
        name: "constraints",
        doc: "Path constraints `h(x, u)` (NH), bounded by `bounds`' `lbh`, `ubh`.",
        inputs: X_U_P,
        outputs: &[("h", Nh, One)],
        writes_zeros: true,
    },
    Signature {
        name: "constraints_jac",
        doc: "Path constraints and their Jacobians `jx` (NH x NX), `ju` (NH x NU).",
        inputs: X_U_P,
        outputs: &[("h", Nh, One), ("jx", Nh, Nx), ("ju", Nh, Nu)],
        writes_zeros: false,
    },
    Signature {
        name: "command",
        doc: "The low-level command (collective thrust, body rates) from the first planned input `u0`, the current state `x0` and the predicted state at node 1, `x1`.",
        inputs: &[("x0", Nx), ("u0", Nu), ("x1", Nx), ("p", Np)],
        outputs: &[("cmd", Command, One)],
        writes_zeros: true,
    },
    Signature {
        name: "rotor_thrusts",
        doc: "Predicted rotor thrusts (N) at `(x, u)`.",
        inputs: X_U_P,
        outputs: &[("f", Rotors, One)],
        writes_zeros: true,
    },
    Signature {
        name: "reference",
        doc: "Stage reference `(xref, uref)` from a flat full-state reference `r`.",
        inputs: &[("r", Reference), ("p", Np)],
        outputs: &[("xref", Nx, One), ("uref", Nu, One)],
        writes_zeros: true,
    },
    Signature {
        name: "state_from_measurement",
        doc: "Model state from a measurement vector `meas`.",
        inputs: &[("meas", Measurement), ("p", Np)],
        outputs: &[("x", Nx, One)],
        writes_zeros: true,
    },
    Signature {
        name: "bounds",
        doc: "Input bounds `lbu <= u <= ubu` (NU) and path-constraint bounds `lbh <= h <= ubh` (NH) at the parameters `p` (infinite where unbounded).",
        inputs: &[("p", Np)],
        outputs: &[("lbu", Nu, One), ("ubu", Nu, One), ("lbh", Nh, One), ("ubh", Nh, One)],
        writes_zeros: true,
    },
];

impl Size {
    /// The size for `dims`.
    pub fn resolve(self, dims: &super::Dims) -> usize {
        match self {
            Nx => dims.nx,
            Nu => dims.nu,
            Np => dims.np,
            Ny => dims.ny,
            Nye => dims.nye,
            Nh => dims.nh,
            One => 1,
            Reference => dims.nref,
            Measurement => dims.nmeas,
            Command => dims.ncmd,
            Rotors => dims.nrotors,
        }
    }
}
