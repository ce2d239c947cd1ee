//! The general rows `Cx_k x_k + Cu_k u_k` of an [`OcpQp`] packed, once per
//! solve, to the columns some row of the node reads (lol's mixer rows read 10
//! of the 24 entries of `[x_k; u_k]`): every product of an iteration then
//! skips the zero columns. The rows' term `C' diag(d) C` of the reduced
//! Hessian is [`PackedRows::set_hessian`] (`gram`).

mod gram;

use super::OcpQp;
use crate::ocp::dense::axpy;
use gram::Scatter;

/// The packed rows of every node, sized at construction.
#[derive(Debug, Clone)]
pub(crate) struct PackedRows {
    nx: usize,
    nc: usize,
    /// Per node (`NX + NU` slots each), the entries of `w_k = [x_k; u_k]` some row reads.
    nz: Vec<usize>,
    /// Per node, how many of them.
    nnz: Vec<usize>,
    /// Per node, where its rows start among all rows (`N + 2` entries).
    row_off: Vec<usize>,
    /// Per node, where its packed matrix starts in `c`.
    off: Vec<usize>,
    /// Per node, the `ng_k x nnz_k` column-major matrix of the read columns.
    c: Vec<f64>,
    /// The same matrices row-major (`ct[off_k + r * nnz_k + a]`).
    ct: Vec<f64>,
    /// Whether the scatter plan of `gram` fits the read columns.
    planned: bool,
    /// Per node (`NX + NU` slots), whether the entry of `w_k` has a box bound.
    boxed: Vec<bool>,
    /// Per node, where its Gram matrix starts in `gram`.
    gram_off: Vec<usize>,
    /// `Cc_k' diag(d_k) Cc_k` of every node over its read columns (`nnz_k x nnz_k`).
    gram: Vec<f64>,
    /// One node's read columns scaled by the rows' weights, `diag(d_k) Cc_k`.
    weighted: Vec<f64>,
    /// Where the Gram entries go in `Q`, `S` and `R`.
    to_q: Scatter,
    to_s: Scatter,
    to_r: Scatter,
}

impl PackedRows {
    /// Buffers for problems shaped like `qp`.
    pub fn new(qp: &OcpQp) -> Self {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        let nc = nx + nu;
        Self {
            nx,
            nc,
            nz: vec![0; (n + 1) * nc],
            nnz: vec![0; n + 1],
            row_off: (0..=n + 1).map(|k| qp.row_offset(k)).collect(),
            off: vec![0; n + 2],
            c: vec![0.0; qp.rows() * nc],
            ct: vec![0.0; qp.rows() * nc],
            planned: false,
            boxed: (0..=n)
                .flat_map(|k| {
                    (0..nc).map(move |j| {
                        let i = if j < nx { nu + j } else { j - nx };
                        qp.box_index(k).contains(&i)
                    })
                })
                .collect(),
            gram_off: vec![0; n + 2],
            gram: vec![0.0; (n + 1) * nc * nc],
            weighted: vec![0.0; qp.rows() * nc],
            to_q: Scatter::with_capacity((n + 1) * nx * nx),
            to_s: Scatter::with_capacity(n * nx * nu),
            to_r: Scatter::with_capacity(n * nu * nu),
        }
    }

    /// Packs `qp`'s rows (same shape as at construction); plans the Gram
    /// scatter again if the read columns changed.
    pub fn load(&mut self, qp: &OcpQp) {
        let (n, nx, nc) = (qp.horizon(), self.nx, self.nc);
        let mut same = self.planned;
        self.off[0] = 0;
        for k in 0..=n {
            let ng = qp.ng(k);
            let (cx, cu) = (qp.cx_k(k), if k < n { qp.cu_k(k) } else { &[][..] });
            let nz = &mut self.nz[k * nc..(k + 1) * nc];
            let mut count = 0;
            let o = self.off[k];
            for j in 0..nc {
                let col = if j < nx {
                    &cx[j * ng..(j + 1) * ng]
                } else {
                    cu.get((j - nx) * ng..(j - nx + 1) * ng).unwrap_or(&[])
                };
                if col.iter().any(|v| *v != 0.0) {
                    same &= nz[count] == j;
                    nz[count] = j;
                    self.c[o + count * ng..o + (count + 1) * ng].copy_from_slice(col);
                    count += 1;
                }
            }
            same &= self.nnz[k] == count;
            self.nnz[k] = count;
            self.off[k + 1] = o + count * ng;
            let (c, ct) = (&self.c[o..o + count * ng], &mut self.ct[o..o + count * ng]);
            for (a, col) in c.chunks_exact(ng.max(1)).enumerate() {
                for (r, v) in col.iter().enumerate() {
                    ct[r * count + a] = *v;
                }
            }
        }
        if !same {
            self.plan_scatter();
            self.planned = true;
        }
    }

    /// Node `k`'s read entries of `w_k` and their `ng_k x nnz_k` columns.
    #[inline(always)]
    pub fn node(&self, k: usize) -> (&[usize], &[f64]) {
        (
            &self.nz[k * self.nc..k * self.nc + self.nnz[k]],
            &self.c[self.off[k]..self.off[k + 1]],
        )
    }

    /// `out = C w` over every row of every node.
    pub fn values_all(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let (nx, nc) = (self.nx, self.nc);
        let n = self.nnz.len() - 1;
        for k in 0..=n {
            let out = &mut out[self.row_off[k]..self.row_off[k + 1]];
            out.fill(0.0);
            let (nz, c) = self.node(k);
            let ng = out.len();
            if nz.is_empty() {
                continue;
            }
            let (xk, uk) = (&x[k * nx..(k + 1) * nx], &u[(k * (nc - nx)).min(u.len())..]);
            for (col, &j) in c.chunks_exact(ng).zip(nz) {
                let wj = if j < nx { xk[j] } else { uk[j - nx] };
                axpy(wj, col, out);
            }
        }
    }

    /// `gx += C' v`, `gu += C' v` over every row of every node.
    pub fn add_transposed_all(&self, v: &[f64], gx: &mut [f64], gu: &mut [f64]) {
        let (nx, nc) = (self.nx, self.nc);
        let n = self.nnz.len() - 1;
        for k in 0..=n {
            let v = &v[self.row_off[k]..self.row_off[k + 1]];
            let (nz, c) = self.node(k);
            if nz.is_empty() {
                continue;
            }
            let gx = &mut gx[k * nx..(k + 1) * nx];
            let at = (k * (nc - nx)).min(gu.len());
            let gu = &mut gu[at..];
            for (col, &j) in c.chunks_exact(v.len()).zip(nz) {
                let dot: f64 = col.iter().zip(v).map(|(ci, vi)| ci * vi).sum();
                if j < nx {
                    gx[j] += dot;
                } else {
                    gu[j - nx] += dot;
                }
            }
        }
    }

    /// `gx += alpha Cx_k' v`, `gu += alpha Cu_k' v` (`ng` entries of `v`).
    pub fn add_transposed(&self, k: usize, v: &[f64], alpha: f64, gx: &mut [f64], gu: &mut [f64]) {
        let (nz, c) = self.node(k);
        let ng = v.len();
        if ng == 0 {
            return;
        }
        for (col, &j) in c.chunks_exact(ng).zip(nz) {
            let dot: f64 = col.iter().zip(v).map(|(ci, vi)| ci * vi).sum();
            if j < self.nx {
                gx[j] += alpha * dot;
            } else {
                gu[j - self.nx] += alpha * dot;
            }
        }
    }
}
