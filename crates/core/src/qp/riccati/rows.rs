//! The general rows `Cx_k x_k + Cu_k u_k` of an [`OcpQp`] packed, once per
//! solve, to the columns some row of the node reads (lol's mixer rows read 10
//! of the 24 entries of `[x_k; u_k]`): every product of an iteration then
//! skips the zero columns. The rows' term `C' diag(d) C` of the reduced
//! Hessian is [`PackedRows::set_hessian`] (`gram`).
//!
//! A node of [`LANES`] rows (a quadrotor's four mixer rows) runs every loop
//! with the row count a constant, so a column is one fixed-length vector;
//! any other count runs the same loops with it a variable.

mod gram;

use crate::qp::OcpQp;
use crate::linalg::dense::{axpy, dot};
use crate::linalg::kernels::Kernels;
use gram::Scatter;

/// The row count whose loops are compiled with it a constant, and the width
/// of the Gram panels (`gram`).
const LANES: usize = 4;

/// The packed rows of every node, sized at construction.
#[derive(Debug, Clone)]
pub(crate) struct PackedRows {
    /// Whether the node loops run compiled for AVX2 (see [`Kernels`]).
    kernels: Kernels,
    nx: usize,
    nc: usize,
    /// Per node (`NX + NU` slots each), the entries of `w_k = [x_k; u_k]`
    /// some row reads (increasing: the states' first).
    nz: Vec<usize>,
    /// The same entries as indices into `x_k` (the first `nnzx_k`) or `u_k` (the rest).
    slot: Vec<usize>,
    /// Per node, how many entries are read.
    nnz: Vec<usize>,
    /// The nodes that read some entry (the only ones the products visit).
    live: Vec<usize>,
    /// Whether some node has rows that read nothing (their values are 0).
    idle_rows: bool,
    /// Per node, how many of them are states.
    nnzx: Vec<usize>,
    /// Per node, where its rows start among all rows (`N + 2` entries).
    row_off: Vec<usize>,
    /// Per node, where its packed matrix starts in `c`.
    off: Vec<usize>,
    /// Per node, the `ng_k x nnz_k` column-major matrix of the read columns.
    c: Vec<f64>,
    /// Per node, where its panels start in `panels`.
    panel_off: Vec<usize>,
    /// Per node, the read columns by [`LANES`] (the last zero-padded), each
    /// group an `ng_k x LANES` row-major panel.
    panels: Vec<f64>,
    /// Whether the scatter plan of `gram` fits the read columns.
    planned: bool,
    /// Per node (`NX + NU` slots), whether the entry of `w_k` has a box bound.
    boxed: Vec<bool>,
    /// Per node, where its Gram matrix starts in `gram`.
    gram_off: Vec<usize>,
    /// `Cc_k' diag(d_k) Cc_k` of every node over its read columns, column
    /// by column (`nnz_k` columns of the padded length, upper triangle).
    gram: Vec<f64>,
    /// One node's panels scaled by the rows' weights, `diag(d_k) Cc_k`.
    weighted: Vec<f64>,
    /// Where the Gram entries go in `Q`, `S` and `R`.
    to_q: Scatter,
    to_s: Scatter,
    to_r: Scatter,
}

/// `n` rounded up to whole panels.
fn padded(n: usize) -> usize {
    n.div_ceil(LANES) * LANES
}

