//! The rows' term of the reduced Hessian, `[Q S; S' R] = H + C' diag(d) C`
//! on the entries the rows read. Each node's Gram matrix
//! `Cc_k' diag(d_k) Cc_k` over its read columns is formed densely, then
//! scattered into `Q`, `S` and `R` by index lists planned once per load (the
//! read columns can change from problem to problem), so an iteration spends
//! no branch on where an entry goes.

use super::PackedRows;
use crate::ocp::dense::axpy;

/// Where Gram entries go in one kind of Hessian block (`Q`, `S` or `R`):
/// `(gram index, flat index)` pairs.
#[derive(Debug, Clone)]
pub(crate) struct Scatter {
    /// `h[dst] = base[dst] + gram[g]`.
    set: Vec<(u32, u32)>,
    /// `h[dst] += gram[g]`: the diagonals of boxed entries, which the box
    /// update has already written from the problem's.
    add: Vec<(u32, u32)>,
}

impl Scatter {
    /// Room for `n` destinations of each kind (so planning never reallocates).
    pub fn with_capacity(n: usize) -> Self {
        Self {
            set: Vec::with_capacity(n),
            add: Vec::with_capacity(n),
        }
    }

    fn clear(&mut self) {
        self.set.clear();
        self.add.clear();
    }

    fn push(&mut self, g: usize, dst: usize, onto_box: bool) {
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
        for &(g, dst) in &self.set {
            let (g, dst) = (g as usize, dst as usize);
            h[dst] = base[dst] + gram[g];
        }
        for &(g, dst) in &self.add {
            h[dst as usize] += gram[g as usize];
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
            for (b, &jb) in nz.iter().enumerate() {
                for (a, &ja) in nz[..=b].iter().enumerate() {
                    let g = o + b * nnz + a;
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
            self.gram_off[k + 1] = o + nnz * nnz;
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
        for k in 0..self.nnz.len() {
            let (nnz, rows) = (self.nnz[k], self.row_off[k]..self.row_off[k + 1]);
            if nnz == 0 {
                continue;
            }
            let dk = &d[rows];
            let (ct, gram) = (
                &self.ct[self.off[k]..self.off[k + 1]],
                &mut self.gram[self.gram_off[k]..self.gram_off[k + 1]],
            );
            // Row by row, every column at full length (fixed trip counts):
            // G[.., b] += (d_r c_r) c_r[b].
            let dct = &mut self.weighted[..ct.len()];
            for ((w, c), d) in dct.chunks_exact_mut(nnz).zip(ct.chunks_exact(nnz)).zip(dk) {
                w.iter_mut().zip(c).for_each(|(w, c)| *w = c * d);
            }
            gram.fill(0.0);
            for (w, c) in dct.chunks_exact(nnz).zip(ct.chunks_exact(nnz)) {
                for (col, cb) in gram.chunks_exact_mut(nnz).zip(c) {
                    axpy(*cb, w, col);
                }
            }
        }
        self.to_q.apply(&self.gram, base.0, h.0);
        self.to_s.apply(&self.gram, base.1, h.1);
        self.to_r.apply(&self.gram, base.2, h.2);
    }
}

#[cfg(test)]
mod tests {
    use super::super::PackedRows;
    use crate::qp::riccati::OcpQp;
    use nalgebra::DMatrix;

    /// N = 2, NX = 3, NU = 2; boxes on u_0 (node 0), u_1 and x_1 (node 1),
    /// x_2 (node 2); rows 2, 3, 1, node 1's never reading x_0.
    fn problem() -> OcpQp {
        let boxes = vec![vec![0], vec![1, 2 + 1], vec![2 + 2]];
        let mut qp = OcpQp::with_boxes(2, 3, 2, &boxes, &[2, 3, 1]).unwrap();
        let mut v = 0.3;
        let mut next = || {
            v = (v * 7.31 + 0.17) % 2.0 - 1.0;
            v
        };
        qp.cx.iter_mut().for_each(|c| *c = next());
        qp.cu.iter_mut().for_each(|c| *c = next());
        qp.cx_k_mut(1)[..3].fill(0.0);
        qp
    }

    #[test]
    fn set_hessian_adds_the_dense_gram_on_the_read_entries() {
        let qp = problem();
        let mut rows = PackedRows::new(&qp);
        check(&mut rows, &qp);
        // Other read columns: the scatter is planned again, and back.
        let mut other = qp.clone();
        other.cx_k_mut(1)[..3].fill(0.5);
        other.cu_k_mut(0)[2..4].fill(0.0);
        check(&mut rows, &other);
        check(&mut rows, &qp);
    }

    /// Loads `qp` into `rows` and compares `set_hessian` with the dense
    /// `H + C_k' diag(d_k) C_k` of every node.
    fn check(rows: &mut PackedRows, qp: &OcpQp) {
        let (n, nx, nu) = (2, 3, 2);
        rows.load(qp);
        let d = [0.5, 2.0, 1.5, 0.25, 3.0, 0.75];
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
