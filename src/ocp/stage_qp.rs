//! The linearised OCP handed stage by stage to the structured QP solver
//! ([`crate::qp::riccati`]): no condensing, no sparse matrices, only copies
//! of the per-stage blocks and the bounds shifted by the plan.
//!
//! Rows of node `k`: the active input bounds (`k < N`), the state bounds of
//! node `k` (`k >= 1`), the active path constraints (`k < N`), in that order.

use super::config::{is_active, OcpConfig};
use super::stage_data::OcpData;
use crate::qp::riccati::OcpQp;

/// An empty stage-wise QP with `cfg`'s shape.
pub fn stage_qp(cfg: &OcpConfig) -> Result<OcpQp, String> {
    let n = cfg.horizon();
    let n_inputs = cfg.input_bounds.iter().filter(|b| is_active(b)).count();
    let n_paths = cfg
        .constraint_bounds
        .iter()
        .filter(|b| is_active(b))
        .count();
    let ng: Vec<usize> = (0..=n)
        .map(|k| {
            let states = if k == 0 {
                0
            } else {
                cfg.node_state_bounds[k].len()
            };
            if k < n {
                n_inputs + states + n_paths
            } else {
                states
            }
        })
        .collect();
    OcpQp::new(n, cfg.nx, cfg.nu, &ng)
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
    qp.cx.fill(0.0);
    qp.cu.fill(0.0);
    for k in 0..=n {
        let (o, ng) = (qp.row_offset(k), qp.ng(k));
        let mut row = 0;
        if k < n {
            let ubar = data.ubar_k(k);
            for (i, b) in cfg
                .input_bounds
                .iter()
                .enumerate()
                .filter(|(_, b)| is_active(b))
            {
                qp.cu_k_mut(k)[i * ng + row] = 1.0;
                (qp.lower[o + row], qp.upper[o + row]) = (b.lower - ubar[i], b.upper - ubar[i]);
                row += 1;
            }
        }
        if k > 0 {
            let xbar = data.xbar_k(k);
            for &(i, b) in &cfg.node_state_bounds[k] {
                qp.cx_k_mut(k)[i * ng + row] = 1.0;
                (qp.lower[o + row], qp.upper[o + row]) = (b.lower - xbar[i], b.upper - xbar[i]);
                row += 1;
            }
        }
        if k < n {
            let (h, hx, hu) = (data.h_k(k), data.hx_k(k), data.hu_k(k));
            for (r, b) in cfg
                .constraint_bounds
                .iter()
                .enumerate()
                .filter(|(_, b)| is_active(b))
            {
                for j in 0..nx {
                    qp.cx_k_mut(k)[j * ng + row] = hx[j * nh + r];
                }
                for j in 0..nu {
                    qp.cu_k_mut(k)[j * ng + row] = hu[j * nh + r];
                }
                (qp.lower[o + row], qp.upper[o + row]) = (b.lower - h[r], b.upper - h[r]);
                row += 1;
            }
        }
    }
}