impl PackedRows {
    /// Buffers for problems shaped like `qp`.
    pub fn new(qp: &OcpQp) -> Self {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        let nc = nx + nu;
        let gram_len = (n + 1) * nc * padded(nc);
        Self {
            kernels: Kernels::detect(),
            nx,
            nc,
            nz: vec![0; (n + 1) * nc],
            slot: vec![0; (n + 1) * nc],
            nnz: vec![0; n + 1],
            live: Vec::with_capacity(n + 1),
            idle_rows: false,
            nnzx: vec![0; n + 1],
            row_off: (0..=n + 1).map(|k| qp.row_offset(k)).collect(),
            off: vec![0; n + 2],
            c: vec![0.0; qp.rows() * nc],
            panel_off: vec![0; n + 2],
            panels: vec![0.0; qp.rows() * padded(nc)],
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
            gram: vec![0.0; gram_len],
            weighted: vec![0.0; (0..=n).map(|k| qp.ng(k)).max().unwrap_or(0) * padded(nc)],
            to_q: Scatter::new((n + 1) * nx * nx, gram_len),
            to_s: Scatter::new(n * nx * nu, gram_len),
            to_r: Scatter::new(n * nu * nu, gram_len),
        }
    }

    /// Packs `qp`'s rows (same shape as at construction); plans the Gram
    /// scatter again if the read columns changed.
    pub fn load(&mut self, qp: &OcpQp) {
        let (n, nc) = (qp.horizon(), self.nc);
        let mut same = self.planned;
        self.off[0] = 0;
        self.panel_off[0] = 0;
        self.live.clear();
        self.idle_rows = false;
        for k in 0..=n {
            let ng = qp.ng(k);
            let (cx, cu) = (qp.cx_k(k), if k < n { qp.cu_k(k) } else { &[][..] });
            let node = (
                &mut self.nz[k * nc..(k + 1) * nc],
                &mut self.slot[k * nc..(k + 1) * nc],
                &mut self.c[self.off[k]..],
            );
            let (count, states, same_k) = if ng == LANES {
                pack::<LANES>(ng, cx, cu, node)
            } else {
                pack::<0>(ng, cx, cu, node)
            };
            same &= same_k && self.nnz[k] == count;
            if count > 0 {
                self.live.push(k);
            } else {
                self.idle_rows |= ng > 0;
            }
            self.nnz[k] = count;
            self.nnzx[k] = states;
            let o = self.off[k];
            self.off[k + 1] = o + count * ng;
            let po = self.panel_off[k];
            self.panel_off[k + 1] = po + ng * padded(count);
            let c = &self.c[o..o + count * ng];
            let panels = &mut self.panels[po..po + ng * padded(count)];
            if ng == LANES {
                to_panels::<LANES>(ng, c, panels);
            } else {
                to_panels::<0>(ng, c, panels);
            }
        }
        if !same {
            self.plan_scatter();
            self.planned = true;
        }
    }

    /// Node `k`'s rows: their count, read columns, and read entries' slots
    /// with how many of them are states.
    #[inline(always)]
    fn node(&self, k: usize) -> (usize, &[f64], &[usize], usize) {
        (
            self.row_off[k + 1] - self.row_off[k],
            &self.c[self.off[k]..self.off[k + 1]],
            &self.slot[k * self.nc..k * self.nc + self.nnz[k]],
            self.nnzx[k],
        )
    }

