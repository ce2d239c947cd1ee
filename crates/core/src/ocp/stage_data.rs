//! The linearised OCP of one tick: per-stage dynamics, Gauss-Newton cost and
//! constraint Jacobians around the current plan, in flat column-major buffers.

use super::config::OcpConfig;

/// Linearisation of the OCP around the plan `(xbar, ubar)`:
/// `dx_{k+1} = A_k dx_k + B_k du_k + c_k`, stage cost
/// `1/2 [dx; du]' [Q S; S' R] [dx; du] + [qx; qu]' [dx; du]`, terminal
/// `1/2 dx' Q_N dx + qx_N' dx`, path rows `h_k + Hx_k dx_k + Hu_k du_k`.
#[derive(Debug, Clone)]
pub struct OcpData {
    nx: usize,
    nu: usize,
    nh: usize,
    /// `A_k`, `N` blocks of `NX x NX`.
    pub a: Vec<f64>,
    /// `B_k`, `N` blocks of `NX x NU`.
    pub b: Vec<f64>,
    /// Gaps `c_k = F(xbar_k, ubar_k) - xbar_{k+1}`, `N` blocks of `NX`.
    pub gap: Vec<f64>,
    /// `Q_k`, `N + 1` blocks of `NX x NX` (the last is terminal).
    pub q: Vec<f64>,
    /// `S_k`, `N` blocks of `NX x NU`.
    pub s: Vec<f64>,
    /// `R_k`, `N` blocks of `NU x NU`.
    pub r: Vec<f64>,
    /// `qx_k`, `N + 1` blocks of `NX`.
    pub qx: Vec<f64>,
    /// `qu_k`, `N` blocks of `NU`.
    pub qu: Vec<f64>,
    /// `h_k`, `N` blocks of `NH`.
    pub h: Vec<f64>,
    /// `Hx_k`, `N` blocks of `NH x NX`.
    pub hx: Vec<f64>,
    /// `Hu_k`, `N` blocks of `NH x NU`.
    pub hu: Vec<f64>,
    /// The fixed initial delta `dx_0 = x_measured - xbar_0`.
    pub dx0: Vec<f64>,
    /// The plan's states `xbar_k`, `N + 1` blocks of `NX` (for state-bound offsets).
    pub xbar: Vec<f64>,
    /// The plan's inputs `ubar_k`, `N` blocks of `NU` (for input-bound offsets).
    pub ubar: Vec<f64>,
}

macro_rules! block {
    ($name:ident, $name_mut:ident, $field:ident, $len:expr) => {
        #[doc = concat!("Block `k` of `", stringify!($field), "`.")]
        pub fn $name(&self, k: usize) -> &[f64] {
            let len = $len(self);
            &self.$field[k * len..(k + 1) * len]
        }
        #[doc = concat!("Block `k` of `", stringify!($field), "`, mutable.")]
        pub fn $name_mut(&mut self, k: usize) -> &mut [f64] {
            let len = $len(self);
            &mut self.$field[k * len..(k + 1) * len]
        }
    };
}

impl OcpData {
    /// Zeroed buffers for `cfg`.
    pub fn new(cfg: &OcpConfig) -> Self {
        let (n, nx, nu, nh) = (cfg.horizon(), cfg.nx, cfg.nu, cfg.nh);
        Self {
            nx,
            nu,
            nh,
            a: vec![0.0; n * nx * nx],
            b: vec![0.0; n * nx * nu],
            gap: vec![0.0; n * nx],
            q: vec![0.0; (n + 1) * nx * nx],
            s: vec![0.0; n * nx * nu],
            r: vec![0.0; n * nu * nu],
            qx: vec![0.0; (n + 1) * nx],
            qu: vec![0.0; n * nu],
            h: vec![0.0; n * nh],
            hx: vec![0.0; n * nh * nx],
            hu: vec![0.0; n * nh * nu],
            dx0: vec![0.0; nx],
            xbar: vec![0.0; (n + 1) * nx],
            ubar: vec![0.0; n * nu],
        }
    }

    block!(a_k, a_k_mut, a, |s: &Self| s.nx * s.nx);
    block!(b_k, b_k_mut, b, |s: &Self| s.nx * s.nu);
    block!(gap_k, gap_k_mut, gap, |s: &Self| s.nx);
    block!(q_k, q_k_mut, q, |s: &Self| s.nx * s.nx);
    block!(s_k, s_k_mut, s, |s: &Self| s.nx * s.nu);
    block!(r_k, r_k_mut, r, |s: &Self| s.nu * s.nu);
    block!(qx_k, qx_k_mut, qx, |s: &Self| s.nx);
    block!(qu_k, qu_k_mut, qu, |s: &Self| s.nu);
    block!(h_k, h_k_mut, h, |s: &Self| s.nh);
    block!(hx_k, hx_k_mut, hx, |s: &Self| s.nh * s.nx);
    block!(hu_k, hu_k_mut, hu, |s: &Self| s.nh * s.nu);
    block!(xbar_k, xbar_k_mut, xbar, |s: &Self| s.nx);
    block!(ubar_k, ubar_k_mut, ubar, |s: &Self| s.nu);

    /// Whether every number in the linearisation is finite.
    pub fn is_finite(&self) -> bool {
        use crate::linalg::dense::all_finite;
        [&self.a, &self.b, &self.gap, &self.q, &self.s, &self.r, &self.qx, &self.qu, &self.h, &self.hx, &self.hu, &self.dx0]
            .iter()
            .all(|v| all_finite(v))
    }
}
