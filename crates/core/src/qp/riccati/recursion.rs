//! The Riccati recursion that solves the equality-constrained LQ subproblem of
//! one interior-point step: factorise once per iteration (with the dynamics
//! offsets, which predictor and corrector share), then solve for any number
//! of gradients (predictor and corrector).
//!
//! With `[A B]` the stage's dynamics, `P_N = Q_N` and the stage Hessian
//! `[Q S; S' R]`, backwards: `G = [A B]' P_{k+1} [A B]` (upper triangle, the
//! zero runs of `A`'s and `B`'s columns skipped), `Rbar = R + G_uu = L L'`,
//! `M = S + G_xu`, `Y = M L^-T`, `P_k = Q + G_xx - Y Y'`, and the feedback
//! gain `K = -Rbar^-1 M'` (stored with its transpose `K' = -Y L^-1`). The
//! step is `du = K dx + k` with the feed-forward `k = -Rbar^-1 rbar`, which
//! the backward pass forms, so the forward pass is one small product per
//! stage on the chain `dx_k -> du_k -> dx_{k+1}` (no triangular solve).
//!
//! On CPUs with AVX2 + FMA both passes are compiled for the stage shape
//! `(NX, NU)` the solver is built for ([`StageShape`], handed in by the model
//! type), the dimensions constants, so every small loop is unrolled for them;
//! other shapes (and other CPUs) run the same code with the dimensions read at
//! run time.

use crate::linalg::dense::axpy;
use crate::linalg::kernels::{self, Kernels};
use crate::linalg::{specialise, ShapeFamily, StageShape};

