//! Linearisation of every stage around the plan, written in place into the
//! stage-wise QP in deltas ([`OcpQp`]), with the model's generated
//! sensitivities (RK4 substeps chained: `A = A2 A1`, `B = A2 B1 + B2`, over
//! their structural patterns, [`super::sens_chain`]),
//! evaluated four points at a time ([`Model::step_sens_x4`], intervals on
//! lanes by [`LaneSchedule`]), and the Gauss-Newton cost `J' W J`, `J' W y`
//! over the residual Jacobians' structural nonzeros ([`super::gauss_newton`]).
//! The path constraints' Jacobians are the QP's general rows (written there
//! directly when every row is active), the plan and the constraints at the
//! plan the constants of its box bounds and rows.

use std::marker::PhantomData;

use super::config::OcpConfig;
use super::gauss_newton::{gauss_newton, GaussNewtonPlan};
use crate::linalg::kernels::Kernels;
use super::lane_schedule::{LaneSchedule, LANES};
use super::config::is_active;
use super::sens_chain::ChainPlan;
use crate::model::{DimensionError, Model};
use crate::qp::OcpQp;

/// Scratch buffers of [`linearise`], allocated once. The residual
/// Jacobians write only their structural nonzeros (`Signature::writes_zeros`),
/// so each has its own zeroed buffer: `jx`, `ju` for the stage residual,
/// `jxe` for the terminal one, and `stage_plan`, `terminal_plan` list their
/// nonzeros row by row (from `M`'s sparsity constants). `lane_*` hold each
/// lane's state and the outputs of one [`Model::step_sens_x4`] call, lane
/// after lane (a first substep's `A1` is written where its chain starts
/// instead, see `integrate`).
#[derive(Debug, Clone)]
pub struct LineariseWork<M: Model> {
    kernels: Kernels,
    schedule: LaneSchedule,
    lane_x: Vec<f64>,
    lane_x_next: Vec<f64>,
    lane_a: Vec<f64>,
    lane_b: Vec<f64>,
    /// Two `NX x NX` buffers per lane between which the chained `A` of a
    /// several-substep interval passes (the last product lands in `A_k`).
    acc: Vec<f64>,
    b_tmp: Vec<f64>,
    chain: ChainPlan,
    y: Vec<f64>,
    jx: Vec<f64>,
    ju: Vec<f64>,
    jxe: Vec<f64>,
    stage_plan: GaussNewtonPlan,
    terminal_plan: GaussNewtonPlan,
    /// The active rows of `h` (the QP's general rows), and one stage's `h`,
    /// `Hx`, `Hu` when some row is inactive (else they are written in place).
    active_rows: Vec<usize>,
    h: Vec<f64>,
    hx: Vec<f64>,
    hu: Vec<f64>,
    model: PhantomData<fn() -> M>,
}

impl<M: Model> LineariseWork<M> {
    /// Buffers sized for `cfg`, its intervals' lane schedule, and the
    /// Gauss-Newton plans of `M`'s residual Jacobians.
    pub fn new(cfg: &OcpConfig) -> Self {
        let (nx, nu, ny) = (cfg.nx, cfg.nu, cfg.ny.max(cfg.nye));
        Self {
            kernels: Kernels::detect(),
            schedule: LaneSchedule::new(&cfg.substeps),
            lane_x: vec![0.0; LANES * nx],
            lane_x_next: vec![0.0; LANES * nx],
            lane_a: vec![0.0; LANES * nx * nx],
            lane_b: vec![0.0; LANES * nx * nu],
            acc: vec![0.0; 2 * LANES * nx * nx],
            b_tmp: vec![0.0; nx * nu],
            chain: ChainPlan::new::<M>(M::NX, M::NU, &M::STEP_SENS_A_SPARSITY, &M::STEP_SENS_B_SPARSITY),
            y: vec![0.0; ny],
            jx: vec![0.0; cfg.ny * nx],
            ju: vec![0.0; cfg.ny * nu],
            jxe: vec![0.0; cfg.nye * nx],
            stage_plan: GaussNewtonPlan::new((M::NY, M::NX, M::NU), M::RESIDUAL_JX_SPARSITY.nonzeros(), M::RESIDUAL_JU_SPARSITY.nonzeros()),
            terminal_plan: GaussNewtonPlan::new((M::NYE, M::NX, 0), M::TERMINAL_JX_SPARSITY.nonzeros(), []),
            active_rows: (0..cfg.nh).filter(|&r| is_active(&cfg.constraint_bounds[r])).collect(),
            h: vec![0.0; cfg.nh],
            hx: vec![0.0; cfg.nh * nx],
            hu: vec![0.0; cfg.nh * nu],
            model: PhantomData,
        }
    }
}

