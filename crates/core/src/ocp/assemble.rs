//! From the linearised OCP to the values of the fixed-structure QP, and from
//! the QP's solution back to the deltas of every state and input.

use super::condense::{condense, CondenseWork, Condensed};
use super::config::OcpConfig;
use crate::linalg::dense::gemv_n;
use super::layout::{QpLayout, RowKind};
use super::stage_data::OcpData;
use crate::qp::QpProblem;

/// Owns the QP layout and the buffers that turn [`OcpData`] into [`QpProblem`] values.
#[derive(Debug, Clone)]
pub struct QpAssembler {
    layout: QpLayout,
    condensed: Condensed,
    work: CondenseWork,
}

impl QpAssembler {
    /// Layout and buffers for `cfg`.
    pub fn new(cfg: &OcpConfig) -> Self {
        let layout = QpLayout::new(cfg);
        let condensed = Condensed::new(&layout);
        let work = CondenseWork::new(cfg, &layout);
        Self { layout, condensed, work }
    }

    /// The layout.
    pub fn layout(&self) -> &QpLayout {
        &self.layout
    }

    /// An empty problem with this layout's structure.
    pub fn problem(&self) -> QpProblem {
        QpProblem::new(self.layout.p_pattern.clone(), self.layout.a_pattern.clone(), self.layout.n_eq)
    }

    /// Condenses `data` and writes every value of `qp`.
    pub fn assemble(&mut self, cfg: &OcpConfig, data: &OcpData, qp: &mut QpProblem) {
        let l = &self.layout;
        let c = &mut self.condensed;
        condense(cfg, l, data, c, &mut self.work);
        for (v, &src) in qp.p_values.iter_mut().zip(&l.p_src) {
            *v = c.hess[src];
        }
        qp.q[..l.n_blocks].copy_from_slice(&c.grad);
        qp.q[l.n_blocks..].fill(0.0);
        for (v, &(src, sign)) in qp.a_values.iter_mut().zip(&l.a_src) {
            *v = sign * c.coef[src];
        }
        for (b, &(lr, kind)) in qp.b.iter_mut().zip(&l.b_src) {
            let off = c.offset[lr];
            *b = match kind {
                RowKind::Link => -off,
                RowKind::Upper => l.rows[lr].upper - off,
                RowKind::Lower => off - l.rows[lr].lower,
                RowKind::SlackUpper => l.rows[lr].upper,
                RowKind::SlackLower => -l.rows[lr].lower,
            };
        }
    }

    /// The deltas of the QP solution `z`: `du` (N x NU) read from `z`, `dx`
    /// ((N+1) x NX) by the linearised dynamics from `dx_0`.
    pub fn recover(&self, cfg: &OcpConfig, data: &OcpData, z: &[f64], dx: &mut [f64], du: &mut [f64]) {
        let (nx, nu) = (cfg.nx, cfg.nu);
        for b in &self.layout.blocks {
            for k in b.start..b.start + b.len {
                let c = b.var_offset + b.input_col(k, nx, nu);
                du[k * nu..(k + 1) * nu].copy_from_slice(&z[c..c + nu]);
            }
        }
        dx[..nx].copy_from_slice(&data.dx0);
        for k in 0..cfg.horizon() {
            let (prev, next) = dx.split_at_mut((k + 1) * nx);
            let next = &mut next[..nx];
            next.copy_from_slice(data.gap_k(k));
            gemv_n(nx, nx, 1.0, data.a_k(k), &prev[k * nx..], 1.0, next);
            gemv_n(nx, nu, 1.0, data.b_k(k), &du[k * nu..(k + 1) * nu], 1.0, next);
        }
    }
}
