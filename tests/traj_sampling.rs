//! The common Trajectory type: validation, interpolation (exact on the
//! polynomials it is built for), held ends, resampling and horizon windows.
#![cfg(feature = "sim")]

use lolnmpc::traj::{Sample, Trajectory};
use nalgebra::{Vector3, Vector4};

/// p(t) = c0 + c1 t + c2 t^2 + c3 t^3 per axis, v, a its derivatives.
fn cubic(t: f64) -> Sample {
    let c = [
        Vector3::new(1.0, -2.0, 0.5),
        Vector3::new(0.3, 1.0, -1.0),
        Vector3::new(-0.2, 0.4, 0.1),
        Vector3::new(0.05, -0.03, 0.02),
    ];
    let p = c[0] + c[1] * t + c[2] * t * t + c[3] * t * t * t;
    let v = c[1] + c[2] * (2.0 * t) + c[3] * (3.0 * t * t);
    let a = c[2] * 2.0 + c[3] * (6.0 * t);
    let mut s = Sample::kinematic(t, p, v, a);
    s.heading = 0.1 * t;
    s.heading_rate = 0.1;
    s.f = Some(Vector4::new(1.0, 2.0, 3.0, 4.0) * (1.0 + t));
    s
}

/// Samples of `cubic` on an irregular grid.
fn irregular() -> Trajectory {
    let times = [0.0, 0.013, 0.05, 0.051, 0.2, 0.33, 0.7, 1.0, 1.4, 2.0];
    Trajectory::new(times.iter().map(|&t| cubic(t)).collect(), true).unwrap()
}

#[test]
fn interpolation_is_exact_for_cubic_position_and_linear_fields() {
    let traj = irregular();
    for k in 0..=200 {
        let t = 2.0 * k as f64 / 200.0;
        let s = traj.sample(t);
        let e = cubic(t);
        assert!((s.p - e.p).norm() < 1e-13, "p at {t}");
        assert!(
            (s.heading - e.heading).abs() < 1e-14 && (s.f.unwrap() - e.f.unwrap()).norm() < 1e-12,
            "linear fields at {t}"
        );
        // Velocity is linear between samples: error at most h^2 / 8 max|v''|,
        // with the longest step h = 0.6 s and v'' = 6 c3.
        let bound = 0.6 * 0.6 / 8.0 * 6.0 * Vector3::new(0.05, -0.03, 0.02).norm();
        assert!((s.v - e.v).norm() <= bound * (1.0 + 1e-9), "v at {t}");
    }
}

#[test]
fn outside_the_span_the_ends_are_held_at_rest() {
    let traj = irregular();
    let before = traj.sample(-1.0);
    let after = traj.sample(5.0);
    assert_eq!((before.t, before.p), (-1.0, cubic(0.0).p));
    assert_eq!((after.t, after.p), (5.0, cubic(2.0).p));
    assert!(after.v.norm() == 0.0 && after.a.norm() == 0.0 && after.heading_rate == 0.0);
    assert_eq!(after.heading, cubic(2.0).heading);
}

#[test]
fn resample_and_window() {
    let traj = irregular();
    let r = traj.resample(0.3).unwrap();
    let times: Vec<f64> = r.samples().iter().map(|s| s.t).collect();
    let expected = [0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8, 2.0];
    assert_eq!(times.len(), expected.len());
    for (a, b) in times.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{times:?}");
    }
    let grid = [0.1, 0.15, 0.9, 1.95];
    let g = traj.resample_at(&grid).unwrap();
    for (s, t) in g.samples().iter().zip(grid) {
        assert!(s.t == t && (s.p - cubic(t).p).norm() < 1e-13);
    }
    assert!(traj.resample_at(&[0.2, 0.1]).is_err());
    // The paper's horizon: 10 x 0.02, 5 x 0.04, 5 x 0.08 s.
    let mut offsets = vec![0.0];
    for (n, dt) in [(10, 0.02), (5, 0.04), (5, 0.08)] {
        for _ in 0..n {
            offsets.push(offsets[offsets.len() - 1] + dt);
        }
    }
    let w = traj.window(0.7, &offsets);
    assert_eq!(w.len(), 21);
    for (s, o) in w.iter().zip(&offsets) {
        assert!((s.t - (0.7 + o)).abs() < 1e-15 && (s.p - cubic(0.7 + o).p).norm() < 1e-13);
    }
}

#[test]
fn invalid_trajectories_are_rejected_naming_the_sample() {
    let mut s = vec![cubic(0.0), cubic(0.1), cubic(0.1)];
    let err = Trajectory::new(s.clone(), true).unwrap_err().to_string();
    assert!(err.contains("samples[2].t"), "{err}");
    s[2] = cubic(0.2);
    s[1].v.x = f64::NAN;
    assert!(Trajectory::new(s.clone(), true)
        .unwrap_err()
        .to_string()
        .contains("samples[1]"));
    s[1] = cubic(0.1);
    s[1].f = None;
    assert!(Trajectory::new(s.clone(), true)
        .unwrap_err()
        .to_string()
        .contains("samples[1]"));
    assert!(Trajectory::new(vec![cubic(0.0)], true).is_err());
    assert!(irregular().resample(0.0).is_err());
}
