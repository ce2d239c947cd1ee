//! Small dense kernels on flat column-major slices (entry `(i, j)` of an
//! `r x c` matrix at `j * r + i`), written out so the tick allocates nothing.
//!
//! The matrices of one stage are at most a few dozen rows wide; plain loops in
//! column order vectorise well at that size and need no packing buffers.

/// `c = alpha * a * b + beta * c` with `a: m x k`, `b: k x n`, `c: m x n`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm_nn(m: usize, n: usize, k: usize, alpha: f64, a: &[f64], b: &[f64], beta: f64, c: &mut [f64]) {
    debug_assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n);
    for j in 0..n {
        let cj = &mut c[j * m..(j + 1) * m];
        scale(beta, cj);
        for l in 0..k {
            let s = alpha * b[j * k + l];
            if s != 0.0 {
                axpy(s, &a[l * m..(l + 1) * m], cj);
            }
        }
    }
}

/// `c = alpha * a^T * b + beta * c` with `a: k x m`, `b: k x n`, `c: m x n`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm_tn(m: usize, n: usize, k: usize, alpha: f64, a: &[f64], b: &[f64], beta: f64, c: &mut [f64]) {
    debug_assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n);
    for j in 0..n {
        let bj = &b[j * k..(j + 1) * k];
        for i in 0..m {
            let d = dot(&a[i * k..(i + 1) * k], bj);
            let cij = &mut c[j * m + i];
            *cij = if beta == 0.0 { alpha * d } else { alpha * d + beta * *cij };
        }
    }
}

/// `y = alpha * a * x + beta * y` with `a: m x n`.
#[inline]
pub(crate) fn gemv_n(m: usize, n: usize, alpha: f64, a: &[f64], x: &[f64], beta: f64, y: &mut [f64]) {
    scale(beta, &mut y[..m]);
    for (j, &xj) in x[..n].iter().enumerate() {
        let s = alpha * xj;
        if s != 0.0 {
            axpy(s, &a[j * m..(j + 1) * m], &mut y[..m]);
        }
    }
}

/// `y = alpha * a^T * x + beta * y` with `a: m x n` (so `x: m`, `y: n`).
#[inline]
pub(crate) fn gemv_t(m: usize, n: usize, alpha: f64, a: &[f64], x: &[f64], beta: f64, y: &mut [f64]) {
    for (j, yj) in y[..n].iter_mut().enumerate() {
        let d = dot(&a[j * m..(j + 1) * m], &x[..m]);
        *yj = if beta == 0.0 { alpha * d } else { alpha * d + beta * *yj };
    }
}

/// `y += s * x`.
#[inline]
pub(crate) fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}

/// `x *= s` (`s = 0` writes exact zeros, so non-finite garbage is cleared).
#[inline]
pub(crate) fn scale(s: f64, x: &mut [f64]) {
    if s == 0.0 {
        x.fill(0.0);
    } else if s != 1.0 {
        x.iter_mut().for_each(|v| *v *= s);
    }
}

