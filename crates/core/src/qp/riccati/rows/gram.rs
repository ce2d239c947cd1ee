//! The rows' term of the reduced Hessian, `[Q S; S' R] = H + C' diag(d) C`
//! on the entries the rows read. Each node's Gram matrix
//! `Cc_k' diag(d_k) Cc_k` over its read columns is formed densely (its upper
//! triangle, [`LANES`] entries of a column at a time from the node's panels),
//! then scattered into `Q`, `S` and `R` by index lists planned once per load
//! (the read columns can change from problem to problem), so an iteration
//! spends no branch on where an entry goes.

use super::{padded, PackedRows, LANES};

/// Where Gram entries go in one kind of Hessian block (`Q`, `S` or `R`):
/// `(gram index, flat index)` pairs, every one checked at planning against
/// the lengths the Gram matrices and the block have.
#[derive(Debug, Clone)]
pub(crate) struct Scatter {
    /// `h[dst] = base[dst] + gram[g]`.
    set: Vec<(u32, u32)>,
    /// `h[dst] += gram[g]`: the diagonals of boxed entries, which the box
    /// update has already written from the problem's.
    add: Vec<(u32, u32)>,
    /// Every `dst` is below this, the length of the block.
    h_len: usize,
    /// Every `g` is below this, the length of the Gram matrices.
    gram_len: usize,
}

impl Scatter {
    /// An empty plan into a block of `h_len` entries from Gram matrices of
    /// `gram_len` (room for `h_len` destinations of each kind, so planning
    /// never reallocates).
    pub fn new(h_len: usize, gram_len: usize) -> Self {
        Self {
            set: Vec::with_capacity(h_len),
            add: Vec::with_capacity(h_len),
            h_len,
            gram_len,
        }
    }

    fn clear(&mut self) {
        self.set.clear();
        self.add.clear();
    }

    fn push(&mut self, g: usize, dst: usize, onto_box: bool) {
        assert!(
            g < self.gram_len && dst < self.h_len,
            "Gram scatter: entry {g} of {} to {dst} of {}",
            self.gram_len,
            self.h_len
        );
        let pair = (
            u32::try_from(g).expect("Gram index exceeds u32"),
            u32::try_from(dst).expect("Hessian index exceeds u32"),
        );
        if onto_box {
            self.add.push(pair);
        } else {
            self.set.push(pair);
        }
    }

    fn apply(&self, gram: &[f64], base: &[f64], h: &mut [f64]) {
        assert!(gram.len() >= self.gram_len && base.len() >= self.h_len && h.len() >= self.h_len);
        for &(g, dst) in &self.set {
            let (g, dst) = (g as usize, dst as usize);
            // SAFETY: `push` admitted only `g < gram_len <= gram.len()` and
            // `dst < h_len <= base.len(), h.len()` (asserted above).
            unsafe { *h.get_unchecked_mut(dst) = base.get_unchecked(dst) + gram.get_unchecked(g) };
        }
        for &(g, dst) in &self.add {
            let (g, dst) = (g as usize, dst as usize);
            // SAFETY: as above.
            unsafe { *h.get_unchecked_mut(dst) += gram.get_unchecked(g) };
        }
    }
}

impl PackedRows {
    /// Plans the scatter of every node's Gram matrix for the read columns
    /// just packed: `Q` both triangles, `S` once, `R` both triangles.
    pub(super) fn plan_scatter(&mut self) {
        let (nx, nc) = (self.nx, self.nc);
        let nu = nc - nx;
        let (xx, xu, uu) = (nx * nx, nx * nu, nu * nu);
        self.to_q.clear();
        self.to_s.clear();
        self.to_r.clear();
        self.gram_off[0] = 0;
        for k in 0..self.nnz.len() {
            let nz = &self.nz[k * nc..k * nc + self.nnz[k]];
            let boxed = &self.boxed[k * nc..(k + 1) * nc];
            let (o, nnz) = (self.gram_off[k], nz.len());
            let stride = padded(nnz);
            for (b, &jb) in nz.iter().enumerate() {
                for (a, &ja) in nz[..=b].iter().enumerate() {
                    let g = o + b * stride + a;
                    // ja <= jb (nz is increasing).
                    if jb < nx {
                        self.to_q
                            .push(g, k * xx + jb * nx + ja, ja == jb && boxed[jb]);
                        if ja != jb {
                            self.to_q.push(g, k * xx + ja * nx + jb, false);
                        }
                    } else if ja < nx {
                        self.to_s.push(g, k * xu + (jb - nx) * nx + ja, false);
                    } else {
                        let (ia, ib) = (ja - nx, jb - nx);
                        self.to_r
                            .push(g, k * uu + ib * nu + ia, ia == ib && boxed[jb]);
                        if ia != ib {
                            self.to_r.push(g, k * uu + ia * nu + ib, false);
                        }
                    }
                }
            }
            self.gram_off[k + 1] = o + nnz * stride;
        }
    }

