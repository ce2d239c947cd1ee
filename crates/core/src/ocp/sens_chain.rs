//! The sensitivity chain of an interval's RK4 substeps, `B <- A1 B + B1`,
//! `A <- A1 A`, over the structural patterns of the model's step
//! sensitivities: a cascaded model's `A1` has zero blocks (lol's rates,
//! integrators and motors do not depend on position, attitude or velocity),
//! which every product of the chain keeps, so their terms are skipped.

use crate::linalg::kernels::{self, Kernels, TileSpan};
#[cfg(target_arch = "x86_64")]
use crate::linalg::{specialise, ShapeFamily};
use crate::linalg::StageShape;
use crate::model::Sparsity;

/// The planned blocks of the chain's two products, built once per model.
#[derive(Debug, Clone)]
pub(crate) struct ChainPlan {
    nx: usize,
    nu: usize,
    /// [`chain_avx`] for the shape the plan was built for.
    #[cfg(target_arch = "x86_64")]
    chain_avx: <ChainAvx as ShapeFamily>::Fn,
    /// `A1 A`: `A1`'s pattern times the pattern every chained `A` stays in.
    a_tiles: Vec<TileSpan>,
    /// `A1 B`: likewise for `B`.
    b_tiles: Vec<TileSpan>,
}

impl ChainPlan {
    /// The plan for the step sensitivities `a1` (`nx x nx`) and `b1`
    /// (`nx x nu`) with the structural patterns `a1`, `b1` (every entry
    /// outside them zero), its products compiled for `S`'s stage shape where
    /// it is `(nx, nu)`. Panics if a pattern's shape is not that, or if it
    /// lists an entry outside its matrix.
    pub fn new<S: StageShape>(nx: usize, nu: usize, a1: &Sparsity, b1: &Sparsity) -> Self {
        let pa1 = dense_pattern(a1, (nx, nx), "a");
        let pb1 = dense_pattern(b1, (nx, nu), "b");
        // The chained `A` (a product of `A1`s) and `B` (`A1 B + B1`) stay in
        // the least patterns closed under those updates.
        let pa = closure(nx, &pa1, &pa1, nx);
        let pb = closure(nx, &pa1, &pb1, nu);
        let a_rows: Vec<(usize, usize)> = (0..nx).map(|i| range((0..nx).map(|j| pa1[j * nx + i]))).collect();
        let cols = |p: &[bool], n: usize| -> Vec<(usize, usize)> { (0..n).map(|j| range(p[j * nx..(j + 1) * nx].iter().copied())).collect() };
        Self {
            nx,
            nu,
            #[cfg(target_arch = "x86_64")]
            chain_avx: specialise::<S, ChainAvx>(nx, nu),
            a_tiles: kernels::plan_tiles(nx, nx, &a_rows, &cols(&pa, nx)),
            b_tiles: kernels::plan_tiles(nx, nu, &a_rows, &cols(&pb, nu)),
        }
    }

    /// `(NX, NU)` of the plan.
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.nu)
    }

    /// One substep: `B <- A1 B + B1` (in place, through `tmp`, `NX x NU`) and
    /// `A' = A1 A` from `a = (A, A')`; compiled for AVX2 + FMA for the plan's
    /// stage shape where the CPU has them.
    pub fn chain(&self, kernels: Kernels, step: (&[f64], &[f64]), a: (&[f64], &mut [f64]), b: &mut [f64], tmp: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if kernels.fma() {
            // SAFETY: `fma()` only where the CPU has AVX2 and FMA.
            return unsafe { (self.chain_avx)(self, step, a, b, tmp) };
        }
        self.chain_body::<false>((self.nx, self.nu), step, a, b, tmp)
    }

    /// [`ChainPlan::chain`] with fused multiply-adds if `F`.
    #[inline(always)]
    fn chain_body<const F: bool>(&self, (nx, nu): (usize, usize), (a1, b1): (&[f64], &[f64]), (a, a_next): (&[f64], &mut [f64]), b: &mut [f64], tmp: &mut [f64]) {
        kernels::gemm_planned::<F>(nx, nx, a1, b, &self.b_tiles, &mut tmp[..nx * nu]);
        for (bi, (t, b1)) in b.iter_mut().zip(tmp.iter().zip(b1)) {
            *bi = t + b1;
        }
        kernels::gemm_planned::<F>(nx, nx, a1, a, &self.a_tiles, a_next);
    }
}

/// [`ChainPlan::chain`] compiled for AVX2 + FMA, for `NX x NU` stages (`0, 0`: the plan's own).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn chain_avx<const NX: usize, const NU: usize>(plan: &ChainPlan, step: (&[f64], &[f64]), a: (&[f64], &mut [f64]), b: &mut [f64], tmp: &mut [f64]) {
    plan.chain_body::<true>(if NX == 0 { plan.dims() } else { (NX, NU) }, step, a, b, tmp)
}

/// [`chain_avx`] for every stage shape.
#[cfg(target_arch = "x86_64")]
struct ChainAvx;

#[cfg(target_arch = "x86_64")]
impl ShapeFamily for ChainAvx {
    type Fn = unsafe fn(&ChainPlan, (&[f64], &[f64]), (&[f64], &mut [f64]), &mut [f64], &mut [f64]);
    fn at<const NX: usize, const NU: usize>() -> Self::Fn {
        chain_avx::<NX, NU>
    }
}

