//! The Riccati interior-point solver on textbook OCP QPs, each checked against
//! an independent source: the discrete Riccati solution of finite-horizon LQR
//! (computed here with nalgebra), and the KKT conditions of constrained
//! problems evaluated here from the problem data and the returned multipliers.

use lolnmpc::qp::{OcpQp, OcpQpSolver, QpStatus, RiccatiSolver, SolverSettings, Start};
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator (64-bit LCG), values in `[-1, 1)`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// A random stable-ish OCP: `A = I + 0.1 G`, dense `B`, SPD `[Q S; S' R]`, random linear terms.
fn random_qp(seed: u64, n: usize, nx: usize, nu: usize, ng: &[usize]) -> OcpQp {
    random_boxed_qp(seed, n, nx, nu, &vec![Vec::new(); n + 1], ng)
}

/// [`random_qp`] with box bounds on the entries `boxes[k]` of `[u_k; x_k]` (unbounded).
fn random_boxed_qp(
    seed: u64,
    n: usize,
    nx: usize,
    nu: usize,
    boxes: &[Vec<usize>],
    ng: &[usize],
) -> OcpQp {
    let mut g = Lcg(seed);
    let mut qp = OcpQp::with_boxes(n, nx, nu, boxes, ng).unwrap();
    for k in 0..n {
        for j in 0..nx {
            for i in 0..nx {
                qp.a[k * nx * nx + j * nx + i] = f64::from(u8::from(i == j)) + 0.1 * g.next();
            }
        }
        qp.b.iter_mut()
            .skip(k * nx * nu)
            .take(nx * nu)
            .for_each(|v| *v = g.next());
        qp.c.iter_mut()
            .skip(k * nx)
            .take(nx)
            .for_each(|v| *v = 0.1 * g.next());
    }
    for k in 0..=n {
        let nw = if k < n { nx + nu } else { nx };
        let l = DMatrix::from_fn(nw, nw, |_, _| g.next());
        let h = &l * l.transpose() + DMatrix::identity(nw, nw) * 0.5;
        for j in 0..nx {
            for i in 0..nx {
                qp.q[k * nx * nx + j * nx + i] = h[(i, j)];
            }
            qp.qx[k * nx + j] = g.next();
        }
        if k < n {
            for j in 0..nu {
                for i in 0..nx {
                    qp.s[k * nx * nu + j * nx + i] = h[(i, nx + j)];
                }
                for i in 0..nu {
                    qp.r[k * nu * nu + j * nu + i] = h[(nx + i, nx + j)];
                }
                qp.qu[k * nu + j] = g.next();
            }
        }
    }
    qp.x0.iter_mut().for_each(|v| *v = g.next());
    qp
}

fn settings() -> SolverSettings {
    SolverSettings {
        tol_feas: 1e-9,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        ..SolverSettings::default()
    }
}

