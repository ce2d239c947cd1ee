//! Hand-written linear test models implementing `Model`: a damped, coupled
//! 3-state system `xdot = Ac x + Bc u` with 2 inputs, integrated by RK4.
//! Its RK4 map is linear, so finite-horizon LQR (a discrete Riccati
//! recursion on the RK4 matrices) is the exact solution of its OCP.
//!
//! Its layout is not the paper models' quadrotor one: a 3-value reference
//! (the target), a 3-value measurement (the state), a 3-value command and two
//! "rotors", so every controller test that flies it checks that the core
//! assumes no reference length, measurement, command or rotor count.

#![allow(dead_code)]

use lolnmpc::models::{
    Bound, CommandLayout, DimensionError, HoverParams, MeasurementLayout, MissingParam, Model, RateIntegrator, ReferenceLayout, RigidBodyParams,
    ShapeVisitor, Span, Sparsity, StageShape, StateGroup, TelemetryStates,
};

/// The linear models' flat reference length: the target state.
pub const LINEAR_NREF: usize = 3;

/// `start..start + len` as a [`Span`].
const fn span(start: usize, len: usize) -> Span {
    Span { start, len }
}

/// Continuous state matrix (row-major, for readability).
pub const AC: [[f64; 3]; 3] = [[0.0, 1.0, 0.0], [-2.0, -0.5, 1.0], [0.0, 0.0, -3.0]];
/// Continuous input matrix (row-major).
pub const BC: [[f64; 2]; 3] = [[0.0, 0.0], [1.0, 0.0], [0.5, 2.0]];

fn check(function: &'static str, argument: &'static str, s: &[f64], expected: usize) -> Result<(), DimensionError> {
    if s.len() == expected {
        Ok(())
    } else {
        Err(DimensionError { function, argument, expected, found: s.len() })
    }
}

/// `xdot = Ac x + Bc u`.
pub fn xdot(x: &[f64], u: &[f64], out: &mut [f64]) {
    for i in 0..3 {
        out[i] = (0..3).map(|j| AC[i][j] * x[j]).sum::<f64>() + (0..2).map(|j| BC[i][j] * u[j]).sum::<f64>();
    }
}