/// Fills `qp` (shaped by [`super::stage_qp()`] from `cfg`) around the plan
/// `xbar` ((N+1) x NX), `ubar` (N x NU): dynamics `A_k`, `B_k` and gaps
/// `c_k = F(xbar_k, ubar_k) - xbar_{k+1}`, the Gauss-Newton cost, the path
/// constraints' Jacobians as general rows and their values as the rows'
/// constants, the plan's values as the box constants; with per-node
/// references `xref` ((N+1) x NX) and `uref` ((N+1) x NU). `qp.x0` is the
/// caller's. `cfg` must be `M`'s and `w` built for a configuration of the
/// same horizon and dimensions (else [`DimensionError`] on argument `work`).
pub fn linearise<M: Model>(
    cfg: &OcpConfig,
    (xbar, ubar): (&[f64], &[f64]),
    xref: &[f64],
    uref: &[f64],
    qp: &mut OcpQp,
    w: &mut LineariseWork<M>,
) -> Result<(), DimensionError> {
    let (n, nx, nu, ny, nye) = (cfg.horizon(), cfg.nx, cfg.nu, cfg.ny, cfg.nye);
    for (argument, expected, found) in [
        ("xbar", (n + 1) * nx, xbar.len()),
        ("ubar", n * nu, ubar.len()),
        ("qp.a", n * nx * nx, qp.a.len()),
        ("qp.b", n * nx * nu, qp.b.len()),
    ] {
        if expected != found {
            return Err(DimensionError { function: "ocp::linearise", argument, expected, found });
        }
    }
    integrate::<M>(cfg, (xbar, ubar), qp, w)?;
    // The plans are `M`'s: `cfg` must have its dimensions (else the plans' indices would not fit).
    let (plan, terminal) = (w.stage_plan.dims(), w.terminal_plan.dims());
    let rows = (qp.rows(), n * w.active_rows.len());
    for (expected, found) in [(ny, plan.0), (nx, plan.1), (nu, plan.2), (nye, terminal.0), (ny.max(nye), w.y.len()), rows] {
        if expected != found {
            return Err(DimensionError { function: "ocp::linearise", argument: "work", expected, found });
        }
    }
    for k in 0..n {
        let p = cfg.stage_params(k);
        let u: &[f64] = &ubar[k * nu..(k + 1) * nu];
        let x = &xbar[k * nx..(k + 1) * nx];
        let (xr, ur) = (&xref[k * nx..(k + 1) * nx], &uref[k * nu..(k + 1) * nu]);
        M::residual_jac(x, u, p, xr, ur, &mut w.y[..ny], &mut w.jx, &mut w.ju)?;
        gauss_newton(
            &w.stage_plan,
            &cfg.stage_weights,
            cfg.stage_cost_scale[k],
            &w.jx,
            &w.ju,
            &w.y,
            (
                &mut qp.q[k * nx * nx..(k + 1) * nx * nx],
                &mut qp.s[k * nx * nu..(k + 1) * nx * nu],
                &mut qp.r[k * nu * nu..(k + 1) * nu * nu],
            ),
            &mut qp.qx[k * nx..(k + 1) * nx],
            &mut qp.qu[k * nu..(k + 1) * nu],
        );
        constraint_rows::<M>((x, u, p), k, qp, w)?;
    }
    box_constants((xbar, ubar), qp);
    let x = &xbar[n * nx..(n + 1) * nx];
    let xr = &xref[n * nx..(n + 1) * nx];
    M::terminal_residual_jac(x, cfg.stage_params(n), xr, &mut w.y[..nye], &mut w.jxe)?;
    gauss_newton(
        &w.terminal_plan,
        &cfg.terminal_weights,
        1.0,
        &w.jxe,
        &[],
        &w.y,
        (&mut qp.q[n * nx * nx..(n + 1) * nx * nx], &mut [], &mut []),
        &mut qp.qx[n * nx..(n + 1) * nx],
        &mut [],
    );
    Ok(())
}