    /// Writes `H + C' diag(d) C` on every entry some row reads: `h = (hq, hs,
    /// hr)` from the problem's `base = (q, s, r)` and the weights `d` of all
    /// rows; on a boxed diagonal it adds to what the box update wrote there.
    pub fn set_hessian(
        &mut self,
        d: &[f64],
        base: (&[f64], &[f64], &[f64]),
        h: (&mut [f64], &mut [f64], &mut [f64]),
    ) {
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            unsafe { grams_avx(self, d) };
        } else {
            self.grams(d);
        }
        #[cfg(not(target_arch = "x86_64"))]
        self.grams(d);
        self.to_q.apply(&self.gram, base.0, h.0);
        self.to_s.apply(&self.gram, base.1, h.1);
        self.to_r.apply(&self.gram, base.2, h.2);
    }

    /// Every node's Gram matrix for the row weights `d` (inlined into each
    /// instruction set's build).
    #[inline(always)]
    fn grams(&mut self, d: &[f64]) {
        for &k in &self.live {
            let rows = self.row_off[k]..self.row_off[k + 1];
            let ng = rows.len();
            let (c, panels, gram) = (
                &self.c[self.off[k]..self.off[k + 1]],
                &self.panels[self.panel_off[k]..self.panel_off[k + 1]],
                &mut self.gram[self.gram_off[k]..self.gram_off[k + 1]],
            );
            let weighted = &mut self.weighted[..panels.len()];
            if ng == LANES {
                node_gram::<LANES>(ng, c, panels, &d[rows], weighted, gram);
            } else {
                node_gram::<0>(ng, c, panels, &d[rows], weighted, gram);
            }
        }
    }
}

/// [`PackedRows::grams`] compiled for AVX2 + FMA (no product is fused: the
/// results are the portable build's).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn grams_avx(rows: &mut PackedRows, d: &[f64]) {
    rows.grams(d);
}

