//! Poly generator: the minimum-snap spline against its closed form, thrust
//! limit reached and respected, waypoints at knots, continuity, rest to rest,
//! and the paper's Poly files.
#![cfg(feature = "sim")]

use std::path::{Path, PathBuf};

use lolnmpc::traj::{
    generate_poly, gravity, read_trajectory, PolyOptions, PolySpline, Shape, ThrustLimit,
    TrajStats, G,
};
use nalgebra::Vector3;

fn shared_trajectories() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/trajectories");
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipping the comparison with the paper's files: {} is absent",
            dir.display()
        );
        None
    }
}

/// Largest |a - g| and |a| over a fine grid of the spline.
fn peaks(s: &PolySpline) -> (f64, f64) {
    let n = 200_000;
    (0..=n)
        .map(|k| s.derivative(s.duration() * k as f64 / n as f64, 2))
        .fold((0.0, 0.0), |(p, q), a| {
            (f64::max(p, (a - gravity()).norm()), f64::max(q, a.norm()))
        })
}

#[test]
fn two_waypoints_give_the_closed_form_rest_to_rest_min_snap() {
    // Rest to rest over one segment: p = p0 + d (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7).
    let (p0, p1) = (Vector3::new(1.0, -2.0, 0.5), Vector3::new(4.0, 2.0, -1.5));
    let spline = PolySpline::min_snap(&[p0, p1], &[2.0]).unwrap();
    for k in 0..=20 {
        let s: f64 = k as f64 / 20.0;
        let expected = p0
            + (p1 - p0)
                * (35.0 * s.powi(4) - 84.0 * s.powi(5) + 70.0 * s.powi(6) - 20.0 * s.powi(7));
        assert!(
            (spline.derivative(2.0 * s, 0) - expected).norm() < 1e-12,
            "s = {s}"
        );
    }
}

#[test]
fn interior_knots_are_c6_waypoints_exact_rest_to_rest() {
    let w = Shape::Fig8.waypoints();
    let spline = generate_poly(&w, &PolyOptions::new(2.5)).unwrap();
    let knots = spline.knots().to_vec();
    assert_eq!(knots.len(), w.len());
    for (i, (t, p)) in knots.iter().zip(&w).enumerate() {
        assert!((spline.derivative(*t, 0) - p).norm() < 1e-9, "waypoint {i}");
        if i > 0 && i + 1 < knots.len() {
            for r in 0..=6 {
                let left = spline.segment_derivative(i - 1, 1.0, r);
                let right = spline.segment_derivative(i, 0.0, r);
                let scale = 1.0 + left.norm();
                assert!(
                    (left - right).norm() < 1e-7 * scale,
                    "knot {i} derivative {r}: {left:?} vs {right:?}"
                );
            }
        }
    }
    for r in 1..=3 {
        assert!(
            spline.derivative(0.0, r).norm() < 1e-9
                && spline.derivative(spline.duration(), r).norm() < 1e-9,
            "derivative {r} at the ends"
        );
    }
}

#[test]
fn thrust_limit_is_reached_and_respected() {
    for shape in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        for n in [2.5, 3.5] {
            let s = generate_poly(&shape.waypoints(), &PolyOptions::new(n)).unwrap();
            let (peak, _) = peaks(&s);
            assert!(
                peak <= n * G * (1.0 + 1e-3),
                "{shape:?} {n}: peak {} g",
                peak / G
            );
            assert!(peak >= n * G * 0.99, "{shape:?} {n}: peak {} g", peak / G);
            let c = generate_poly(
                &shape.waypoints(),
                &PolyOptions {
                    thrust_g: n,
                    limit: ThrustLimit::AccelerationNorm,
                },
            )
            .unwrap();
            let (_, acc) = peaks(&c);
            assert!(
                (acc - (n - 1.0) * G).abs() < 1e-3 * n * G,
                "{shape:?} {n}: |a| peak {} g",
                acc / G
            );
        }
    }
}

#[test]
fn durations_within_15_percent_of_the_papers_poly_files() {
    let Some(dir) = shared_trajectories() else {
        return;
    };
    for shape in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        for n in [2.5, 3.5] {
            let file = dir.join(format!("poly_{}_nodrag_{n}g.csv", shape.name()));
            let (paper, _) = read_trajectory(&file).unwrap();
            let paper = TrajStats::of(&paper);
            let ours = generate_poly(&shape.waypoints(), &PolyOptions::new(n)).unwrap();
            let ratio = ours.duration() / paper.duration;
            println!(
                "{}: ours {:.2} s, paper {:.2} s, ratio {ratio:.3}",
                file.display(),
                ours.duration(),
                paper.duration
            );
            assert!(
                (ratio - 1.0).abs() <= 0.15,
                "{}: ratio {ratio}",
                file.display()
            );
        }
    }
}

/// Largest body rate per axis over a fine grid, from the flatness references.
fn max_rates(s: &PolySpline) -> Vector3<f64> {
    let params = lolnmpc::traj::FlatnessParams::new(1.21).unwrap();
    let n = 20_000;
    (0..=n).fold(Vector3::zeros(), |m: Vector3<f64>, k| {
        let t = s.duration() * k as f64 / n as f64;
        let mut x = lolnmpc::traj::Sample::kinematic(
            t,
            s.derivative(t, 0),
            s.derivative(t, 1),
            s.derivative(t, 2),
        );
        x.jerk = Some(s.derivative(t, 3));
        m.zip_map(&lolnmpc::traj::flat_state(&x, &params).w, |a, b| {
            a.max(b.abs())
        })
    })
}

#[test]
fn body_rate_limit_is_reached_and_respected() {
    let w = Shape::Fig8Slanted.waypoints();
    let opts = PolyOptions::new(3.5);
    let free = generate_poly(&w, &opts).unwrap();
    let free_rates = max_rates(&free);
    // Ask for 60 % of the unconstrained peak rate on every axis.
    let limit = free_rates * 0.6 + Vector3::repeat(1e-3);
    let limited = lolnmpc::traj::generate_poly_rate_limited(&w, &opts, &limit).unwrap();
    let rates = max_rates(&limited);
    println!(
        "free rates {free_rates:?} ({:.2} s), limited {rates:?} ({:.2} s)",
        free.duration(),
        limited.duration()
    );
    assert!(limited.duration() > free.duration());
    assert!(
        (0..3).all(|i| rates[i] <= limit[i] * 1.01),
        "{rates:?} vs {limit:?}"
    );
    assert!(
        (0..3).any(|i| rates[i] >= limit[i] * 0.97),
        "{rates:?} vs {limit:?}"
    );
    let (peak, _) = peaks(&limited);
    assert!(peak <= 3.5 * G * (1.0 + 1e-3));
    // An unattainable limit fails cleanly.
    assert!(
        lolnmpc::traj::generate_poly_rate_limited(&w, &opts, &Vector3::new(0.0, 1.0, 1.0)).is_err()
    );
}
