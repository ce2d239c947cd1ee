//! The interface of a generated model: the [`Model`] trait the runtime is
//! generic over, and what the generated code builds on (fixed-size views,
//! SIMD lanes, CPU detection). The models themselves are rendered by
//! `lolnmpc-build` into the crate that declares them (`lolnmpc-models` for the
//! paper's); this module knows none of them.
//!
//! Every function works on flat `f64` slices. Matrices are dense and
//! column-major (nalgebra's layout): entry `(i, j)` of an `r x c` matrix is at
//! `j * r + i`. A slice of the wrong length is misuse and returns
//! [`DimensionError`]; nothing is read or written then.
//!
//! The residual and constraint Jacobians ([`Model::residual_jac`],
//! [`Model::terminal_residual_jac`], [`Model::constraints_jac`]) write only
//! their structural nonzeros: pass buffers that are zero elsewhere (allocated
//! zeroed and written only by that function of that model). Every other
//! function writes every entry of its outputs. The residual Jacobians'
//! patterns are constants ([`Model::RESIDUAL_JX_SPARSITY`], ...), so the
//! Gauss-Newton cost visits only their nonzeros.
//!
//! [`Model::step_sens_x4`] evaluates the RK4 sensitivities at four points at
//! once (each point's results bit-identical to [`Model::step_sens`]); the
//! generated models run it on 256-bit AVX registers where the CPU has them.

mod by_name;
mod contract;
#[doc(hidden)]
pub mod cpu;
mod dimension_error;
mod fixed_size;
#[doc(hidden)]
pub mod lanes;
mod layout;
mod param_ranges;
mod registry;

pub use by_name::{evaluate, Arguments, Output};
pub use contract::{CommandLayout, CommandVector, HoverParams, MeasurementLayout, MissingParam, RateIntegrator, ReferenceLayout, RigidBodyParams, Span, TelemetryStates};
pub use dimension_error::DimensionError;
/// For the generated code.
#[doc(hidden)]
pub use fixed_size::{fixed, fixed_lanes, fixed_lanes_mut, fixed_mut};
pub use crate::linalg::{ShapeVisitor, StageShape};
pub use layout::{Bound, Sparsity, StateGroup};
pub use param_ranges::{check_param, check_weight, param_range, ParamRange, WEIGHT_RANGE};
pub use registry::{ModelInfo, ModelVisitor};

