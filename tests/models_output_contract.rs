//! The output-writing contract of `ir::Signature::writes_zeros`: with every
//! output buffer pre-filled with NaN, a function that writes zeros leaves no
//! NaN, and one that does not (the residual and constraint Jacobians) writes
//! exactly the structural nonzeros its IR declares and nothing else.

mod model_support;

use lolnmpc::ir::{load_ir, FunctionIr, SIGNATURES};
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use model_support::{generated, golden};

/// Checks the written entries of each output of `function` (buffers NaN-filled before the call).
fn check(function: &FunctionIr, outputs: &[&[f64]], failures: &mut Vec<String>, model: &str) {
    let signature = SIGNATURES.iter().find(|s| s.name == function.name).expect("signature");
    for (ir, values) in function.outputs.iter().zip(outputs) {
        assert_eq!(ir.dense_len(), values.len(), "{model}::{}.{}: length", function.name, ir.name);
        let mut declared = vec![signature.writes_zeros; values.len()];
        for index in ir.dense_indices() {
            declared[index] = true;
        }
        for (index, (value, written)) in values.iter().zip(&declared).enumerate() {
            if value.is_nan() == *written {
                let what = if *written { "not written" } else { "written outside the sparsity pattern" };
                failures.push(format!("{model}::{}.{}[{index}]: {what}", function.name, ir.name));
            }
        }
    }
}

struct Contract;

impl ModelVisitor for Contract {
    type Output = (Vec<String>, usize);

    fn visit<M: Model>(self) -> (Vec<String>, usize) {
        let ir = load_ir(&generated(&format!("{}.ir.json", M::NAME))).expect("valid IR");
        let function = |name: &str| ir.functions.iter().find(|f| f.name == name).expect("function in IR");
        let point = &golden(M::NAME).points[0];
        let g = point.arguments();
        let (x, u, p, xref, uref) = (&g.x, &g.u, &g.p, &g.xref, &g.uref);
        let (nx, nu, ny, nye, nh) = (M::NX, M::NU, M::NY, M::NYE, M::NH);
        let nan = |n: usize| vec![f64::NAN; n];
        let mut failures = Vec::new();

        let (mut x_next, mut a, mut b) = (nan(nx), nan(nx * nx), nan(nx * nu));
        M::step_sens(x, u, p, g.dt, &mut x_next, &mut a, &mut b).unwrap();
        check(function("step_sens"), &[&x_next, &a, &b], &mut failures, M::NAME);

        let (mut y, mut jx, mut ju) = (nan(ny), nan(ny * nx), nan(ny * nu));
        M::residual_jac(x, u, p, xref, uref, &mut y, &mut jx, &mut ju).unwrap();
        check(function("residual_jac"), &[&y, &jx, &ju], &mut failures, M::NAME);

        let (mut ye, mut jxe) = (nan(nye), nan(nye * nx));
        M::terminal_residual_jac(x, p, xref, &mut ye, &mut jxe).unwrap();
        check(function("terminal_residual_jac"), &[&ye, &jxe], &mut failures, M::NAME);

        let (mut h, mut hx, mut hu) = (nan(nh), nan(nh * nx), nan(nh * nu));
        M::constraints_jac(x, u, p, &mut h, &mut hx, &mut hu).unwrap();
        check(function("constraints_jac"), &[&h, &hx, &hu], &mut failures, M::NAME);

        let checked = x_next.len() + a.len() + b.len() + y.len() + jx.len() + ju.len() + ye.len() + jxe.len() + h.len() + hx.len() + hu.len();
        (failures, checked)
    }
}

#[test]
fn functions_write_exactly_the_entries_their_contract_says() {
    assert!(SIGNATURES.iter().any(|s| !s.writes_zeros), "no function writes only its nonzeros: this test checks nothing");
    let mut failures = Vec::new();
    for name in MODEL_NAMES {
        let (model_failures, checked) = visit_model(name, Contract).expect("registered model");
        assert!(checked > 100, "{name}: only {checked} entries checked");
        failures.extend(model_failures);
    }
    assert!(failures.is_empty(), "{} entries break the contract, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
}
