//! The fixed structure of the condensed QP: condensing blocks, variables, rows
//! and the CSC sparsity patterns of `P` and `A` (built once from an
//! [`OcpQp`]'s shape, values refilled each solve).
//!
//! Variables, block by block: `[dx_s (NX, only if the block's first state is
//! free)] [du_s .. du_{s+m-1}]`. Rows (Clarabel form `A z + s = b`): first the
//! equality rows linking each block's end state to the next block's first state
//! (zero cone), then the inequality rows (nonnegative cone): an upper row
//! `+a z <= upper - offset` and a lower row `-a z <= offset - lower` for every
//! finite end of every bounded quantity.
//!
//! A dense row bounded on both sides (`lower <= a z + offset <= upper`) gets a
//! slack variable `t` instead: one equality row `a z - t = -offset` and two
//! one-entry rows `t <= upper`, `-t <= -lower`, so the dense coefficients
//! enter the KKT matrix once rather than twice (about half the factorisation
//! work of the condensed forms).

use super::problem::CscPattern;
use crate::qp::{OcpQp, QpFormulation};

/// A run of consecutive shooting intervals condensed into one set of variables.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// First node `s`.
    pub start: usize,
    /// Number of intervals `m` (0 for a lone terminal block).
    pub len: usize,
    /// Whether `dx_s` is a variable (false only for the block holding node 0).
    pub free_start: bool,
    /// Whether the block holds the terminal node `N` (its cost and bounds).
    pub terminal: bool,
    /// Index of the block's first variable in the QP.
    pub var_offset: usize,
    /// Number of variables.
    pub nv: usize,
    /// Offset of its dense `nv x nv` Hessian in the Hessian buffer.
    pub hess_offset: usize,
}

impl Block {
    /// Block-local column of `du_j`'s first component.
    pub fn input_col(&self, j: usize, nx: usize, nu: usize) -> usize {
        self.state_cols(nx) + (j - self.start) * nu
    }

    /// Number of leading state columns (NX if free, else 0).
    pub fn state_cols(&self, nx: usize) -> usize {
        if self.free_start { nx } else { 0 }
    }

    /// One past the last node whose cost and bounds the block holds.
    pub fn nodes_end(&self) -> usize {
        self.start + self.len + usize::from(self.terminal)
    }
}

/// The rows attached to one node of one block: state bounds and path constraints
/// (dense over the block's columns `0..width`).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeRows {
    /// The block.
    pub block: usize,
    /// The node.
    pub node: usize,
    /// First logical row.
    pub first_row: usize,
    /// Bounded states: `(state index, box bound)` (one row each, first).
    pub states: Vec<(usize, usize)>,
    /// The node's general rows, `0..ng_k` (one row each, after the states).
    pub paths: Vec<usize>,
    /// Number of block columns the rows depend on.
    pub width: usize,
}

/// One logical row `a z (+ offset)`: bounded (inequality) or a dynamics link (equality).
#[derive(Debug, Clone, PartialEq)]
pub struct LogicalRow {
    /// Global column of the row's first coefficient.
    pub col: usize,
    /// Number of coefficients (consecutive columns).
    pub width: usize,
    /// Where its coefficients start in the coefficient buffer.
    pub coef_start: usize,
    /// For a link row: the global column of the next block's state that gets
    /// `-1`; for a two-sided dense row: its slack's column.
    pub link_col: Option<usize>,
    /// The bound the row carries.
    pub bound: RowBound,
    /// Lower end at construction (`-inf` for links and one-sided rows): which ends are finite.
    pub lower: f64,
    /// Upper end at construction.
    pub upper: f64,
}

/// Where a logical row's bound ends are in the [`OcpQp`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowBound {
    /// A dynamics link: an equality, no bounds.
    Link,
    /// Box bound `j` (`box_lower[j]`, `box_upper[j]`).
    Box(usize),
    /// General row `j` (`lower[j]`, `upper[j]`).
    Row(usize),
}

impl RowBound {
    /// The bound's `(lower, upper)` ends in `qp` (`(-inf, inf)` for a link).
    pub fn ends(self, qp: &OcpQp) -> (f64, f64) {
        match self {
            RowBound::Link => (f64::NEG_INFINITY, f64::INFINITY),
            RowBound::Box(j) => (qp.box_lower[j], qp.box_upper[j]),
            RowBound::Row(j) => (qp.lower[j], qp.upper[j]),
        }
    }
}

