//! The iterate of the interior-point method on [`OcpQp`] and the operations
//! one iteration needs: residuals, the reduced Hessian, Newton directions
//! through the Riccati recursion, step lengths and the update.
//!
//! Every inequality is one entry of flat arrays: the box bounds of all nodes
//! first (indices `0..nb`), then the general rows (`nb..nb + ng`). A box adds
//! a diagonal entry to the reduced Hessian and reads one variable; a general
//! row adds `C' d C` and reads `C w`.

mod boxes;
mod ends;
mod newton;
mod residuals;
mod step;

use super::ipm::Scales;
use super::recursion::Riccati;
use super::rows::PackedRows;
use crate::qp::OcpQp;
use crate::linalg::dense::transpose;
use crate::linalg::kernels::{mul_add, profile, Kernels};
#[cfg(target_arch = "x86_64")]
use crate::linalg::{specialise, ShapeFamily};
use crate::linalg::StageShape;
use boxes::BoxMap;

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
    /// The largest finite bound end in magnitude (of the loaded problem).
    bound_max: f64,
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
    /// `1 / s` and `1 / lam` at the finite ends, 0 at the infinite ones (set by `factorise`).
    inv_sl: Vec<f64>,
    inv_su: Vec<f64>,
    inv_laml: Vec<f64>,
    inv_lamu: Vec<f64>,
    /// The largest `-d / v` over the slacks and multipliers `v` of the last
    /// direction (0 if none tightens): the largest step is its reciprocal.
    ratio: f64,
    /// `sum s lam`, `sum (s dlam + lam ds)`, `sum ds dlam` of the last direction.
    comp_poly: [f64; 3],
    /// `sum s lam` after the last `take_step`.
    comp: f64,
    /// The box bounds by kind of variable.
    boxes: BoxMap,
    /// `[A B]' v` scratch.
    tc: Vec<f64>,
    /// The general rows, packed to the columns they read.
    rows: PackedRows,
    riccati: Riccati,
    /// [`residuals::ResidualsAvx`] for the shape the solver was built for.
    #[cfg(target_arch = "x86_64")]
    residuals_avx: <residuals::ResidualsAvx as ShapeFamily>::Fn,
}

impl Kkt {
    /// Buffers for `qp`'s structure, the loops compiled for `S`'s shape where it is `qp`'s.
    pub fn new<S: StageShape>(qp: &OcpQp) -> Self {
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
            bound_max: 0.0,
            ab: v(n * nx * (nx + nu)),
            abt: v(n * nx * (nx + nu)),
            tc: v(nx + nu),
            rows: PackedRows::new(qp),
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
            inv_sl: v(m),
            inv_su: v(m),
            inv_laml: v(m),
            inv_lamu: v(m),
            ratio: 0.0,
            comp_poly: [0.0; 3],
            comp: 0.0,
            boxes: BoxMap::new(qp),
            riccati: Riccati::new::<S>(n, nx, nu),
            #[cfg(target_arch = "x86_64")]
            residuals_avx: specialise::<S, residuals::ResidualsAvx>(nx, nu),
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
        // The bounds of `w` itself: the ends less the bounded quantities' constants.
        let nb = self.nb;
        let shifted = |out: &mut [f64], ends: &[f64], constant: &[f64]| {
            for ((o, e), c) in out.iter_mut().zip(ends).zip(constant) {
                *o = e - c;
            }
        };
        shifted(&mut self.lo[..nb], &qp.box_lower, &qp.box_constant);
        shifted(&mut self.hi[..nb], &qp.box_upper, &qp.box_constant);
        shifted(&mut self.lo[nb..], &qp.lower, &qp.row_constant);
        shifted(&mut self.hi[nb..], &qp.upper, &qp.row_constant);
        self.active = 0;
        let mut bound_max = 0.0f64;
        for i in 0..self.lo.len() {
            let (lo, hi) = (self.lo[i], self.hi[i]);
            self.has_l[i] = lo.is_finite();
            self.has_u[i] = hi.is_finite();
            self.active += usize::from(self.has_l[i]) + usize::from(self.has_u[i]);
            if self.has_l[i] {
                bound_max = bound_max.max(lo.abs());
            }
            if self.has_u[i] {
                bound_max = bound_max.max(hi.abs());
            }
        }
        self.bound_max = bound_max;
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
            self.kernels
                .gemv(nx, nx, 1.0, &ab[..nx * nx], &prev[k * nx..(k + 1) * nx], 1.0, xn);
            // (`u` is zero at both starts: the zero inputs' columns are skipped.)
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

    /// The tolerance scales of `qp` (loaded: the bounds' part is taken in [`Kkt::load`]).
    pub fn scales(&self, qp: &OcpQp) -> Scales {
        let amax = |v: &[f64]| {
            v.iter()
                .filter(|x| x.is_finite())
                .fold(0.0f64, |m, x| m.max(x.abs()))
        };
        let cost = 1.0 + amax(&qp.qx).max(amax(&qp.qu));
        let primal = 1.0 + amax(&qp.c).max(amax(&qp.x0)).max(self.bound_max);
        Scales { cost, primal }
    }

    /// `out` = the values of every inequality for the step `(x, u)`: boxes read
    /// their variable, rows `Cx x + Cu u`.
    fn constraint_values(
        boxes: &BoxMap,
        rows: &PackedRows,
        nb: usize,
        x: &[f64],
        u: &[f64],
        out: &mut [f64],
    ) {
        let (b, g) = out.split_at_mut(nb);
        boxes.gather(x, u, b);
        rows.values_all(x, u, g);
    }

    /// `gx += C' v`, `gu += C' v` over every inequality of node `k` (`v` over all inequalities).
    #[allow(clippy::too_many_arguments)]
    #[inline]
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

    /// `cw` = the values of every inequality at the iterate (`_qp`: the
    /// problem `load` read, whose layout `boxes` and `rows` hold).
    fn values(&mut self, _qp: &OcpQp) {
        Self::constraint_values(&self.boxes, &self.rows, self.nb, &self.x, &self.u, &mut self.cw);
    }

    /// The largest bound multiplier.
    pub fn max_dual(&self) -> f64 {
        self.laml
            .iter()
            .chain(&self.lamu)
            .fold(0.0f64, |m, v| m.max(*v))
    }
}