/// One node's Gram matrix `C' diag(d) C` (`ng` rows, `NG` the count if not
/// 0; `c` its read columns, `panels` the same by [`LANES`]) into `gram`, one
/// column of the padded length per read column, the entries on and above
/// the diagonal written (by whole panels). Every entry is the sum over the
/// rows in order of `(c_ra d_r) c_rb`, from 0.
#[inline(always)]
fn node_gram<const NG: usize>(
    ng: usize,
    c: &[f64],
    panels: &[f64],
    d: &[f64],
    weighted: &mut [f64],
    gram: &mut [f64],
) {
    let ng = if NG == 0 { ng } else { NG };
    let (d, panel) = (&d[..ng], ng * LANES);
    for (wp, cp) in weighted
        .chunks_exact_mut(panel)
        .zip(panels.chunks_exact(panel))
    {
        for ((w, c), dr) in wp
            .chunks_exact_mut(LANES)
            .zip(cp.chunks_exact(LANES))
            .zip(d)
        {
            for l in 0..LANES {
                w[l] = c[l] * dr;
            }
        }
    }
    let stride = weighted.len() / ng;
    for (b, (col, cb)) in gram
        .chunks_exact_mut(stride)
        .zip(c.chunks_exact(ng))
        .enumerate()
    {
        let cb = &cb[..ng];
        for (g, wp) in col
            .chunks_exact_mut(LANES)
            .zip(weighted.chunks_exact(panel))
            .take(b / LANES + 1)
        {
            let mut acc = [0.0f64; LANES];
            for (w, cr) in wp.chunks_exact(LANES).zip(cb) {
                for l in 0..LANES {
                    acc[l] += w[l] * cr;
                }
            }
            g.copy_from_slice(&acc);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{tests::problem, PackedRows};
    use crate::linalg::kernels::Kernels;
    use crate::qp::OcpQp;
    use nalgebra::DMatrix;

    #[test]
    fn set_hessian_adds_the_dense_gram_on_the_read_entries() {
        for kernels in [Kernels::portable(), Kernels::detect()] {
            let qp = problem();
            let mut rows = PackedRows::new(&qp);
            rows.kernels = kernels;
            check(&mut rows, &qp);
            // Other read columns: the scatter is planned again, and back.
            let mut other = qp.clone();
            other.cx_k_mut(1)[..4].fill(0.5);
            other.cu_k_mut(0)[2..4].fill(0.0);
            check(&mut rows, &other);
            check(&mut rows, &qp);
        }
    }

    /// Loads `qp` into `rows` and compares `set_hessian` with the dense
    /// `H + C_k' diag(d_k) C_k` of every node.
    fn check(rows: &mut PackedRows, qp: &OcpQp) {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        rows.load(qp);
        let d: Vec<f64> = (0..qp.rows())
            .map(|i| 0.25 + (i * 5 % 7) as f64 * 0.5)
            .collect();
        let dbox = 10.0;
        let q: Vec<f64> = (0..(n + 1) * nx * nx).map(|i| i as f64).collect();
        let s: Vec<f64> = (0..n * nx * nu).map(|i| 100.0 + i as f64).collect();
        let r: Vec<f64> = (0..n * nu * nu).map(|i| 200.0 + i as f64).collect();
        // Garbage everywhere but the box diagonals, which hold `base + dbox`.
        let (mut hq, mut hs, mut hr) = (
            vec![-1e3; q.len()],
            vec![-1e3; s.len()],
            vec![-1e3; r.len()],
        );
        for k in 0..=n {
            for &i in qp.box_index(k) {
                if i < nu {
                    hr[k * nu * nu + i * (nu + 1)] = r[k * nu * nu + i * (nu + 1)] + dbox;
                } else {
                    let j = i - nu;
                    hq[k * nx * nx + j * (nx + 1)] = q[k * nx * nx + j * (nx + 1)] + dbox;
                }
            }
        }
        let before = (hq.clone(), hs.clone(), hr.clone());
        rows.set_hessian(&d, (&q, &s, &r), (&mut hq, &mut hs, &mut hr));
        for k in 0..=n {
            // w_k = [x_k; u_k]: the dense C_k = [Cx_k Cu_k] and its Gram.
            let (ng, nw) = (qp.ng(k), if k < n { nx + nu } else { nx });
            let c = DMatrix::from_fn(ng, nw, |i, j| {
                if j < nx {
                    qp.cx_k(k)[j * ng + i]
                } else {
                    qp.cu_k(k)[(j - nx) * ng + i]
                }
            });
            let dk = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(
                &d[qp.row_offset(k)..qp.row_offset(k) + ng],
            ));
            let g = c.transpose() * dk * &c;
            let read = |j: usize| c.column(j).iter().any(|v| *v != 0.0);
            for jb in 0..nw {
                for ja in 0..nw {
                    let (got, base, old) = if jb < nx && ja < nx {
                        let e = k * nx * nx + jb * nx + ja;
                        (hq[e], q[e], before.0[e])
                    } else if ja < nx {
                        let e = k * nx * nu + (jb - nx) * nx + ja;
                        (hs[e], s[e], before.1[e])
                    } else if jb < nx {
                        continue; // S' is not stored.
                    } else {
                        let e = k * nu * nu + (jb - nx) * nu + ja - nx;
                        (hr[e], r[e], before.2[e])
                    };
                    let expect = if read(ja) && read(jb) {
                        let boxed = ja == jb && (old != -1e3);
                        base + if boxed { dbox } else { 0.0 } + g[(ja, jb)]
                    } else {
                        old
                    };
                    assert!(
                        (got - expect).abs() <= 1e-12 * expect.abs().max(1.0),
                        "node {k} entry ({ja}, {jb}): {got} != {expect}"
                    );
                }
            }
        }
    }
}
