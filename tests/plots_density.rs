//! The statistics behind the compute-time violins and the Fig. 6 average,
//! against hand-computed values.
#![cfg(feature = "cli")]

use lolnmpc::experiment::plots::{gaussian_kde, mean_curve, silverman_bandwidth};

/// Two samples at 0 and 1, bandwidth 1: at 0 the density is
/// (1 + e^-0.5) / (2 sqrt(2 pi)), at the midpoint 2 e^-0.125 / (2 sqrt(2 pi)).
#[test]
fn kde_of_two_points_matches_the_formula_by_hand() {
    let d = gaussian_kde(&[0.0, 1.0], 1.0, &[0.0, 0.5, 1.0]);
    assert!((d[0] - 0.320456502460288).abs() < 1e-12, "{d:?}");
    assert!((d[1] - 0.3520653267642995).abs() < 1e-12, "{d:?}");
    // Symmetric about the midpoint.
    assert!((d[2] - d[0]).abs() < 1e-15);
}

/// A density integrates to one (trapezoid rule far into the tails).
#[test]
fn kde_integrates_to_one() {
    let samples = [0.3, 1.7, 2.0, 2.2, 5.0];
    let h = 0.4;
    let grid: Vec<f64> = (0..=20_000)
        .map(|i| -5.0 + 15.0 * i as f64 / 20_000.0)
        .collect();
    let d = gaussian_kde(&samples, h, &grid);
    let dx = grid[1] - grid[0];
    let integral: f64 = d.windows(2).map(|w| 0.5 * (w[0] + w[1]) * dx).sum();
    assert!((integral - 1.0).abs() < 1e-9, "{integral}");
}

/// 1..5: s = sqrt(2.5), nearest-rank quartiles 2 and 4, IQR / 1.34 = 1.4925
/// is the smaller, h = 0.9 * 1.4925 * 5^-0.2.
#[test]
fn silverman_takes_the_iqr_when_it_is_smaller() {
    let h = silverman_bandwidth(&[3.0, 1.0, 5.0, 2.0, 4.0]).unwrap();
    assert!((h - 0.9735846228506357).abs() < 1e-12, "{h}");
}

/// 0, 0, 0, 0, 10: the IQR is zero, so s = sqrt(20) alone sets h.
#[test]
fn silverman_falls_back_to_the_std_when_the_iqr_is_zero() {
    let h = silverman_bandwidth(&[0.0, 0.0, 10.0, 0.0, 0.0]).unwrap();
    assert!((h - 2.917181874046973).abs() < 1e-12, "{h}");
}

#[test]
fn silverman_has_no_bandwidth_without_spread() {
    assert_eq!(silverman_bandwidth(&[]), None);
    assert_eq!(silverman_bandwidth(&[1.0]), None);
    assert_eq!(silverman_bandwidth(&[2.0, 2.0, 2.0]), None);
}

#[test]
fn mean_curve_averages_node_by_node() {
    let a = [1.0, 2.0, 3.0];
    let b = [3.0, 2.0, 0.0];
    assert_eq!(mean_curve(&[&a, &b]), Some(vec![2.0, 2.0, 1.5]));
    assert_eq!(mean_curve(&[&a, &b[..2]]), None, "unequal horizons");
    assert_eq!(mean_curve(&[]), None);
}
