//! The Riccati recursion that solves the equality-constrained LQ subproblem of
//! one interior-point step: factorise once per iteration (with the dynamics
//! offsets, which predictor and corrector share), then solve for any number
//! of gradients (predictor and corrector).
//!
//! With `[A B]` the stage's dynamics, `P_N = Q_N` and the stage Hessian
//! `[Q S; S' R]`, backwards: `G = [A B]' P_{k+1} [A B]` (upper triangle, the
//! zero runs of `A`'s and `B`'s columns skipped), `Rbar = R + G_uu = L L'`,
//! `M = S + G_xu`, `Y = M L^-T`, `P_k = Q + G_xx - Y Y'`. The step is
//! `du = -Rbar^-1 (M' dx + rbar)`.

use crate::ocp::kernels::{mul_add, Kernels};
use crate::ocp::dense::{axpy, gemv_t};

/// Factor storage of one horizon, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Riccati {
    kernels: Kernels,
    n: usize,
    nx: usize,
    nu: usize,
    p: Vec<f64>,
    l: Vec<f64>,
    m: Vec<f64>,
    y: Vec<f64>,
    /// `Y_k'` of the stage being factorised.
    yt: Vec<f64>,
    w: Vec<f64>,
    g: Vec<f64>,
    plin: Vec<f64>,
    /// The dynamics offsets `e_k` of the factorisation.
    e: Vec<f64>,
    /// `P_{k+1} e_k`.
    pe: Vec<f64>,
    rbar: Vec<f64>,
    t: Vec<f64>,
    tc: Vec<f64>,
    v: Vec<f64>,
}

/// The stage Hessians and dynamics the recursion reads.
pub(crate) struct LqData<'a> {
    /// `[A_k B_k]`, `N` blocks of `NX x (NX + NU)`.
    pub ab: &'a [f64],
    /// `[A_k B_k]'`, `N` blocks of `(NX + NU) x NX`.
    pub abt: &'a [f64],
    /// The nonzero row range of every column of `[A_k B_k]`, `N` blocks of `NX + NU`.
    pub range: &'a [(usize, usize)],
    pub hq: &'a [f64],
    pub hs: &'a [f64],
    pub hr: &'a [f64],
}

impl LqData<'_> {
    fn stage(&self, k: usize, nx: usize, nu: usize) -> (&[f64], &[f64], &[(usize, usize)]) {
        let nc = nx + nu;
        let block = k * nx * nc..(k + 1) * nx * nc;
        (
            &self.ab[block.clone()],
            &self.abt[block],
            &self.range[k * nc..(k + 1) * nc],
        )
    }
}

impl Riccati {
    pub fn new(n: usize, nx: usize, nu: usize) -> Self {
        let nc = nx + nu;
        Self {
            kernels: Kernels::detect(),
            n,
            nx,
            nu,
            p: vec![0.0; (n + 1) * nx * nx],
            l: vec![0.0; n * nu * nu],
            m: vec![0.0; n * nx * nu],
            y: vec![0.0; n * nx * nu],
            yt: vec![0.0; nx * nu],
            w: vec![0.0; nx * nc],
            g: vec![0.0; nc * nc],
            plin: vec![0.0; (n + 1) * nx],
            e: vec![0.0; n * nx],
            pe: vec![0.0; n * nx],
            rbar: vec![0.0; n * nu],
            t: vec![0.0; nx],
            tc: vec![0.0; nc],
            v: vec![0.0; nu],
        }
    }

