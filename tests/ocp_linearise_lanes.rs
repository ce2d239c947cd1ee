//! `linearise` integrates the intervals four at a time (`step_sens_x4`,
//! intervals spread over the lanes by substep count). Its dynamics must be
//! those of the one-point recursion, written here from the scalar
//! `step_sens` and plain matrix products: `x` chained through the substeps,
//! `A <- A1 A`, `B <- A1 B + B1`, gap `c_k = x_end - xbar_{k+1}`. The gaps
//! are bit-identical (no product is involved); `A`, `B` agree to rounding
//! (the runtime's products use other kernels). Every model, the paper's grid
//! (lol: 40 substeps on 20 intervals) and an uneven grid whose last calls
//! leave lanes idle.

mod model_support;

use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use lolnmpc::ocp::{linearise, stage_qp, LineariseWork, OcpConfig};
use lolnmpc::qp::OcpQp;
use model_support::golden;

/// Allowed difference of `A`, `B` entries, relative to `1 + |entry|`.
const TOL: f64 = 1e-10;

/// `A_k`, `B_k` (column-major) and `c_k` of every interval.
struct Dynamics {
    a: Vec<f64>,
    b: Vec<f64>,
    gap: Vec<f64>,
}

/// `out = m (r x k) * n (k x c)`, column-major, in plain loops.
fn matmul(r: usize, k: usize, c: usize, m: &[f64], n: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; r * c];
    for j in 0..c {
        for t in 0..k {
            for i in 0..r {
                out[j * r + i] += m[t * r + i] * n[j * k + t];
            }
        }
    }
    out
}

/// A plan: states `(N+1) x NX`, inputs `N x NU`.
struct Plan {
    xbar: Vec<f64>,
    ubar: Vec<f64>,
}

/// The one-point recursion over every interval of `cfg` around `data`'s plan.
fn reference<M: Model>(cfg: &OcpConfig, data: &Plan) -> Dynamics {
    let (nx, nu) = (cfg.nx, cfg.nu);
    let mut dynamics = Dynamics { a: Vec::new(), b: Vec::new(), gap: Vec::new() };
    for k in 0..cfg.horizon() {
        let steps = cfg.substeps[k];
        let h = cfg.grid.intervals()[k] / steps as f64;
        let (u, p) = (&data.ubar[k * nu..(k + 1) * nu], cfg.stage_params(k));
        let mut x = data.xbar[k * nx..(k + 1) * nx].to_vec();
        let (mut a, mut b) = (vec![0.0; nx * nx], vec![0.0; nx * nu]);
        let (mut x_next, mut a1, mut b1) = (vec![0.0; nx], vec![0.0; nx * nx], vec![0.0; nx * nu]);
        for j in 0..steps {
            M::step_sens(&x, u, p, h, &mut x_next, &mut a1, &mut b1).expect("sizes");
            if j == 0 {
                (a, b) = (a1.clone(), b1.clone());
            } else {
                b = matmul(nx, nx, nu, &a1, &b).iter().zip(&b1).map(|(t, b1)| t + b1).collect();
                a = matmul(nx, nx, nx, &a1, &a);
            }
            x.clone_from(&x_next);
        }
        dynamics.a.extend(a);
        dynamics.b.extend(b);
        dynamics.gap.extend(x.iter().zip(&data.xbar[(k + 1) * nx..(k + 2) * nx]).map(|(f, xn)| f - xn));
    }
    dynamics
}

/// The controller's configuration on `grid` (the paper's if `None`).
fn config<M: Model>(grid: Option<Vec<f64>>) -> OcpConfig {
    let settings = match grid {
        Some(grid) => NmpcSettings::builder().intervals(grid).build(),
        None => NmpcSettings::builder().build(),
    };
    Nmpc::<M>::new(&settings.expect("settings")).expect("controller").config().clone()
}

/// A plan through the model's golden points (node `k` at point `k`, cycled).
fn plan<M: Model>(cfg: &OcpConfig) -> Plan {
    let points = golden(M::NAME).points;
    let (nx, nu, n) = (cfg.nx, cfg.nu, cfg.horizon());
    let mut data = Plan { xbar: vec![0.0; (n + 1) * nx], ubar: vec![0.0; n * nu] };
    for k in 0..=cfg.horizon() {
        let args = points[k % points.len()].arguments();
        data.xbar[k * nx..(k + 1) * nx].copy_from_slice(&args.x);
        if k < cfg.horizon() {
            data.ubar[k * nu..(k + 1) * nu].copy_from_slice(&args.u);
        }
    }
    data
}