/// `pattern` as a dense column-major `rows x cols` mask; panics (naming the
/// output) if its shape differs or an entry lies outside.
fn dense_pattern(pattern: &Sparsity, (rows, cols): (usize, usize), output: &str) -> Vec<bool> {
    assert!(
        (pattern.rows, pattern.cols) == (rows, cols),
        "step_sens.{output} sparsity: {} x {}, expected {rows} x {cols}",
        pattern.rows,
        pattern.cols
    );
    let mut mask = vec![false; rows * cols];
    for (i, j) in pattern.nonzeros() {
        assert!(i < rows && j < cols, "step_sens.{output} sparsity: entry ({i}, {j}) outside {rows} x {cols}");
        mask[j * rows + i] = true;
    }
    mask
}

/// The least `n x cols` pattern `P` holding `start` and `a P` (`a`: `n x n`).
fn closure(n: usize, a: &[bool], start: &[bool], cols: usize) -> Vec<bool> {
    let mut p = start.to_vec();
    loop {
        let mut next = p.clone();
        for j in 0..cols {
            for l in (0..n).filter(|&l| p[j * n + l]) {
                for i in (0..n).filter(|&i| a[l * n + i]) {
                    next[j * n + i] = true;
                }
            }
        }
        if next == p {
            return p;
        }
        p = next;
    }
}

/// `(first, last + 1)` of the set entries of `mask`, `(0, 0)` if none.
fn range(mask: impl Iterator<Item = bool>) -> (usize, usize) {
    let set: Vec<usize> = mask.enumerate().filter(|(_, v)| *v).map(|(i, _)| i).collect();
    match (set.first(), set.last()) {
        (Some(&lo), Some(&hi)) => (lo, hi + 1),
        _ => (0, 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::RuntimeShape;

    /// A column-major matrix with the given mask, nonzero values inside it.
    fn filled(mask: &[bool], seed: usize) -> Vec<f64> {
        mask.iter().enumerate().map(|(i, &m)| if m { ((i * 37 + seed * 11) % 19) as f64 * 0.125 - 1.1 } else { 0.0 }).collect()
    }

    /// `m x k` times `k x n`, column-major, in plain loops.
    fn matmul(m: usize, k: usize, n: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; m * n];
        for j in 0..n {
            for l in 0..k {
                for i in 0..m {
                    out[j * m + i] += a[l * m + i] * b[j * k + l];
                }
            }
        }
        out
    }

    // Four substeps chained through the plan equal the plain products, for a
    // block-triangular pattern with an empty row and column (lol's shape of
    // zeros, at 13 x 3 so that every tile size occurs), portable and with
    // this CPU's kernels; the plan does skip terms.
    #[test]
    fn the_planned_chain_equals_the_plain_products() {
        let (nx, nu) = (13, 3);
        let a_mask: Vec<bool> = (0..nx * nx).map(|e| {
            let (i, j) = (e % nx, e / nx);
            i != 5 && j != 9 && !(i >= 7 && j < 7) && (i + 2 * j) % 5 != 0
        }).collect();
        let b_mask: Vec<bool> = (0..nx * nu).map(|e| e % nx < 10).collect();
        let sparsity = |mask: &[bool], rows: usize, cols: usize| -> Sparsity {
            let mut colind = vec![0];
            let mut row = Vec::new();
            for j in 0..cols {
                row.extend((0..rows).filter(|&i| mask[j * rows + i]));
                colind.push(row.len());
            }
            Sparsity { rows, cols, colind: Vec::leak(colind), row: Vec::leak(row) }
        };
        let plan = ChainPlan::new::<RuntimeShape>(nx, nu, &sparsity(&a_mask, nx, nx), &sparsity(&b_mask, nx, nu));
        let skipped = nx * nx * nx - plan.a_tiles.iter().map(TileSpan::terms).sum::<usize>();
        assert!(skipped > nx * nx * nx / 5, "the plan skips only {skipped} terms");
        for kernels in [Kernels::portable(), Kernels::detect()] {
            let (mut a, mut b) = (filled(&a_mask, 0), filled(&b_mask, 1));
            let (mut a_ref, mut b_ref) = (a.clone(), b.clone());
            let (mut a_next, mut tmp) = (vec![f64::NAN; nx * nx], vec![f64::NAN; nx * nu]);
            for s in 2..5 {
                let (a1, b1) = (filled(&a_mask, s), filled(&b_mask, s + 7));
                plan.chain(kernels, (&a1, &b1), (&a, &mut a_next), &mut b, &mut tmp);
                std::mem::swap(&mut a, &mut a_next);
                b_ref = matmul(nx, nx, nu, &a1, &b_ref).iter().zip(&b1).map(|(p, q)| p + q).collect();
                a_ref = matmul(nx, nx, nx, &a1, &a_ref);
            }
            let close = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| (p - q).abs() <= 1e-12 * (1.0 + q.abs()));
            assert!(close(&a, &a_ref) && close(&b, &b_ref), "{kernels:?}: planned chain differs from the plain products");
        }
    }

    #[test]
    #[should_panic(expected = "step_sens.a sparsity: 3 x 3, expected 4 x 4")]
    fn a_pattern_of_the_wrong_shape_is_refused() {
        let dense = |rows: usize, cols: usize| Sparsity { rows, cols, colind: Vec::leak((0..=cols).map(|j| j * rows).collect()), row: Vec::leak((0..rows * cols).map(|e| e % rows).collect()) };
        ChainPlan::new::<RuntimeShape>(4, 2, &dense(3, 3), &dense(4, 2));
    }
}