/// Infinity norms of the KKT residuals of `(x, u, pi, lam_l, lam_u)` for `qp`,
/// evaluated from the data: stationarity, dynamics, bounds, complementarity and
/// the sign of the multipliers.
fn kkt_residual(qp: &OcpQp, s: &RiccatiSolver) -> f64 {
    let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
    let (x, u, pi) = (s.states(), s.inputs(), s.dynamics_multipliers());
    let (laml, lamu) = s.row_multipliers();
    let (bl, bu) = s.box_multipliers();
    let mat = |v: &[f64], r: usize, c: usize| DMatrix::from_column_slice(r, c, v);
    let vec = |v: &[f64]| DVector::from_column_slice(v);
    let mut worst = 0.0f64;
    let mut upd = |v: f64| worst = worst.max(v.abs());
    for (xi, x0i) in x[..nx].iter().zip(&qp.x0) {
        upd(xi - x0i);
    }
    for k in 0..=n {
        let (o, ng) = (qp.row_offset(k), qp.ng(k));
        let xk = vec(&x[k * nx..(k + 1) * nx]);
        let cx = mat(qp.cx_k(k), ng, nx);
        let lam = vec(&laml[o..o + ng]) - vec(&lamu[o..o + ng]);
        let mut cw = &cx * &xk;
        let mut stat_u = DVector::<f64>::zeros(nu);
        let mut rx = mat(&qp.q[k * nx * nx..(k + 1) * nx * nx], nx, nx) * &xk
            + vec(&qp.qx[k * nx..(k + 1) * nx])
            - cx.transpose() * &lam;
        if k > 0 {
            rx -= vec(&pi[(k - 1) * nx..k * nx]);
        }
        if k < n {
            let uk = vec(&u[k * nu..(k + 1) * nu]);
            let (a, b) = (
                mat(&qp.a[k * nx * nx..(k + 1) * nx * nx], nx, nx),
                mat(&qp.b[k * nx * nu..(k + 1) * nx * nu], nx, nu),
            );
            let sm = mat(&qp.s[k * nx * nu..(k + 1) * nx * nu], nx, nu);
            let cu = mat(qp.cu_k(k), ng, nu);
            let pik = vec(&pi[k * nx..(k + 1) * nx]);
            cw += &cu * &uk;
            rx += &sm * &uk + a.transpose() * &pik;
            let ru = mat(&qp.r[k * nu * nu..(k + 1) * nu * nu], nu, nu) * &uk
                + sm.transpose() * &xk
                + vec(&qp.qu[k * nu..(k + 1) * nu])
                + b.transpose() * &pik
                - cu.transpose() * &lam;
            stat_u = ru;
            let gap = a * &xk + b * &uk + vec(&qp.c[k * nx..(k + 1) * nx])
                - vec(&x[(k + 1) * nx..(k + 2) * nx]);
            gap.iter().for_each(|v| upd(*v));
        }
        // Box bounds: feasibility, signs, complementarity, and their multipliers in stationarity.
        let mut ru_box = DVector::<f64>::zeros(nu);
        for (t, &i) in qp.box_index(k).iter().enumerate() {
            let c = qp.box_offset(k) + t;
            let (lo, hi, l, h) = (qp.box_lower[c], qp.box_upper[c], bl[c], bu[c]);
            let w = if i < nu {
                u[k * nu + i]
            } else {
                x[k * nx + i - nu]
            };
            if i < nu {
                ru_box[i] -= l - h;
            } else {
                rx[i - nu] -= l - h;
            }
            upd((lo - w).max(0.0));
            upd((w - hi).max(0.0));
            upd(l.min(0.0));
            upd(h.min(0.0));
            if lo.is_finite() {
                upd(l * (w - lo));
            }
            if hi.is_finite() {
                upd(h * (hi - w));
            }
        }
        if k < n {
            // The input part of stationarity, with the box multipliers.
            for j in 0..nu {
                upd(stat_u[j] + ru_box[j]);
            }
        }
        if k > 0 {
            rx.iter().for_each(|v| upd(*v));
        }
        for i in 0..ng {
            let (lo, hi, l, h) = (qp.lower[o + i], qp.upper[o + i], laml[o + i], lamu[o + i]);
            upd((lo - cw[i]).max(0.0));
            upd((cw[i] - hi).max(0.0));
            upd(l.min(0.0));
            upd(h.min(0.0));
            if lo.is_finite() {
                upd(l * (cw[i] - lo));
            }
            if hi.is_finite() {
                upd(h * (hi - cw[i]));
            }
        }
    }
    worst
}