/// The complete QP structure.
#[derive(Debug, Clone)]
pub struct QpLayout {
    /// Condensing blocks in horizon order.
    pub blocks: Vec<Block>,
    /// Number of block variables (the slacks follow them).
    pub n_blocks: usize,
    /// Size of the Hessian buffer (sum of `nv^2`).
    pub hess_len: usize,
    /// Logical rows: the links first, then the bounded rows.
    pub rows: Vec<LogicalRow>,
    /// Node row groups.
    pub node_rows: Vec<NodeRows>,
    /// Input bound rows: `(logical row, box bound)`.
    pub input_rows: Vec<(usize, usize)>,
    /// Bounds on a free block's first state, a variable itself (one coefficient
    /// each): `(logical row, box bound)`.
    pub start_state_rows: Vec<(usize, usize)>,
    /// Size of the coefficient buffer (its last slot holds the constant `1`).
    pub coef_len: usize,
    /// Pattern of the upper triangle of `P`.
    pub p_pattern: CscPattern,
    /// Hessian-buffer index of every `P` nonzero.
    pub p_src: Vec<usize>,
    /// Pattern of `A`.
    pub a_pattern: CscPattern,
    /// Coefficient-buffer index and sign of every `A` nonzero.
    pub a_src: Vec<(usize, f64)>,
    /// Per Clarabel row: `(logical row, kind)`.
    pub b_src: Vec<(usize, RowKind)>,
    /// Number of equality (zero-cone) rows.
    pub n_eq: usize,
}

/// What a Clarabel row is of its logical row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    /// `a z - z_next = -offset`.
    Link,
    /// `a z <= upper - offset`.
    Upper,
    /// `-a z <= offset - lower`.
    Lower,
    /// `t <= upper` for the slack `t` of the logical row.
    SlackUpper,
    /// `-t <= -lower` for the slack `t` of the logical row.
    SlackLower,
}