/// Stage `k`'s path constraints at the plan point `(x, u, p)` as `qp`'s
/// general rows: `h` the rows' constants, `Hx`, `Hu` their `Cx_k`, `Cu_k`;
/// written in place when every row of `h` is active (the blocks then have
/// the same layout), else through `w`'s buffers, the active rows picked.
fn constraint_rows<M: Model>((x, u, p): (&[f64], &[f64], &[f64]), k: usize, qp: &mut OcpQp, w: &mut LineariseWork<M>) -> Result<(), DimensionError> {
    let (nx, nu, nh, ng) = (M::NX, M::NU, w.h.len(), qp.ng(k));
    let o = qp.row_offset(k);
    if ng == nh && w.active_rows.len() == nh {
        return M::constraints_jac(
            x,
            u,
            p,
            &mut qp.row_constant[o..o + ng],
            &mut qp.cx[o * nx..(o + ng) * nx],
            &mut qp.cu[o * nu..(o + ng) * nu],
        );
    }
    M::constraints_jac(x, u, p, &mut w.h, &mut w.hx, &mut w.hu)?;
    let (cx, cu) = (&mut qp.cx[o * nx..(o + ng) * nx], &mut qp.cu[o * nu..(o + ng) * nu]);
    for (row, &r) in w.active_rows.iter().enumerate().take(ng) {
        qp.row_constant[o + row] = w.h[r];
        for (c, hc) in cx.chunks_exact_mut(ng).zip(w.hx.chunks_exact(nh)) {
            c[row] = hc[r];
        }
        for (c, hc) in cu.chunks_exact_mut(ng).zip(w.hu.chunks_exact(nh)) {
            c[row] = hc[r];
        }
    }
    Ok(())
}

/// Every box bound's constant: the plan's value of the bounded input or state.
fn box_constants((xbar, ubar): (&[f64], &[f64]), qp: &mut OcpQp) {
    let (nx, nu) = (qp.nx(), qp.nu());
    for k in 0..=qp.horizon() {
        let o = qp.box_offset(k);
        for j in 0..qp.nb(k) {
            let i = qp.box_index(k)[j];
            qp.box_constant[o + j] = if i < nu { ubar[k * nu + i] } else { xbar[k * nx + i - nu] };
        }
    }
}

