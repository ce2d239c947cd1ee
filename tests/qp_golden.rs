//! The assembled QP against CasADi: `generated/qp_golden.json`, written by
//! `python -m lolnmpc_codegen.qp_reference` (codegen/), holds the fully
//! condensed Hessian, gradient and constraint rows for N = 3 at seeded
//! linearisation points, built from the model declarations alone. The Rust
//! side linearises with the generated functions into the stage-wise QP and
//! condenses it with `QpAssembler`; everything must agree to 1e-9 (relative
//! to the entry).

use std::path::Path;

use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;
use lolnmpc::ocp::{linearise, stage_qp, LineariseWork, QpFormulation};
use lolnmpc::qp::condensing::QpAssembler;
use serde_json::Value;

const TOL: f64 = 1e-9;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn close(what: &str, a: f64, b: f64) {
    assert!((a - b).abs() <= TOL * (1.0 + b.abs()), "{what}: rust {a} vs casadi {b}");
}

fn check<M: Model>(case: &Value, grid: Vec<f64>) {
    let n = grid.len();
    let (nx, nu) = (M::NX, M::NU);
    let settings = NmpcSettings::builder().intervals(grid).formulation(QpFormulation::FullCondensing).build().unwrap();
    let cfg = Nmpc::<M>::new(&settings).unwrap().config().clone();
    let mut data = stage_qp(&cfg).unwrap();
    let (xbar, ubar) = (floats(&case["xbar"]), floats(&case["ubar"]));
    let xm = floats(&case["x_measured"]);
    for i in 0..nx {
        data.x0[i] = xm[i] - xbar[i];
    }
    let xref = floats(&case["xref"]);
    let mut uref = vec![0.0; (n + 1) * nu];
    uref[..n * nu].copy_from_slice(&floats(&case["uref"])[..n * nu]);
    linearise::<M>(&cfg, (&xbar, &ubar[..n * nu]), &xref, &uref, &mut data, &mut LineariseWork::new(&cfg)).unwrap();
    let mut assembler = QpAssembler::new(&data, QpFormulation::FullCondensing);
    let mut qp = assembler.problem();
    assembler.assemble(&data, &mut qp);

    let nv = n * nu;
    let label = format!("{} seed {}", M::NAME, case["seed"]);
    let (h, g) = (floats(&case["hessian"]), floats(&case["gradient"]));
    assert_eq!((h.len(), g.len()), (nv * nv, nv), "{label}: golden sizes");
    let mut dense = vec![0.0; nv * nv];
    for j in 0..nv {
        for t in qp.p.colptr[j]..qp.p.colptr[j + 1] {
            let i = qp.p.rowval[t];
            dense[j * nv + i] = qp.p_values[t];
            dense[i * nv + j] = qp.p_values[t];
        }
    }
    for (t, (a, b)) in dense.iter().zip(&h).enumerate() {
        close(&format!("{label}: H({}, {})", t % nv, t / nv), *a, *b);
    }
    for i in 0..nv {
        close(&format!("{label}: g[{i}]"), qp.q[i], g[i]);
    }
    // Every bounded state and path row is two-sided: an equality row `a du - t = -offset`.
    let rows = case["rows"].as_array().unwrap();
    assert_eq!(qp.n_eq, rows.len(), "{label}: number of constraint rows");
    let mut coef = vec![vec![0.0; nv]; qp.n_eq];
    for j in 0..nv {
        for t in qp.a.colptr[j]..qp.a.colptr[j + 1] {
            if qp.a.rowval[t] < qp.n_eq {
                coef[qp.a.rowval[t]][j] = qp.a_values[t];
            }
        }
    }
    for (r, row) in rows.iter().enumerate() {
        close(&format!("{label}: row {r} offset"), -qp.b[r], row["offset"].as_f64().unwrap());
        for (j, c) in floats(&row["coef"]).iter().enumerate() {
            close(&format!("{label}: row {r} coef {j}"), coef[r][j], *c);
        }
    }
}

#[test]
fn the_condensed_qp_matches_casadi() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/qp_golden.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}; run `python -m lolnmpc_codegen.qp_reference` in codegen/", path.display()));
    let doc: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(doc["schema_version"], 1, "{}: schema_version", path.display());
    let grid = floats(&doc["grid"]);
    let mut seen = [0, 0];
    for case in doc["cases"].as_array().unwrap() {
        match case["model"].as_str().unwrap() {
            "standard" => {
                check::<Standard>(case, grid.clone());
                seen[0] += 1;
            }
            "lol" => {
                check::<Lol>(case, grid.clone());
                seen[1] += 1;
            }
            other => panic!("{}: unexpected model `{other}`", path.display()),
        }
    }
    assert!(seen[0] >= 1 && seen[1] >= 1, "cases per model: {seen:?}");
}
