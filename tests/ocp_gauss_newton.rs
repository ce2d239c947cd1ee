//! `linearise`'s Gauss-Newton cost, which visits only the residual
//! Jacobians' listed nonzeros, against the dense products written out over
//! every entry of the generated `residual_jac` / `terminal_residual_jac`
//! (zeroed buffers): `Q = c Jx' W Jx`, `S = c Jx' W Ju`, `R = c Ju' W Ju`,
//! `qx = c Jx' W y`, `qu = c Ju' W y` at every stage of every model, around a
//! plan and references through the golden points (CasADi's random points
//! among them). A nonzero missing from the sparsity constants or placed
//! wrongly by the plan changes some product.

mod model_support;

use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use lolnmpc::ocp::{linearise, stage_qp, LineariseWork};
use model_support::golden;

/// Allowed difference, relative to `1 + |entry|` (the sums' order differs).
const TOL: f64 = 1e-12;

/// `sum_i c w_i J(i, a) J(i, b)` and `sum_i c w_i J(i, a) y_i` for the dense
/// column-major `ny x n` `j`, every `(a, b)`.
fn dense(ny: usize, n: usize, j: &[f64], weights: &[f64], c: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let hessian = (0..n * n).map(|ab| (0..ny).map(|i| c * weights[i] * j[(ab % n) * ny + i] * j[(ab / n) * ny + i]).sum()).collect();
    let gradient = (0..n).map(|a| (0..ny).map(|i| c * weights[i] * j[a * ny + i] * y[i]).sum()).collect();
    (hessian, gradient)
}

struct Check;

impl ModelVisitor for Check {
    type Output = Vec<String>;
    fn visit<M: Model>(self) -> Vec<String> {
        let cfg = Nmpc::<M>::new(&NmpcSettings::builder().build().expect("settings")).expect("controller").config().clone();
        let (n, nx, nu, ny, nye) = (cfg.horizon(), cfg.nx, cfg.nu, cfg.ny, cfg.nye);
        let points = golden(M::NAME).points;
        let mut data = stage_qp(&cfg).expect("a stage-wise QP");
        let (mut xbar, mut ubar) = (vec![0.0; (n + 1) * nx], vec![0.0; n * nu]);
        let (mut xref, mut uref) = (vec![0.0; (n + 1) * nx], vec![0.0; (n + 1) * nu]);
        for k in 0..=n {
            let (at, next) = (points[k % points.len()].arguments(), points[(k + 5) % points.len()].arguments());
            xbar[k * nx..(k + 1) * nx].copy_from_slice(&at.x);
            xref[k * nx..(k + 1) * nx].copy_from_slice(&next.x);
            uref[k * nu..(k + 1) * nu].copy_from_slice(&next.u);
            if k < n {
                ubar[k * nu..(k + 1) * nu].copy_from_slice(&at.u);
            }
        }
        linearise::<M>(&cfg, (&xbar, &ubar), &xref, &uref, &mut data, &mut LineariseWork::new(&cfg)).expect("sizes");
        let mut failures = Vec::new();
        let mut compare = |what: String, found: &[f64], wanted: &[f64]| {
            for (i, (f, w)) in found.iter().zip(wanted).enumerate() {
                if (f - w).abs() > TOL * (1.0 + w.abs()) {
                    failures.push(format!("{} {what} entry {i}: {f} vs {w}", M::NAME));
                }
            }
        };
        let nz = nx + nu;
        for k in 0..n {
            let (x, u, p) = (&xbar[k * nx..(k + 1) * nx], &ubar[k * nu..(k + 1) * nu], cfg.stage_params(k));
            let (mut y, mut jx, mut ju) = (vec![0.0; ny], vec![0.0; ny * nx], vec![0.0; ny * nu]);
            M::residual_jac(x, u, p, &xref[k * nx..(k + 1) * nx], &uref[k * nu..(k + 1) * nu], &mut y, &mut jx, &mut ju).expect("sizes");
            // [Jx Ju] is column-major: Ju's columns follow Jx's.
            let j: Vec<f64> = jx.iter().chain(&ju).copied().collect();
            let (h, g) = dense(ny, nz, &j, &cfg.stage_weights, cfg.stage_cost_scale[k], &y);
            let h = &h;
            let block = |rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| cols.flat_map(|b| rows.clone().map(move |a| h[b * nz + a])).collect::<Vec<f64>>();
            compare(format!("Q_{k}"), data.q_k(k), &block(0..nx, 0..nx));
            compare(format!("S_{k}"), data.s_k(k), &block(0..nx, nx..nz));
            compare(format!("R_{k}"), data.r_k(k), &block(nx..nz, nx..nz));
            compare(format!("qx_{k}"), data.qx_k(k), &g[..nx]);
            compare(format!("qu_{k}"), data.qu_k(k), &g[nx..]);
        }
        let (mut y, mut jx) = (vec![0.0; nye], vec![0.0; nye * nx]);
        M::terminal_residual_jac(&xbar[n * nx..], cfg.stage_params(n), &xref[n * nx..], &mut y, &mut jx).expect("sizes");
        let (h, g) = dense(nye, nx, &jx, &cfg.terminal_weights, 1.0, &y);
        compare(format!("Q_{n}"), data.q_k(n), &h);
        compare(format!("qx_{n}"), data.qx_k(n), &g);
        assert!(data.q_k(n).iter().filter(|v| **v != 0.0).count() > nx, "{}: terminal Q nearly empty", M::NAME);
        failures
    }
}

#[test]
fn the_cost_blocks_equal_the_dense_products() {
    for name in MODEL_NAMES {
        let failures = visit_model(name, Check).expect("registered model");
        assert!(failures.is_empty(), "{name}: {} failures, first ones:\n{}", failures.len(), failures[..failures.len().min(20)].join("\n"));
    }
}
