//! The linearised OCP handed stage by stage to the structured QP solver
//! ([`crate::qp::riccati`]): no condensing, no sparse matrices, only the
//! per-stage blocks (copied, or lent without a copy) and the bounds shifted
//! by the plan.
//!
//! Box bounds of node `k`: the active input bounds (`k < N`), then the state
//! bounds of node `k` (`k >= 1`). General rows: the active path constraints (`k < N`).

use super::config::{is_active, OcpConfig};
use super::stage_data::OcpData;
use crate::qp::riccati::OcpQp;

/// An empty stage-wise QP with `cfg`'s shape.
pub fn stage_qp(cfg: &OcpConfig) -> Result<OcpQp, String> {
    let (n, nu) = (cfg.horizon(), cfg.nu);
    let inputs: Vec<usize> = (0..nu)
        .filter(|&i| is_active(&cfg.input_bounds[i]))
        .collect();
    let n_paths = cfg
        .constraint_bounds
        .iter()
        .filter(|b| is_active(b))
        .count();
    let boxes: Vec<Vec<usize>> = (0..=n)
        .map(|k| {
            let mut idx = if k < n { inputs.clone() } else { Vec::new() };
            if k > 0 {
                idx.extend(cfg.node_state_bounds[k].iter().map(|(i, _)| nu + i));
            }
            idx
        })
        .collect();
    let ng: Vec<usize> = (0..=n).map(|k| if k < n { n_paths } else { 0 }).collect();
    OcpQp::with_boxes(n, cfg.nx, nu, &boxes, &ng)
}

/// Writes every value of `qp` (shaped by [`stage_qp`]) from `data`: the deltas'
/// QP, bounds offset by the plan (`lower - ubar`, `lower - xbar`, `lower - h`).
pub fn fill_stage_qp(cfg: &OcpConfig, data: &OcpData, qp: &mut OcpQp) {
    qp.a.copy_from_slice(&data.a);
    qp.b.copy_from_slice(&data.b);
    qp.c.copy_from_slice(&data.gap);
    qp.q.copy_from_slice(&data.q);
    qp.s.copy_from_slice(&data.s);
    qp.r.copy_from_slice(&data.r);
    qp.qx.copy_from_slice(&data.qx);
    qp.qu.copy_from_slice(&data.qu);
    qp.x0.copy_from_slice(&data.dx0);
    fill_bounds(cfg, data, qp);
    fill_rows(cfg, data, qp);
}

/// Runs `solve` on the QP of `data`, as [`fill_stage_qp`] writes it, without
/// copying the stage blocks: `data`'s dynamics, cost and initial-state
/// buffers (and its constraint Jacobians, when every path constraint is
/// active, so that they are laid out as `qp`'s rows) are exchanged with
/// `qp`'s (the same lengths, both shaped by `cfg`) for the call and
/// exchanged back after it, so `data` is unchanged. The bounds, and the rows
/// if not exchanged, are written as by [`fill_stage_qp`].
pub fn with_stage_qp<R>(
    cfg: &OcpConfig,
    data: &mut OcpData,
    qp: &mut OcpQp,
    solve: impl FnOnce(&OcpQp) -> R,
) -> R {
    // All rows active: `Cx_k`, `Cu_k` are `Hx_k`, `Hu_k` (both `NH x NX`, `NH x NU`).
    let lend_rows = qp.cx.len() == data.hx.len() && qp.cu.len() == data.hu.len();
    fill_bounds(cfg, data, qp);
    if !lend_rows {
        fill_rows(cfg, data, qp);
    }
    exchange_blocks(data, qp, lend_rows);
    let result = solve(qp);
    exchange_blocks(data, qp, lend_rows);
    result
}

/// Swaps the buffers `data` and `qp` hold in common (a pointer swap each),
/// the constraint Jacobians if `rows`.
fn exchange_blocks(data: &mut OcpData, qp: &mut OcpQp, rows: bool) {
    use std::mem::swap;
    if rows {
        swap(&mut qp.cx, &mut data.hx);
        swap(&mut qp.cu, &mut data.hu);
    }
    swap(&mut qp.a, &mut data.a);
    swap(&mut qp.b, &mut data.b);
    swap(&mut qp.c, &mut data.gap);
    swap(&mut qp.q, &mut data.q);
    swap(&mut qp.s, &mut data.s);
    swap(&mut qp.r, &mut data.r);
    swap(&mut qp.qx, &mut data.qx);
    swap(&mut qp.qu, &mut data.qu);
    swap(&mut qp.x0, &mut data.dx0);
}

/// Writes the box bounds of `qp` and the bounds of its general rows from `data`.
fn fill_bounds(cfg: &OcpConfig, data: &OcpData, qp: &mut OcpQp) {
    let n = cfg.horizon();
    for k in 0..=n {
        let mut o = qp.box_offset(k);
        if k < n {
            let ubar = data.ubar_k(k);
            for (i, b) in cfg
                .input_bounds
                .iter()
                .enumerate()
                .filter(|(_, b)| is_active(b))
            {
                (qp.box_lower[o], qp.box_upper[o]) = (b.lower - ubar[i], b.upper - ubar[i]);
                o += 1;
            }
        }
        if k > 0 {
            let xbar = data.xbar_k(k);
            for &(i, b) in &cfg.node_state_bounds[k] {
                (qp.box_lower[o], qp.box_upper[o]) = (b.lower - xbar[i], b.upper - xbar[i]);
                o += 1;
            }
        }
        if k < n {
            let (o, h) = (qp.row_offset(k), data.h_k(k));
            let active = cfg.constraint_bounds.iter().enumerate().filter(|(_, b)| is_active(b));
            for (row, (r, b)) in active.enumerate() {
                (qp.lower[o + row], qp.upper[o + row]) = (b.lower - h[r], b.upper - h[r]);
            }
        }
    }
}

/// Writes the general rows `Cx_k`, `Cu_k` of `qp`: the active rows of `Hx_k`, `Hu_k`.
fn fill_rows(cfg: &OcpConfig, data: &OcpData, qp: &mut OcpQp) {
    let (nx, nu, nh) = (cfg.nx, cfg.nu, cfg.nh);
    for k in 0..cfg.horizon() {
        let (o, ng) = (qp.row_offset(k), qp.ng(k));
        let (hx, hu) = (data.hx_k(k), data.hu_k(k));
        let (cx, cu) = (&mut qp.cx[o * nx..(o + ng) * nx], &mut qp.cu[o * nu..(o + ng) * nu]);
        let active = cfg.constraint_bounds.iter().enumerate().filter(|(_, b)| is_active(b));
        for (row, (r, _)) in active.enumerate() {
            for (c, hc) in cx.chunks_exact_mut(ng).zip(hx.chunks_exact(nh)) {
                c[row] = hc[r];
            }
            for (c, hc) in cu.chunks_exact_mut(ng).zip(hu.chunks_exact(nh)) {
                c[row] = hc[r];
            }
        }
    }
}