    /// `out = C w` over every row of every node.
    pub fn values_all(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { values_avx(self, x, u, out) };
        }
        self.values_body(x, u, out);
    }

    /// [`PackedRows::values_all`] (inlined into each instruction set's build).
    #[inline(always)]
    fn values_body(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let (nx, nu) = (self.nx, self.nc - self.nx);
        if self.idle_rows {
            out.fill(0.0);
        }
        for &k in &self.live {
            let out = &mut out[self.row_off[k]..self.row_off[k + 1]];
            let (ng, c, slot, nnzx) = self.node(k);
            let (xk, uk) = (&x[k * nx..(k + 1) * nx], u.get(k * nu..).unwrap_or(&[]));
            if ng == LANES {
                node_values::<LANES>(ng, c, slot, nnzx, xk, uk, out);
            } else {
                node_values::<0>(ng, c, slot, nnzx, xk, uk, out);
            }
        }
    }

    /// `gx += C' v`, `gu += C' v` over every row of every node.
    pub fn add_transposed_all(&self, v: &[f64], gx: &mut [f64], gu: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { transposed_avx(self, v, gx, gu) };
        }
        self.transposed_body(v, gx, gu);
    }

    /// [`PackedRows::add_transposed_all`] (inlined into each instruction set's build).
    #[inline(always)]
    fn transposed_body(&self, v: &[f64], gx: &mut [f64], gu: &mut [f64]) {
        let (nx, nu) = (self.nx, self.nc - self.nx);
        for &k in &self.live {
            let v = &v[self.row_off[k]..self.row_off[k + 1]];
            let gx = &mut gx[k * nx..(k + 1) * nx];
            let gu = gu.get_mut(k * nu..).unwrap_or(&mut []);
            self.live_transposed(k, v, 1.0, gx, gu);
        }
    }

    /// `gx += alpha Cx_k' v`, `gu += alpha Cu_k' v` (`ng` entries of `v`).
    pub fn add_transposed(&self, k: usize, v: &[f64], alpha: f64, gx: &mut [f64], gu: &mut [f64]) {
        self.add_transposed_node(k, v, alpha, gx, gu);
    }

    /// [`PackedRows::add_transposed`] (inlined into each instruction set's build).
    #[inline(always)]
    fn add_transposed_node(&self, k: usize, v: &[f64], alpha: f64, gx: &mut [f64], gu: &mut [f64]) {
        if self.nnz[k] > 0 {
            self.live_transposed(k, v, alpha, gx, gu);
        }
    }

    /// [`PackedRows::add_transposed`] for a node that reads some entry.
    #[inline(always)]
    fn live_transposed(&self, k: usize, v: &[f64], alpha: f64, gx: &mut [f64], gu: &mut [f64]) {
        let (ng, c, slot, nnzx) = self.node(k);
        if ng == LANES {
            node_transposed::<LANES>(ng, c, slot, nnzx, v, alpha, gx, gu);
        } else {
            node_transposed::<0>(ng, c, slot, nnzx, v, alpha, gx, gu);
        }
    }
}

/// [`PackedRows::values_all`] compiled for AVX2 + FMA (no product is fused:
/// the results are the portable build's).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn values_avx(rows: &PackedRows, x: &[f64], u: &[f64], out: &mut [f64]) {
    rows.values_body(x, u, out);
}

/// [`PackedRows::add_transposed_all`] compiled for AVX2 + FMA (as [`values_avx`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn transposed_avx(rows: &PackedRows, v: &[f64], gx: &mut [f64], gu: &mut [f64]) {
    rows.transposed_body(v, gx, gu);
}

/// Packs one node's `ng x NX` `cx` and `ng x NU` `cu` (`NG` the row count if
/// not 0): the read entries of `w_k` into `nz` (their slots into `slot`),
/// their columns into `c`; returns how many are read, how many of them are
/// states, and whether `nz` held them already.
#[inline(always)]
fn pack<const NG: usize>(
    ng: usize,
    cx: &[f64],
    cu: &[f64],
    (nz, slot, c): (&mut [usize], &mut [usize], &mut [f64]),
) -> (usize, usize, bool) {
    let ng = if NG == 0 { ng } else { NG };
    if ng == 0 {
        return (0, 0, true);
    }
    let (mut count, mut same) = (0, true);
    let mut keep = |j: usize, s: usize, col: &[f64]| {
        if col.iter().fold(false, |any, v| any | (*v != 0.0)) {
            same &= nz[count] == j;
            nz[count] = j;
            slot[count] = s;
            c[count * ng..(count + 1) * ng].copy_from_slice(col);
            count += 1;
        }
    };
    let nx = cx.len() / ng;
    for (j, col) in cx.chunks_exact(ng).enumerate() {
        keep(j, j, col);
    }
    for (i, col) in cu.chunks_exact(ng).enumerate() {
        keep(nx + i, i, col);
    }
    let states = nz[..count].partition_point(|&j| j < nx);
    (count, states, same)
}

