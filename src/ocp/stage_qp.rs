//! The linearised OCP handed stage by stage to the structured QP solver
//! ([`crate::qp::riccati`]): no condensing, no sparse matrices, only copies
//! of the per-stage blocks and the bounds shifted by the plan.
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
    let (n, nx, nu, nh) = (cfg.horizon(), cfg.nx, cfg.nu, cfg.nh);
    qp.a.copy_from_slice(&data.a);
    qp.b.copy_from_slice(&data.b);
    qp.c.copy_from_slice(&data.gap);
    qp.q.copy_from_slice(&data.q);
    qp.s.copy_from_slice(&data.s);
    qp.r.copy_from_slice(&data.r);
    qp.qx.copy_from_slice(&data.qx);
    qp.qu.copy_from_slice(&data.qu);
    qp.x0.copy_from_slice(&data.dx0);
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
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            let (h, hx, hu) = (data.h_k(k), data.hx_k(k), data.hu_k(k));
            for (row, (r, b)) in cfg
                .constraint_bounds
                .iter()
                .enumerate()
                .filter(|(_, b)| is_active(b))
                .enumerate()
            {
                for j in 0..nx {
                    qp.cx_k_mut(k)[j * ng + row] = hx[j * nh + r];
                }
                for j in 0..nu {
                    qp.cu_k_mut(k)[j * ng + row] = hu[j * nh + r];
                }
                (qp.lower[o + row], qp.upper[o + row]) = (b.lower - h[r], b.upper - h[r]);
            }
        }
    }
}
