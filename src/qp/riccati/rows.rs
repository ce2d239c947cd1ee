//! The general rows `Cx_k x_k + Cu_k u_k` of an [`OcpQp`] packed, once per
//! solve, to the columns some row of the node reads (lol's mixer rows read 10
//! of the 24 entries of `[x_k; u_k]`): every product of an iteration then
//! skips the zero columns.

use super::OcpQp;

/// The packed rows of every node, sized at construction.
#[derive(Debug, Clone)]
pub(crate) struct PackedRows {
    nx: usize,
    nc: usize,
    /// Per node (`NX + NU` slots each), the entries of `w_k = [x_k; u_k]` some row reads.
    nz: Vec<usize>,
    /// Per node, how many of them.
    nnz: Vec<usize>,
    /// Per node, where its packed matrix starts in `c`.
    off: Vec<usize>,
    /// Per node, the `ng_k x nnz_k` column-major matrix of the read columns.
    c: Vec<f64>,
}

impl PackedRows {
    /// Buffers for problems shaped like `qp`.
    pub fn new(qp: &OcpQp) -> Self {
        let (n, nc) = (qp.horizon(), qp.nx() + qp.nu());
        Self {
            nx: qp.nx(),
            nc,
            nz: vec![0; (n + 1) * nc],
            nnz: vec![0; n + 1],
            off: vec![0; n + 2],
            c: vec![0.0; qp.rows() * nc],
        }
    }

    /// Packs `qp`'s rows (same shape as at construction).
    pub fn load(&mut self, qp: &OcpQp) {
        let (n, nx, nc) = (qp.horizon(), self.nx, self.nc);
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
                    nz[count] = j;
                    self.c[o + count * ng..o + (count + 1) * ng].copy_from_slice(col);
                    count += 1;
                }
            }
            self.nnz[k] = count;
            self.off[k + 1] = o + count * ng;
        }
    }

    /// Node `k`'s read entries of `w_k` and their `ng_k x nnz_k` columns.
    pub fn node(&self, k: usize) -> (&[usize], &[f64]) {
        (
            &self.nz[k * self.nc..k * self.nc + self.nnz[k]],
            &self.c[self.off[k]..self.off[k + 1]],
        )
    }

    /// `out = Cx_k x_k + Cu_k u_k` (`ng` rows; `u_k` empty at node `N`).
    pub fn values(&self, k: usize, xk: &[f64], uk: &[f64], out: &mut [f64]) {
        let (nz, c) = self.node(k);
        let ng = out.len();
        out.fill(0.0);
        if ng == 0 {
            return;
        }
        for (col, &j) in c.chunks_exact(ng).zip(nz) {
            let wj = if j < self.nx { xk[j] } else { uk[j - self.nx] };
            if wj != 0.0 {
                out.iter_mut().zip(col).for_each(|(o, ci)| *o += wj * ci);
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
