//! The iterate of the interior-point method on [`OcpQp`] and the operations
//! one iteration needs: residuals, the reduced Hessian, Newton directions
//! through the Riccati recursion, step lengths and the update.

use super::ipm::Scales;
use super::recursion::{LqData, Riccati};
use super::OcpQp;
use crate::ocp::dense::{gemm_tn, gemv_n, gemv_t};

/// Infinity norms of the KKT residuals and the mean complementarity.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Residuals {
    /// Stationarity.
    pub stat: f64,
    /// Dynamics.
    pub dyn_: f64,
    /// Row slacks.
    pub ineq: f64,
    /// Mean `s * lam` over the finite row ends.
    pub mu: f64,
    /// Duality gap `sum s * lam`.
    pub gap: f64,
}

impl Residuals {
    pub fn is_finite(&self) -> bool {
        self.stat.is_finite()
            && self.dyn_.is_finite()
            && self.ineq.is_finite()
            && self.mu.is_finite()
    }
}

/// A primal-dual iterate and every scratch buffer, sized at construction.
#[derive(Debug, Clone)]
pub(crate) struct Kkt {
    n: usize,
    nx: usize,
    nu: usize,
    active: usize,
    x: Vec<f64>,
    u: Vec<f64>,
    pi: Vec<f64>,
    has_l: Vec<bool>,
    has_u: Vec<bool>,
    sl: Vec<f64>,
    su: Vec<f64>,
    laml: Vec<f64>,
    lamu: Vec<f64>,
    cw: Vec<f64>,
    rl: Vec<f64>,
    ru: Vec<f64>,
    rdx: Vec<f64>,
    rdu: Vec<f64>,
    e: Vec<f64>,
    hq: Vec<f64>,
    hs: Vec<f64>,
    hr: Vec<f64>,
    gx: Vec<f64>,
    gu: Vec<f64>,
    dx: Vec<f64>,
    du: Vec<f64>,
    dpi: Vec<f64>,
    dsl: Vec<f64>,
    dsu: Vec<f64>,
    dlaml: Vec<f64>,
    dlamu: Vec<f64>,
    aff: [Vec<f64>; 4],
    row: Vec<f64>,
    dcx: Vec<f64>,
    dcu: Vec<f64>,
    riccati: Riccati,
}

impl Kkt {
    pub fn new(qp: &OcpQp) -> Self {
        let (n, nx, nu, m) = (qp.horizon(), qp.nx(), qp.nu(), qp.rows());
        let ng_max = (0..=n).map(|k| qp.ng(k)).max().unwrap_or(0);
        let v = |len: usize| vec![0.0; len];
        Self {
            n,
            nx,
            nu,
            active: 0,
            x: v((n + 1) * nx),
            u: v(n * nu),
            pi: v(n * nx),
            has_l: vec![false; m],
            has_u: vec![false; m],
            sl: v(m),
            su: v(m),
            laml: v(m),
            lamu: v(m),
            cw: v(m),
            rl: v(m),
            ru: v(m),
            rdx: v((n + 1) * nx),
            rdu: v(n * nu),
            e: v(n * nx),
            hq: v((n + 1) * nx * nx),
            hs: v(n * nx * nu),
            hr: v(n * nu * nu),
            gx: v((n + 1) * nx),
            gu: v(n * nu),
            dx: v((n + 1) * nx),
            du: v(n * nu),
            dpi: v(n * nx),
            dsl: v(m),
            dsu: v(m),
            dlaml: v(m),
            dlamu: v(m),
            aff: [v(m), v(m), v(m), v(m)],
            row: v(m),
            dcx: v(ng_max * nx),
            dcu: v(ng_max * nu),
            riccati: Riccati::new(n, nx, nu),
        }
    }

    pub fn states(&self) -> &[f64] {
        &self.x
    }

    pub fn inputs(&self) -> &[f64] {
        &self.u
    }

    pub fn multipliers(&self) -> &[f64] {
        &self.pi
    }

    pub fn row_multipliers(&self) -> (&[f64], &[f64]) {
        (&self.laml, &self.lamu)
    }