    /// Factorises for the dynamics offsets `e` (`dx_{k+1} = A dx_k + B du_k +
    /// e_k`, `N` blocks of `NX`), which every [`Riccati::solve`] of this
    /// factorisation uses; false if some `Rbar_k` is not positive definite.
    #[inline]
    pub fn factorise(&mut self, d: &LqData, e: &[f64]) -> bool {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
        self.e.copy_from_slice(e);
        self.p[n * xx..].copy_from_slice(&d.hq[n * xx..(n + 1) * xx]);
        for k in (0..n).rev() {
            let (head, tail) = self.p.split_at_mut((k + 1) * xx);
            let p_next = &tail[..xx];
            self.kernels.gemv(
                nx,
                nx,
                1.0,
                p_next,
                &e[k * nx..(k + 1) * nx],
                0.0,
                &mut self.pe[k * nx..(k + 1) * nx],
            );
            let (ab, abt, range) = d.stage(k, nx, nu);
            // At k = 0 only the input columns matter (x_0 is fixed).
            let j_min = if k == 0 { nx } else { 0 };
            self.kernels.mul_profiled(
                nx,
                nc - j_min,
                p_next,
                &ab[j_min * nx..],
                &range[j_min..],
                &mut self.w[j_min * nx..],
            );
            self.kernels
                .gram_upper(nx, nc, abt, range, &self.w, j_min, &mut self.g);
            let g = &self.g;
            let l = &mut self.l[k * uu..(k + 1) * uu];
            let hr = &d.hr[k * uu..(k + 1) * uu];
            for c in 0..nu {
                for r in c..nu {
                    l[c * nu + r] = hr[c * nu + r] + g[(nx + r) * nc + nx + c];
                }
            }
            if !cholesky(nu, l) {
                return false;
            }
            let m = &mut self.m[k * xu..(k + 1) * xu];
            let hs = &d.hs[k * xu..(k + 1) * xu];
            for c in 0..nu {
                let gc = &g[(nx + c) * nc..(nx + c) * nc + nx];
                for ((mi, hi), gi) in m[c * nx..(c + 1) * nx]
                    .iter_mut()
                    .zip(&hs[c * nx..])
                    .zip(gc)
                {
                    *mi = hi + gi;
                }
            }
            let y = &mut self.y[k * xu..(k + 1) * xu];
            y.copy_from_slice(m);
            solve_right_lt(nx, nu, l, y);
            if k == 0 {
                break;
            }
            for c in 0..nu {
                for j in 0..nx {
                    self.yt[j * nu + c] = y[c * nx + j];
                }
            }
            // P_k = Q + G_xx - Y Y' (G's xx block: its first NX rows and columns).
            self.kernels.sym_downdate(
                nx,
                nu,
                &d.hq[k * xx..(k + 1) * xx],
                g,
                nc,
                y,
                &self.yt,
                &mut head[k * xx..(k + 1) * xx],
            );
        }
        true
    }