/// Box bounds `|u_k| <= umax` on every input and `|x_k[0]| <= xmax` at nodes `1..=N`.
fn boxed(seed: u64, n: usize, nx: usize, nu: usize, umax: f64, xmax: f64) -> OcpQp {
    let ng: Vec<usize> = (0..=n)
        .map(|k| {
            if k == 0 {
                nu
            } else if k < n {
                nu + 1
            } else {
                1
            }
        })
        .collect();
    let mut qp = random_qp(seed, n, nx, nu, &ng);
    // A small initial state and small gaps keep the bound sets feasible.
    qp.x0.iter_mut().for_each(|v| *v *= 0.2);
    qp.c.iter_mut().for_each(|v| *v *= 0.1);
    for k in 0..=n {
        let o = qp.row_offset(k);
        let ng = qp.ng(k);
        if k < n {
            for j in 0..nu {
                qp.cu_k_mut(k)[j * ng + j] = 1.0;
                qp.lower[o + j] = -umax;
                qp.upper[o + j] = umax;
            }
        }
        if k > 0 {
            let i = ng - 1;
            qp.cx_k_mut(k)[i] = 1.0;
            qp.lower[o + i] = -xmax;
            qp.upper[o + i] = xmax;
        }
    }
    qp
}

/// Time-varying finite-horizon LQR by the textbook recursion
/// `K_k = (R + B'PB)^-1 (S' + B'PA)`, `P_k = Q + A'PA - K'(R + B'PB)K`, with
/// the affine terms of the dynamics and cost; returns the optimal `u_0`.
fn lqr_first_input(qp: &OcpQp) -> DVector<f64> {
    let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
    let mat = |v: &[f64], r: usize, c: usize| DMatrix::from_column_slice(r, c, v);
    let mut p = mat(&qp.q[n * nx * nx..], nx, nx);
    let mut pl = DVector::from_column_slice(&qp.qx[n * nx..]);
    let mut gain = (DMatrix::zeros(nu, nx), DVector::zeros(nu));
    for k in (0..n).rev() {
        let a = mat(&qp.a[k * nx * nx..(k + 1) * nx * nx], nx, nx);
        let b = mat(&qp.b[k * nx * nu..(k + 1) * nx * nu], nx, nu);
        let s = mat(&qp.s[k * nx * nu..(k + 1) * nx * nu], nx, nu);
        let c = DVector::from_column_slice(&qp.c[k * nx..(k + 1) * nx]);
        let h = mat(&qp.r[k * nu * nu..(k + 1) * nu * nu], nu, nu) + b.transpose() * &p * &b;
        let hinv = h.clone().try_inverse().unwrap();
        let g = s.transpose() + b.transpose() * &p * &a;
        let t = &p * &c + &pl;
        let gl = DVector::from_column_slice(&qp.qu[k * nu..(k + 1) * nu]) + b.transpose() * &t;
        let kk = &hinv * &g;
        let kf = &hinv * &gl;
        pl = DVector::from_column_slice(&qp.qx[k * nx..(k + 1) * nx]) + a.transpose() * &t
            - g.transpose() * &kf;
        p = mat(&qp.q[k * nx * nx..(k + 1) * nx * nx], nx, nx) + a.transpose() * &p * &a
            - g.transpose() * &kk;
        gain = (kk, kf);
    }
    -(&gain.0 * DVector::from_column_slice(&qp.x0)) - gain.1
}

#[test]
fn unconstrained_lqr_matches_the_discrete_riccati_solution() {
    for seed in 1..6 {
        let (n, nx, nu) = (15, 5, 2);
        let qp = random_qp(seed, n, nx, nu, &vec![0; n + 1]);
        let mut s = RiccatiSolver::new(&qp, &settings());
        let out = s.solve(&qp, Start::Warm).status;
        assert_eq!(out, QpStatus::Solved, "seed {seed}");
        let u0 = lqr_first_input(&qp);
        for j in 0..nu {
            assert!(
                (s.inputs()[j] - u0[j]).abs() < 1e-8 * (1.0 + u0[j].abs()),
                "seed {seed}: u0[{j}] {} vs {}",
                s.inputs()[j],
                u0[j]
            );
        }
        assert!(kkt_residual(&qp, &s) < 1e-8, "seed {seed}");
    }
}