    /// `u = 0`, states rolled out from `x0`, `pi = 0`, slacks `max(slack, 1)`, multipliers 1.
    pub fn cold_start(&mut self, qp: &OcpQp) {
        let nx = self.nx;
        self.u.fill(0.0);
        self.pi.fill(0.0);
        self.x[..nx].copy_from_slice(&qp.x0);
        for k in 0..self.n {
            let (prev, next) = self.x.split_at_mut((k + 1) * nx);
            let xn = &mut next[..nx];
            xn.copy_from_slice(&qp.c[k * nx..(k + 1) * nx]);
            gemv_n(
                nx,
                nx,
                1.0,
                &qp.a[k * nx * nx..(k + 1) * nx * nx],
                &prev[k * nx..],
                1.0,
                xn,
            );
        }
        self.row_values(qp);
        self.active = 0;
        for i in 0..qp.rows() {
            self.has_l[i] = qp.lower[i].is_finite();
            self.has_u[i] = qp.upper[i].is_finite();
            let (cw, lo, hi) = (self.cw[i], qp.lower[i], qp.upper[i]);
            self.sl[i] = if self.has_l[i] {
                (cw - lo).max(1.0)
            } else {
                1.0
            };
            self.su[i] = if self.has_u[i] {
                (hi - cw).max(1.0)
            } else {
                1.0
            };
            self.laml[i] = if self.has_l[i] { 1.0 } else { 0.0 };
            self.lamu[i] = if self.has_u[i] { 1.0 } else { 0.0 };
            self.active += usize::from(self.has_l[i]) + usize::from(self.has_u[i]);
        }
    }

    /// The tolerance scales of `qp`.
    pub fn scales(&self, qp: &OcpQp) -> Scales {
        let amax = |v: &[f64]| {
            v.iter()
                .filter(|x| x.is_finite())
                .fold(0.0f64, |m, x| m.max(x.abs()))
        };
        let cost = 1.0 + amax(&qp.qx).max(amax(&qp.qu));
        let primal = 1.0
            + amax(&qp.c)
                .max(amax(&qp.x0))
                .max(amax(&qp.lower))
                .max(amax(&qp.upper));
        Scales { cost, primal }
    }

    /// `cw = Cx x + Cu u`, node by node.
    fn row_values(&mut self, qp: &OcpQp) {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        for k in 0..=n {
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            if ng == 0 {
                continue;
            }
            let cw = &mut self.cw[o..o + ng];
            gemv_n(
                ng,
                nx,
                1.0,
                qp.cx_k(k),
                &self.x[k * nx..(k + 1) * nx],
                0.0,
                cw,
            );
            if k < n {
                gemv_n(
                    ng,
                    nu,
                    1.0,
                    qp.cu_k(k),
                    &self.u[k * nu..(k + 1) * nu],
                    1.0,
                    cw,
                );
            }
        }
    }