/// Inner product.
#[inline]
pub(crate) fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// Inner product summed in four independent lanes, so the loop vectorises
/// (a single running sum is one long dependency chain the compiler may not
/// reorder); rounds differently from [`dot`].
#[inline]
pub(crate) fn dot_lanes(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let rest: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// Writes the `n x n` identity into `a`.
pub(crate) fn set_identity(n: usize, a: &mut [f64]) {
    a[..n * n].fill(0.0);
    for i in 0..n {
        a[i * n + i] = 1.0;
    }
}

/// `t = a'` for the `m x n` column-major `a` (`t` is `n x m`, column-major),
/// in 4 x 4 blocks (four contiguous reads, four contiguous writes), the
/// edges entry by entry.
#[inline]
pub(crate) fn transpose(m: usize, n: usize, a: &[f64], t: &mut [f64]) {
    let (a, t) = (&a[..m * n], &mut t[..m * n]);
    let mb = m / 4 * 4;
    let mut j = 0;
    while j + 4 <= n {
        let col = |q: usize| a[(j + q) * m..(j + q + 1) * m].chunks_exact(4);
        let blocks = col(0).zip(col(1)).zip(col(2)).zip(col(3));
        for (b, (((c0, c1), c2), c3)) in blocks.enumerate() {
            for r in 0..4 {
                let o = (4 * b + r) * n + j;
                t[o..o + 4].copy_from_slice(&[c0[r], c1[r], c2[r], c3[r]]);
            }
        }
        for i in mb..m {
            for q in 0..4 {
                t[i * n + j + q] = a[(j + q) * m + i];
            }
        }
        j += 4;
    }
    for j in j..n {
        for i in 0..m {
            t[i * n + j] = a[j * m + i];
        }
    }
}

/// Whether every entry is finite.
pub(crate) fn all_finite(x: &[f64]) -> bool {
    // `0 v` is 0 for a finite `v` and NaN otherwise; summed without an early
    // exit, so the loop vectorises, in sixteen lanes: with four, the adds
    // wait on each other (latency-bound, ~0.75 cycles an entry).
    let mut acc = [0.0f64; 16];
    let mut chunks = x.chunks_exact(16);
    for c in &mut chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += 0.0 * v;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|v| 0.0 * v).sum();
    acc.iter().sum::<f64>() + rest == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_lanes_matches_the_sequential_sum_for_every_remainder() {
        for n in 0..11 {
            let a: Vec<f64> = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 0.25).collect();
            let b: Vec<f64> = (0..n).map(|i| 1.0 + (i * 3 % 5) as f64).collect();
            let expect: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            // Quarter-integers times small integers: every partial sum is exact.
            assert_eq!(dot_lanes(&a, &b), expect, "n = {n}");
        }
    }

    // Every non-finite value, alone, in the vectorised part and in the remainder.
    #[test]
    fn all_finite_finds_every_non_finite_entry() {
        let finite: Vec<f64> = (0..37).map(|i| i as f64 * 1e299 - 3e300).collect();
        assert!(all_finite(&finite));
        assert!(all_finite(&[]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..finite.len() {
                let mut v = finite.clone();
                v[at] = bad;
                assert!(!all_finite(&v), "{bad} at {at}");
            }
        }
    }

    // Against the entry-by-entry definition, at sizes with and without edges.
    #[test]
    fn transpose_matches_the_definition() {
        for (m, n) in [(4, 4), (20, 24), (13, 17), (3, 2), (1, 9), (9, 1), (8, 5)] {
            let a: Vec<f64> = (0..m * n).map(|i| i as f64 * 0.5 - 7.0).collect();
            let mut t = vec![f64::NAN; m * n];
            transpose(m, n, &a, &mut t);
            for j in 0..n {
                for i in 0..m {
                    assert_eq!(t[i * n + j], a[j * m + i], "{m}x{n} ({i},{j})");
                }
            }
        }
    }

    // 2x3 times 3x2 against a hand-computed product.
    #[test]
    fn products_match_hand_computation() {
        let a = [1.0, 4.0, 2.0, 5.0, 3.0, 6.0]; // [[1 2 3], [4 5 6]]
        let b = [7.0, 9.0, 11.0, 8.0, 10.0, 12.0]; // [[7 8], [9 10], [11 12]]
        let mut c = [0.0; 4];
        gemm_nn(2, 2, 3, 1.0, &a, &b, 0.0, &mut c);
        assert_eq!(c, [58.0, 139.0, 64.0, 154.0]);
        // a^T a (3x3) entry (0, 2) = 1*3 + 4*6 = 27.
        let mut ata = [0.0; 9];
        gemm_tn(3, 3, 2, 1.0, &a, &a, 0.0, &mut ata);
        assert_eq!(ata[2 * 3], 27.0);
        let mut y = [1.0, 1.0];
        gemv_n(2, 3, 2.0, &a, &[1.0, 0.0, -1.0], 1.0, &mut y);
        assert_eq!(y, [-3.0, -3.0]);
        let mut z = [0.0; 3];
        gemv_t(2, 3, 1.0, &a, &[1.0, 1.0], 0.0, &mut z);
        assert_eq!(z, [5.0, 7.0, 9.0]);
    }
}
