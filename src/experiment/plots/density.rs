//! The statistics behind the violin plot: a Gaussian kernel density estimate
//! with Silverman's rule-of-thumb bandwidth.

use crate::experiment::percentile;

/// Silverman's rule of thumb, `0.9 min(s, IQR / 1.34) n^(-1/5)`, with `s` the
/// sample standard deviation and the quartiles by nearest rank; falls back to
/// `s` alone when the IQR is zero, and `None` for fewer than two samples or
/// no spread at all.
pub fn silverman_bandwidth(samples: &[f64]) -> Option<f64> {
    let n = samples.len();
    if n < 2 {
        return None;
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let std = (samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let iqr = percentile(&sorted, 0.75) - percentile(&sorted, 0.25);
    let spread = if iqr > 0.0 { std.min(iqr / 1.34) } else { std };
    (spread > 0.0).then(|| 0.9 * spread * (n as f64).powf(-0.2))
}

/// The Gaussian kernel density estimate of `samples` with `bandwidth`,
/// evaluated at each of `at`: `1/(n h) sum_i phi((x - x_i) / h)`.
pub fn gaussian_kde(samples: &[f64], bandwidth: f64, at: &[f64]) -> Vec<f64> {
    let norm = 1.0 / (samples.len() as f64 * bandwidth * (2.0 * std::f64::consts::PI).sqrt());
    at.iter()
        .map(|x| {
            norm * samples
                .iter()
                .map(|xi| (-0.5 * ((x - xi) / bandwidth).powi(2)).exp())
                .sum::<f64>()
        })
        .collect()
}
