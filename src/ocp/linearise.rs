//! Linearisation of every stage around the plan with the model's generated
//! sensitivities (RK4 substeps chained: `A = A2 A1`, `B = A2 B1 + B2`) and
//! the Gauss-Newton cost `J' W J`, `J' W y` ([`super::gauss_newton`]).

use super::config::OcpConfig;
use super::gauss_newton::{gauss_newton, RowScratch};
use super::kernels::Kernels;
use super::stage_data::OcpData;
use crate::models::{DimensionError, Model};

/// Scratch buffers of [`linearise`], allocated once. The residual
/// Jacobians write only their structural nonzeros (`Signature::writes_zeros`),
/// so each has its own zeroed buffer: `jx`, `ju` for the stage residual,
/// `jxe` for the terminal one.
#[derive(Debug, Clone)]
pub struct LineariseWork {
    kernels: Kernels,
    x: Vec<f64>,
    x_next: Vec<f64>,
    a1: Vec<f64>,
    b1: Vec<f64>,
    a_tmp: Vec<f64>,
    y: Vec<f64>,
    jx: Vec<f64>,
    ju: Vec<f64>,
    jxe: Vec<f64>,
    rows: RowScratch,
}

impl LineariseWork {
    /// Buffers sized for `cfg`.
    pub fn new(cfg: &OcpConfig) -> Self {
        let (nx, nu, ny) = (cfg.nx, cfg.nu, cfg.ny.max(cfg.nye));
        Self {
            kernels: Kernels::detect(),
            x: vec![0.0; nx],
            x_next: vec![0.0; nx],
            a1: vec![0.0; nx * nx],
            b1: vec![0.0; nx * nu],
            a_tmp: vec![0.0; nx * nx],
            y: vec![0.0; ny],
            jx: vec![0.0; cfg.ny * nx],
            ju: vec![0.0; cfg.ny * nu],
            jxe: vec![0.0; cfg.nye * nx],
            rows: RowScratch::new(nx + nu),
        }
    }
}

/// Fills `data` (dynamics, gaps, cost, path constraints) around the plan stored
/// in `data.xbar` / `data.ubar`, with per-node references `xref` ((N+1) x NX)
/// and `uref` ((N+1) x NU).
pub fn linearise<M: Model>(
    cfg: &OcpConfig,
    xref: &[f64],
    uref: &[f64],
    data: &mut OcpData,
    w: &mut LineariseWork,
) -> Result<(), DimensionError> {
    let (n, nx, nu, ny, nye) = (cfg.horizon(), cfg.nx, cfg.nu, cfg.ny, cfg.nye);
    for k in 0..n {
        let p = cfg.stage_params(k);
        let steps = cfg.substeps[k];
        let h = cfg.grid.intervals()[k] / steps as f64;
        w.x.copy_from_slice(data.xbar_k(k));
        let u: &[f64] = &data.ubar[k * nu..(k + 1) * nu];
        let (a, b) = (&mut data.a[k * nx * nx..(k + 1) * nx * nx], &mut data.b[k * nx * nu..(k + 1) * nx * nu]);
        // The first substep's sensitivities are the chain's start.
        M::step_sens(&w.x, u, p, h, &mut w.x_next, a, b)?;
        if steps > 1 {
            w.x.copy_from_slice(&w.x_next);
            for _ in 1..steps {
                M::step_sens(&w.x, u, p, h, &mut w.x_next, &mut w.a1, &mut w.b1)?;
                // B <- A1 B + B1, A <- A1 A.
                w.kernels.gemm(nx, nu, nx, &w.a1, b, &mut w.a_tmp[..nx * nu]);
                for (bi, (t, b1)) in b.iter_mut().zip(w.a_tmp.iter().zip(&w.b1)) {
                    *bi = t + b1;
                }
                w.kernels.gemm(nx, nx, nx, &w.a1, a, &mut w.a_tmp);
                a.copy_from_slice(&w.a_tmp);
                w.x.copy_from_slice(&w.x_next);
            }
        }
        let next = &data.xbar[(k + 1) * nx..(k + 2) * nx];
        for ((c, f), xn) in data.gap[k * nx..(k + 1) * nx].iter_mut().zip(&w.x_next).zip(next) {
            *c = f - xn;
        }

        let x = &data.xbar[k * nx..(k + 1) * nx];
        let (xr, ur) = (&xref[k * nx..(k + 1) * nx], &uref[k * nu..(k + 1) * nu]);
        M::residual_jac(x, u, p, xr, ur, &mut w.y[..ny], &mut w.jx, &mut w.ju)?;
        gauss_newton(
            (ny, nx, nu),
            &cfg.stage_weights,
            cfg.stage_cost_scale[k],
            &w.jx,
            &w.ju,
            &w.y,
            (
                &mut data.q[k * nx * nx..(k + 1) * nx * nx],
                &mut data.s[k * nx * nu..(k + 1) * nx * nu],
                &mut data.r[k * nu * nu..(k + 1) * nu * nu],
            ),
            &mut data.qx[k * nx..(k + 1) * nx],
            &mut data.qu[k * nu..(k + 1) * nu],
            &mut w.rows,
        );

        let nh = cfg.nh;
        M::constraints_jac(
            x,
            u,
            p,
            &mut data.h[k * nh..(k + 1) * nh],
            &mut data.hx[k * nh * nx..(k + 1) * nh * nx],
            &mut data.hu[k * nh * nu..(k + 1) * nh * nu],
        )?;
    }
    let x = &data.xbar[n * nx..(n + 1) * nx];
    let xr = &xref[n * nx..(n + 1) * nx];
    M::terminal_residual_jac(x, cfg.stage_params(n), xr, &mut w.y[..nye], &mut w.jxe)?;
    gauss_newton(
        (nye, nx, 0),
        &cfg.terminal_weights,
        1.0,
        &w.jxe,
        &[],
        &w.y,
        (&mut data.q[n * nx * nx..(n + 1) * nx * nx], &mut [], &mut []),
        &mut data.qx[n * nx..(n + 1) * nx],
        &mut [],
        &mut w.rows,
    );
    Ok(())
}
