//! Condensing of one block of stages: the state deltas inside the block are
//! eliminated through the linearised dynamics, leaving the block's variables
//! `z = [dx_s (if free); du_s .. du_{s+m-1}]`.
//!
//! With `e_k` the deltas' affine part (`e_s = dx_0` for the first block, else 0,
//! `e_{k+1} = A_k e_k + c_k`), the backward recursions
//! `L_k = Q_k + A_k' L_{k+1} A_k` and `lam_k = Q_k e_k + qx_k + A_k' lam_{k+1}`
//! give the Hessian `H_kk = R_k + B_k' L_{k+1} B_k`,
//! `H_ij = K_i A_{i-1} .. A_{j+1} B_j` (i > j) with `K_i = S_i' + B_i' L_{i+1} A_i`,
//! `H_(dx_s) = L_s`, and the gradient `g_k = qu_k + S_k' e_k + B_k' lam_{k+1}`,
//! `g_(dx_s) = lam_s`. Rows `C dx_k + D du_k` become `C Phi dx_s + sum_j C Gamma_kj du_j
//! + D du_k` by the same backward products (`O(N^2 NX^2 (NU + rows))` in all).

use super::layout::{Block, QpLayout};
use crate::linalg::dense::{gemm_nn, gemm_tn, gemv_n, gemv_t, set_identity};
use crate::qp::OcpQp;

/// Outputs of condensing, in the layout's buffers.
#[derive(Debug, Clone)]
pub struct Condensed {
    /// Dense block Hessians (see [`Block::hess_offset`]).
    pub hess: Vec<f64>,
    /// Gradient, one entry per QP variable.
    pub grad: Vec<f64>,
    /// Row coefficients (see [`LogicalRow::coef_start`](super::layout::LogicalRow)).
    pub coef: Vec<f64>,
    /// Constant part of every logical row.
    pub offset: Vec<f64>,
}

