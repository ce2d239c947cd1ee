//! From the stage-wise QP to the values of the fixed-structure condensed QP,
//! and from the condensed QP's solution back to every state and input.

use super::condense::{condense, CondenseWork, Condensed};
use super::layout::{QpLayout, RowKind};
use super::problem::QpProblem;
use crate::linalg::dense::gemv_n;
use crate::qp::{OcpQp, QpFormulation};

/// Owns the condensed QP's layout and the buffers that turn [`OcpQp`] into [`QpProblem`] values.
#[derive(Debug, Clone)]
pub struct QpAssembler {
    layout: QpLayout,
    condensed: Condensed,
    work: CondenseWork,
}

impl QpAssembler {
    /// Layout and buffers for problems shaped like `qp`, condensed as `formulation` says.
    pub fn new(qp: &OcpQp, formulation: QpFormulation) -> Self {
        let layout = QpLayout::new(qp, formulation);
        let condensed = Condensed::new(&layout);
        let work = CondenseWork::new(qp.nx(), qp.nu(), &layout);
        Self { layout, condensed, work }
    }

    /// An empty problem with this layout's structure.
    pub fn problem(&self) -> QpProblem {
        QpProblem::new(self.layout.p_pattern.clone(), self.layout.a_pattern.clone(), self.layout.n_eq)
    }

    /// Condenses `data` and writes every value of `qp`.
    pub fn assemble(&mut self, data: &OcpQp, qp: &mut QpProblem) {
        let l = &self.layout;
        let c = &mut self.condensed;
        condense(l, data, c, &mut self.work);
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
            let (lower, upper) = l.rows[lr].bound.ends(data);
            *b = match kind {
                RowKind::Link => -off,
                RowKind::Upper => upper - off,
                RowKind::Lower => off - lower,
                RowKind::SlackUpper => upper,
                RowKind::SlackLower => -lower,
            };
        }
    }

    /// The stage-wise solution of the condensed solution `z`: `du` (N x NU)
    /// read from `z`, `dx` ((N+1) x NX) by `data`'s dynamics from `x0`.
    pub fn recover(&self, data: &OcpQp, z: &[f64], dx: &mut [f64], du: &mut [f64]) {
        let (nx, nu) = (data.nx(), data.nu());
        for b in &self.layout.blocks {
            for k in b.start..b.start + b.len {
                let c = b.var_offset + b.input_col(k, nx, nu);
                du[k * nu..(k + 1) * nu].copy_from_slice(&z[c..c + nu]);
            }
        }
        dx[..nx].copy_from_slice(&data.x0);
        for k in 0..data.horizon() {
            let (prev, next) = dx.split_at_mut((k + 1) * nx);
            let next = &mut next[..nx];
            next.copy_from_slice(data.c_k(k));
            gemv_n(nx, nx, 1.0, data.a_k(k), &prev[k * nx..], 1.0, next);
            gemv_n(nx, nu, 1.0, data.b_k(k), &du[k * nu..(k + 1) * nu], 1.0, next);
        }
    }
}
