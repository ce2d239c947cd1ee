//! The iterate of the interior-point method on [`OcpQp`] and the operations
//! one iteration needs: residuals, the reduced Hessian, Newton directions
//! through the Riccati recursion, step lengths and the update.
//!
//! Every inequality is one entry of flat arrays: the box bounds of all nodes
//! first (indices `0..nb`), then the general rows (`nb..nb + ng`). A box adds
//! a diagonal entry to the reduced Hessian and reads one variable; a general
//! row adds `C' d C` and reads `C w`.

use super::ipm::Scales;
use crate::ocp::kernels::{mul_add, profile, Kernels};
use super::recursion::{LqData, Riccati};
use super::rows::PackedRows;
use super::OcpQp;
use crate::ocp::dense::{gemv_n, gemv_t, transpose};

/// Infinity norms of the KKT residuals and the mean complementarity.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Residuals {
    /// Stationarity.
    pub stat: f64,
    /// Dynamics.
    pub dyn_: f64,
    /// Inequality slacks.
    pub ineq: f64,
    /// Mean `s * lam` over the finite bound ends.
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
    kernels: Kernels,
    n: usize,
    nx: usize,
    nu: usize,
    /// Number of box bounds (the first entries of every inequality array).
    nb: usize,
    active: usize,
    ab: Vec<f64>,
    abt: Vec<f64>,
    range: Vec<(usize, usize)>,
    x: Vec<f64>,
    u: Vec<f64>,
    pi: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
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
    /// `[A B]' v` scratch.
    tc: Vec<f64>,
    /// The general rows, packed to the columns they read.
    rows: PackedRows,
    /// One node's packed row columns scaled by the rows' weights, `diag(d) C`.
    weighted: Vec<f64>,
    /// Per node (`NX + NU` slots, `w_k = [x_k; u_k]`), whether the entry has a box bound.
    boxed: Vec<bool>,
    riccati: Riccati,
}