/// A model generated from its IR: dimensions, names, defaults and the
/// allocation-free functions the controller evaluates each tick.
///
/// Its [`StageShape`] hands the solver loops its `(NX, NU)` as constants.
pub trait Model: StageShape + Send + Sync + 'static {
    /// The model's name (`standard`, `lol`, ...).
    const NAME: &'static str;
    /// State dimension.
    const NX: usize;
    /// Input dimension.
    const NU: usize;
    /// Parameter dimension.
    const NP: usize;
    /// Stage residual dimension.
    const NY: usize;
    /// Terminal residual dimension.
    const NYE: usize;
    /// Number of general path constraints `h(x, u)`.
    const NH: usize;
    /// Length of the flat reference [`Model::reference`] reads (laid out as [`Model::REFERENCE`]).
    const NREF: usize;
    /// Length of the measurement [`Model::state_from_measurement`] reads
    /// (laid out as [`Model::MEASUREMENT`]).
    const NMEAS: usize;
    /// Length of the command [`Model::command`] writes (laid out as [`Model::COMMAND`]).
    const NCMD: usize;
    /// Number of rotors, the length of [`Model::rotor_thrusts`]' output.
    const NROTORS: usize;
    /// The command as a value (`[f64; NCMD]`), which the controller returns
    /// by copy each tick without allocating: stable Rust cannot size an
    /// array by `Self::NCMD` in generic code, so the model names the type.
    type Command: CommandVector;
    /// State names, in state order.
    const STATE_NAMES: &'static [&'static str];
    /// State units.
    const STATE_UNITS: &'static [&'static str];
    /// Named contiguous state groups (`p`, `q`, `v`, `w`, `z`, `r`, ...).
    const STATE_GROUPS: &'static [StateGroup];
    /// Input names.
    const INPUT_NAMES: &'static [&'static str];
    /// Input units.
    const INPUT_UNITS: &'static [&'static str];
    /// Parameter names.
    const PARAM_NAMES: &'static [&'static str];
    /// Parameter units.
    const PARAM_UNITS: &'static [&'static str];
    /// Parameter defaults (the paper's NMPC configuration).
    const PARAM_DEFAULTS: &'static [f64];
    /// Stage residual component names.
    const RESIDUAL_NAMES: &'static [&'static str];
    /// Default stage weights, one per stage residual component.
    const RESIDUAL_WEIGHTS: &'static [f64];
    /// Terminal residual component names.
    const TERMINAL_RESIDUAL_NAMES: &'static [&'static str];
    /// Default terminal weights, one per terminal residual component.
    const TERMINAL_WEIGHTS: &'static [f64];
    /// Default state bounds (index into the state, bound). Input and
    /// path-constraint bounds depend on the parameters: [`Model::bounds`].
    const STATE_BOUNDS: &'static [(usize, Bound)];
    /// Longest RK4 substep the model declares stable over its whole input range (s).
    const MAX_SUBSTEP: f64;
    /// Structural sparsity of [`Model::residual_jac`]'s `jx` (NY x NX): the
    /// only entries it writes, every other one is zero.
    const RESIDUAL_JX_SPARSITY: Sparsity;
    /// Structural sparsity of [`Model::residual_jac`]'s `ju` (NY x NU).
    const RESIDUAL_JU_SPARSITY: Sparsity;
    /// Structural sparsity of [`Model::terminal_residual_jac`]'s `jx` (NYE x NX).
    const TERMINAL_JX_SPARSITY: Sparsity;
    /// Structural sparsity of [`Model::step_sens`]'s `a` (NX x NX): every
    /// other entry it writes is zero.
    const STEP_SENS_A_SPARSITY: Sparsity;
    /// Structural sparsity of [`Model::step_sens`]'s `b` (NX x NU).
    const STEP_SENS_B_SPARSITY: Sparsity;
    /// Where position, attitude, velocity, body rates and rotor thrusts sit
    /// in the flat reference [`Model::reference`] reads.
    const REFERENCE: ReferenceLayout;
    /// Where position, attitude, velocity, body rates, the ESC thrusts and
    /// the rate integrator sit in the measurement
    /// [`Model::state_from_measurement`] reads.
    const MEASUREMENT: MeasurementLayout;
    /// Where collective thrust and body rates sit in the command
    /// [`Model::command`] writes, and what the vehicle accepts of them.
    const COMMAND: CommandLayout;
    /// Indices of the parameters `dist_torque_x`, `dist_torque_y`,
    /// `dist_torque_z` (the external body torque the controller's observer
    /// sets), if the model declares all three.
    const DIST_TORQUE_PARAMS: Option<[usize; 3]>;
    /// Indices of `mass` and `gravity` (the safe command's hover thrust), or
    /// the first of them the model lacks.
    const HOVER_PARAMS: Result<HoverParams, MissingParam>;
    /// Indices of the rigid-body parameters (inertia, drag, arms, yaw torque
    /// constant), or the first of them the model lacks.
    const RIGID_BODY_PARAMS: Result<RigidBodyParams, MissingParam>;
    /// The low-level rate integrator the model carries (its `ki_x`, `ki_y`,
    /// `ki_z` gains and its state group `z`), or the first part it lacks.
    const RATE_INTEGRATOR: Result<RateIntegrator, MissingParam>;
    /// The state groups the measurement's ESC thrusts and rate integrator set.
    const TELEMETRY_STATES: TelemetryStates;

    /// Continuous dynamics `xdot = f(x, u, p)`.
    fn dynamics(x: &[f64], u: &[f64], p: &[f64], xdot: &mut [f64]) -> Result<(), DimensionError>;
    /// One explicit RK4 step of length `dt`.
    fn step(x: &[f64], u: &[f64], p: &[f64], dt: f64, x_next: &mut [f64]) -> Result<(), DimensionError>;
    /// One RK4 step and its sensitivities `a = dx+/dx` (NX x NX), `b = dx+/du` (NX x NU).
    #[allow(clippy::too_many_arguments)]
    fn step_sens(
        x: &[f64],
        u: &[f64],
        p: &[f64],
        dt: f64,
        x_next: &mut [f64],
        a: &mut [f64],
        b: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// [`Model::step_sens`] at four independent points: lane `l` reads
    /// `x[l]`, `u[l]`, `p[l]`, `dt[l]` and writes `x_next[l]`, `a[l]`, `b[l]`,
    /// bit-identical to `step_sens` at that point. A slice of the wrong
    /// length in any lane returns [`DimensionError`] before anything is written.
    ///
    /// The generated models evaluate the four lanes in one pass (one SIMD op
    /// per op of `step_sens`); this default evaluates them one by one.
    #[allow(clippy::too_many_arguments)]
    fn step_sens_x4(
        x: [&[f64]; 4],
        u: [&[f64]; 4],
        p: [&[f64]; 4],
        dt: [f64; 4],
        x_next: [&mut [f64]; 4],
        a: [&mut [f64]; 4],
        b: [&mut [f64]; 4],
    ) -> Result<(), DimensionError> {
        let (nx, nu, np) = (Self::NX, Self::NU, Self::NP);
        let lengths: [(&'static str, usize, [usize; 4]); 6] = [
            ("x", nx, x.map(<[f64]>::len)),
            ("u", nu, u.map(<[f64]>::len)),
            ("p", np, p.map(<[f64]>::len)),
            ("x_next", nx, [0, 1, 2, 3].map(|l| x_next[l].len())),
            ("a", nx * nx, [0, 1, 2, 3].map(|l| a[l].len())),
            ("b", nx * nu, [0, 1, 2, 3].map(|l| b[l].len())),
        ];
        for (argument, expected, found) in lengths {
            if let Some(&found) = found.iter().find(|&&found| found != expected) {
                return Err(DimensionError { function: "Model::step_sens_x4", argument, expected, found });
            }
        }
        for (l, ((x_next, a), b)) in x_next.into_iter().zip(a).zip(b).enumerate() {
            Self::step_sens(x[l], u[l], p[l], dt[l], x_next, a, b)?;
        }
        Ok(())
    }
    /// Stage residual `y(x, u; xref, uref)` (NY); the cost is `sum w_i y_i^2`.
    fn residual(x: &[f64], u: &[f64], p: &[f64], xref: &[f64], uref: &[f64], y: &mut [f64]) -> Result<(), DimensionError>;
    /// Stage residual and its Jacobians `jx` (NY x NX), `ju` (NY x NU).
    ///
    /// Writes only the structural nonzeros of the Jacobians: their buffers
    /// must be zero elsewhere (see the [module docs](self)).
    #[allow(clippy::too_many_arguments)]
    fn residual_jac(
        x: &[f64],
        u: &[f64],
        p: &[f64],
        xref: &[f64],
        uref: &[f64],
        y: &mut [f64],
        jx: &mut [f64],
        ju: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// Terminal residual `y_e(x; xref)` (NYE).
    fn terminal_residual(x: &[f64], p: &[f64], xref: &[f64], y: &mut [f64]) -> Result<(), DimensionError>;
    /// Terminal residual and its Jacobian `jx` (NYE x NX).
    ///
    /// Writes only the structural nonzeros of the Jacobians: their buffers
    /// must be zero elsewhere (see the [module docs](self)).
    fn terminal_residual_jac(x: &[f64], p: &[f64], xref: &[f64], y: &mut [f64], jx: &mut [f64]) -> Result<(), DimensionError>;
    /// Path constraints `h(x, u)` (NH), bounded by [`Model::bounds`]' `lbh`, `ubh`.
    fn constraints(x: &[f64], u: &[f64], p: &[f64], h: &mut [f64]) -> Result<(), DimensionError>;
    /// Path constraints and their Jacobians `jx` (NH x NX), `ju` (NH x NU).
    ///
    /// Writes only the structural nonzeros of the Jacobians: their buffers
    /// must be zero elsewhere (see the [module docs](self)).
    #[allow(clippy::too_many_arguments)]
    fn constraints_jac(
        x: &[f64],
        u: &[f64],
        p: &[f64],
        h: &mut [f64],
        jx: &mut [f64],
        ju: &mut [f64],
    ) -> Result<(), DimensionError>;
    /// The low-level command ([`Model::NCMD`], laid out as [`Model::COMMAND`]) from the first planned input `u0`,
    /// the current state `x0` and the predicted state at node 1, `x1`.
    fn command(x0: &[f64], u0: &[f64], x1: &[f64], p: &[f64], cmd: &mut [f64]) -> Result<(), DimensionError>;
    /// Predicted rotor thrusts (N, [`Model::NROTORS`]) at `(x, u)`.
    fn rotor_thrusts(x: &[f64], u: &[f64], p: &[f64], f: &mut [f64]) -> Result<(), DimensionError>;
    /// Stage reference `(xref, uref)` from a flat full-state reference ([`Model::NREF`]).
    fn reference(r: &[f64], p: &[f64], xref: &mut [f64], uref: &mut [f64]) -> Result<(), DimensionError>;
    /// Model state from a measurement vector ([`Model::NMEAS`]).
    fn state_from_measurement(meas: &[f64], p: &[f64], x: &mut [f64]) -> Result<(), DimensionError>;
    /// Input bounds `lbu <= u <= ubu` (NU) and path-constraint bounds
    /// `lbh <= h <= ubh` (NH) at the parameters `p`, infinite where unbounded:
    /// expressions of the parameters (`f_max`, `f_min`, collective limits), so
    /// they follow the parameters a controller is built with.
    fn bounds(p: &[f64], lbu: &mut [f64], ubu: &mut [f64], lbh: &mut [f64], ubh: &mut [f64]) -> Result<(), DimensionError>;
}