/// One node's read columns `c` (`ng` rows, `NG` the count if not 0) by
/// [`LANES`] into row-major `ng x LANES` panels, the last zero-padded.
#[inline(always)]
fn to_panels<const NG: usize>(ng: usize, c: &[f64], panels: &mut [f64]) {
    let ng = if NG == 0 { ng } else { NG };
    if ng == 0 {
        return;
    }
    for (panel, cols) in panels
        .chunks_exact_mut(ng * LANES)
        .zip(c.chunks(ng * LANES))
    {
        panel.fill(0.0);
        for (l, col) in cols.chunks_exact(ng).enumerate() {
            for (p, v) in panel.chunks_exact_mut(LANES).zip(col) {
                p[l] = *v;
            }
        }
    }
}

/// One node's `out = C w` (`ng` rows; `NG` the count if not 0): the read
/// columns `c` times the entries of `xk` (`slot[..nnzx]`) and `uk` (the rest).
#[inline(always)]
fn node_values<const NG: usize>(
    ng: usize,
    c: &[f64],
    slot: &[usize],
    nnzx: usize,
    xk: &[f64],
    uk: &[f64],
    out: &mut [f64],
) {
    let ng = if NG == 0 { ng } else { NG };
    let out = &mut out[..ng];
    out.fill(0.0);
    if ng == 0 {
        return;
    }
    let (cx, cu) = c.split_at(nnzx * ng);
    let (sx, su) = slot.split_at(nnzx);
    for (col, &j) in cx.chunks_exact(ng).zip(sx) {
        axpy(xk[j], col, out);
    }
    for (col, &j) in cu.chunks_exact(ng).zip(su) {
        axpy(uk[j], col, out);
    }
}

