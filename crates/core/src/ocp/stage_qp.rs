//! The stage-wise QP of a configuration: its shape and its bound ends, set
//! once; the linearisation writes every other value each tick.
//!
//! Box bounds of node `k`: the active input bounds (`k < N`), then the state
//! bounds of node `k` (`k >= 1`). General rows: the active path constraints (`k < N`).

use super::config::{is_active, OcpConfig};
use crate::qp::OcpQp;

/// The stage-wise QP of `cfg`: zero data, the bounds' ends from `cfg`.
pub fn stage_qp(cfg: &OcpConfig) -> Result<OcpQp, String> {
    let (n, nu) = (cfg.horizon(), cfg.nu);
    let inputs: Vec<usize> = (0..nu).filter(|&i| is_active(&cfg.input_bounds[i])).collect();
    let paths: Vec<usize> = (0..cfg.nh).filter(|&r| is_active(&cfg.constraint_bounds[r])).collect();
    let boxes: Vec<Vec<usize>> = (0..=n)
        .map(|k| {
            let mut idx = if k < n { inputs.clone() } else { Vec::new() };
            if k > 0 {
                idx.extend(cfg.node_state_bounds[k].iter().map(|(i, _)| nu + i));
            }
            idx
        })
        .collect();
    let ng: Vec<usize> = (0..=n).map(|k| if k < n { paths.len() } else { 0 }).collect();
    let mut qp = OcpQp::with_boxes(n, cfg.nx, nu, &boxes, &ng)?;
    for k in 0..=n {
        let mut o = qp.box_offset(k);
        let input_bounds = inputs.iter().filter(|_| k < n).map(|&i| cfg.input_bounds[i]);
        let state_bounds = cfg.node_state_bounds[k].iter().filter(|_| k > 0).map(|&(_, b)| b);
        for b in input_bounds.chain(state_bounds) {
            (qp.box_lower[o], qp.box_upper[o]) = (b.lower, b.upper);
            o += 1;
        }
        let o = qp.row_offset(k);
        for (row, &r) in paths.iter().enumerate().filter(|_| k < n) {
            (qp.lower[o + row], qp.upper[o + row]) = (cfg.constraint_bounds[r].lower, cfg.constraint_bounds[r].upper);
        }
    }
    Ok(qp)
}
