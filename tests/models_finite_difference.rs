//! The analytic sensitivities of every model agree with central finite
//! differences of the corresponding value functions: `a`, `b` of
//! `step_sens` against `step`, `jx`, `ju` of `residual_jac`,
//! `terminal_residual_jac` and `constraints_jac` against their values.
//! The evaluation points are the golden points' arguments.

mod model_support;

use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use model_support::golden;

/// Relative step of the central differences (times `max(1, |z|)`).
const STEP: f64 = 1e-6;
/// Allowed truncation error, relative to `1 + |analytic|` (central
/// differences are `O(h^2)`, here ~1e-12 times the third derivative).
const TOLERANCE: f64 = 1e-6;
/// Allowed rounding error, in units of `eps * |f| / h`: the function values
/// carry the rounding of thousands of operations (the random golden points
/// reach |x_next| ~ 1e5, where rounding dominates the difference quotient).
const ROUNDING: f64 = 100.0;

/// A Jacobian (rows x cols, column-major) by central differences, with the
/// rounding-error scale `eps * max(1, |f(z +- h)|) / h` of every entry.
struct FiniteDifference {
    jacobian: Vec<f64>,
    rounding: Vec<f64>,
}

fn central_difference(z: &[f64], rows: usize, f: impl Fn(&[f64], &mut [f64])) -> FiniteDifference {
    let mut jacobian = vec![0.0; rows * z.len()];
    let mut rounding = vec![0.0; rows * z.len()];
    let (mut plus, mut minus) = (vec![0.0; rows], vec![0.0; rows]);
    for j in 0..z.len() {
        let h = STEP * z[j].abs().max(1.0);
        let mut shifted = z.to_vec();
        shifted[j] = z[j] + h;
        f(&shifted, &mut plus);
        shifted[j] = z[j] - h;
        f(&shifted, &mut minus);
        for i in 0..rows {
            jacobian[j * rows + i] = (plus[i] - minus[i]) / (2.0 * h);
            rounding[j * rows + i] = f64::EPSILON * plus[i].abs().max(minus[i].abs()).max(1.0) / h;
        }
    }
    FiniteDifference { jacobian, rounding }
}

/// Records every entry where `analytic` and `fd` disagree beyond truncation
/// plus rounding; returns the largest `|fd - analytic| / (1 + |analytic|)`.
fn compare(what: &str, analytic: &[f64], fd: &FiniteDifference, rows: usize, failures: &mut Vec<String>) -> f64 {
    assert_eq!(analytic.len(), fd.jacobian.len(), "{what}: sizes");
    let mut largest = 0.0_f64;
    for (k, (&a, &d)) in analytic.iter().zip(&fd.jacobian).enumerate() {
        let difference = (a - d).abs();
        largest = largest.max(difference / (1.0 + a.abs()));
        let allowed = TOLERANCE * (1.0 + a.abs()) + ROUNDING * fd.rounding[k];
        if difference > allowed || !difference.is_finite() {
            failures.push(format!(
                "{what}[{}, {}]: analytic {a:e}, finite difference {d:e}, allowed difference {allowed:e}",
                k % rows,
                k / rows
            ));
        }
    }
    largest
}

struct FiniteDifferenceCheck;

impl ModelVisitor for FiniteDifferenceCheck {
    type Output = (Vec<String>, f64);

    fn visit<M: Model>(self) -> (Vec<String>, f64) {
        let (nx, nu, ny, nye, nh) = (M::NX, M::NU, M::NY, M::NYE, M::NH);
        let mut failures = Vec::new();
        let mut largest = 0.0_f64;
        for point in golden(M::NAME).points {
            let g = point.arguments();
            let at = |what: &str| format!("{}::{what} at `{}`", M::NAME, point.label);
            let (x, u, p, dt) = (&g.x, &g.u, &g.p, g.dt);

            let (mut x_next, mut a, mut b) = (vec![0.0; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
            M::step_sens(x, u, p, dt, &mut x_next, &mut a, &mut b).unwrap();
            let mut stepped = vec![0.0; nx];
            M::step(x, u, p, dt, &mut stepped).unwrap();
            assert_eq!(x_next, stepped, "{}: step_sens.x_next equals step", at("step_sens"));
            let fd_a = central_difference(x, nx, |x, out| M::step(x, u, p, dt, out).unwrap());
            let fd_b = central_difference(u, nx, |u, out| M::step(x, u, p, dt, out).unwrap());
            largest = largest.max(compare(&at("step_sens.a"), &a, &fd_a, nx, &mut failures));
            largest = largest.max(compare(&at("step_sens.b"), &b, &fd_b, nx, &mut failures));

            let (xref, uref) = (&g.xref, &g.uref);
            let (mut y, mut jx, mut ju) = (vec![0.0; ny], vec![0.0; ny * nx], vec![0.0; ny * nu]);
            M::residual_jac(x, u, p, xref, uref, &mut y, &mut jx, &mut ju).unwrap();
            let fd_x = central_difference(x, ny, |x, out| M::residual(x, u, p, xref, uref, out).unwrap());
            let fd_u = central_difference(u, ny, |u, out| M::residual(x, u, p, xref, uref, out).unwrap());
            largest = largest.max(compare(&at("residual_jac.jx"), &jx, &fd_x, ny, &mut failures));
            largest = largest.max(compare(&at("residual_jac.ju"), &ju, &fd_u, ny, &mut failures));

            let (mut ye, mut jxe) = (vec![0.0; nye], vec![0.0; nye * nx]);
            M::terminal_residual_jac(x, p, xref, &mut ye, &mut jxe).unwrap();
            let fd_xe = central_difference(x, nye, |x, out| M::terminal_residual(x, p, xref, out).unwrap());
            largest = largest.max(compare(&at("terminal_residual_jac.jx"), &jxe, &fd_xe, nye, &mut failures));

            let (mut h, mut hx, mut hu) = (vec![0.0; nh], vec![0.0; nh * nx], vec![0.0; nh * nu]);
            M::constraints_jac(x, u, p, &mut h, &mut hx, &mut hu).unwrap();
            let fd_hx = central_difference(x, nh, |x, out| M::constraints(x, u, p, out).unwrap());
            let fd_hu = central_difference(u, nh, |u, out| M::constraints(x, u, p, out).unwrap());
            largest = largest.max(compare(&at("constraints_jac.jx"), &hx, &fd_hx, nh, &mut failures));
            largest = largest.max(compare(&at("constraints_jac.ju"), &hu, &fd_hu, nh, &mut failures));
        }
        (failures, largest)
    }
}

#[test]
fn sensitivities_agree_with_central_finite_differences() {
    assert!(!MODEL_NAMES.is_empty(), "no generated models");
    let mut failures = Vec::new();
    for name in MODEL_NAMES {
        let (model_failures, largest) = visit_model(name, FiniteDifferenceCheck).expect("registered model");
        println!("{name}: largest |fd - analytic| / (1 + |analytic|) = {largest:e} (allowed {TOLERANCE:e} plus {ROUNDING} eps |f| / h)");
        failures.extend(model_failures);
    }
    assert!(failures.is_empty(), "{} disagreements, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
}