impl Kkt {
    pub fn new(qp: &OcpQp) -> Self {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        let m = qp.boxes() + qp.rows();
        let v = |len: usize| vec![0.0; len];
        Self {
            kernels: Kernels::detect(),
            n,
            nx,
            nu,
            nb: qp.boxes(),
            active: 0,
            ab: v(n * nx * (nx + nu)),
            abt: v(n * nx * (nx + nu)),
            tc: v(nx + nu),
            rows: PackedRows::new(qp),
            weighted: v(qp.rows() * (nx + nu)),
            boxed: (0..=n)
                .flat_map(|k| {
                    (0..nx + nu).map(move |j| {
                        let i = if j < nx { nu + j } else { j - nx };
                        qp.box_index(k).contains(&i)
                    })
                })
                .collect(),
            range: vec![(0, 0); n * (nx + nu)],
            x: v((n + 1) * nx),
            u: v(n * nu),
            pi: v(n * nx),
            lo: v(m),
            hi: v(m),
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

    /// Multipliers of the lower and upper ends of the box bounds.
    pub fn box_multipliers(&self) -> (&[f64], &[f64]) {
        (&self.laml[..self.nb], &self.lamu[..self.nb])
    }

    /// Multipliers of the lower and upper ends of the general rows.
    pub fn row_multipliers(&self) -> (&[f64], &[f64]) {
        (&self.laml[self.nb..], &self.lamu[self.nb..])
    }

    /// Reads the problem's dynamics (`[A B]` and its column profiles) and bounds.
    pub fn load(&mut self, qp: &OcpQp) {
        let (nx, nu) = (self.nx, self.nu);
        let (xx, xu, nc) = (nx * nx, nx * nu, nx + nu);
        for k in 0..self.n {
            let ab = &mut self.ab[k * nx * nc..(k + 1) * nx * nc];
            ab[..xx].copy_from_slice(&qp.a[k * xx..(k + 1) * xx]);
            ab[xx..].copy_from_slice(&qp.b[k * xu..(k + 1) * xu]);
            transpose(nx, nc, ab, &mut self.abt[k * nx * nc..(k + 1) * nx * nc]);
            for (r, col) in self.range[k * nc..(k + 1) * nc]
                .iter_mut()
                .zip(ab.chunks_exact(nx))
            {
                *r = profile(col);
            }
        }
        self.rows.load(qp);
        // The reduced Hessian starts as the problem's; `factorise` changes
        // only the box diagonals and the rows' columns, and restores them.
        self.hq.copy_from_slice(&qp.q);
        self.hs.copy_from_slice(&qp.s);
        self.hr.copy_from_slice(&qp.r);
        let nb = self.nb;
        self.lo[..nb].copy_from_slice(&qp.box_lower);
        self.hi[..nb].copy_from_slice(&qp.box_upper);
        self.lo[nb..].copy_from_slice(&qp.lower);
        self.hi[nb..].copy_from_slice(&qp.upper);
        self.active = 0;
        for i in 0..self.lo.len() {
            self.has_l[i] = self.lo[i].is_finite();
            self.has_u[i] = self.hi[i].is_finite();
            self.active += usize::from(self.has_l[i]) + usize::from(self.has_u[i]);
        }
    }

    /// `x_{k+1} = A x_k + B u_k + c_k` from `x_0 = x0` for the current `u`.
    fn roll_out(&mut self, qp: &OcpQp) {
        let (nx, nu) = (self.nx, self.nu);
        let nc = nx + nu;
        self.x[..nx].copy_from_slice(&qp.x0);
        for k in 0..self.n {
            let (ab, range) = (
                &self.ab[k * nx * nc..(k + 1) * nx * nc],
                &self.range[k * nc..(k + 1) * nc],
            );
            let (prev, next) = self.x.split_at_mut((k + 1) * nx);
            let xn = &mut next[..nx];
            xn.copy_from_slice(&qp.c[k * nx..(k + 1) * nx]);
            mul_add(nx, ab, &range[..nx], 1.0, &prev[k * nx..], xn);
            mul_add(
                nx,
                &ab[nx * nx..],
                &range[nx..],
                1.0,
                &self.u[k * nu..(k + 1) * nu],
                xn,
            );
        }
    }

    /// `u = 0`, states rolled out from `x0`, `pi = 0`, slacks `max(slack, 1)`, multipliers 1.
    pub fn cold_start(&mut self, qp: &OcpQp) {
        self.u.fill(0.0);
        self.pi.fill(0.0);
        self.roll_out(qp);
        self.values(qp);
        for i in 0..self.lo.len() {
            let (cw, has_l, has_u) = (self.cw[i], self.has_l[i], self.has_u[i]);
            self.sl[i] = if has_l {
                (cw - self.lo[i]).max(1.0)
            } else {
                1.0
            };
            self.su[i] = if has_u {
                (self.hi[i] - cw).max(1.0)
            } else {
                1.0
            };
            self.laml[i] = if has_l { 1.0 } else { 0.0 };
            self.lamu[i] = if has_u { 1.0 } else { 0.0 };
        }
    }

    /// `u = 0` (the previous solution, once the caller has moved the
    /// linearisation onto it), states rolled out, the previous `pi` and bound
    /// multipliers kept, slacks from the rolled-out values; every slack and
    /// multiplier at least `floor`.
    pub fn warm_start(&mut self, qp: &OcpQp, floor: f64) {
        self.u.fill(0.0);
        self.roll_out(qp);
        self.values(qp);
        for i in 0..self.lo.len() {
            let (cw, has_l, has_u) = (self.cw[i], self.has_l[i], self.has_u[i]);
            self.sl[i] = if has_l {
                (cw - self.lo[i]).max(floor)
            } else {
                1.0
            };
            self.su[i] = if has_u {
                (self.hi[i] - cw).max(floor)
            } else {
                1.0
            };
            self.laml[i] = if has_l { self.laml[i].max(floor) } else { 0.0 };
            self.lamu[i] = if has_u { self.lamu[i].max(floor) } else { 0.0 };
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
                .max(amax(&self.lo))
                .max(amax(&self.hi));
        Scales { cost, primal }
    }

    /// `out` = the values of every inequality for the step `(x, u)`: boxes read
    /// their variable, rows `Cx x + Cu u`.
    fn constraint_values(
        qp: &OcpQp,
        rows: &PackedRows,
        nb: usize,
        x: &[f64],
        u: &[f64],
        out: &mut [f64],
    ) {
        let (n, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        for k in 0..=n {
            let o = qp.box_offset(k);
            for (v, &i) in out[o..o + qp.nb(k)].iter_mut().zip(qp.box_index(k)) {
                *v = if i < nu {
                    u[k * nu + i]
                } else {
                    x[k * nx + i - nu]
                };
            }
            let (o, ng) = (nb + qp.row_offset(k), qp.ng(k));
            if ng == 0 {
                continue;
            }
            let uk = if k < n { &u[k * nu..(k + 1) * nu] } else { &[][..] };
            rows.values(k, &x[k * nx..(k + 1) * nx], uk, &mut out[o..o + ng]);
        }
    }

    /// `gx += C' v`, `gu += C' v` over every inequality of node `k` (`v` over all inequalities).
    #[allow(clippy::too_many_arguments)]
    fn add_transposed(
        qp: &OcpQp,
        rows: &PackedRows,
        nb: usize,
        k: usize,
        v: &[f64],
        gx: &mut [f64],
        gu: &mut [f64],
        alpha: f64,
    ) {
        let nu = qp.nu();
        let o = qp.box_offset(k);
        for (vi, &i) in v[o..o + qp.nb(k)].iter().zip(qp.box_index(k)) {
            if i < nu {
                gu[i] += alpha * vi;
            } else {
                gx[i - nu] += alpha * vi;
            }
        }
        let (o, ng) = (nb + qp.row_offset(k), qp.ng(k));
        rows.add_transposed(k, &v[o..o + ng], alpha, gx, gu);
    }

    fn values(&mut self, qp: &OcpQp) {
        Self::constraint_values(qp, &self.rows, self.nb, &self.x, &self.u, &mut self.cw);
    }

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
    /// (to rounding); the complementarity is summed afresh.
    pub fn stepped_residuals(&mut self, before: &Residuals, alpha: f64) -> Residuals {
        let f = 1.0 - alpha;
        for v in [&mut self.rl, &mut self.ru, &mut self.rdx, &mut self.rdu, &mut self.e] {
            v.iter_mut().for_each(|r| *r *= f);
        }
        let comp: f64 = self
            .sl
            .iter()
            .zip(&self.laml)
            .zip(self.su.iter().zip(&self.lamu))
            .map(|((sl, ll), (su, lu))| sl * ll + su * lu)
            .sum();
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

    /// The largest step in `[0, cap]` keeping every slack and multiplier nonnegative.
    pub fn max_step(&self, cap: f64) -> f64 {
        let mut alpha = cap;
        for (v, d) in [
            (&self.sl, &self.dsl),
            (&self.su, &self.dsu),
            (&self.laml, &self.dlaml),
            (&self.lamu, &self.dlamu),
        ] {
            for (vi, di) in v.iter().zip(d.iter()) {
                // Divides only where the bound tightens (`v + alpha d < 0`).
                if *di < 0.0 && alpha * -di > *vi {
                    alpha = -vi / di;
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

    /// The largest bound multiplier.
    pub fn max_dual(&self) -> f64 {
        self.laml
            .iter()
            .chain(&self.lamu)
            .fold(0.0f64, |m, v| m.max(*v))
    }
}
