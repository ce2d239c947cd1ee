//! The OCP-structured QP in stage-wise form, the data the Riccati solver reads.

/// `min sum_k 1/2 [x;u]' [Q S; S' R] [x;u] + qx' x + qu' u + 1/2 x_N' Q_N x_N + qx_N' x_N`
/// subject to `x_0 = x0`, `x_{k+1} = A_k x_k + B_k u_k + c_k` and, at every
/// node `k = 0..=N`, `lower_k <= Cx_k x_k + Cu_k u_k <= upper_k` (`Cu_N` is empty).
///
/// Matrices are flat column-major blocks. A bound end that is infinite is
/// ignored; box bounds are rows with a single entry.
#[derive(Debug, Clone)]
pub struct OcpQp {
    n: usize,
    nx: usize,
    nu: usize,
    ng: Vec<usize>,
    row_offset: Vec<usize>,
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
    /// `Cx_k`, one `ng_k x NX` block per node, concatenated.
    pub cx: Vec<f64>,
    /// `Cu_k`, one `ng_k x NU` block per node `k < N`, concatenated.
    pub cu: Vec<f64>,
    /// Lower ends of every row, node after node (`-inf` for none).
    pub lower: Vec<f64>,
    /// Upper ends of every row, node after node (`+inf` for none).
    pub upper: Vec<f64>,
}

impl OcpQp {
    /// Zero data for horizon `n`, `nx` states, `nu` inputs and `ng[k]` rows at
    /// node `k` (`ng.len() == n + 1`); every row starts unbounded.
    pub fn new(n: usize, nx: usize, nu: usize, ng: &[usize]) -> Result<Self, String> {
        if ng.len() != n + 1 {
            return Err(format!(
                "OcpQp::new: ng has {} entries, expected N + 1 = {}",
                ng.len(),
                n + 1
            ));
        }
        if n == 0 || nx == 0 || nu == 0 {
            return Err(format!(
                "OcpQp::new: found N = {n}, NX = {nx}, NU = {nu}, expected all >= 1"
            ));
        }
        let mut row_offset = vec![0; n + 2];
        for k in 0..=n {
            row_offset[k + 1] = row_offset[k] + ng[k];
        }
        let m = row_offset[n + 1];
        let m_u = row_offset[n];
        Ok(Self {
            n,
            nx,
            nu,
            ng: ng.to_vec(),
            a: vec![0.0; n * nx * nx],
            b: vec![0.0; n * nx * nu],
            c: vec![0.0; n * nx],
            q: vec![0.0; (n + 1) * nx * nx],
            s: vec![0.0; n * nx * nu],
            r: vec![0.0; n * nu * nu],
            qx: vec![0.0; (n + 1) * nx],
            qu: vec![0.0; n * nu],
            x0: vec![0.0; nx],
            cx: vec![0.0; m * nx],
            cu: vec![0.0; m_u * nu],
            lower: vec![f64::NEG_INFINITY; m],
            upper: vec![f64::INFINITY; m],
            row_offset,
        })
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

    /// Rows at node `k`.
    pub fn ng(&self, k: usize) -> usize {
        self.ng[k]
    }

    /// Index of node `k`'s first row among all rows.
    pub fn row_offset(&self, k: usize) -> usize {
        self.row_offset[k]
    }

    /// Total number of rows.
    pub fn rows(&self) -> usize {
        self.row_offset[self.n + 1]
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
        let data = [
            &self.a, &self.b, &self.c, &self.q, &self.s, &self.r, &self.qx, &self.qu, &self.x0,
            &self.cx, &self.cu,
        ];
        data.iter().all(|v| v.iter().all(|x| x.is_finite()))
            && self.lower.iter().chain(&self.upper).all(|x| !x.is_nan())
    }
}