/// The dynamics of every interval: `A_k`, `B_k` and the gap `c_k`, the RK4
/// substeps of four intervals per [`Model::step_sens_x4`] call. Each lane
/// works through its queue of the schedule: substep `j` of interval `k`
/// starts from `xbar_k` (`j = 0`) or from the lane's previous `x_next`, and
/// is chained into `A_k`, `B_k` as in a one-point loop. A lane whose queue
/// is done repeats another lane's point (finite whenever the plan is) and
/// its outputs are ignored.
fn integrate<M: Model>(cfg: &OcpConfig, (xbar, ubar): (&[f64], &[f64]), data: &mut OcpQp, w: &mut LineariseWork<M>) -> Result<(), DimensionError> {
    let (n, nx, nu) = (cfg.horizon(), cfg.nx, cfg.nu);
    // `w` must be built for this horizon and these dimensions (else the lanes' slices would not fit).
    let chain = w.chain.dims();
    let (xx, xu) = (nx * nx, nx * nu);
    for (expected, found) in [(w.schedule.horizon(), n), (w.lane_x.len(), LANES * nx), (w.lane_b.len(), LANES * xu), (w.acc.len(), 2 * LANES * xx), (nx, chain.0), (nu, chain.1)] {
        if expected != found {
            return Err(DimensionError { function: "ocp::linearise", argument: "work", expected, found });
        }
    }
    let intervals = cfg.grid.intervals();
    let substeps = |k: usize| cfg.substeps[k].max(1);
    // Per lane: the position in its queue, the substep within that interval,
    // and which of its two buffers holds the chained `A`.
    let (mut position, mut substep, mut held) = ([0usize; LANES], [0usize; LANES], [0usize; LANES]);
    loop {
        let current: [Option<usize>; LANES] = std::array::from_fn(|l| w.schedule.queue(l).get(position[l]).copied());
        let Some((donor, donor_k)) = (0..LANES).find_map(|l| current[l].map(|k| (l, k))) else {
            break;
        };
        // The lane whose point each lane evaluates (itself, or the donor when idle).
        let source: [usize; LANES] = std::array::from_fn(|l| if current[l].is_some() { l } else { donor });
        let k: [usize; LANES] = std::array::from_fn(|l| current[l].unwrap_or(donor_k));
        let lane_x = &w.lane_x;
        let x = std::array::from_fn(|l| {
            let s = source[l];
            if substep[s] == 0 {
                &xbar[k[l] * nx..(k[l] + 1) * nx]
            } else {
                &lane_x[s * nx..(s + 1) * nx]
            }
        });
        let u = std::array::from_fn(|l| &ubar[k[l] * nu..(k[l] + 1) * nu]);
        let p = std::array::from_fn(|l| cfg.stage_params(k[l]));
        let dt = std::array::from_fn(|l| intervals[k[l]] / cfg.substeps[k[l]] as f64);
        // A first substep's `A1` goes where the chain starts: `A_k` itself
        // for a one-substep interval, else the lane's first buffer; every
        // other lane's (idle or chaining) to its scratch.
        let mut a_out = lanes(&mut w.lane_a, xx);
        for (k, a) in data.a.chunks_exact_mut(xx).enumerate() {
            if let Some(l) = (0..LANES).find(|&l| current[l] == Some(k) && substep[l] == 0 && substeps(k) == 1) {
                a_out[l] = a;
            }
        }
        for (l, first) in w.acc.chunks_exact_mut(2 * xx).enumerate() {
            if current[l].is_some_and(|k| substep[l] == 0 && substeps(k) > 1) {
                a_out[l] = &mut first[..xx];
            }
        }
        M::step_sens_x4(x, u, p, dt, lanes(&mut w.lane_x_next, nx), a_out, lanes(&mut w.lane_b, xu))?;
        for (l, k) in current.into_iter().enumerate() {
            let Some(k) = k else { continue };
            let x_next = &w.lane_x_next[l * nx..(l + 1) * nx];
            let (a1, b1) = (&w.lane_a[l * xx..(l + 1) * xx], &w.lane_b[l * xu..(l + 1) * xu]);
            let b = &mut data.b[k * xu..(k + 1) * xu];
            if substep[l] == 0 {
                // The first substep's sensitivities are the chain's start.
                b.copy_from_slice(b1);
                held[l] = 0;
            } else {
                let (first, second) = w.acc[2 * l * xx..(2 * l + 2) * xx].split_at_mut(xx);
                let (from, to) = if held[l] == 0 { (&*first, second) } else { (&*second, first) };
                let to = if substep[l] + 1 == substeps(k) { &mut data.a[k * xx..(k + 1) * xx] } else { to };
                w.chain.chain(w.kernels, (a1, b1), (from, to), b, &mut w.b_tmp);
                held[l] = 1 - held[l];
            }
            w.lane_x[l * nx..(l + 1) * nx].copy_from_slice(x_next);
            substep[l] += 1;
            if substep[l] >= substeps(k) {
                let next = &xbar[(k + 1) * nx..(k + 2) * nx];
                for ((c, f), xn) in data.c[k * nx..(k + 1) * nx].iter_mut().zip(x_next).zip(next) {
                    *c = f - xn;
                }
                substep[l] = 0;
                position[l] += 1;
            }
        }
    }
    Ok(())
}

/// `buffer` (at least `LANES * len` long) as one `len`-slice per lane.
fn lanes(buffer: &mut [f64], len: usize) -> [&mut [f64]; LANES] {
    let (l0, rest) = buffer.split_at_mut(len);
    let (l1, rest) = rest.split_at_mut(len);
    let (l2, rest) = rest.split_at_mut(len);
    [l0, l1, l2, &mut rest[..len]]
}