struct Check(Option<Vec<f64>>);

impl ModelVisitor for Check {
    type Output = usize;
    fn visit<M: Model>(self) -> usize {
        let cfg = config::<M>(self.0);
        let (n, nx, nu) = (cfg.horizon(), cfg.nx, cfg.nu);
        let data = plan::<M>(&cfg);
        let xref = data.xbar.clone();
        let uref = vec![0.0; (n + 1) * nu];
        let mut qp: OcpQp = stage_qp(&cfg).expect("a stage-wise QP");
        linearise::<M>(&cfg, (&data.xbar, &data.ubar), &xref, &uref, &mut qp, &mut LineariseWork::new(&cfg)).expect("sizes");
        let expected = reference::<M>(&cfg, &data);
        let label = format!("{} on {:?} (substeps {:?})", M::NAME, cfg.grid.intervals(), cfg.substeps);
        let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        for k in 0..n {
            let gap = k * nx..(k + 1) * nx;
            assert_eq!(bits(&qp.c[gap.clone()]), bits(&expected.gap[gap]), "{label}: gap {k}");
        }
        for (what, found, wanted, block) in [("A", &qp.a, &expected.a, nx * nx), ("B", &qp.b, &expected.b, nx * nu)] {
            assert_eq!(found.len(), wanted.len());
            for (i, (f, w)) in found.iter().zip(wanted).enumerate() {
                assert!((f - w).abs() <= TOL * (1.0 + w.abs()), "{label}: {what}_{} entry {}: {f} vs {w}", i / block, i % block);
            }
        }
        cfg.substeps.iter().sum()
    }
}

#[test]
fn the_batched_dynamics_equal_the_one_point_recursion() {
    // Lol's 0.02 s substeps on this grid: 1, 5, 2, 4, 3, 1, 8, 1, 1 (26 on 4 lanes, 8 calls).
    let uneven = vec![0.02, 0.1, 0.03, 0.08, 0.05, 0.02, 0.16, 0.01, 0.02];
    for name in MODEL_NAMES {
        let paper = visit_model(name, Check(None)).expect("a model");
        let other = visit_model(name, Check(Some(uneven.clone()))).expect("a model");
        println!("{name}: {paper} substeps on the paper grid, {other} on the uneven grid");
        assert!(paper >= 20 && other >= 9);
    }
}

#[test]
fn work_built_for_another_horizon_or_model_is_an_error() {
    use lolnmpc::models::lol::Lol;
    let cfg = config::<Lol>(None);
    let other = config::<Lol>(Some(vec![0.02; 7]));
    let data = plan::<Lol>(&cfg);
    let mut qp = stage_qp(&cfg).expect("a stage-wise QP");
    let point = (data.xbar.as_slice(), data.ubar.as_slice());
    let (xref, uref) = (data.xbar.clone(), vec![0.0; (cfg.horizon() + 1) * cfg.nu]);
    let error = linearise::<Lol>(&cfg, point, &xref, &uref, &mut qp, &mut LineariseWork::new(&other)).expect_err("a mismatch");
    assert_eq!((error.argument, error.expected, error.found), ("work", 7, 20), "{error}");
    // The same horizon, another model's dimensions.
    use lolnmpc::models::standard::Standard;
    let error = linearise::<Lol>(&cfg, point, &xref, &uref, &mut qp, &mut LineariseWork::new(&config::<Standard>(None))).expect_err("a mismatch");
    assert_eq!((error.argument, error.expected, error.found), ("work", 4 * Standard::NX, 4 * Lol::NX), "{error}");
    // A plan of the wrong length.
    let error = linearise::<Lol>(&cfg, (&data.xbar[1..], &data.ubar), &xref, &uref, &mut qp, &mut LineariseWork::new(&cfg)).expect_err("a mismatch");
    assert_eq!((error.argument, error.expected, error.found), ("xbar", data.xbar.len(), data.xbar.len() - 1), "{error}");
}
