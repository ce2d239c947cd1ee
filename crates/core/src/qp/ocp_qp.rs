//! The OCP-structured QP in stage-wise form: the one problem type the
//! linearisation fills and every solver reads (acados' `ocp_qp_in`).

/// `min sum_k 1/2 [x;u]' [Q S; S' R] [x;u] + qx' x + qu' u + 1/2 x_N' Q_N x_N + qx_N' x_N`
/// subject to `x_0 = x0`, `x_{k+1} = A_k x_k + B_k u_k + c_k`, at every node
/// `k = 0..=N` the box bounds `box_lower <= box_constant + w_k[i] <= box_upper`
/// on chosen entries `i` of `w_k = [u_k; x_k]` (inputs first, as in HPIPM's
/// `idxb`) and the general rows
/// `lower_k <= row_constant_k + Cx_k x_k + Cu_k u_k <= upper_k` (`Cu_N` is empty).
///
/// The constants are the bounded quantities at `w = 0`: for the QP in deltas
/// of an RTI step, the plan's values and the path constraints at the plan, so
/// the bound ends stay the problem's own and each tick writes only the
/// constants (a solver shifts the ends itself, in one subtraction, as acados
/// does when it forms `lbx - xbar`).
///
/// Box bounds cost the solver a diagonal term, general rows a dense product:
/// give every single-variable bound as a box. Matrices are flat column-major
/// blocks. A bound end that is infinite is ignored; which ends are finite is
/// part of the structure a solver is built for.
#[derive(Debug, Clone)]
pub struct OcpQp {
    n: usize,
    nx: usize,
    nu: usize,
    ng: Vec<usize>,
    row_offset: Vec<usize>,
    box_offset: Vec<usize>,
    box_index: Vec<usize>,
    /// `A_k`, `N` blocks of `NX x NX`.
    pub a: Vec<f64>,
    /// `B_k`, `N` blocks of `NX x NU`.
    pub b: Vec<f64>,
    /// `c_k`, `N` blocks of `NX`.
    pub c: Vec<f64>,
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
    /// The fixed initial state.
    pub x0: Vec<f64>,
    /// Lower ends of every box bound, node after node (`-inf` for none).
    pub box_lower: Vec<f64>,
    /// Upper ends of every box bound, node after node (`+inf` for none).
    pub box_upper: Vec<f64>,
    /// The bounded entry's value at `w = 0`, every box bound, node after node.
    pub box_constant: Vec<f64>,
    /// `Cx_k`, one `ng_k x NX` block per node, concatenated.
    pub cx: Vec<f64>,
    /// `Cu_k`, one `ng_k x NU` block per node `k < N`, concatenated.
    pub cu: Vec<f64>,
    /// Lower ends of every general row, node after node (`-inf` for none).
    pub lower: Vec<f64>,
    /// Upper ends of every general row, node after node (`+inf` for none).
    pub upper: Vec<f64>,
    /// Every general row's value at `w = 0`, node after node.
    pub row_constant: Vec<f64>,
}

macro_rules! block {
    ($name:ident, $field:ident, $len:expr) => {
        #[doc = concat!("Block `k` of `", stringify!($field), "`.")]
        pub fn $name(&self, k: usize) -> &[f64] {
            let len = $len(self);
            &self.$field[k * len..(k + 1) * len]
        }
    };
}

impl OcpQp {
    /// Zero data for horizon `n`, `nx` states, `nu` inputs, no box bounds and
    /// `ng[k]` general rows at node `k` (`ng.len() == n + 1`); every row starts unbounded.
    pub fn new(n: usize, nx: usize, nu: usize, ng: &[usize]) -> Result<Self, String> {
        Self::with_boxes(n, nx, nu, &vec![Vec::new(); n + 1], ng)
    }