/// One RK4 step.
pub fn rk4(x: &[f64], u: &[f64], dt: f64, out: &mut [f64]) {
    let (mut k1, mut k2, mut k3, mut k4, mut t) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    xdot(x, u, &mut k1);
    for i in 0..3 {
        t[i] = x[i] + 0.5 * dt * k1[i];
    }
    xdot(&t, u, &mut k2);
    for i in 0..3 {
        t[i] = x[i] + 0.5 * dt * k2[i];
    }
    xdot(&t, u, &mut k3);
    for i in 0..3 {
        t[i] = x[i] + dt * k3[i];
    }
    xdot(&t, u, &mut k4);
    for i in 0..3 {
        out[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

macro_rules! linear_model {
    ($ty:ident, $name:literal, nh = $nh:expr, input_bounds = $ib:expr, state_bounds = $sb:expr, constraint_bounds = $cb:expr, max_substep = $ms:expr) => {
        /// A linear test model (see the module docs).
        pub struct $ty;

        impl StageShape for $ty {
            fn visit<V: ShapeVisitor>(visitor: V) -> V::Output {
                visitor.visit::<3, 2>()
            }
        }

        impl Model for $ty {
            const NAME: &'static str = $name;
            const NX: usize = 3;
            const NU: usize = 2;
            const NP: usize = 2;
            const NY: usize = 5;
            const NYE: usize = 3;
            const NH: usize = $nh;
            const STATE_NAMES: &'static [&'static str] = &["x0", "x1", "x2"];
            const STATE_UNITS: &'static [&'static str] = &["1", "1", "1"];
            const STATE_GROUPS: &'static [StateGroup] = &[StateGroup { name: "x", start: 0, len: 3 }];
            const INPUT_NAMES: &'static [&'static str] = &["u0", "u1"];
            const INPUT_UNITS: &'static [&'static str] = &["1", "1"];
            const PARAM_NAMES: &'static [&'static str] = &["mass", "gravity"];
            const PARAM_UNITS: &'static [&'static str] = &["kg", "m/s^2"];
            const PARAM_DEFAULTS: &'static [f64] = &[1.5, 9.8];
            const RESIDUAL_NAMES: &'static [&'static str] = &["e0", "e1", "e2", "eu0", "eu1"];
            const RESIDUAL_WEIGHTS: &'static [f64] = &[10.0, 1.0, 0.5, 0.3, 0.2];
            const TERMINAL_RESIDUAL_NAMES: &'static [&'static str] = &["e0", "e1", "e2"];
            const TERMINAL_WEIGHTS: &'static [f64] = &[40.0, 4.0, 2.0];
            const STATE_BOUNDS: &'static [(usize, Bound)] = &$sb;
            const MAX_SUBSTEP: f64 = $ms;
            // The residuals are `x - xr` and `u - ur`: identity rows.
            const RESIDUAL_JX_SPARSITY: Sparsity = Sparsity { rows: 5, cols: 3, colind: &[0, 1, 2, 3], row: &[0, 1, 2] };
            const RESIDUAL_JU_SPARSITY: Sparsity = Sparsity { rows: 5, cols: 2, colind: &[0, 1, 2], row: &[3, 4] };
            const TERMINAL_JX_SPARSITY: Sparsity = Sparsity { rows: 3, cols: 3, colind: &[0, 1, 2, 3], row: &[0, 1, 2] };
            // The step's sensitivities, dense.
            const STEP_SENS_A_SPARSITY: Sparsity = Sparsity { rows: 3, cols: 3, colind: &[0, 3, 6, 9], row: &[0, 1, 2, 0, 1, 2, 0, 1, 2] };
            const STEP_SENS_B_SPARSITY: Sparsity = Sparsity { rows: 3, cols: 2, colind: &[0, 3, 6], row: &[0, 1, 2, 0, 1, 2] };
            const NREF: usize = LINEAR_NREF;
            const NMEAS: usize = 3;
            const NCMD: usize = 3;
            const NROTORS: usize = 2;
            type Command = [f64; 3];
            // Not the quadrotor layout: the reference and the measurement are
            // the 3 states (`p` only), the command `[collective, 2 rates]`.
            const REFERENCE: ReferenceLayout = ReferenceLayout { p: span(0, 3), q: span(3, 0), v: span(3, 0), w: span(3, 0), f: span(3, 0) };
            const MEASUREMENT: MeasurementLayout =
                MeasurementLayout { p: span(0, 3), q: span(3, 0), v: span(3, 0), w: span(3, 0), f_esc: span(3, 0), i_rate: span(3, 0) };
            const COMMAND: CommandLayout = CommandLayout { collective: span(0, 1), w_c: span(1, 2), bounds: &[FREE; 3] };
            const DIST_TORQUE_PARAMS: Option<[usize; 3]> = None;
            const HOVER_PARAMS: Result<HoverParams, MissingParam> = Ok(HoverParams { mass: 0, gravity: 1 });
            const RIGID_BODY_PARAMS: Result<RigidBodyParams, MissingParam> = Err(MissingParam { model: $name, missing: "parameter `inertia_x`" });
            const RATE_INTEGRATOR: Result<RateIntegrator, MissingParam> = Err(MissingParam { model: $name, missing: "parameter `ki_x`" });
            const TELEMETRY_STATES: TelemetryStates = TelemetryStates { esc: &[], rate_integrator: &[] };

            fn dynamics(x: &[f64], u: &[f64], _p: &[f64], out: &mut [f64]) -> Result<(), DimensionError> {
                check("dynamics", "x", x, 3)?;
                xdot(x, u, out);
                Ok(())
            }
            fn step(x: &[f64], u: &[f64], _p: &[f64], dt: f64, out: &mut [f64]) -> Result<(), DimensionError> {
                check("step", "x", x, 3)?;
                rk4(x, u, dt, out);
                Ok(())
            }
            fn step_sens(x: &[f64], u: &[f64], _p: &[f64], dt: f64, out: &mut [f64], a: &mut [f64], b: &mut [f64]) -> Result<(), DimensionError> {
                check("step_sens", "x", x, 3)?;
                check("step_sens", "a", a, 9)?;
                check("step_sens", "b", b, 6)?;
                rk4(x, u, dt, out);
                // The RK4 map is linear: its columns are the images of unit vectors.
                let mut col = [0.0; 3];
                for j in 0..3 {
                    let mut e = [0.0; 3];
                    e[j] = 1.0;
                    rk4(&e, &[0.0, 0.0], dt, &mut col);
                    a[j * 3..j * 3 + 3].copy_from_slice(&col);
                }
                for j in 0..2 {
                    let mut e = [0.0; 2];
                    e[j] = 1.0;
                    rk4(&[0.0; 3], &e, dt, &mut col);
                    b[j * 3..j * 3 + 3].copy_from_slice(&col);
                }
                Ok(())
            }
            fn residual(x: &[f64], u: &[f64], _p: &[f64], xr: &[f64], ur: &[f64], y: &mut [f64]) -> Result<(), DimensionError> {
                for i in 0..3 {
                    y[i] = x[i] - xr[i];
                }
                y[3] = u[0] - ur[0];
                y[4] = u[1] - ur[1];
                Ok(())
            }
            fn residual_jac(x: &[f64], u: &[f64], p: &[f64], xr: &[f64], ur: &[f64], y: &mut [f64], jx: &mut [f64], ju: &mut [f64]) -> Result<(), DimensionError> {
                check("residual_jac", "jx", jx, 15)?;
                check("residual_jac", "ju", ju, 10)?;
                Self::residual(x, u, p, xr, ur, y)?;
                jx.fill(0.0);
                ju.fill(0.0);
                for i in 0..3 {
                    jx[i * 5 + i] = 1.0;
                }
                ju[3] = 1.0;
                ju[5 + 4] = 1.0;
                Ok(())
            }
            fn terminal_residual(x: &[f64], _p: &[f64], xr: &[f64], y: &mut [f64]) -> Result<(), DimensionError> {
                for i in 0..3 {
                    y[i] = x[i] - xr[i];
                }
                Ok(())
            }
            fn terminal_residual_jac(x: &[f64], p: &[f64], xr: &[f64], y: &mut [f64], jx: &mut [f64]) -> Result<(), DimensionError> {
                check("terminal_residual_jac", "jx", jx, 9)?;
                Self::terminal_residual(x, p, xr, y)?;
                jx.fill(0.0);
                for i in 0..3 {
                    jx[i * 3 + i] = 1.0;
                }
                Ok(())
            }
            /// h = x0 + u0 (one row, when NH = 1).
            fn constraints(x: &[f64], u: &[f64], _p: &[f64], h: &mut [f64]) -> Result<(), DimensionError> {
                if $nh == 1 {
                    h[0] = x[0] + u[0];
                }
                Ok(())
            }
            fn constraints_jac(x: &[f64], u: &[f64], p: &[f64], h: &mut [f64], jx: &mut [f64], ju: &mut [f64]) -> Result<(), DimensionError> {
                check("constraints_jac", "jx", jx, 3 * $nh)?;
                Self::constraints(x, u, p, h)?;
                jx.fill(0.0);
                ju.fill(0.0);
                if $nh == 1 {
                    jx[0] = 1.0;
                    ju[0] = 1.0;
                }
                Ok(())
            }
            /// [mass * (gravity + u0), x1 at node 1, u1].
            fn command(_x0: &[f64], u0: &[f64], x1: &[f64], p: &[f64], cmd: &mut [f64]) -> Result<(), DimensionError> {
                check("command", "cmd", cmd, 3)?;
                cmd[0] = p[0] * (p[1] + u0[0]);
                cmd[1] = x1[1];
                cmd[2] = u0[1];
                Ok(())
            }
            fn rotor_thrusts(_x: &[f64], u: &[f64], p: &[f64], f: &mut [f64]) -> Result<(), DimensionError> {
                check("rotor_thrusts", "f", f, 2)?;
                f.fill(p[0] * (p[1] + u[0]) / 2.0);
                Ok(())
            }
            /// xref = r[0..3] (the reference position), uref = 0.
            fn reference(r: &[f64], _p: &[f64], xr: &mut [f64], ur: &mut [f64]) -> Result<(), DimensionError> {
                check("reference", "r", r, LINEAR_NREF)?;
                xr.copy_from_slice(r);
                ur.fill(0.0);
                Ok(())
            }
            fn state_from_measurement(meas: &[f64], _p: &[f64], x: &mut [f64]) -> Result<(), DimensionError> {
                check("state_from_measurement", "meas", meas, 3)?;
                x.copy_from_slice(meas);
                Ok(())
            }
            /// The macro's constant bounds (they depend on no parameter).
            fn bounds(_p: &[f64], lbu: &mut [f64], ubu: &mut [f64], lbh: &mut [f64], ubh: &mut [f64]) -> Result<(), DimensionError> {
                check("bounds", "lbu", lbu, 2)?;
                check("bounds", "lbh", lbh, $nh)?;
                let (inputs, rows): ([Bound; 2], [Bound; $nh]) = ($ib, $cb);
                for (i, b) in inputs.iter().enumerate() {
                    (lbu[i], ubu[i]) = (b.lower, b.upper);
                }
                for (i, b) in rows.iter().enumerate() {
                    (lbh[i], ubh[i]) = (b.lower, b.upper);
                }
                Ok(())
            }
        }
    };
}

const FREE: Bound = Bound { lower: f64::NEG_INFINITY, upper: f64::INFINITY };

linear_model!(Linear, "linear", nh = 0, input_bounds = [FREE, FREE], state_bounds = [], constraint_bounds = [], max_substep = 0.05);

linear_model!(
    BoundedLinear,
    "bounded_linear",
    nh = 1,
    input_bounds = [Bound { lower: -1.0, upper: 1.0 }, Bound { lower: -2.0, upper: 2.0 }],
    state_bounds = [(1, Bound { lower: -0.8, upper: 0.8 })],
    constraint_bounds = [Bound { lower: -1.5, upper: 1.5 }],
    max_substep = 0.05
);

/// A flat reference window (the linear models' layout) with every node at `target`.
pub fn reference_window(nodes: usize, target: [f64; 3]) -> Vec<f64> {
    target.repeat(nodes)
}
