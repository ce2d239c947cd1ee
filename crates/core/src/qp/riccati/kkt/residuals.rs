//! The KKT residuals of the iterate: computed afresh, or stepped after a
//! Newton step (every residual but complementarity is linear).

use super::{Kkt, Residuals};
use crate::linalg::dense::{dot, gemv_n};
use crate::linalg::kernels;
#[cfg(target_arch = "x86_64")]
use crate::linalg::ShapeFamily;
use crate::qp::OcpQp;

impl Kkt {
    /// Every residual at the current iterate (stored for the directions).
    pub fn residuals(&mut self, qp: &OcpQp) -> Residuals {
        self.values(qp);
        self.residuals_with(qp, false)
    }

    /// Every residual right after [`Kkt::warm_start`] or [`Kkt::cold_start`],
    /// which leave the constraint values of the iterate computed, `u = 0`
    /// and the states rolled out through the dynamics: the dynamics residual
    /// is then zero (to the rounding of the roll-out) and is set so, and the
    /// input terms are skipped; everything else is computed as by [`Kkt::residuals`].
    pub fn start_residuals(&mut self, qp: &OcpQp) -> Residuals {
        self.residuals_with(qp, true)
    }

    /// The residuals from the constraint values in `cw`; `start` as in [`Kkt::start_residuals`].
    fn residuals_with(&mut self, qp: &OcpQp, start: bool) -> Residuals {
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { (self.residuals_avx)(self, qp, start) };
        }
        self.residuals_body::<false>(qp, start, self.nx, self.nu)
    }

    /// [`Kkt::residuals_with`] for `nx`, `nu` (constants where the caller can
    /// make them so), with fused multiply-adds if `F`.
    #[inline(always)]
    fn residuals_body<const F: bool>(&mut self, qp: &OcpQp, start: bool, nx: usize, nu: usize) -> Residuals {
        let (n, nb) = (self.n, self.nb);
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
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
        // A cold start's `pi` is zero: `[A B]' pi` is skipped with it.
        let has_pi = !(start && self.pi.iter().all(|p| *p == 0.0));
        let mut stat = 0.0f64;
        let mut dyn_ = 0.0f64;
        for k in 0..=n {
            let xk = &self.x[k * nx..(k + 1) * nx];
            let rx = &mut self.rdx[k * nx..(k + 1) * nx];
            rx.copy_from_slice(&qp.qx[k * nx..(k + 1) * nx]);
            kernels::gemv::<F>(nx, nx, 1.0, &qp.q[k * xx..(k + 1) * xx], xk, 1.0, rx);
            if k > 0 {
                rx.iter_mut()
                    .zip(&self.pi[(k - 1) * nx..k * nx])
                    .for_each(|(r, p)| *r -= p);
            }
            if k < n {
                let ru = &mut self.rdu[k * nu..(k + 1) * nu];
                ru.copy_from_slice(&qp.qu[k * nu..(k + 1) * nu]);
                let uk = &self.u[k * nu..(k + 1) * nu];
                let sk = &qp.s[k * xu..(k + 1) * xu];
                // rx += S u, ru += S' x + R u, one pass over S's columns.
                for ((r, col), &uj) in ru.iter_mut().zip(sk.chunks_exact(nx)).zip(uk) {
                    *r += dot(col, xk);
                    if !start && uj != 0.0 {
                        rx.iter_mut().zip(col).for_each(|(r, c)| *r += uj * c);
                    }
                }
                if !start {
                    gemv_n(nu, nu, 1.0, &qp.r[k * uu..(k + 1) * uu], uk, 1.0, ru);
                }
                if has_pi {
                    kernels::gemv::<F>(
                        nc,
                        nx,
                        1.0,
                        &self.abt[k * nx * nc..(k + 1) * nx * nc],
                        &self.pi[k * nx..(k + 1) * nx],
                        0.0,
                        &mut self.tc,
                    );
                    rx.iter_mut().zip(&self.tc[..nx]).for_each(|(r, t)| *r += t);
                    ru.iter_mut().zip(&self.tc[nx..]).for_each(|(r, t)| *r += t);
                }
                Self::add_transposed(qp, &self.rows, nb, k, &self.row, rx, ru, -1.0);
                stat = ru.iter().fold(stat, |m, v| m.max(v.abs()));
                // e_k = A x_k + B u_k + c_k - x_{k+1}: the step's
                // dx_{k+1} = A dx_k + B du_k + e_k closes the gap.
                let e = &mut self.e[k * nx..(k + 1) * nx];
                if start {
                    e.fill(0.0);
                } else {
                    let ab = &self.ab[k * nx * nc..(k + 1) * nx * nc];
                    e.iter_mut()
                        .zip(&qp.c[k * nx..(k + 1) * nx])
                        .zip(&self.x[(k + 1) * nx..(k + 2) * nx])
                        .for_each(|((v, c), xn)| *v = c - xn);
                    kernels::gemv::<F>(nx, nx, 1.0, &ab[..xx], xk, 1.0, e);
                    kernels::gemv::<F>(nx, nu, 1.0, &ab[xx..], uk, 1.0, e);
                    dyn_ = e.iter().fold(dyn_, |m, v| m.max(v.abs()));
                }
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

/// [`Kkt::residuals_with`] compiled for AVX2 + FMA, for `NX x NU` stages
/// (`0, 0`: the iterate's own dimensions).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn residuals_avx<const NX: usize, const NU: usize>(k: &mut Kkt, qp: &OcpQp, start: bool) -> Residuals {
    let (nx, nu) = if NX == 0 { (k.nx, k.nu) } else { (NX, NU) };
    k.residuals_body::<true>(qp, start, nx, nu)
}

/// [`residuals_avx`] for every stage shape.
#[cfg(target_arch = "x86_64")]
pub(super) struct ResidualsAvx;

#[cfg(target_arch = "x86_64")]
impl ShapeFamily for ResidualsAvx {
    type Fn = unsafe fn(&mut Kkt, &OcpQp, bool) -> Residuals;
    fn at<const NX: usize, const NU: usize>() -> Self::Fn {
        residuals_avx::<NX, NU>
    }
}