    /// Solves the LQ step for gradients `(gx, gu)` and the factorisation's
    /// dynamics offsets (`dx_0 = 0`), giving `dx`, `du` and the dynamics
    /// multipliers `dpi_k = P_{k+1} dx_{k+1} + p_{k+1}`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn solve(
        &mut self,
        d: &LqData,
        gx: &[f64],
        gu: &[f64],
        dx: &mut [f64],
        du: &mut [f64],
        dpi: &mut [f64],
    ) {
        let (n, nx, nu) = (self.n, self.nx, self.nu);
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
        self.plin[n * nx..].copy_from_slice(&gx[n * nx..(n + 1) * nx]);
        for k in (0..n).rev() {
            let (_, abt, _) = d.stage(k, nx, nu);
            let (head, tail) = self.plin.split_at_mut((k + 1) * nx);
            // t = P_{k+1} e_k + p_{k+1}.
            self.t
                .iter_mut()
                .zip(&self.pe[k * nx..(k + 1) * nx])
                .zip(&tail[..nx])
                .for_each(|((t, pe), p)| *t = pe + p);
            // tc = [A B]' t.
            self.kernels
                .gemv(nc, nx, 1.0, abt, &self.t, 0.0, &mut self.tc);
            let rb = &mut self.rbar[k * nu..(k + 1) * nu];
            rb.iter_mut()
                .zip(&gu[k * nu..(k + 1) * nu])
                .zip(&self.tc[nx..])
                .for_each(|((r, g), t)| *r = g + t);
            if k == 0 {
                break;
            }
            self.v.copy_from_slice(rb);
            solve_lower(nu, &self.l[k * uu..(k + 1) * uu], &mut self.v);
            let p = &mut head[k * nx..];
            p.iter_mut()
                .zip(&gx[k * nx..(k + 1) * nx])
                .zip(&self.tc[..nx])
                .for_each(|((p, g), t)| *p = g + t);
            self.kernels
                .gemv(nx, nu, -1.0, &self.y[k * xu..(k + 1) * xu], &self.v, 1.0, p);
        }
        dx[..nx].fill(0.0);
        for k in 0..n {
            let (ab, _, range) = d.stage(k, nx, nu);
            let (prev, next) = dx.split_at_mut((k + 1) * nx);
            let dxk = &prev[k * nx..];
            let duk = &mut du[k * nu..(k + 1) * nu];
            duk.copy_from_slice(&self.rbar[k * nu..(k + 1) * nu]);
            gemv_t(nx, nu, 1.0, &self.m[k * xu..(k + 1) * xu], dxk, 1.0, duk);
            let l = &self.l[k * uu..(k + 1) * uu];
            solve_lower(nu, l, duk);
            solve_upper_lt(nu, l, duk);
            duk.iter_mut().for_each(|v| *v = -*v);
            let xn = &mut next[..nx];
            xn.copy_from_slice(&self.e[k * nx..(k + 1) * nx]);
            mul_add(nx, ab, &range[..nx], 1.0, dxk, xn);
            mul_add(nx, &ab[xx..], &range[nx..], 1.0, duk, xn);
            let pik = &mut dpi[k * nx..(k + 1) * nx];
            pik.copy_from_slice(&self.plin[(k + 1) * nx..(k + 2) * nx]);
            self.kernels.gemv(
                nx,
                nx,
                1.0,
                &self.p[(k + 1) * xx..(k + 2) * xx],
                xn,
                1.0,
                pik,
            );
        }
    }
}

/// In-place lower Cholesky factor of the `n x n` column-major `a` (upper part
/// left as is); false if `a` is not numerically positive definite.
pub(crate) fn cholesky(n: usize, a: &mut [f64]) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[k * n + j] * a[k * n + j];
        }
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[j * n + i];
            for k in 0..j {
                s -= a[k * n + i] * a[k * n + j];
            }
            a[j * n + i] = s / d;
        }
    }
    true
}

/// `x <- L^-1 x` for the lower factor in `l`.
fn solve_lower(n: usize, l: &[f64], x: &mut [f64]) {
    for j in 0..n {
        x[j] /= l[j * n + j];
        let xj = x[j];
        for i in j + 1..n {
            x[i] -= l[j * n + i] * xj;
        }
    }
}

/// `x <- L^-T x` for the lower factor in `l`.
fn solve_upper_lt(n: usize, l: &[f64], x: &mut [f64]) {
    for j in (0..n).rev() {
        let mut s = x[j];
        for i in j + 1..n {
            s -= l[j * n + i] * x[i];
        }
        x[j] = s / l[j * n + j];
    }
}

/// `Y <- Y L^-T` for `Y: rows x n`.
fn solve_right_lt(rows: usize, n: usize, l: &[f64], y: &mut [f64]) {
    for j in 0..n {
        for i in 0..j {
            let lji = l[i * n + j];
            if lji != 0.0 {
                let (a, b) = y.split_at_mut(j * rows);
                axpy(-lji, &a[i * rows..(i + 1) * rows], &mut b[..rows]);
            }
        }
        let d = 1.0 / l[j * n + j];
        y[j * rows..(j + 1) * rows].iter_mut().for_each(|v| *v *= d);
    }
}
