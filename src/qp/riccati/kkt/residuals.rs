//! The KKT residuals of the iterate: computed afresh, or stepped after a
//! Newton step (every residual but complementarity is linear).

use super::{Kkt, Residuals};
use crate::ocp::dense::{gemv_n, gemv_t};
use crate::ocp::kernels::mul_add;
use crate::qp::riccati::OcpQp;

impl Kkt {
    /// Every residual at the current iterate (stored for the directions).
    pub fn residuals(&mut self, qp: &OcpQp) -> Residuals {
        let (n, nx, nu, nb) = (self.n, self.nx, self.nu, self.nb);
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
        self.values(qp);
        let (mut ineq, mut comp) = (0.0f64, 0.0);
        for i in 0..self.lo.len() {
            self.rl[i] = if self.has_l[i] {
                self.cw[i] - self.lo[i] - self.sl[i]
            } else {
                0.0
            };
            self.ru[i] = if self.has_u[i] {
                self.hi[i] - self.cw[i] - self.su[i]
            } else {
                0.0
            };
            ineq = ineq.max(self.rl[i].abs()).max(self.ru[i].abs());
            comp += self.sl[i] * self.laml[i] + self.su[i] * self.lamu[i];
            self.row[i] = self.laml[i] - self.lamu[i];
        }
        let mut stat = 0.0f64;
        let mut dyn_ = 0.0f64;
        for k in 0..=n {
            let xk = &self.x[k * nx..(k + 1) * nx];
            let rx = &mut self.rdx[k * nx..(k + 1) * nx];
            rx.copy_from_slice(&qp.qx[k * nx..(k + 1) * nx]);
            self.kernels
                .gemv(nx, nx, 1.0, &qp.q[k * xx..(k + 1) * xx], xk, 1.0, rx);
            if k > 0 {
                rx.iter_mut()
                    .zip(&self.pi[(k - 1) * nx..k * nx])
                    .for_each(|(r, p)| *r -= p);
            }
            if k < n {
                let ru = &mut self.rdu[k * nu..(k + 1) * nu];
                let (ab, range) = (
                    &self.ab[k * nx * nc..(k + 1) * nx * nc],
                    &self.range[k * nc..(k + 1) * nc],
                );
                let uk = &self.u[k * nu..(k + 1) * nu];
                let pik = &self.pi[k * nx..(k + 1) * nx];
                gemv_n(nx, nu, 1.0, &qp.s[k * xu..(k + 1) * xu], uk, 1.0, rx);
                self.kernels.gemv(
                    nc,
                    nx,
                    1.0,
                    &self.abt[k * nx * nc..(k + 1) * nx * nc],
                    pik,
                    0.0,
                    &mut self.tc,
                );
                rx.iter_mut().zip(&self.tc[..nx]).for_each(|(r, t)| *r += t);
                ru.copy_from_slice(&qp.qu[k * nu..(k + 1) * nu]);
                ru.iter_mut().zip(&self.tc[nx..]).for_each(|(r, t)| *r += t);
                gemv_n(nu, nu, 1.0, &qp.r[k * uu..(k + 1) * uu], uk, 1.0, ru);
                gemv_t(nx, nu, 1.0, &qp.s[k * xu..(k + 1) * xu], xk, 1.0, ru);
                Self::add_transposed(qp, &self.rows, nb, k, &self.row, rx, ru, -1.0);
                stat = ru.iter().fold(stat, |m, v| m.max(v.abs()));
                // e_k = A x_k + B u_k + c_k - x_{k+1}: the step's
                // dx_{k+1} = A dx_k + B du_k + e_k closes the gap.
                let e = &mut self.e[k * nx..(k + 1) * nx];
                e.iter_mut()
                    .zip(&qp.c[k * nx..(k + 1) * nx])
                    .zip(&self.x[(k + 1) * nx..(k + 2) * nx])
                    .for_each(|((v, c), xn)| *v = c - xn);
                mul_add(nx, ab, &range[..nx], 1.0, xk, e);
                mul_add(nx, &ab[xx..], &range[nx..], 1.0, uk, e);
                dyn_ = e.iter().fold(dyn_, |m, v| m.max(v.abs()));
            } else {
                Self::add_transposed(qp, &self.rows, nb, k, &self.row, rx, &mut [], -1.0);
            }
            if k > 0 {
                stat = self.rdx[k * nx..(k + 1) * nx]
                    .iter()
                    .fold(stat, |m, v| m.max(v.abs()));
            }
        }
        let mu = if self.active > 0 {
            comp / self.active as f64
        } else {
            0.0
        };
        Residuals {
            stat,
            dyn_,
            ineq,
            mu,
            gap: comp,
        }
    }

    /// The residuals after [`Kkt::take_step`] of `alpha` from an iterate whose
    /// residuals were `before`, without recomputing them: every equation but
    /// complementarity is linear and the Newton direction solves it, so the
    /// stored stationarity, dynamics and slack residuals shrink by `1 - alpha`
    /// (to rounding); the complementarity is the one `take_step` summed.
    pub fn stepped_residuals(&mut self, before: &Residuals, alpha: f64) -> Residuals {
        let f = 1.0 - alpha;
        for v in [&mut self.rl, &mut self.ru, &mut self.rdx, &mut self.rdu, &mut self.e] {
            v.iter_mut().for_each(|r| *r *= f);
        }
        let comp = self.comp;
        Residuals {
            stat: f * before.stat,
            dyn_: f * before.dyn_,
            ineq: f * before.ineq,
            mu: if self.active > 0 {
                comp / self.active as f64
            } else {
                0.0
            },
            gap: comp,
        }
    }
}
