//! The Newton system of one iteration: the reduced Hessian
//! `H + C' diag(lam/s) C`, its Riccati factorisation, and the directions
//! (predictor and corrector) through it.

use super::Kkt;
use crate::qp::riccati::recursion::LqData;
use crate::qp::riccati::OcpQp;

impl Kkt {
    /// Reduced Hessian `H + C' diag(lam/s) C` and its Riccati factorisation;
    /// false if it is not positive definite.
    pub fn factorise(&mut self, qp: &OcpQp) -> bool {
        let (n, nx, nu, nb) = (self.n, self.nx, self.nu, self.nb);
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
        for i in 0..self.lo.len() {
            let wl = if self.has_l[i] {
                self.laml[i] / self.sl[i]
            } else {
                0.0
            };
            let wu = if self.has_u[i] {
                self.lamu[i] / self.su[i]
            } else {
                0.0
            };
            self.row[i] = wl + wu;
        }
        for k in 0..=n {
            let (hq, hs, hr) = (
                &mut self.hq[k * xx..(k + 1) * xx],
                &mut self.hs[(k * xu).min(n * xu)..((k + 1) * xu).min(n * xu)],
                &mut self.hr[(k * uu).min(n * uu)..((k + 1) * uu).min(n * uu)],
            );
            let (q, qs, r) = (
                &qp.q[k * xx..(k + 1) * xx],
                &qp.s[(k * xu).min(n * xu)..((k + 1) * xu).min(n * xu)],
                &qp.r[(k * uu).min(n * uu)..((k + 1) * uu).min(n * uu)],
            );
            // Every entry an earlier iteration changed is written afresh from
            // the problem's (`load` copied every other): box diagonals first.
            let o = qp.box_offset(k);
            for (d, &i) in self.row[o..o + qp.nb(k)].iter().zip(qp.box_index(k)) {
                if i < nu {
                    hr[i * nu + i] = r[i * nu + i] + d;
                } else {
                    let j = i - nu;
                    hq[j * nx + j] = q[j * nx + j] + d;
                }
            }
            let (nz, cc) = self.rows.node(k);
            let ng = qp.ng(k);
            if nz.is_empty() {
                continue;
            }
            // C' diag(d) C over the columns the rows read, from the weighted
            // columns diag(d) c_a, into [Q S; S' R] (onto a box's diagonal
            // where the column is boxed, else onto the problem's entry).
            let d = &self.row[nb + qp.row_offset(k)..nb + qp.row_offset(k) + ng];
            let dc = &mut self.weighted[..cc.len()];
            for (w, c) in dc.chunks_exact_mut(ng).zip(cc.chunks_exact(ng)) {
                w.iter_mut().zip(c).zip(d).for_each(|((w, c), d)| *w = c * d);
            }
            let boxed = &self.boxed[k * nc..(k + 1) * nc];
            for (b, (&jb, cb)) in nz.iter().zip(cc.chunks_exact(ng)).enumerate() {
                for (&ja, da) in nz[..=b].iter().zip(dc.chunks_exact(ng)) {
                    let v: f64 = da.iter().zip(cb).map(|(x, y)| x * y).sum();
                    // ja <= jb: x-x into Q (both triangles), x-u into S, u-u into R (both triangles).
                    if jb < nx {
                        if ja == jb {
                            let base = if boxed[jb] { hq[jb * nx + jb] } else { q[jb * nx + jb] };
                            hq[jb * nx + jb] = base + v;
                        } else {
                            hq[jb * nx + ja] = q[jb * nx + ja] + v;
                            hq[ja * nx + jb] = q[ja * nx + jb] + v;
                        }
                    } else if ja < nx {
                        let e = (jb - nx) * nx + ja;
                        hs[e] = qs[e] + v;
                    } else {
                        let (ia, ib) = (ja - nx, jb - nx);
                        if ia == ib {
                            let base = if boxed[jb] { hr[ib * nu + ib] } else { r[ib * nu + ib] };
                            hr[ib * nu + ib] = base + v;
                        } else {
                            hr[ib * nu + ia] = r[ib * nu + ia] + v;
                            hr[ia * nu + ib] = r[ia * nu + ib] + v;
                        }
                    }
                }
            }
        }
        let lq = LqData {
            ab: &self.ab,
            abt: &self.abt,
            range: &self.range,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.factorise(&lq, &self.e)
    }

    /// The Newton direction for the complementarity target `target_mu`, with the
    /// Mehrotra second-order term of the stored affine direction if `corrector`.
    pub fn direction(&mut self, qp: &OcpQp, target_mu: f64, corrector: bool) {
        let (n, nx, nu, nb) = (self.n, self.nx, self.nu, self.nb);
        for i in 0..self.lo.len() {
            let mut ev = 0.0;
            if self.has_l[i] {
                let second = if corrector {
                    self.aff[0][i] * self.aff[2][i]
                } else {
                    0.0
                };
                let rc = self.sl[i] * self.laml[i] - target_mu + second;
                self.dlaml[i] = rc; // complementarity residual, kept for the recovery below
                ev += (rc + self.laml[i] * self.rl[i]) / self.sl[i];
            }
            if self.has_u[i] {
                let second = if corrector {
                    self.aff[1][i] * self.aff[3][i]
                } else {
                    0.0
                };
                let rc = self.su[i] * self.lamu[i] - target_mu + second;
                self.dlamu[i] = rc;
                ev -= (rc + self.lamu[i] * self.ru[i]) / self.su[i];
            }
            self.row[i] = ev;
        }
        self.gx.copy_from_slice(&self.rdx);
        self.gu.copy_from_slice(&self.rdu);
        for k in 0..=n {
            let gx = &mut self.gx[k * nx..(k + 1) * nx];
            if k < n {
                Self::add_transposed(
                    qp,
                    &self.rows,
                    nb,
                    k,
                    &self.row,
                    gx,
                    &mut self.gu[k * nu..(k + 1) * nu],
                    1.0,
                );
            } else {
                Self::add_transposed(qp, &self.rows, nb, k, &self.row, gx, &mut [], 1.0);
            }
        }
        let lq = LqData {
            ab: &self.ab,
            abt: &self.abt,
            range: &self.range,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.solve(
            &lq,
            &self.gx,
            &self.gu,
            &mut self.dx,
            &mut self.du,
            &mut self.dpi,
        );
        Self::constraint_values(qp, &self.rows, nb, &self.dx, &self.du, &mut self.row);
        for i in 0..self.lo.len() {
            if self.has_l[i] {
                self.dsl[i] = self.rl[i] + self.row[i];
                self.dlaml[i] = -(self.dlaml[i] + self.laml[i] * self.dsl[i]) / self.sl[i];
            } else {
                (self.dsl[i], self.dlaml[i]) = (0.0, 0.0);
            }
            if self.has_u[i] {
                self.dsu[i] = self.ru[i] - self.row[i];
                self.dlamu[i] = -(self.dlamu[i] + self.lamu[i] * self.dsu[i]) / self.su[i];
            } else {
                (self.dsu[i], self.dlamu[i]) = (0.0, 0.0);
            }
        }
    }
}
