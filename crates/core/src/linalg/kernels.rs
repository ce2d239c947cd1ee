//! Dense stage kernels (the Riccati recursion's, the linearisation's) on flat column-major blocks
//! whose columns are zero outside a row range (the column profile): the
//! sensitivities of a cascaded model (position driven by velocity driven by
//! attitude driven by rates ...) have long zero runs, and every product here
//! skips them. Products are register-tiled (up to 8 x 4 outputs per pass) so the
//! inner loops vectorise without packing.
//!
//! [`Kernels`] picks, once, between the portable build (x86-64 baseline
//! SSE2, or whatever the target guarantees) and, on x86-64 CPUs that have
//! them, the same loops compiled for AVX2 with fused multiply-adds.

/// The row range `[lo, hi)` outside which the `rows`-long column `col` is zero
/// (`(0, 0)` for a zero column).
pub(crate) fn profile(col: &[f64]) -> (usize, usize) {
    match col.iter().position(|v| *v != 0.0) {
        None => (0, 0),
        Some(lo) => (
            lo,
            col.iter().rposition(|v| *v != 0.0).map_or(lo, |h| h) + 1,
        ),
    }
}

/// The kernel set of this CPU.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernels {
    fma: bool,
}

impl Kernels {
    /// AVX2 + FMA where the CPU has them, else the portable loops.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        let fma = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        #[cfg(not(target_arch = "x86_64"))]
        let fma = false;
        Self { fma }
    }

    /// Whether the AVX2 + FMA loops apply.
    pub fn fma(self) -> bool {
        self.fma
    }

    /// The portable loops only.
    #[cfg(test)]
    pub fn portable() -> Self {
        Self { fma: false }
    }

    /// `y = alpha * a x + beta * y` for the `m x n` column-major `a`.
    #[allow(clippy::too_many_arguments)]
    pub fn gemv(
        self,
        m: usize,
        n: usize,
        alpha: f64,
        a: &[f64],
        x: &[f64],
        beta: f64,
        y: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is set only where the CPU reports AVX2 and FMA.
            return unsafe { x86::gemv(m, n, alpha, a, x, beta, y) };
        }
        gemv::<false>(m, n, alpha, a, x, beta, y)
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! The kernels compiled for AVX2 + FMA (callers check the CPU first).

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn gemv(
        m: usize,
        n: usize,
        alpha: f64,
        a: &[f64],
        x: &[f64],
        beta: f64,
        y: &mut [f64],
    ) {
        super::gemv::<true>(m, n, alpha, a, x, beta, y)
    }
}

/// `w[:, j] = p * c[:, j]` for the `n x n` `p` and the `n x nc` `c` whose
/// column `j` is zero outside `range[j]`, with fused multiply-adds if `F`.
/// Inlined into its caller, which picks the instruction set (and may make
/// the dimensions constants): see `qp::riccati::recursion`.
#[inline(always)]
pub(crate) fn mul_profiled<const F: bool>(
    n: usize,
    nc: usize,
    p: &[f64],
    c: &[f64],
    range: &[(usize, usize)],
    w: &mut [f64],
) {
    let mut j = 0;
    while j < nc {
        let nr = if j + 4 <= nc { 4 } else { 1 };
        let (lo, hi) = union(&range[j..j + nr]);
        let mut i = 0;
        while i < n {
            let mr = tile_rows(n - i);
            let t = Tile {
                a: p,
                lda: n,
                i,
                b: c,
                ldb: n,
                j,
                lo,
                hi,
            };
            t.compute_into::<F>(mr, nr, w, n);
            i += mr;
        }
        j += nr;
    }
}

/// The upper triangle, from column `j_min` on, of `g = c' w` (`nc x nc`) for
/// the `n x nc` `c` (column `i` zero outside `range[i]`), given `ct = c'`
/// (`nc x n`), and the `n x nc` `w`; a few entries below the diagonal are
/// written too. Inlined as [`mul_profiled`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn gram_upper<const F: bool>(
    n: usize,
    nc: usize,
    ct: &[f64],
    range: &[(usize, usize)],
    w: &[f64],
    j_min: usize,
    g: &mut [f64],
) {
    let mut i = 0;
    while i < nc {
        let mr = tile_rows(nc - i);
        let (lo, hi) = union(&range[i..i + mr]);
        let mut j = i.max(j_min);
        while j < nc {
            let nr = if j + 4 <= nc { 4 } else { 1 };
            let t = Tile {
                a: ct,
                lda: nc,
                i,
                b: w,
                ldb: n,
                j,
                lo,
                hi,
            };
            t.compute_into::<F>(mr, nr, g, nc);
            j += nr;
        }
        i += mr;
    }
}

