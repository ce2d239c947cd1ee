//! Sums over the inequality arrays in four independent lanes, so the loops
//! vectorise (a single running sum is one long dependency chain, which the
//! compiler may not reorder).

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
}