/// Factor storage of one horizon, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Riccati {
    kernels: Kernels,
    /// [`factorise_avx`] for the shape the solver was built for.
    #[cfg(target_arch = "x86_64")]
    factorise_avx: <FactoriseAvx as ShapeFamily>::Fn,
    /// [`solve_avx`] for that shape.
    #[cfg(target_arch = "x86_64")]
    solve_avx: <SolveAvx as ShapeFamily>::Fn,
    n: usize,
    nx: usize,
    nu: usize,
    p: Vec<f64>,
    l: Vec<f64>,
    /// Reciprocals of the diagonal of every `L_k`.
    dinv: Vec<f64>,
    /// `Y_k` of the stage being factorised.
    y: Vec<f64>,
    /// `K_k'`, `N` blocks of `NX x NU`.
    kt: Vec<f64>,
    /// `K_k`, `N` blocks of `NU x NX`.
    k: Vec<f64>,
    /// `Y_k'` of the stage being factorised.
    yt: Vec<f64>,
    w: Vec<f64>,
    g: Vec<f64>,
    plin: Vec<f64>,
    /// The dynamics offsets `e_k` of the factorisation.
    e: Vec<f64>,
    /// `P_{k+1} e_k`.
    pe: Vec<f64>,
    /// The feed-forward `k_k = -Rbar_k^-1 rbar_k` of the last solve.
    kff: Vec<f64>,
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
    #[inline]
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
    /// Storage for `n` stages of `nx` states and `nu` inputs, its loops
    /// compiled for `S`'s shape where that is `(nx, nu)`.
    pub fn new<S: StageShape>(n: usize, nx: usize, nu: usize) -> Self {
        let nc = nx + nu;
        Self {
            kernels: Kernels::detect(),
            #[cfg(target_arch = "x86_64")]
            factorise_avx: specialise::<S, FactoriseAvx>(nx, nu),
            #[cfg(target_arch = "x86_64")]
            solve_avx: specialise::<S, SolveAvx>(nx, nu),
            n,
            nx,
            nu,
            p: vec![0.0; (n + 1) * nx * nx],
            l: vec![0.0; n * nu * nu],
            dinv: vec![0.0; n * nu],
            y: vec![0.0; nx * nu],
            kt: vec![0.0; n * nx * nu],
            k: vec![0.0; n * nx * nu],
            yt: vec![0.0; nx * nu],
            w: vec![0.0; nx * nc],
            g: vec![0.0; nc * nc],
            plin: vec![0.0; (n + 1) * nx],
            e: vec![0.0; n * nx],
            pe: vec![0.0; n * nx],
            kff: vec![0.0; n * nu],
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
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { (self.factorise_avx)(self, d, e) };
        }
        self.factorise_body::<false>(d, e, self.nx, self.nu)
    }

    /// [`Riccati::factorise`] for `nx`, `nu` (constants where the caller can
    /// make them so), with fused multiply-adds if `F`.
    #[inline(always)]
    fn factorise_body<const F: bool>(&mut self, d: &LqData, e: &[f64], nx: usize, nu: usize) -> bool {
        let n = self.n;
        let (xx, xu, uu, nc) = (nx * nx, nx * nu, nu * nu, nx + nu);
        self.e.copy_from_slice(e);
        self.p[n * xx..].copy_from_slice(&d.hq[n * xx..(n + 1) * xx]);
        for k in (0..n).rev() {
            let (head, tail) = self.p.split_at_mut((k + 1) * xx);
            let p_next = &tail[..xx];
            kernels::gemv::<F>(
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
            kernels::mul_profiled::<F>(
                nx,
                nc - j_min,
                p_next,
                &ab[j_min * nx..],
                &range[j_min..],
                &mut self.w[j_min * nx..],
            );
            kernels::gram_upper::<F>(nx, nc, abt, range, &self.w, j_min, &mut self.g);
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
            let dinv = &mut self.dinv[k * nu..(k + 1) * nu];
            for (c, di) in dinv.iter_mut().enumerate() {
                *di = 1.0 / l[c * nu + c];
            }
            if k == 0 {
                // dx_0 = 0: the first stage needs only its feed-forward.
                break;
            }
            // Y = M L^-T with M = S + G_xu.
            let y = &mut self.y;
            let hs = &d.hs[k * xu..(k + 1) * xu];
            for c in 0..nu {
                let gc = &g[(nx + c) * nc..(nx + c) * nc + nx];
                for ((yi, hi), gi) in y[c * nx..(c + 1) * nx]
                    .iter_mut()
                    .zip(&hs[c * nx..])
                    .zip(gc)
                {
                    *yi = hi + gi;
                }
            }
            solve_right_lt(nx, nu, l, dinv, y);
            // K' = -Y L^-1, and K.
            let kt = &mut self.kt[k * xu..(k + 1) * xu];
            kt.copy_from_slice(y);
            solve_right_l(nx, nu, l, dinv, kt);
            kt.iter_mut().for_each(|v| *v = -*v);
            // K and Y' by loops over the constant dimensions (cheaper here
            // than the blocked `dense::transpose` with its edge rows).
            let gain = &mut self.k[k * xu..(k + 1) * xu];
            for c in 0..nu {
                for j in 0..nx {
                    gain[j * nu + c] = kt[c * nx + j];
                    self.yt[j * nu + c] = y[c * nx + j];
                }
            }
            // P_k = Q + G_xx - Y Y' (G's xx block: its first NX rows and columns).
            kernels::sym_downdate::<F>(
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
        let out = Step { dx, du, dpi };
        #[cfg(target_arch = "x86_64")]
        if self.kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { (self.solve_avx)(self, d, gx, gu, out) };
        }
        self.solve_body::<false>(d, gx, gu, out, self.nx, self.nu)
    }

    /// [`Riccati::solve`] for `nx`, `nu` (constants where the caller can make
    /// them so), with fused multiply-adds if `F`.
    #[inline(always)]
    fn solve_body<const F: bool>(
        &mut self,
        d: &LqData,
        gx: &[f64],
        gu: &[f64],
        out: Step,
        nx: usize,
        nu: usize,
    ) {
        let Step { dx, du, dpi } = out;
        let n = self.n;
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
            kernels::gemv::<F>(nc, nx, 1.0, abt, &self.t, 0.0, &mut self.tc);
            // rbar = gu + B' t; k_k = -Rbar^-1 rbar.
            let kff = &mut self.kff[k * nu..(k + 1) * nu];
            for ((f, g), t) in kff.iter_mut().zip(&gu[k * nu..(k + 1) * nu]).zip(&self.tc[nx..]) {
                *f = g + t;
            }
            self.v.copy_from_slice(kff);
            let (l, dinv) = (&self.l[k * uu..(k + 1) * uu], &self.dinv[k * nu..(k + 1) * nu]);
            solve_lower(nu, l, dinv, kff);
            solve_upper_lt(nu, l, dinv, kff);
            kff.iter_mut().for_each(|v| *v = -*v);
            if k == 0 {
                break;
            }
            // p_k = gx + A' t + K' rbar.
            let p = &mut head[k * nx..];
            p.iter_mut()
                .zip(&gx[k * nx..(k + 1) * nx])
                .zip(&self.tc[..nx])
                .for_each(|((p, g), t)| *p = g + t);
            kernels::gemv::<F>(nx, nu, 1.0, &self.kt[k * xu..(k + 1) * xu], &self.v, 1.0, p);
        }
        dx[..nx].fill(0.0);
        for k in 0..n {
            let (ab, _, _) = d.stage(k, nx, nu);
            let (prev, next) = dx.split_at_mut((k + 1) * nx);
            let dxk = &prev[k * nx..(k + 1) * nx];
            let duk = &mut du[k * nu..(k + 1) * nu];
            duk.copy_from_slice(&self.kff[k * nu..(k + 1) * nu]);
            if k > 0 {
                kernels::gemv::<F>(nu, nx, 1.0, &self.k[k * xu..(k + 1) * xu], dxk, 1.0, duk);
            }
            // dx_{k+1} = [A B] [dx; du] + e (dense: the short profiled
            // columns cost more in loop overhead than their zeros).
            self.tc[..nx].copy_from_slice(dxk);
            self.tc[nx..].copy_from_slice(duk);
            let xn = &mut next[..nx];
            xn.copy_from_slice(&self.e[k * nx..(k + 1) * nx]);
            kernels::gemv::<F>(nx, nc, 1.0, ab, &self.tc, 1.0, xn);
            let pik = &mut dpi[k * nx..(k + 1) * nx];
            pik.copy_from_slice(&self.plin[(k + 1) * nx..(k + 2) * nx]);
            kernels::gemv::<F>(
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

/// [`Riccati::factorise`] compiled for AVX2 + FMA, for `NX x NU` stages
/// (`0, 0`: the solver's own dimensions, not constants).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn factorise_avx<const NX: usize, const NU: usize>(r: &mut Riccati, d: &LqData, e: &[f64]) -> bool {
    let (nx, nu) = if NX == 0 { (r.nx, r.nu) } else { (NX, NU) };
    r.factorise_body::<true>(d, e, nx, nu)
}

/// [`factorise_avx`] for every stage shape.
#[cfg(target_arch = "x86_64")]
struct FactoriseAvx;

#[cfg(target_arch = "x86_64")]
impl ShapeFamily for FactoriseAvx {
    type Fn = unsafe fn(&mut Riccati, &LqData, &[f64]) -> bool;
    fn at<const NX: usize, const NU: usize>() -> Self::Fn {
        factorise_avx::<NX, NU>
    }
}

/// [`Riccati::solve`] compiled for AVX2 + FMA, for `NX x NU` stages (`0,
/// 0`: the solver's own dimensions).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn solve_avx<const NX: usize, const NU: usize>(r: &mut Riccati, d: &LqData, gx: &[f64], gu: &[f64], out: Step) {
    let (nx, nu) = if NX == 0 { (r.nx, r.nu) } else { (NX, NU) };
    r.solve_body::<true>(d, gx, gu, out, nx, nu)
}

/// [`solve_avx`] for every stage shape.
#[cfg(target_arch = "x86_64")]
struct SolveAvx;

#[cfg(target_arch = "x86_64")]
impl ShapeFamily for SolveAvx {
    type Fn = unsafe fn(&mut Riccati, &LqData, &[f64], &[f64], Step);
    fn at<const NX: usize, const NU: usize>() -> Self::Fn {
        solve_avx::<NX, NU>
    }
}

/// The outputs of [`Riccati::solve`].
struct Step<'a> {
    dx: &'a mut [f64],
    du: &'a mut [f64],
    dpi: &'a mut [f64],
}

/// In-place lower Cholesky factor of the `n x n` column-major `a` (upper part
/// left as is); false if `a` is not numerically positive definite.
#[inline(always)]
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

/// `x <- L^-1 x` for the lower factor in `l` (`dinv` its reciprocal diagonal).
#[inline(always)]
fn solve_lower(n: usize, l: &[f64], dinv: &[f64], x: &mut [f64]) {
    for j in 0..n {
        x[j] *= dinv[j];
        let xj = x[j];
        for i in j + 1..n {
            x[i] -= l[j * n + i] * xj;
        }
    }
}

/// `x <- L^-T x` for the lower factor in `l` (`dinv` its reciprocal diagonal).
#[inline(always)]
fn solve_upper_lt(n: usize, l: &[f64], dinv: &[f64], x: &mut [f64]) {
    for j in (0..n).rev() {
        let mut s = x[j];
        for i in j + 1..n {
            s -= l[j * n + i] * x[i];
        }
        x[j] = s * dinv[j];
    }
}

/// `Y <- Y L^-T` for `Y: rows x n` (`dinv` the reciprocal diagonal of `L`).
#[inline(always)]
fn solve_right_lt(rows: usize, n: usize, l: &[f64], dinv: &[f64], y: &mut [f64]) {
    for j in 0..n {
        for i in 0..j {
            let lji = l[i * n + j];
            if lji != 0.0 {
                let (a, b) = y.split_at_mut(j * rows);
                axpy(-lji, &a[i * rows..(i + 1) * rows], &mut b[..rows]);
            }
        }
        y[j * rows..(j + 1) * rows].iter_mut().for_each(|v| *v *= dinv[j]);
    }
}

/// `Y <- Y L^-1` for `Y: rows x n` (`dinv` the reciprocal diagonal of `L`):
/// column `j` of the result is `(y_j - sum_{i > j} x_i L_ij) / L_jj`.
#[inline(always)]
fn solve_right_l(rows: usize, n: usize, l: &[f64], dinv: &[f64], y: &mut [f64]) {
    for j in (0..n).rev() {
        for i in j + 1..n {
            let lij = l[j * n + i];
            if lij != 0.0 {
                let (a, b) = y.split_at_mut(i * rows);
                axpy(-lij, &b[..rows], &mut a[j * rows..(j + 1) * rows]);
            }
        }
        y[j * rows..(j + 1) * rows].iter_mut().for_each(|v| *v *= dinv[j]);
    }
}