    /// Zero data as [`OcpQp::new`], plus box bounds: `boxes[k]` lists the
    /// entries of `w_k = [u_k; x_k]` bounded at node `k` (index `i < NU` is
    /// input `i`, `i >= NU` is state `i - NU`; node `N` has states only, node 0
    /// inputs only since `x_0` is fixed). Every box starts unbounded.
    pub fn with_boxes(
        n: usize,
        nx: usize,
        nu: usize,
        boxes: &[Vec<usize>],
        ng: &[usize],
    ) -> Result<Self, String> {
        if ng.len() != n + 1 || boxes.len() != n + 1 {
            return Err(format!(
                "OcpQp: ng has {} entries and boxes {}, expected N + 1 = {} each",
                ng.len(),
                boxes.len(),
                n + 1
            ));
        }
        if n == 0 || nx == 0 || nu == 0 {
            return Err(format!(
                "OcpQp: found N = {n}, NX = {nx}, NU = {nu}, expected all >= 1"
            ));
        }
        for (k, idx) in boxes.iter().enumerate() {
            let (lo, hi) = match k {
                0 => (0, nu),
                _ if k == n => (nu, nu + nx),
                _ => (0, nu + nx),
            };
            for (j, &i) in idx.iter().enumerate() {
                if !(lo..hi).contains(&i) || idx[..j].contains(&i) {
                    return Err(format!(
                        "OcpQp: boxes[{k}][{j}] = {i}, expected a distinct index of w_{k} in {lo}..{hi}"
                    ));
                }
            }
        }
        let offsets = |len: &dyn Fn(usize) -> usize| {
            let mut o = vec![0; n + 2];
            for k in 0..=n {
                o[k + 1] = o[k] + len(k);
            }
            o
        };
        let row_offset = offsets(&|k| ng[k]);
        let box_offset = offsets(&|k| boxes[k].len());
        let (m, m_u, nb) = (row_offset[n + 1], row_offset[n], box_offset[n + 1]);
        Ok(Self {
            n,
            nx,
            nu,
            ng: ng.to_vec(),
            box_index: boxes.concat(),
            a: vec![0.0; n * nx * nx],
            b: vec![0.0; n * nx * nu],
            c: vec![0.0; n * nx],
            q: vec![0.0; (n + 1) * nx * nx],
            s: vec![0.0; n * nx * nu],
            r: vec![0.0; n * nu * nu],
            qx: vec![0.0; (n + 1) * nx],
            qu: vec![0.0; n * nu],
            x0: vec![0.0; nx],
            box_lower: vec![f64::NEG_INFINITY; nb],
            box_upper: vec![f64::INFINITY; nb],
            box_constant: vec![0.0; nb],
            cx: vec![0.0; m * nx],
            cu: vec![0.0; m_u * nu],
            lower: vec![f64::NEG_INFINITY; m],
            upper: vec![f64::INFINITY; m],
            row_constant: vec![0.0; m],
            row_offset,
            box_offset,
        })
    }

    block!(a_k, a, |s: &Self| s.nx * s.nx);
    block!(b_k, b, |s: &Self| s.nx * s.nu);
    block!(c_k, c, |s: &Self| s.nx);
    block!(q_k, q, |s: &Self| s.nx * s.nx);
    block!(s_k, s, |s: &Self| s.nx * s.nu);
    block!(r_k, r, |s: &Self| s.nu * s.nu);
    block!(qx_k, qx, |s: &Self| s.nx);
    block!(qu_k, qu, |s: &Self| s.nu);

    /// `row_constant` of node `k`'s general rows.
    pub fn row_constant_k(&self, k: usize) -> &[f64] {
        &self.row_constant[self.row_offset[k]..self.row_offset[k + 1]]
    }

    /// Horizon `N`.
    pub fn horizon(&self) -> usize {
        self.n
    }

    /// State dimension.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Input dimension.
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// General rows at node `k`.
    pub fn ng(&self, k: usize) -> usize {
        self.ng[k]
    }

    /// Index of node `k`'s first general row among all rows.
    pub fn row_offset(&self, k: usize) -> usize {
        self.row_offset[k]
    }

    /// Total number of general rows.
    pub fn rows(&self) -> usize {
        self.row_offset[self.n + 1]
    }

    /// Box bounds at node `k`.
    pub fn nb(&self, k: usize) -> usize {
        self.box_offset[k + 1] - self.box_offset[k]
    }

    /// Index of node `k`'s first box among all boxes.
    pub fn box_offset(&self, k: usize) -> usize {
        self.box_offset[k]
    }

    /// Total number of box bounds.
    pub fn boxes(&self) -> usize {
        self.box_offset[self.n + 1]
    }

    /// The bounded entries of `w_k = [u_k; x_k]` at node `k`.
    pub fn box_index(&self, k: usize) -> &[usize] {
        &self.box_index[self.box_offset[k]..self.box_offset[k + 1]]
    }

    /// `Cx_k` (`ng_k x NX`).
    pub fn cx_k(&self, k: usize) -> &[f64] {
        &self.cx[self.row_offset[k] * self.nx..self.row_offset[k + 1] * self.nx]
    }

    /// `Cx_k`, mutable.
    pub fn cx_k_mut(&mut self, k: usize) -> &mut [f64] {
        &mut self.cx[self.row_offset[k] * self.nx..self.row_offset[k + 1] * self.nx]
    }

    /// `Cu_k` (`ng_k x NU`, `k < N`).
    pub fn cu_k(&self, k: usize) -> &[f64] {
        &self.cu[self.row_offset[k] * self.nu..self.row_offset[k + 1] * self.nu]
    }

    /// `Cu_k`, mutable.
    pub fn cu_k_mut(&mut self, k: usize) -> &mut [f64] {
        &mut self.cu[self.row_offset[k] * self.nu..self.row_offset[k + 1] * self.nu]
    }

    /// Whether every number (bounds excepted, which may be infinite but not NaN) is finite.
    pub fn is_finite(&self) -> bool {
        use crate::linalg::dense::all_finite;
        let data = [
            &self.a, &self.b, &self.c, &self.q, &self.s, &self.r, &self.qx, &self.qu, &self.x0,
            &self.cx, &self.cu, &self.box_constant, &self.row_constant,
        ];
        data.iter().all(|v| all_finite(v))
            && self
                .lower
                .iter()
                .chain(&self.upper)
                .chain(&self.box_lower)
                .chain(&self.box_upper)
                .all(|x| !x.is_nan())
    }
}