/// One output block of a planned product (see [`plan_tiles`]): the
/// `mr x nr` block at `(i, j)` and the inner range `lo..hi` outside which its
/// terms are structurally zero (`lo == hi`: the block is zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TileSpan {
    i: usize,
    mr: usize,
    j: usize,
    nr: usize,
    lo: usize,
    hi: usize,
}

#[cfg(test)]
impl TileSpan {
    /// The products the block computes.
    pub(crate) fn terms(&self) -> usize {
        self.mr * self.nr * (self.hi - self.lo)
    }
}

/// The blocks of the `m x n` product `a b` (8 x 4 tiles, then the edges), for
/// the structural patterns of `a` (the nonzero column range of each of its
/// `m` rows, `a_rows`) and of `b` (the nonzero row range of each of its `n`
/// columns, `b_cols`); `(0, 0)` is an empty row or column.
pub(crate) fn plan_tiles(m: usize, n: usize, a_rows: &[(usize, usize)], b_cols: &[(usize, usize)]) -> Vec<TileSpan> {
    assert!(a_rows.len() == m && b_cols.len() == n, "plan_tiles: {} row ranges for {m} rows, {} column ranges for {n} columns", a_rows.len(), b_cols.len());
    let mut tiles = Vec::new();
    let mut j = 0;
    while j < n {
        let nr = if j + 4 <= n { 4 } else { 1 };
        let (b_lo, b_hi) = union(&b_cols[j..j + nr]);
        let mut i = 0;
        while i < m {
            let mr = tile_rows(m - i);
            let (a_lo, a_hi) = union(&a_rows[i..i + mr]);
            let (lo, hi) = (a_lo.max(b_lo), a_hi.min(b_hi));
            let (lo, hi) = if lo < hi { (lo, hi) } else { (0, 0) };
            tiles.push(TileSpan { i, mr, j, nr, lo, hi });
            i += mr;
        }
        j += nr;
    }
    tiles
}

/// `out = a b` for the `m x k` `a` and the `k x n` `b` (column-major) over
/// the blocks `tiles` planned for them ([`plan_tiles`]), with fused
/// multiply-adds if `F`. Every entry of `out` is written (the zero blocks
/// with zeros). Where `a` and `b` are zero outside their patterns this is
/// the dense product's sums, bit for bit: the skipped terms are zeros at the
/// ends of each sum. Inlined as [`mul_profiled`].
#[inline(always)]
pub(crate) fn gemm_planned<const F: bool>(m: usize, k: usize, a: &[f64], b: &[f64], tiles: &[TileSpan], out: &mut [f64]) {
    for t in tiles {
        let tile = Tile {
            a,
            lda: m,
            i: t.i,
            b,
            ldb: k,
            j: t.j,
            lo: t.lo,
            hi: t.hi,
        };
        tile.compute_into::<F>(t.mr, t.nr, out, m);
    }
}

/// The symmetric `n x n` `p = q + g - y y'` (both triangles), reading only
/// the upper triangles of the symmetric `q` (leading dimension `n`) and
/// `g` (leading dimension `ldg`), for the `n x k` `y` given `yt = y'`
/// (`k x n`). Inlined as [`mul_profiled`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sym_downdate<const F: bool>(
    n: usize,
    k: usize,
    q: &[f64],
    g: &[f64],
    ldg: usize,
    y: &[f64],
    yt: &[f64],
    p: &mut [f64],
) {
    let mut i = 0;
    while i < n {
        let mr = tile_rows(n - i);
        let mut j = i;
        while j < n {
            let nr = if j + 4 <= n { 4 } else { 1 };
            let t = Tile {
                a: y,
                lda: n,
                i,
                b: yt,
                ldb: k,
                j,
                lo: 0,
                hi: k,
            };
            match (mr, nr) {
                (8, 4) => t.downdate_upper(&t.run::<8, 4, F>(), q, g, ldg, p, n),
                (8, _) => t.downdate_upper(&t.run::<8, 1, F>(), q, g, ldg, p, n),
                (4, 4) => t.downdate_upper(&t.run::<4, 4, F>(), q, g, ldg, p, n),
                (4, _) => t.downdate_upper(&t.run::<4, 1, F>(), q, g, ldg, p, n),
                (_, 4) => t.downdate_upper(&t.run::<1, 4, F>(), q, g, ldg, p, n),
                _ => t.downdate_upper(&t.run::<1, 1, F>(), q, g, ldg, p, n),
            }
            j += nr;
        }
        i += mr;
    }
}