#[test]
fn random_boxed_qps_satisfy_the_kkt_conditions_with_active_bounds() {
    let mut active_seen = 0;
    for seed in 10..30 {
        let (n, nx, nu) = (12, 6, 3);
        let qp = boxed(seed, n, nx, nu, 0.3, 0.8);
        let mut s = RiccatiSolver::new(&qp, &settings());
        let out = s.solve(&qp, Start::Warm).status;
        assert_eq!(out, QpStatus::Solved, "seed {seed}");
        let r = kkt_residual(&qp, &s);
        assert!(r < 1e-6, "seed {seed}: KKT residual {r:e}");
        let (l, u) = s.row_multipliers();
        active_seen += l.iter().chain(u).filter(|v| **v > 1e-4).count();
    }
    assert!(
        active_seen > 20,
        "too few active bounds ({active_seen}) for the test to mean anything"
    );
}

#[test]
fn general_rows_mixing_states_and_inputs_are_satisfied() {
    let (n, nx, nu, ngr) = (10, 4, 2, 3);
    let mut qp = random_qp(77, n, nx, nu, &vec![ngr; n + 1]);
    let mut g = Lcg(5);
    qp.cx.iter_mut().for_each(|v| *v = g.next());
    qp.cu.iter_mut().for_each(|v| *v = g.next());
    for k in 0..=n {
        for i in 0..ngr {
            let o = qp.row_offset(k) + i;
            if k == 0 {
                continue;
            }
            qp.lower[o] = -0.2;
            qp.upper[o] = if i == 0 { f64::INFINITY } else { 0.2 };
        }
    }
    let mut s = RiccatiSolver::new(&qp, &settings());
    assert_eq!(s.solve(&qp, Start::Warm).status, QpStatus::Solved);
    let r = kkt_residual(&qp, &s);
    assert!(r < 1e-6, "KKT residual {r:e}");
}

#[test]
fn a_bound_at_the_unconstrained_optimum_has_zero_multiplier() {
    let (n, nx, nu) = (8, 3, 1);
    let mut qp = random_qp(3, n, nx, nu, &{
        let mut ng = vec![0; n + 1];
        ng[0] = 2;
        ng
    });
    let u0 = lqr_first_input(&qp)[0];
    // The same upper bound twice: active, degenerate (zero multiplier) and redundant.
    for i in 0..2 {
        qp.cu_k_mut(0)[i] = 1.0;
        qp.upper[i] = u0;
    }
    let mut s = RiccatiSolver::new(&qp, &settings());
    let out = s.solve(&qp, Start::Warm).status;
    assert!(out.is_usable(), "{out:?}");
    assert!(
        (s.inputs()[0] - u0).abs() < 1e-5,
        "{} vs {u0}",
        s.inputs()[0]
    );
    assert!(s.row_multipliers().1.iter().all(|l| l.abs() < 1e-4));
    assert!(kkt_residual(&qp, &s) < 1e-5);
}

#[test]
fn contradictory_bounds_are_reported_infeasible() {
    let (n, nx, nu) = (6, 3, 1);
    let mut qp = boxed(4, n, nx, nu, 0.1, 10.0);
    // x_1[0] is pinned far outside what |u_0| <= 0.1 can reach from x0.
    let o = qp.row_offset(1) + qp.ng(1) - 1;
    qp.lower[o] = 50.0;
    qp.upper[o] = 60.0;
    let mut s = RiccatiSolver::new(&qp, &settings());
    let out = s.solve(&qp, Start::Warm).status;
    assert_eq!(out, QpStatus::PrimalInfeasible, "{out:?}");
    assert!(!out.is_usable());
}

/// The bounds of [`boxed`] given as box bounds instead of single-entry rows.
fn boxed_as_boxes(seed: u64, n: usize, nx: usize, nu: usize, umax: f64, xmax: f64) -> OcpQp {
    let boxes: Vec<Vec<usize>> = (0..=n)
        .map(|k| {
            let mut b: Vec<usize> = if k < n { (0..nu).collect() } else { Vec::new() };
            if k > 0 {
                b.push(nu);
            }
            b
        })
        .collect();
    let mut qp = random_boxed_qp(seed, n, nx, nu, &boxes, &vec![0; n + 1]);
    qp.x0.iter_mut().for_each(|v| *v *= 0.2);
    qp.c.iter_mut().for_each(|v| *v *= 0.1);
    for k in 0..=n {
        let o = qp.box_offset(k);
        for (t, &i) in qp.box_index(k).to_vec().iter().enumerate() {
            let m = if i < nu { umax } else { xmax };
            (qp.box_lower[o + t], qp.box_upper[o + t]) = (-m, m);
        }
    }
    qp
}

