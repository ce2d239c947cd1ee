//! The sparsity constants of the residual Jacobians (`Model::RESIDUAL_JX_SPARSITY`,
//! `RESIDUAL_JU_SPARSITY`, `TERMINAL_JX_SPARSITY`), which the Gauss-Newton
//! cost trusts to hold every nonzero, and of the step sensitivities
//! (`STEP_SENS_A_SPARSITY`, `STEP_SENS_B_SPARSITY`), which the sensitivity
//! chain trusts likewise: they are the IR's compressed-column patterns as
//! CasADi wrote them, and at every golden point (CasADi's random points) the
//! generated Jacobians, given NaN-filled buffers, write exactly the entries
//! they list and nothing else, and `step_sens` (which writes every entry)
//! writes zeros outside its patterns.

mod model_support;

use lolnmpc::ir::load_ir;
use lolnmpc::models::{visit_model, Model, ModelVisitor, Sparsity, MODEL_NAMES};
use model_support::{generated, golden};

/// Per entry of the column-major `values` (checked to have `sparsity`'s
/// shape), whether `sparsity` lists it.
fn listed(sparsity: &Sparsity, values: &[f64], label: &str) -> Vec<bool> {
    assert_eq!(values.len(), sparsity.rows * sparsity.cols, "{label}: length");
    let mut listed = vec![false; values.len()];
    for (i, j) in sparsity.nonzeros() {
        listed[j * sparsity.rows + i] = true;
    }
    listed
}

/// `sparsity`'s failures against the `values` one call wrote into NaN-filled buffers.
fn written(sparsity: &Sparsity, values: &[f64], label: &str, failures: &mut Vec<String>) {
    for (index, (value, listed)) in values.iter().zip(listed(sparsity, values, label)).enumerate() {
        if value.is_nan() == listed {
            let what = if listed { "listed but not written" } else { "written but not listed" };
            failures.push(format!("{label}: entry ({}, {}) {what}", index % sparsity.rows, index / sparsity.rows));
        }
    }
}

/// `sparsity`'s failures against the `values` of a function that writes every
/// entry: each entry outside the pattern must be zero.
fn zero_outside(sparsity: &Sparsity, values: &[f64], label: &str, failures: &mut Vec<String>) {
    for (index, (value, listed)) in values.iter().zip(listed(sparsity, values, label)).enumerate() {
        if !listed && *value != 0.0 {
            failures.push(format!("{label}: entry ({}, {}) = {value} outside the pattern", index % sparsity.rows, index / sparsity.rows));
        }
    }
}

struct Constants;

impl ModelVisitor for Constants {
    type Output = Vec<String>;
    fn visit<M: Model>(self) -> Vec<String> {
        let ir = load_ir(&generated(&format!("{}.ir.json", M::NAME))).expect("valid IR");
        let mut failures = Vec::new();
        for (function, output, constant) in [
            ("residual_jac", "jx", M::RESIDUAL_JX_SPARSITY),
            ("residual_jac", "ju", M::RESIDUAL_JU_SPARSITY),
            ("terminal_residual_jac", "jx", M::TERMINAL_JX_SPARSITY),
            ("step_sens", "a", M::STEP_SENS_A_SPARSITY),
            ("step_sens", "b", M::STEP_SENS_B_SPARSITY),
        ] {
            let f = ir.functions.iter().find(|f| f.name == function).expect("function in IR");
            let o = f.outputs.iter().find(|o| o.name == output).expect("output in IR");
            let found = (constant.rows, constant.cols, constant.colind.to_vec(), constant.row.to_vec());
            if found != (o.rows, o.cols, o.colind.clone(), o.row.clone()) {
                failures.push(format!("{}::{function}.{output}: constant {found:?}, IR {:?}", M::NAME, (o.rows, o.cols, &o.colind, &o.row)));
            }
        }
        failures
    }
}

#[test]
fn the_sparsity_constants_are_the_irs_patterns() {
    let failures: Vec<String> = MODEL_NAMES.iter().flat_map(|name| visit_model(name, Constants).expect("registered model")).collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

struct Writes;

impl ModelVisitor for Writes {
    type Output = (Vec<String>, usize);
    fn visit<M: Model>(self) -> (Vec<String>, usize) {
        let (nx, nu, ny, nye) = (M::NX, M::NU, M::NY, M::NYE);
        let (mut failures, mut listed) = (Vec::new(), 0);
        for point in golden(M::NAME).points {
            let g = point.arguments();
            let label = |what: &str| format!("{}::{what} at {}", M::NAME, point.label);
            let (mut y, mut jx, mut ju) = (vec![0.0; ny], vec![f64::NAN; ny * nx], vec![f64::NAN; ny * nu]);
            M::residual_jac(&g.x, &g.u, &g.p, &g.xref, &g.uref, &mut y, &mut jx, &mut ju).expect("sizes");
            written(&M::RESIDUAL_JX_SPARSITY, &jx, &label("residual_jac.jx"), &mut failures);
            written(&M::RESIDUAL_JU_SPARSITY, &ju, &label("residual_jac.ju"), &mut failures);
            let (mut ye, mut jxe) = (vec![0.0; nye], vec![f64::NAN; nye * nx]);
            M::terminal_residual_jac(&g.x, &g.p, &g.xref, &mut ye, &mut jxe).expect("sizes");
            written(&M::TERMINAL_JX_SPARSITY, &jxe, &label("terminal_residual_jac.jx"), &mut failures);
            let (mut x_next, mut a, mut b) = (vec![0.0; nx], vec![f64::NAN; nx * nx], vec![f64::NAN; nx * nu]);
            M::step_sens(&g.x, &g.u, &g.p, g.dt, &mut x_next, &mut a, &mut b).expect("sizes");
            zero_outside(&M::STEP_SENS_A_SPARSITY, &a, &label("step_sens.a"), &mut failures);
            zero_outside(&M::STEP_SENS_B_SPARSITY, &b, &label("step_sens.b"), &mut failures);
            listed += M::RESIDUAL_JX_SPARSITY.row.len() + M::RESIDUAL_JU_SPARSITY.row.len() + M::TERMINAL_JX_SPARSITY.row.len();
            listed += M::STEP_SENS_A_SPARSITY.row.len() + M::STEP_SENS_B_SPARSITY.row.len();
        }
        (failures, listed)
    }
}

#[test]
fn the_generated_jacobians_write_exactly_the_listed_entries() {
    for name in MODEL_NAMES {
        let (failures, listed) = visit_model(name, Writes).expect("registered model");
        assert!(listed > 100, "{name}: only {listed} listed entries checked");
        assert!(failures.is_empty(), "{name}: {} failures, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
    }
}