/// [`Kernels::gemv`]'s loops, with fused multiply-adds if `F`.
#[inline(always)]
pub(crate) fn gemv<const F: bool>(
    m: usize,
    n: usize,
    alpha: f64,
    a: &[f64],
    x: &[f64],
    beta: f64,
    y: &mut [f64],
) {
    let mut i = 0;
    while i < m {
        let t = Tile {
            a,
            lda: m,
            i,
            b: x,
            ldb: n,
            j: 0,
            lo: 0,
            hi: n,
        };
        let rows = match m - i {
            r if r >= 16 => gemv_rows::<16, F>(&t, alpha, beta, y),
            r if r >= 8 => gemv_rows::<8, F>(&t, alpha, beta, y),
            r if r >= 4 => gemv_rows::<4, F>(&t, alpha, beta, y),
            _ => gemv_rows::<1, F>(&t, alpha, beta, y),
        };
        i += rows;
    }
}

/// `MR` rows of [`gemv`] from row `t.i`; returns `MR`.
#[inline(always)]
fn gemv_rows<const MR: usize, const F: bool>(
    t: &Tile,
    alpha: f64,
    beta: f64,
    y: &mut [f64],
) -> usize {
    let acc = t.run::<MR, 1, F>();
    for (yr, ar) in y[t.i..t.i + MR].iter_mut().zip(&acc[0]) {
        *yr = if beta == 0.0 {
            alpha * ar
        } else {
            alpha * ar + beta * *yr
        };
    }
    MR
}

/// Rows of the next output tile when `left` rows remain: 8 (eight
/// accumulators, enough to keep two FMA pipes busy), else 4, else 1.
fn tile_rows(left: usize) -> usize {
    match left {
        l if l >= 8 => 8,
        l if l >= 4 => 4,
        _ => 1,
    }
}

/// The smallest row range holding every range in `r`.
#[inline]
fn union(r: &[(usize, usize)]) -> (usize, usize) {
    let lo = r
        .iter()
        .filter(|r| r.1 > r.0)
        .map(|r| r.0)
        .min()
        .unwrap_or(0);
    let hi = r.iter().map(|r| r.1).max().unwrap_or(0);
    (lo, hi.max(lo))
}

/// One output tile `out[i.., j..] = sum_{l in lo..hi} a[i.., l] * b[l, j..]`
/// of column-major `a` (leading dimension `lda`) and `b` (`ldb`).
struct Tile<'a> {
    a: &'a [f64],
    lda: usize,
    i: usize,
    b: &'a [f64],
    ldb: usize,
    j: usize,
    lo: usize,
    hi: usize,
}