#[test]
fn box_bounds_solve_like_the_same_bounds_as_rows() {
    let mut active_seen = 0;
    for seed in 10..30 {
        let (n, nx, nu) = (12, 6, 3);
        let (rows, boxes) = (
            boxed(seed, n, nx, nu, 0.3, 0.8),
            boxed_as_boxes(seed, n, nx, nu, 0.3, 0.8),
        );
        let (mut a, mut b) = (
            RiccatiSolver::new(&rows, &settings()),
            RiccatiSolver::new(&boxes, &settings()),
        );
        assert_eq!(a.solve(&rows, Start::Warm).status, QpStatus::Solved, "seed {seed}");
        assert_eq!(b.solve(&boxes, Start::Warm).status, QpStatus::Solved, "seed {seed}");
        let r = kkt_residual(&boxes, &b);
        assert!(r < 1e-6, "seed {seed}: KKT residual {r:e}");
        for (i, (ua, ub)) in a.inputs().iter().zip(b.inputs()).enumerate() {
            assert!(
                (ua - ub).abs() < 1e-6,
                "seed {seed}: u[{i}] rows {ua} vs boxes {ub}"
            );
        }
        let (l, u) = b.box_multipliers();
        active_seen += l.iter().chain(u).filter(|v| **v > 1e-4).count();
    }
    assert!(
        active_seen > 20,
        "too few active boxes ({active_seen}) for the test to mean anything"
    );
}

#[test]
fn misplaced_boxes_are_rejected_with_the_node_and_entry() {
    // A state box at node 0 (x_0 is fixed), an input box at node N, an index out of range.
    for (k, i) in [(0usize, 2usize), (3, 0), (1, 9)] {
        let mut boxes = vec![Vec::new(); 4];
        boxes[k].push(i);
        let err = OcpQp::with_boxes(3, 2, 2, &boxes, &[0; 4]).unwrap_err();
        assert!(err.contains(&format!("boxes[{k}][0] = {i}")), "{err}");
    }
}

/// The bounded quantities' constants: `lower <= constant + w <= upper` solves
/// exactly (bit for bit) as the bounds shifted by hand, `lower - constant <= w`.
#[test]
fn bound_constants_solve_as_the_shifted_bounds() {
    let (n, nx, nu) = (10, 4, 2);
    let mut with_constants = boxed_as_boxes(21, n, nx, nu, 0.3, 0.8);
    let mut g = Lcg(9);
    with_constants.box_constant.iter_mut().for_each(|v| *v = 0.1 * g.next());
    let mut shifted = with_constants.clone();
    for ((lo, hi), c) in shifted.box_lower.iter_mut().zip(&mut shifted.box_upper).zip(&mut shifted.box_constant) {
        (*lo, *hi, *c) = (*lo - *c, *hi - *c, 0.0);
    }
    let (mut a, mut b) = (RiccatiSolver::new(&with_constants, &settings()), RiccatiSolver::new(&shifted, &settings()));
    let (sa, sb) = (a.solve(&with_constants, Start::Warm).status, b.solve(&shifted, Start::Warm).status);
    assert_eq!((sa, sb), (QpStatus::Solved, QpStatus::Solved));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a.inputs()), bits(b.inputs()));
    assert_eq!(bits(a.states()), bits(b.states()));
    let (l, u) = a.box_multipliers();
    assert!(l.iter().chain(u).any(|v| *v > 1e-4), "no box bound active: the test would not tell the forms apart");
}
