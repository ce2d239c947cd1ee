//! The linearisation fills the controller's stage-wise QP in place: its
//! general rows and their constants are the model's `constraints_jac` at the
//! linearisation point (evaluated here on its own), the active rows picked;
//! its box constants are the plan's values of the bounded inputs and states;
//! its bound ends are the configuration's. On closed-loop data of lol (every
//! mixer row active, so the Jacobians are written in place), of lol with one
//! mixer row switched off (written through the scratch rows) and of the
//! standard model (no rows).

mod common;

use common::closed_loop::{hover_reference, hover_state, PERIOD};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;

/// Flies `M` 20 ticks towards a point 1 m away, then checks the last tick's QP.
fn check<M: Model>(settings: &NmpcSettings) {
    let mut nmpc = Nmpc::<M>::new(settings).unwrap();
    let n = nmpc.config().horizon();
    let r = hover_reference::<M>([1.0, 0.0, 2.0]);
    let window: Vec<f64> = (0..=n).flat_map(|_| r.iter().copied()).collect();
    let (mut x, mut next) = (hover_state::<M>([0.0, 0.0, 2.0]), vec![0.0; M::NX]);
    for i in 0..20 {
        nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD }).unwrap();
        let u = nmpc.planned_inputs()[..M::NU].to_vec();
        M::step(&x, &u, &nmpc.config().params, PERIOD, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    let (cfg, qp, (xbar, ubar)) = (nmpc.config(), nmpc.last_qp(), nmpc.linearisation_point());
    let (nx, nu, nh) = (M::NX, M::NU, M::NH);
    let active: Vec<usize> = (0..nh).filter(|&r| cfg.constraint_bounds[r].lower.is_finite() || cfg.constraint_bounds[r].upper.is_finite()).collect();
    let (mut h, mut hx, mut hu) = (vec![0.0; nh], vec![0.0; nh * nx], vec![0.0; nh * nu]);
    for k in 0..n {
        let (x, u) = (&xbar[k * nx..(k + 1) * nx], &ubar[k * nu..(k + 1) * nu]);
        M::constraints_jac(x, u, cfg.stage_params(k), &mut h, &mut hx, &mut hu).unwrap();
        let (ng, o) = (qp.ng(k), qp.row_offset(k));
        assert_eq!(ng, active.len(), "{}: rows at node {k}", M::NAME);
        for (row, &r) in active.iter().enumerate() {
            assert_eq!(qp.row_constant[o + row], h[r], "{}: node {k}, row {row}: constant", M::NAME);
            assert_eq!((qp.lower[o + row], qp.upper[o + row]), (cfg.constraint_bounds[r].lower, cfg.constraint_bounds[r].upper));
            for c in 0..nx {
                assert_eq!(qp.cx_k(k)[c * ng + row], hx[c * nh + r], "{}: node {k}, row {row}: Cx column {c}", M::NAME);
            }
            for c in 0..nu {
                assert_eq!(qp.cu_k(k)[c * ng + row], hu[c * nh + r], "{}: node {k}, row {row}: Cu column {c}", M::NAME);
            }
        }
    }
    for k in 0..=n {
        let o = qp.box_offset(k);
        for (j, &i) in qp.box_index(k).iter().enumerate() {
            let (value, bound) = match i < nu {
                true => (ubar[k * nu + i], cfg.input_bounds[i]),
                false => (xbar[k * nx + i - nu], cfg.node_state_bounds[k].iter().find(|(s, _)| *s == i - nu).expect("a state bound").1),
            };
            assert_eq!(qp.box_constant[o + j], value, "{}: node {k}, box {j}: constant", M::NAME);
            assert_eq!((qp.box_lower[o + j], qp.box_upper[o + j]), (bound.lower, bound.upper), "{}: node {k}, box {j}", M::NAME);
        }
    }
    // The data is not trivial: the comparisons can tell the values apart.
    assert!(qp.a.iter().any(|v| *v != 0.0) && qp.qx.iter().any(|v| *v != 0.0) && qp.boxes() > 0);
    assert!(active.is_empty() || qp.row_constant.iter().any(|v| *v != 0.0));
}

#[test]
fn lol_every_row_active_is_written_in_place() {
    let settings = NmpcSettings::default();
    let cfg = Nmpc::<Lol>::new(&settings).unwrap().config().clone();
    assert!(cfg.nh > 0 && cfg.constraint_bounds.iter().all(|b| b.lower.is_finite() || b.upper.is_finite()));
    check::<Lol>(&settings);
}

#[test]
fn lol_one_row_inactive_is_picked_out() {
    let settings = NmpcSettings::builder().constraint_bound(1, f64::NEG_INFINITY, f64::INFINITY).build().unwrap();
    check::<Lol>(&settings);
}

#[test]
fn standard_without_rows() {
    check::<Standard>(&NmpcSettings::default());
}