/// One node's `gx += alpha Cx' v`, `gu += alpha Cu' v` (arguments as in [`node_values`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn node_transposed<const NG: usize>(
    ng: usize,
    c: &[f64],
    slot: &[usize],
    nnzx: usize,
    v: &[f64],
    alpha: f64,
    gx: &mut [f64],
    gu: &mut [f64],
) {
    let ng = if NG == 0 { ng } else { NG };
    if ng == 0 {
        return;
    }
    let v = &v[..ng];
    let (cx, cu) = c.split_at(nnzx * ng);
    let (sx, su) = slot.split_at(nnzx);
    for (col, &j) in cx.chunks_exact(ng).zip(sx) {
        gx[j] += alpha * dot(col, v);
    }
    for (col, &j) in cu.chunks_exact(ng).zip(su) {
        gu[j] += alpha * dot(col, v);
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::PackedRows;
    use crate::linalg::kernels::Kernels;
    use crate::qp::OcpQp;
    use nalgebra::{DMatrix, DVector};

    /// N = 2, NX = 4, NU = 3; boxes on u_0 (node 0), u_1 and x_1 (node 1),
    /// x_2 (node 2); rows 2, 4 (the constant count), 5, node 1's never
    /// reading x_0; nodes 0 and 1 read more columns than one panel holds.
    pub fn problem() -> OcpQp {
        let boxes = vec![vec![0], vec![1, 3 + 1], vec![3 + 2]];
        let mut qp = OcpQp::with_boxes(2, 4, 3, &boxes, &[2, 4, 5]).unwrap();
        let mut v = 0.3;
        let mut next = || {
            v = (v * 7.31 + 0.17) % 2.0 - 1.0;
            v
        };
        qp.cx.iter_mut().for_each(|c| *c = next());
        qp.cu.iter_mut().for_each(|c| *c = next());
        qp.cx_k_mut(1)[..4].fill(0.0);
        qp
    }

    /// Node `k`'s dense `C_k = [Cx_k Cu_k]` (`Cx_N` alone).
    fn dense(qp: &OcpQp, k: usize) -> DMatrix<f64> {
        let (ng, nx) = (qp.ng(k), qp.nx());
        let nw = if k < qp.horizon() { nx + qp.nu() } else { nx };
        DMatrix::from_fn(ng, nw, |i, j| {
            if j < nx {
                qp.cx_k(k)[j * ng + i]
            } else {
                qp.cu_k(k)[(j - nx) * ng + i]
            }
        })
    }

    fn numbers(len: usize, seed: f64) -> Vec<f64> {
        (0..len)
            .map(|i| ((i as f64 + seed) * 0.618).sin())
            .collect()
    }

    fn close(got: &[f64], expect: &[f64], what: &str) {
        assert_eq!(got.len(), expect.len(), "{what}");
        for (i, (g, e)) in got.iter().zip(expect).enumerate() {
            assert!(
                (g - e).abs() <= 1e-12 * e.abs().max(1.0),
                "{what} [{i}]: {g} != {e}"
            );
        }
    }

    #[test]
    fn values_and_transposed_products_match_the_dense_rows() {
        for kernels in [Kernels::portable(), Kernels::detect()] {
            check_products(kernels);
        }
    }

    /// The products of [`PackedRows`] with `kernels` against the dense rows'.
    fn check_products(kernels: Kernels) {
        let mut qp = problem();
        let mut rows = PackedRows::new(&qp);
        rows.kernels = kernels;
        for round in 0..2 {
            // The second round reads other columns (and x_0 at node 1),
            // none at node 2 (its rows' values are 0).
            if round == 1 {
                qp.cx_k_mut(1)[..4].fill(0.5);
                qp.cu_k_mut(0)[2..4].fill(0.0);
                qp.cx_k_mut(2).fill(0.0);
            }
            rows.load(&qp);
            let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
            let (x, u) = (numbers((n + 1) * nx, 1.0), numbers(n * nu, 2.0));
            let v = numbers(qp.rows(), 3.0);
            let (gx0, gu0) = (numbers((n + 1) * nx, 4.0), numbers(n * nu, 5.0));
            let mut out = vec![f64::NAN; qp.rows()];
            rows.values_all(&x, &u, &mut out);
            let (mut gx, mut gu) = (gx0.clone(), gu0.clone());
            rows.add_transposed_all(&v, &mut gx, &mut gu);
            for k in 0..=n {
                let c = dense(&qp, k);
                let rows_k = qp.row_offset(k)..qp.row_offset(k) + qp.ng(k);
                let mut w = x[k * nx..(k + 1) * nx].to_vec();
                if k < n {
                    w.extend_from_slice(&u[k * nu..(k + 1) * nu]);
                }
                let cw = &c * DVector::from_vec(w);
                close(
                    &out[rows_k.clone()],
                    cw.as_slice(),
                    &format!("C w, node {k}"),
                );
                let ctv = c.transpose() * DVector::from_column_slice(&v[rows_k.clone()]);
                let (tx, tu) = ctv.as_slice().split_at(nx);
                let plus = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
                    a.iter().zip(b).map(|(a, b)| a + s * b).collect()
                };
                let (sx, su) = (k * nx..(k + 1) * nx, k * nu..k * nu + tu.len());
                close(
                    &gx[sx.clone()],
                    &plus(&gx0[sx.clone()], tx, 1.0),
                    &format!("Cx' v, node {k}"),
                );
                close(
                    &gu[su.clone()],
                    &plus(&gu0[su.clone()], tu, 1.0),
                    &format!("Cu' v, node {k}"),
                );
                // One node, scaled.
                let (mut hx, mut hu) = (gx0[sx.clone()].to_vec(), gu0[su.clone()].to_vec());
                rows.add_transposed(k, &v[rows_k], -0.5, &mut hx, &mut hu);
                close(
                    &hx,
                    &plus(&gx0[sx], tx, -0.5),
                    &format!("-Cx' v / 2, node {k}"),
                );
                close(
                    &hu,
                    &plus(&gu0[su], tu, -0.5),
                    &format!("-Cu' v / 2, node {k}"),
                );
            }
        }
    }
}