impl Tile<'_> {
    /// The `MR x NR` tile (`[column][row]`), with fused multiply-adds if `F`.
    ///
    /// Panics if the tile reads outside `a` or `b` (checked once, so the
    /// inner loop carries no bounds checks).
    // `l` walks `a` by columns and every `b` column by rows at once.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn run<const MR: usize, const NR: usize, const F: bool>(&self) -> [[f64; MR]; NR] {
        let mut acc = [[0.0f64; MR]; NR];
        let len = self.hi.saturating_sub(self.lo);
        if len == 0 {
            return acc;
        }
        assert!(
            (self.hi - 1) * self.lda + self.i + MR <= self.a.len()
                && (self.j + NR - 1) * self.ldb + self.hi <= self.b.len(),
            "tile outside its operands"
        );
        let a = self.a[self.lo * self.lda + self.i..].as_ptr();
        let b: [*const f64; NR] =
            std::array::from_fn(|t| self.b[(self.j + t) * self.ldb + self.lo..].as_ptr());
        for l in 0..len {
            // SAFETY: `l < len = hi - lo`, so `a` is read below
            // `(hi - 1) * lda + i + MR` and column `j + t` of `b` below
            // `(j + t) * ldb + hi`, both in bounds by the assertion.
            let al: [f64; MR] = std::array::from_fn(|r| unsafe { *a.add(l * self.lda + r) });
            for t in 0..NR {
                let bv = unsafe { *b[t].add(l) };
                for r in 0..MR {
                    acc[t][r] = if F {
                        al[r].mul_add(bv, acc[t][r])
                    } else {
                        acc[t][r] + al[r] * bv
                    };
                }
            }
        }
        acc
    }

    /// Computes the `mr x nr` tile (`mr` 8, 4 or 1, `nr` 4 or 1) and writes
    /// it at `(i, j)` of `out` (leading dimension `ldo`).
    #[inline(always)]
    fn compute_into<const F: bool>(&self, mr: usize, nr: usize, out: &mut [f64], ldo: usize) {
        match (mr, nr) {
            (8, 4) => self.store(&self.run::<8, 4, F>(), out, ldo),
            (8, _) => self.store(&self.run::<8, 1, F>(), out, ldo),
            (4, 4) => self.store(&self.run::<4, 4, F>(), out, ldo),
            (4, _) => self.store(&self.run::<4, 1, F>(), out, ldo),
            (_, 4) => self.store(&self.run::<1, 4, F>(), out, ldo),
            _ => self.store(&self.run::<1, 1, F>(), out, ldo),
        }
    }

    /// For the tile `acc` of `y y'` at `(i, j)` (`j >= i`), writes `q + g - acc`
    /// into `p` (leading dimension `ldp`, as `q`'s): every entry of the tile
    /// (those below the diagonal are garbage, as the lower triangles of `q`
    /// and `g` are not read), then the mirror images of the entries above
    /// the diagonal, which overwrite that garbage since tiles go left to
    /// right along a row band.
    #[inline(always)]
    fn downdate_upper<const MR: usize, const NR: usize>(
        &self,
        acc: &[[f64; MR]; NR],
        q: &[f64],
        g: &[f64],
        ldg: usize,
        p: &mut [f64],
        ldp: usize,
    ) {
        let i = self.i;
        for (t, col) in acc.iter().enumerate() {
            let c = self.j + t;
            let (qc, gc) = (&q[c * ldp + i..c * ldp + i + MR], &g[c * ldg + i..c * ldg + i + MR]);
            let pc = &mut p[c * ldp + i..c * ldp + i + MR];
            for r in 0..MR {
                pc[r] = qc[r] + gc[r] - col[r];
            }
        }
        for t in 0..NR {
            let c = self.j + t;
            for r in 0..MR.min(c - i) {
                p[(i + r) * ldp + c] = p[c * ldp + i + r];
            }
        }
    }

    /// Writes a tile at `(i, j)` of `out` (leading dimension `ldo`).
    #[inline(always)]
    fn store<const MR: usize, const NR: usize>(
        &self,
        acc: &[[f64; MR]; NR],
        out: &mut [f64],
        ldo: usize,
    ) {
        for (t, col) in acc.iter().enumerate() {
            let o = (self.j + t) * ldo + self.i;
            out[o..o + MR].copy_from_slice(col);
        }
    }
}