impl QpLayout {
    /// The structure of `qp`'s problem condensed as `formulation` says (its
    /// blocks; the bounds of each node in the order of the box bounds, inputs
    /// after the states and general rows).
    pub fn new(qp: &OcpQp, formulation: QpFormulation) -> Self {
        let (n_int, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
        let blocks = make_blocks(qp, formulation);
        let n = blocks.last().map_or(0, |b| b.var_offset + b.nv);
        let hess_len = blocks.iter().map(|b| b.nv * b.nv).sum();
        let mut rows = Vec::new();
        let mut coef_len = 0;
        let mut push = |rows: &mut Vec<LogicalRow>, col, width, link_col, bound: RowBound| {
            let (lower, upper) = bound.ends(qp);
            rows.push(LogicalRow { col, width, coef_start: coef_len, link_col, bound, lower, upper });
            coef_len += width;
        };
        for (bi, b) in blocks.iter().enumerate() {
            if let Some(next) = blocks.get(bi + 1) {
                for i in 0..nx {
                    push(&mut rows, b.var_offset, b.nv, Some(next.var_offset + i), RowBound::Link);
                }
            }
        }
        let n_links = rows.len();
        let mut node_rows = Vec::new();
        let mut input_rows = Vec::new();
        let mut start_state_rows = Vec::new();
        for (bi, b) in blocks.iter().enumerate() {
            for k in b.start..b.nodes_end() {
                // Node `k`'s box bounds split into inputs and states, each `(index, box bound)`.
                let boxes = qp.box_index(k).iter().enumerate().map(|(j, &i)| (i, qp.box_offset(k) + j));
                let inputs: Vec<(usize, usize)> = boxes.clone().filter(|&(i, _)| i < nu).collect();
                let bounded_states: Vec<(usize, usize)> = boxes.filter(|&(i, _)| i >= nu).map(|(i, j)| (i - nu, j)).collect();
                let at_free_start = b.free_start && k == b.start;
                if at_free_start {
                    for &(i, j) in &bounded_states {
                        start_state_rows.push((rows.len(), j));
                        push(&mut rows, b.var_offset + i, 1, None, RowBound::Box(j));
                    }
                }
                let states = if k == 0 || at_free_start { Vec::new() } else { bounded_states };
                let paths: Vec<usize> = (0..qp.ng(k)).collect();
                if !states.is_empty() || !paths.is_empty() {
                    let width = if k < n_int { b.input_col(k, nx, nu) + nu } else { b.input_col(k, nx, nu) };
                    let first_row = rows.len();
                    for &(_, j) in &states {
                        push(&mut rows, b.var_offset, width, None, RowBound::Box(j));
                    }
                    for &p in &paths {
                        push(&mut rows, b.var_offset, width, None, RowBound::Row(qp.row_offset(k) + p));
                    }
                    node_rows.push(NodeRows { block: bi, node: k, first_row, states, paths, width });
                }
                for &(i, j) in &inputs {
                    input_rows.push((rows.len(), j));
                    push(&mut rows, b.var_offset + b.input_col(k, nx, nu) + i, 1, None, RowBound::Box(j));
                }
            }
        }
        let one_slot = coef_len;
        coef_len += 1;
        let n_blocks = n;
        let mut n = n;
        for row in rows[n_links..].iter_mut() {
            if row.width > 1 && row.lower.is_finite() && row.upper.is_finite() {
                row.link_col = Some(n);
                n += 1;
            }
        }
        let (p_pattern, p_src) = hessian_pattern(&blocks, n);
        let (a_pattern, a_src, b_src, n_eq) = constraint_pattern(&rows, n_links, n, one_slot);
        Self { blocks, n_blocks, hess_len, rows, node_rows, input_rows, start_state_rows, coef_len, p_pattern, p_src, a_pattern, a_src, b_src, n_eq }
    }
}

/// Blocks of the formulation's size; the terminal node is a block of its own
/// unless the formulation folds it into the last block.
fn make_blocks(qp: &OcpQp, formulation: QpFormulation) -> Vec<Block> {
    let (n_int, nx, nu) = (qp.horizon(), qp.nx(), qp.nu());
    let size = formulation.block_size(n_int);
    let fold = formulation.terminal_in_last_block();
    let mut blocks: Vec<Block> = Vec::new();
    let (mut var_offset, mut hess_offset, mut start) = (0, 0, 0);
    let mut add = |blocks: &mut Vec<Block>, start: usize, len: usize, terminal: bool| {
        let free_start = start != 0;
        let nv = if free_start { nx } else { 0 } + len * nu;
        blocks.push(Block { start, len, free_start, terminal, var_offset, nv, hess_offset });
        var_offset += nv;
        hess_offset += nv * nv;
    };
    while start < n_int {
        let len = size.min(n_int - start);
        add(&mut blocks, start, len, fold && start + len == n_int);
        start += len;
    }
    if !fold {
        add(&mut blocks, n_int, 0, true);
    }
    blocks
}

/// Upper triangle of the block-diagonal Hessian, column by column.
fn hessian_pattern(blocks: &[Block], n: usize) -> (CscPattern, Vec<usize>) {
    let mut colptr = vec![0];
    let (mut rowval, mut src) = (Vec::new(), Vec::new());
    for b in blocks {
        for j in 0..b.nv {
            for i in 0..=j {
                rowval.push(b.var_offset + i);
                src.push(b.hess_offset + j * b.nv + i);
            }
            colptr.push(rowval.len());
        }
    }
    // Slack columns carry no cost.
    while colptr.len() < n + 1 {
        colptr.push(rowval.len());
    }
    (CscPattern { nrows: n, ncols: n, colptr, rowval }, src)
}

/// `A`'s pattern, the source of each nonzero, the source of each `b` entry and
/// the number of equality rows.
type ConstraintPattern = (CscPattern, Vec<(usize, f64)>, Vec<(usize, RowKind)>, usize);

/// `A` from the logical rows: entries sorted by column then row.
fn constraint_pattern(rows: &[LogicalRow], n_links: usize, n: usize, one_slot: usize) -> ConstraintPattern {
    type Entry = (usize, usize, usize, f64); // (col, row, src, sign)
    fn emit(entries: &mut Vec<Entry>, b_src: &mut Vec<(usize, RowKind)>, rows: &[LogicalRow], lr: usize, kind: RowKind, sign: f64, one_slot: usize) {
        let r = b_src.len();
        b_src.push((lr, kind));
        let row = &rows[lr];
        for c in 0..row.width {
            entries.push((row.col + c, r, row.coef_start + c, sign));
        }
        if let Some(col) = row.link_col {
            entries.push((col, r, one_slot, -1.0));
        }
    }
    let mut b_src = Vec::new();
    let mut entries: Vec<Entry> = Vec::new();
    let has_slack = |lr: usize| lr >= n_links && rows[lr].link_col.is_some();
    for lr in 0..rows.len() {
        if lr < n_links || has_slack(lr) {
            emit(&mut entries, &mut b_src, rows, lr, RowKind::Link, 1.0, one_slot);
        }
    }
    let n_eq = b_src.len();
    for lr in n_links..rows.len() {
        if let (true, Some(col)) = (has_slack(lr), rows[lr].link_col) {
            for (kind, sign) in [(RowKind::SlackUpper, 1.0), (RowKind::SlackLower, -1.0)] {
                entries.push((col, b_src.len(), one_slot, sign));
                b_src.push((lr, kind));
            }
            continue;
        }
        if rows[lr].upper.is_finite() {
            emit(&mut entries, &mut b_src, rows, lr, RowKind::Upper, 1.0, one_slot);
        }
        if rows[lr].lower.is_finite() {
            emit(&mut entries, &mut b_src, rows, lr, RowKind::Lower, -1.0, one_slot);
        }
    }
    entries.sort_unstable_by_key(|e| (e.0, e.1));
    let mut colptr = vec![0; n + 1];
    for e in &entries {
        colptr[e.0 + 1] += 1;
    }
    for j in 0..n {
        colptr[j + 1] += colptr[j];
    }
    let rowval = entries.iter().map(|e| e.1).collect();
    let a_src = entries.iter().map(|e| (e.2, e.3)).collect();
    let pattern = CscPattern { nrows: b_src.len(), ncols: n, colptr, rowval };
    (pattern, a_src, b_src, n_eq)
}
