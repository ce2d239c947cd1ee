//! `with_stage_qp` (the controller's fill: the linearisation's buffers lent
//! to the stage-wise QP, no copy) hands the solver exactly the QP that
//! `fill_stage_qp` (the copy) writes, and gives the linearisation back
//! unchanged: on closed-loop data of lol (every mixer row active, so the
//! rows are lent too), of lol with one mixer row switched off (the rows
//! copied), and of the standard model (no rows).

mod common;

use common::closed_loop::{hover_reference, hover_state, PERIOD};
use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;
use lolnmpc::ocp::{fill_stage_qp, stage_qp, with_stage_qp, OcpData};
use lolnmpc::qp::riccati::OcpQp;

/// The linearisation after 20 ticks flying `M` towards a point 1 m away.
fn closed_loop_data<M: Model>(settings: &NmpcSettings) -> (lolnmpc::ocp::OcpConfig, OcpData) {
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
    (nmpc.config().clone(), nmpc.last_linearisation().clone())
}

/// Every buffer of `qp`, named.
fn qp_fields(qp: &OcpQp) -> Vec<(&'static str, &[f64])> {
    vec![
        ("a", &qp.a),
        ("b", &qp.b),
        ("c", &qp.c),
        ("q", &qp.q),
        ("s", &qp.s),
        ("r", &qp.r),
        ("qx", &qp.qx),
        ("qu", &qp.qu),
        ("x0", &qp.x0),
        ("box_lower", &qp.box_lower),
        ("box_upper", &qp.box_upper),
        ("cx", &qp.cx),
        ("cu", &qp.cu),
        ("lower", &qp.lower),
        ("upper", &qp.upper),
    ]
}

/// Every buffer of `d`, named.
fn data_fields(d: &OcpData) -> Vec<(&'static str, &[f64])> {
    vec![
        ("a", &d.a),
        ("b", &d.b),
        ("gap", &d.gap),
        ("q", &d.q),
        ("s", &d.s),
        ("r", &d.r),
        ("qx", &d.qx),
        ("qu", &d.qu),
        ("h", &d.h),
        ("hx", &d.hx),
        ("hu", &d.hu),
        ("dx0", &d.dx0),
        ("xbar", &d.xbar),
        ("ubar", &d.ubar),
    ]
}

fn assert_lent_equals_copied<M: Model>(settings: &NmpcSettings) {
    let (cfg, data) = closed_loop_data::<M>(settings);
    let mut copied = stage_qp(&cfg).unwrap();
    fill_stage_qp(&cfg, &data, &mut copied);
    // A QP used before (as the controller's is), then lent the data.
    let mut lent = stage_qp(&cfg).unwrap();
    fill_stage_qp(&cfg, &data, &mut lent);
    for v in [
        &mut lent.a, &mut lent.b, &mut lent.c, &mut lent.q, &mut lent.s, &mut lent.r, &mut lent.qx,
        &mut lent.qu, &mut lent.x0, &mut lent.box_lower, &mut lent.box_upper, &mut lent.cx,
        &mut lent.cu, &mut lent.lower, &mut lent.upper,
    ] {
        v.iter_mut().for_each(|v| *v += 1.0);
    }
    let mut given = data.clone();
    let seen = with_stage_qp(&cfg, &mut given, &mut lent, |qp| qp.clone());
    for ((name, want), (_, got)) in qp_fields(&copied).into_iter().zip(qp_fields(&seen)) {
        assert_eq!(want, got, "{}: qp.{name} differs from fill_stage_qp's", M::NAME);
    }
    for ((name, want), (_, got)) in data_fields(&data).into_iter().zip(data_fields(&given)) {
        assert_eq!(want, got, "{}: data.{name} changed", M::NAME);
    }
    // The data is not trivial: the comparison can tell the buffers apart.
    assert!(data.a.iter().any(|v| *v != 0.0) && data.qx.iter().any(|v| *v != 0.0));
}

#[test]
fn lol_every_row_active_is_lent_exactly() {
    let (cfg, _) = closed_loop_data::<Lol>(&NmpcSettings::default());
    assert!(cfg.nh > 0 && cfg.constraint_bounds.iter().all(|b| b.lower.is_finite() || b.upper.is_finite()));
    assert_lent_equals_copied::<Lol>(&NmpcSettings::default());
}

#[test]
fn lol_one_row_inactive_is_copied_exactly() {
    let settings = NmpcSettings::builder()
        .constraint_bound(1, f64::NEG_INFINITY, f64::INFINITY)
        .build()
        .unwrap();
    assert_lent_equals_copied::<Lol>(&settings);
}

#[test]
fn standard_without_rows_is_lent_exactly() {
    assert_lent_equals_copied::<Standard>(&NmpcSettings::default());
}
