//! Reductions over the inequality arrays in four independent lanes, so the
//! loops vectorise (a single running sum or maximum is one long dependency
//! chain, which the compiler may not reorder).

/// `sum a_i b_i`, summed in four lanes.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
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

/// `max(0, max_i -d_i w_i)`: with `w = 1 / v`, the largest `-d / v`, whose
/// reciprocal is the longest step keeping `v + alpha d >= 0`. A NaN product
/// is ignored.
pub(crate) fn max_ratio(d: &[f64], w: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (cd, cw) = (d.chunks_exact(4), w.chunks_exact(4));
    let rest = cd
        .remainder()
        .iter()
        .zip(cw.remainder())
        .fold(0.0, |m, (d, w)| max(-d * w, m));
    for (x, y) in cd.zip(cw) {
        for l in 0..4 {
            acc[l] = max(-x[l] * y[l], acc[l]);
        }
    }
    max(max(acc[0], acc[1]), max(max(acc[2], acc[3]), rest))
}

/// `a` if `a > b`, else `b` (a NaN `a` gives `b`).
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(n: usize) -> (Vec<f64>, Vec<f64>) {
        let a = (0..n).map(|i| ((i * 7 % 11) as f64 - 5.0) * 0.25).collect();
        let b = (0..n).map(|i| 1.0 + (i * 3 % 5) as f64).collect();
        (a, b)
    }

    #[test]
    fn dot_matches_the_sequential_sum_for_every_remainder() {
        for n in 0..11 {
            let (a, b) = data(n);
            let expect: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            // Quarter-integers times small integers: every partial sum is exact.
            assert_eq!(dot(&a, &b), expect, "n = {n}");
        }
    }

    #[test]
    fn max_ratio_is_the_largest_tightening_product() {
        for n in 0..11 {
            let (d, w) = data(n);
            let expect = d.iter().zip(&w).map(|(d, w)| -d * w).fold(0.0, f64::max);
            assert_eq!(max_ratio(&d, &w), expect, "n = {n}");
        }
        assert_eq!(max_ratio(&[1.0, 2.0], &[1.0, 1.0]), 0.0);
        assert_eq!(max_ratio(&[f64::NAN, -3.0, 1.0, 1.0, 1.0], &[1.0; 5]), 3.0);
        assert_eq!(max_ratio(&[-3.0, 1.0, 1.0, 1.0, f64::NAN], &[1.0; 5]), 3.0);
    }
}