    /// Every residual at the current iterate (stored for the directions).
    pub fn residuals(&mut self, qp: &OcpQp) -> Residuals {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        let (xx, xu, uu) = (nx * nx, nx * nu, nu * nu);
        self.row_values(qp);
        let (mut ineq, mut comp) = (0.0f64, 0.0);
        for i in 0..qp.rows() {
            self.rl[i] = if self.has_l[i] {
                self.cw[i] - qp.lower[i] - self.sl[i]
            } else {
                0.0
            };
            self.ru[i] = if self.has_u[i] {
                qp.upper[i] - self.cw[i] - self.su[i]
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
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            let xk = &self.x[k * nx..(k + 1) * nx];
            let rx = &mut self.rdx[k * nx..(k + 1) * nx];
            rx.copy_from_slice(&qp.qx[k * nx..(k + 1) * nx]);
            gemv_n(nx, nx, 1.0, &qp.q[k * xx..(k + 1) * xx], xk, 1.0, rx);
            gemv_t(ng, nx, -1.0, qp.cx_k(k), &self.row[o..o + ng], 1.0, rx);
            if k > 0 {
                rx.iter_mut()
                    .zip(&self.pi[(k - 1) * nx..k * nx])
                    .for_each(|(r, p)| *r -= p);
            }
            if k < n {
                let uk = &self.u[k * nu..(k + 1) * nu];
                let pik = &self.pi[k * nx..(k + 1) * nx];
                gemv_n(nx, nu, 1.0, &qp.s[k * xu..(k + 1) * xu], uk, 1.0, rx);
                gemv_t(nx, nx, 1.0, &qp.a[k * xx..(k + 1) * xx], pik, 1.0, rx);
                let ru = &mut self.rdu[k * nu..(k + 1) * nu];
                ru.copy_from_slice(&qp.qu[k * nu..(k + 1) * nu]);
                gemv_n(nu, nu, 1.0, &qp.r[k * uu..(k + 1) * uu], uk, 1.0, ru);
                gemv_t(nx, nu, 1.0, &qp.s[k * xu..(k + 1) * xu], xk, 1.0, ru);
                gemv_t(nx, nu, 1.0, &qp.b[k * xu..(k + 1) * xu], pik, 1.0, ru);
                gemv_t(ng, nu, -1.0, qp.cu_k(k), &self.row[o..o + ng], 1.0, ru);
                stat = ru.iter().fold(stat, |m, v| m.max(v.abs()));
                // e_k = -(A x_k + B u_k + c_k - x_{k+1}).
                let e = &mut self.e[k * nx..(k + 1) * nx];
                e.copy_from_slice(&self.x[(k + 1) * nx..(k + 2) * nx]);
                e.iter_mut()
                    .zip(&qp.c[k * nx..(k + 1) * nx])
                    .for_each(|(v, c)| *v -= c);
                gemv_n(nx, nx, -1.0, &qp.a[k * xx..(k + 1) * xx], xk, 1.0, e);
                gemv_n(nx, nu, -1.0, &qp.b[k * xu..(k + 1) * xu], uk, 1.0, e);
                dyn_ = e.iter().fold(dyn_, |m, v| m.max(v.abs()));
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

    /// Reduced Hessian `H + C' diag(lam/s) C` and its Riccati factorisation;
    /// false if it is not positive definite.
    pub fn factorise(&mut self, qp: &OcpQp) -> bool {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        self.hq.copy_from_slice(&qp.q);
        self.hs.copy_from_slice(&qp.s);
        self.hr.copy_from_slice(&qp.r);
        for i in 0..qp.rows() {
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
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            if ng == 0 {
                continue;
            }
            let d = &self.row[o..o + ng];
            let cx = qp.cx_k(k);
            scale_rows(ng, nx, d, cx, &mut self.dcx);
            gemm_tn(
                nx,
                nx,
                ng,
                1.0,
                cx,
                &self.dcx,
                1.0,
                &mut self.hq[k * nx * nx..(k + 1) * nx * nx],
            );
            if k < n {
                let cu = qp.cu_k(k);
                scale_rows(ng, nu, d, cu, &mut self.dcu);
                gemm_tn(
                    nx,
                    nu,
                    ng,
                    1.0,
                    cx,
                    &self.dcu,
                    1.0,
                    &mut self.hs[k * nx * nu..(k + 1) * nx * nu],
                );
                gemm_tn(
                    nu,
                    nu,
                    ng,
                    1.0,
                    cu,
                    &self.dcu,
                    1.0,
                    &mut self.hr[k * nu * nu..(k + 1) * nu * nu],
                );
            }
        }
        let lq = LqData {
            a: &qp.a,
            b: &qp.b,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.factorise(&lq)
    }

    /// The Newton direction for the complementarity target `target_mu`, with the
    /// Mehrotra second-order term of the stored affine direction if `corrector`.
    pub fn direction(&mut self, qp: &OcpQp, target_mu: f64, corrector: bool) {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        let m = qp.rows();
        for i in 0..m {
            let mut ev = 0.0;
            if self.has_l[i] {
                let rc = self.sl[i] * self.laml[i] - target_mu
                    + if corrector {
                        self.aff[0][i] * self.aff[2][i]
                    } else {
                        0.0
                    };
                self.dlaml[i] = rc; // complementarity residual, kept for the recovery below
                ev += (rc + self.laml[i] * self.rl[i]) / self.sl[i];
            }
            if self.has_u[i] {
                let rc = self.su[i] * self.lamu[i] - target_mu
                    + if corrector {
                        self.aff[1][i] * self.aff[3][i]
                    } else {
                        0.0
                    };
                self.dlamu[i] = rc;
                ev -= (rc + self.lamu[i] * self.ru[i]) / self.su[i];
            }
            self.row[i] = ev;
        }
        self.gx.copy_from_slice(&self.rdx);
        self.gu.copy_from_slice(&self.rdu);
        for k in 0..=n {
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            gemv_t(
                ng,
                nx,
                1.0,
                qp.cx_k(k),
                &self.row[o..o + ng],
                1.0,
                &mut self.gx[k * nx..(k + 1) * nx],
            );
            if k < n {
                gemv_t(
                    ng,
                    nu,
                    1.0,
                    qp.cu_k(k),
                    &self.row[o..o + ng],
                    1.0,
                    &mut self.gu[k * nu..(k + 1) * nu],
                );
            }
        }
        let lq = LqData {
            a: &qp.a,
            b: &qp.b,
            hq: &self.hq,
            hs: &self.hs,
            hr: &self.hr,
        };
        self.riccati.solve(
            &lq,
            &self.gx,
            &self.gu,
            &self.e,
            &mut self.dx,
            &mut self.du,
            &mut self.dpi,
        );
        for k in 0..=n {
            let (o, ng) = (qp.row_offset(k), qp.ng(k));
            if ng == 0 {
                continue;
            }
            let dcw = &mut self.row[o..o + ng];
            gemv_n(
                ng,
                nx,
                1.0,
                qp.cx_k(k),
                &self.dx[k * nx..(k + 1) * nx],
                0.0,
                dcw,
            );
            if k < n {
                gemv_n(
                    ng,
                    nu,
                    1.0,
                    qp.cu_k(k),
                    &self.du[k * nu..(k + 1) * nu],
                    1.0,
                    dcw,
                );
            }
        }
        for i in 0..m {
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

    /// The largest step in `[0, 1]` keeping every slack and multiplier nonnegative.
    pub fn max_step(&self) -> f64 {
        let mut alpha = 1.0f64;
        for (v, d) in [
            (&self.sl, &self.dsl),
            (&self.su, &self.dsu),
            (&self.laml, &self.dlaml),
            (&self.lamu, &self.dlamu),
        ] {
            for (vi, di) in v.iter().zip(d.iter()) {
                if *di < 0.0 {
                    alpha = alpha.min(-vi / di);
                }
            }
        }
        alpha
    }

    /// Mean complementarity after a step of `alpha`.
    pub fn mu_after(&self, alpha: f64) -> f64 {
        if self.active == 0 {
            return 0.0;
        }
        let mut sum = 0.0;
        for i in 0..self.sl.len() {
            if self.has_l[i] {
                sum += (self.sl[i] + alpha * self.dsl[i]) * (self.laml[i] + alpha * self.dlaml[i]);
            }
            if self.has_u[i] {
                sum += (self.su[i] + alpha * self.dsu[i]) * (self.lamu[i] + alpha * self.dlamu[i]);
            }
        }
        sum / self.active as f64
    }

    /// Stores the current direction's slack and multiplier parts as the affine one.
    pub fn keep_affine(&mut self) {
        self.aff[0].copy_from_slice(&self.dsl);
        self.aff[1].copy_from_slice(&self.dsu);
        self.aff[2].copy_from_slice(&self.dlaml);
        self.aff[3].copy_from_slice(&self.dlamu);
    }

    /// Moves the iterate by `alpha` along the direction; false if it is not finite.
    pub fn take_step(&mut self, alpha: f64) -> bool {
        let pairs: [(&mut Vec<f64>, &Vec<f64>); 7] = [
            (&mut self.x, &self.dx),
            (&mut self.u, &self.du),
            (&mut self.pi, &self.dpi),
            (&mut self.sl, &self.dsl),
            (&mut self.su, &self.dsu),
            (&mut self.laml, &self.dlaml),
            (&mut self.lamu, &self.dlamu),
        ];
        let mut finite = true;
        for (v, d) in pairs {
            for (vi, di) in v.iter_mut().zip(d.iter()) {
                *vi += alpha * di;
                finite &= vi.is_finite();
            }
        }
        finite
    }

    /// The largest row multiplier.
    pub fn max_dual(&self) -> f64 {
        self.laml
            .iter()
            .chain(&self.lamu)
            .fold(0.0f64, |m, v| m.max(*v))
    }
}

/// `out = diag(d) c` for `c: rows x cols`.
fn scale_rows(rows: usize, cols: usize, d: &[f64], c: &[f64], out: &mut [f64]) {
    for j in 0..cols {
        for i in 0..rows {
            out[j * rows + i] = d[i] * c[j * rows + i];
        }
    }
}