/// Scratch buffers of [`condense_block`].
#[derive(Debug, Clone)]
pub struct CondenseWork {
    e: Vec<f64>,
    l: Vec<f64>,
    l_next: Vec<f64>,
    lam: Vec<f64>,
    lam_next: Vec<f64>,
    la: Vec<f64>,
    lb: Vec<f64>,
    k: Vec<f64>,
    v: Vec<f64>,
    v_tmp: Vec<f64>,
    prod: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl CondenseWork {
    /// Buffers for `layout` of a problem with `nx` states and `nu` inputs.
    pub fn new(nx: usize, nu: usize, layout: &QpLayout) -> Self {
        let max_len = layout.blocks.iter().map(|b| b.len).max().unwrap_or(0);
        let max_rows = layout.node_rows.iter().map(|g| g.states.len() + g.paths.len()).max().unwrap_or(0).max(nx);
        Self {
            e: vec![0.0; (max_len + 1) * nx],
            l: vec![0.0; nx * nx],
            l_next: vec![0.0; nx * nx],
            lam: vec![0.0; nx],
            lam_next: vec![0.0; nx],
            la: vec![0.0; nx * nx],
            lb: vec![0.0; nx * nu],
            k: vec![0.0; max_len * nu * nx],
            v: vec![0.0; max_rows * nx],
            v_tmp: vec![0.0; max_rows * nx],
            prod: vec![0.0; max_rows * nu.max(nx)],
            c: vec![0.0; max_rows * nx],
            d: vec![0.0; max_rows * nu],
        }
    }
}

impl Condensed {
    /// Zeroed buffers for `layout`.
    pub fn new(layout: &QpLayout) -> Self {
        let mut coef = vec![0.0; layout.coef_len];
        coef[layout.coef_len - 1] = 1.0;
        Self { hess: vec![0.0; layout.hess_len], grad: vec![0.0; layout.n_blocks], coef, offset: vec![0.0; layout.rows.len()] }
    }
}

/// Condenses every block of `layout` from `data` into `out`.
pub fn condense(layout: &QpLayout, data: &OcpQp, out: &mut Condensed, w: &mut CondenseWork) {
    for (bi, block) in layout.blocks.iter().enumerate() {
        condense_block(layout, bi, block, data, out, w);
    }
    for &(lr, j) in layout.input_rows.iter().chain(&layout.start_state_rows) {
        out.coef[layout.rows[lr].coef_start] = 1.0;
        out.offset[lr] = data.box_constant[j];
    }
}

fn condense_block(layout: &QpLayout, bi: usize, b: &Block, data: &OcpQp, out: &mut Condensed, w: &mut CondenseWork) {
    let (n, nx, nu) = (data.horizon(), data.nx(), data.nu());
    let (s, end) = (b.start, b.start + b.len);
    // Affine part of the state deltas inside the block.
    if b.free_start {
        w.e[..nx].fill(0.0);
    } else {
        w.e[..nx].copy_from_slice(&data.x0);
    }
    for k in s..end {
        let (prev, next) = w.e.split_at_mut((k - s + 1) * nx);
        let ek = &prev[(k - s) * nx..];
        next[..nx].copy_from_slice(data.c_k(k));
        gemv_n(nx, nx, 1.0, data.a_k(k), ek, 1.0, &mut next[..nx]);
    }
    let e = |k: usize| (k - s) * nx..(k - s + 1) * nx;
    let hess = &mut out.hess[b.hess_offset..b.hess_offset + b.nv * b.nv];
    let grad = &mut out.grad[b.var_offset..b.var_offset + b.nv];
    let nv = b.nv;
    // Backward recursion: diagonal blocks, K_k, gradient.
    if b.terminal {
        w.l.copy_from_slice(data.q_k(n));
        w.lam.copy_from_slice(data.qx_k(n));
        gemv_n(nx, nx, 1.0, data.q_k(n), &w.e[e(end)], 1.0, &mut w.lam);
    } else {
        w.l.fill(0.0);
        w.lam.fill(0.0);
    }
    for k in (s..end).rev() {
        let (a, bm) = (data.a_k(k), data.b_k(k));
        gemm_nn(nx, nx, nx, 1.0, &w.l, a, 0.0, &mut w.la);
        gemm_nn(nx, nu, nx, 1.0, &w.l, bm, 0.0, &mut w.lb);
        let c = b.input_col(k, nx, nu);
        // H_kk = R_k + B' L B.
        gemm_tn(nu, nu, nx, 1.0, bm, &w.lb, 0.0, &mut w.prod[..nu * nu]);
        let r = data.r_k(k);
        for jj in 0..nu {
            for ii in 0..nu {
                hess[(c + jj) * nv + c + ii] = w.prod[jj * nu + ii] + r[jj * nu + ii];
            }
        }
        // K_k = S' + B' L A (NU x NX).
        let kk = &mut w.k[(k - s) * nu * nx..(k - s + 1) * nu * nx];
        gemm_tn(nu, nx, nx, 1.0, bm, &w.la, 0.0, kk);
        let sk = data.s_k(k);
        for jj in 0..nx {
            for ii in 0..nu {
                kk[jj * nu + ii] += sk[ii * nx + jj];
            }
        }
        // g_k = qu + S' e_k + B' lam.
        let gk = &mut grad[c..c + nu];
        gk.copy_from_slice(data.qu_k(k));
        gemv_t(nx, nu, 1.0, sk, &w.e[e(k)], 1.0, gk);
        gemv_t(nx, nu, 1.0, bm, &w.lam, 1.0, gk);
        // L_k = Q + A' L A, lam_k = Q e_k + qx + A' lam.
        w.l_next.copy_from_slice(data.q_k(k));
        gemm_tn(nx, nx, nx, 1.0, a, &w.la, 1.0, &mut w.l_next);
        w.lam_next.copy_from_slice(data.qx_k(k));
        gemv_n(nx, nx, 1.0, data.q_k(k), &w.e[e(k)], 1.0, &mut w.lam_next);
        gemv_t(nx, nx, 1.0, a, &w.lam, 1.0, &mut w.lam_next);
        std::mem::swap(&mut w.l, &mut w.l_next);
        std::mem::swap(&mut w.lam, &mut w.lam_next);
    }
    if b.free_start {
        for jj in 0..nx {
            hess[jj * nv..jj * nv + nx].copy_from_slice(&w.l[jj * nx..(jj + 1) * nx]);
        }
        grad[..nx].copy_from_slice(&w.lam);
    }
    // Off-diagonal blocks: H_ij = K_i A_{i-1} .. A_{j+1} B_j, H_(i, dx_s) = K_i Phi_(i, s).
    for i in s..end {
        let ci = b.input_col(i, nx, nu);
        w.v[..nu * nx].copy_from_slice(&w.k[(i - s) * nu * nx..(i - s + 1) * nu * nx]);
        for j in (s..i).rev() {
            let cj = b.input_col(j, nx, nu);
            gemm_nn(nu, nu, nx, 1.0, &w.v, data.b_k(j), 0.0, &mut w.prod[..nu * nu]);
            put_symmetric(hess, nv, ci, cj, nu, nu, &w.prod);
            gemm_nn(nu, nx, nx, 1.0, &w.v, data.a_k(j), 0.0, &mut w.v_tmp[..nu * nx]);
            std::mem::swap(&mut w.v, &mut w.v_tmp);
        }
        if b.free_start {
            put_symmetric(hess, nv, ci, 0, nu, nx, &w.v);
        }
    }
    // Rows attached to the block's nodes.
    for g in layout.node_rows.iter().filter(|g| g.block == bi) {
        let k = g.node;
        let nc = g.states.len() + g.paths.len();
        w.c[..nc * nx].fill(0.0);
        w.d[..nc * nu].fill(0.0);
        for (r, &(i, j)) in g.states.iter().enumerate() {
            w.c[i * nc + r] = 1.0;
            out.offset[g.first_row + r] = data.box_constant[j];
        }
        let ng = data.ng(k);
        for (pr, &p) in g.paths.iter().enumerate() {
            let r = g.states.len() + pr;
            let (hx, hu) = (data.cx_k(k), data.cu_k(k));
            for jj in 0..nx {
                w.c[jj * nc + r] = hx[jj * ng + p];
            }
            for jj in 0..nu {
                w.d[jj * nc + r] = hu[jj * ng + p];
            }
            out.offset[g.first_row + r] = data.row_constant_k(k)[p];
        }
        // offset += C e_k.
        for r in 0..nc {
            let ek = &w.e[e(k)];
            out.offset[g.first_row + r] += (0..nx).map(|jj| w.c[jj * nc + r] * ek[jj]).sum::<f64>();
        }
        if k < n {
            let ck = b.input_col(k, nx, nu);
            write_rows(layout, &mut out.coef, g.first_row, nc, ck, nu, &w.d);
        }
        w.v[..nc * nx].copy_from_slice(&w.c[..nc * nx]);
        propagate_rows(layout, data, b, &mut out.coef, g.first_row, nc, k, w, nx, nu);
    }
    // Links: dx_(end) = Phi dx_s + sum_j Gamma_(end, j) du_j + e_end.
    if bi + 1 < layout.blocks.len() {
        let first_row = bi * nx;
        debug_assert!(layout.rows[first_row].link_col.is_some());
        set_identity(nx, &mut w.v[..nx * nx]);
        propagate_rows(layout, data, b, &mut out.coef, first_row, nx, end, w, nx, nu);
        out.offset[first_row..first_row + nx].copy_from_slice(&w.e[e(end)]);
    }
}

/// With `w.v = C` (`nc x NX`) for rows at node `k`: writes `C Gamma_(k, j)` for
/// every input `j < k` of the block and `C Phi_(k, s)` for a free start.
#[allow(clippy::too_many_arguments)]
fn propagate_rows(layout: &QpLayout, data: &OcpQp, b: &Block, coef: &mut [f64], first_row: usize, nc: usize, k: usize, w: &mut CondenseWork, nx: usize, nu: usize) {
    for j in (b.start..k).rev() {
        gemm_nn(nc, nu, nx, 1.0, &w.v, data.b_k(j), 0.0, &mut w.prod[..nc * nu]);
        write_rows(layout, coef, first_row, nc, b.input_col(j, nx, nu), nu, &w.prod);
        gemm_nn(nc, nx, nx, 1.0, &w.v, data.a_k(j), 0.0, &mut w.v_tmp[..nc * nx]);
        std::mem::swap(&mut w.v, &mut w.v_tmp);
    }
    if b.free_start {
        write_rows(layout, coef, first_row, nc, 0, nx, &w.v);
    }
}

/// Copies the `nc x cols` matrix `m` into the coefficients of logical rows
/// `first_row..first_row + nc` at block columns `col..col + cols`.
fn write_rows(layout: &QpLayout, coef: &mut [f64], first_row: usize, nc: usize, col: usize, cols: usize, m: &[f64]) {
    for r in 0..nc {
        let start = layout.rows[first_row + r].coef_start + col;
        for jj in 0..cols {
            coef[start + jj] = m[jj * nc + r];
        }
    }
}

/// Writes the `rows x cols` block `m` at `(r0, c0)` of the dense symmetric `nv x nv`
/// matrix `h`, and its transpose at `(c0, r0)`.
fn put_symmetric(h: &mut [f64], nv: usize, r0: usize, c0: usize, rows: usize, cols: usize, m: &[f64]) {
    for jj in 0..cols {
        for ii in 0..rows {
            let v = m[jj * rows + ii];
            h[(c0 + jj) * nv + r0 + ii] = v;
            h[(r0 + ii) * nv + c0 + jj] = v;
        }
    }
}