/// `y += alpha * c * v` for the `n x nk` `c` (column `j` zero outside `range[j]`).
#[inline(always)]
pub(crate) fn mul_add(
    n: usize,
    c: &[f64],
    range: &[(usize, usize)],
    alpha: f64,
    v: &[f64],
    y: &mut [f64],
) {
    for (j, (&vj, &(lo, hi))) in v.iter().zip(range).enumerate() {
        let s = alpha * vj;
        if s != 0.0 && hi > lo {
            let col = &c[j * n + lo..j * n + hi];
            for (yi, ci) in y[lo..hi].iter_mut().zip(col) {
                *yi += s * ci;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic `r x c` matrix with zero runs at the column ends.
    fn profiled(r: usize, c: usize) -> (Vec<f64>, Vec<(usize, usize)>) {
        let mut m = vec![0.0; r * c];
        for j in 0..c {
            for i in (j % 3)..r.saturating_sub(j % 2) {
                m[j * r + i] = ((i * 7 + j * 3) % 11) as f64 - 5.0 + 0.5;
            }
        }
        let range = (0..c).map(|j| profile(&m[j * r..(j + 1) * r])).collect();
        (m, range)
    }

    fn naive_mul(r: usize, k: usize, c: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; r * c];
        for j in 0..c {
            for i in 0..r {
                out[j * r + i] = (0..k).map(|l| a[l * r + i] * b[j * k + l]).sum();
            }
        }
        out
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
    }

    // Against the textbook triple loop, at sizes that exercise the tile
    // remainders, for the portable loops and for this CPU's kernel set.
    #[test]
    fn profiled_products_match_the_triple_loop() {
        // (The fused loops compiled without AVX2 call the libm `fma`: the
        // same arithmetic, slower.)
        check_products::<false>(Kernels::portable());
        check_products::<true>(Kernels::detect());
    }

    fn check_products<const F: bool>(kernels: Kernels) {
        {
            for (n, nc) in [(5, 7), (8, 12), (13, 17), (3, 2), (20, 24)] {
                let (p, _) = profiled(n, n);
                let (c, range) = profiled(n, nc);
                let mut w = vec![f64::NAN; n * nc];
                mul_profiled::<F>(n, nc, &p, &c, &range, &mut w);
                assert!(
                    close(&w, &naive_mul(n, n, nc, &p, &c)),
                    "{kernels:?}: mul {n}x{nc}"
                );
                let mut ct = vec![0.0; nc * n];
                for j in 0..nc {
                    for i in 0..n {
                        ct[i * nc + j] = c[j * n + i];
                    }
                }
                let mut g = vec![f64::NAN; nc * nc];
                gram_upper::<F>(n, nc, &ct, &range, &w, 0, &mut g);
                let full = naive_mul(nc, n, nc, &ct, &w);
                for j in 0..nc {
                    for i in 0..=j {
                        let (a, b) = (g[j * nc + i], full[j * nc + i]);
                        assert!(
                            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                            "gram {n}x{nc} ({i},{j}): {a} vs {b}"
                        );
                    }
                }
                // p = q + g - y y' from the upper triangles of q and g only.
                let k = nc - n + 1;
                let y: Vec<f64> = (0..n * k).map(|i| ((i * 5) % 7) as f64 - 3.0).collect();
                let mut yt = vec![0.0; k * n];
                for c in 0..k {
                    for i in 0..n {
                        yt[i * k + c] = y[c * n + i];
                    }
                }
                let mut q = naive_mul(n, n, n, &p, &p);
                let ld = n + 3;
                let mut gs = vec![0.0; ld * n];
                for j in 0..n {
                    for i in 0..n {
                        let (lo, hi) = (i.min(j), i.max(j));
                        gs[j * ld + i] = if i <= j { (lo * 3 + hi) as f64 * 0.25 } else { f64::NAN };
                        if i > j {
                            q[j * n + i] = f64::NAN;
                        }
                    }
                }
                let mut pd = vec![f64::NAN; n * n];
                sym_downdate::<F>(n, k, &q, &gs, ld, &y, &yt, &mut pd);
                for j in 0..n {
                    for i in 0..n {
                        let (lo, hi) = (i.min(j), i.max(j));
                        let yy: f64 = (0..k).map(|c| y[c * n + i] * y[c * n + j]).sum();
                        let want = q[hi * n + lo] + gs[hi * ld + lo] - yy;
                        assert!(
                            (pd[j * n + i] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                            "{kernels:?}: sym_downdate {n}x{k} ({i},{j}): {} vs {want}",
                            pd[j * n + i]
                        );
                    }
                }
                let v: Vec<f64> = (0..nc).map(|j| j as f64 - 2.0).collect();
                let mut y = vec![1.0; n];
                mul_add(n, &c, &range, 2.0, &v, &mut y);
                let cv = naive_mul(n, nc, 1, &c, &v);
                assert!(y
                    .iter()
                    .zip(&cv)
                    .all(|(a, b)| (a - (1.0 + 2.0 * b)).abs() < 1e-12));
                // Planned products: dense, and over `c`'s column profiles.
                let full_rows = vec![(0, n); n];
                for cols in [vec![(0, n); nc], range.clone()] {
                    let mut wg = vec![f64::NAN; n * nc];
                    gemm_planned::<F>(n, n, &p, &c, &plan_tiles(n, nc, &full_rows, &cols), &mut wg);
                    assert!(
                        close(&wg, &naive_mul(n, n, nc, &p, &c)),
                        "{kernels:?}: gemm_planned {n}x{nc}"
                    );
                }
                let mut z = vec![1.0; n];
                kernels.gemv(n, nc, -0.5, &c, &v, 3.0, &mut z);
                assert!(
                    z.iter()
                        .zip(&cv)
                        .all(|(a, b)| (a - (3.0 - 0.5 * b)).abs() < 1e-12),
                    "{kernels:?}: gemv {n}x{nc}"
                );
            }
        }
    }
}
