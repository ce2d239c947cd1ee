//! PMM generator: the one-axis profiles against hand-computed cases, thrust
//! and speed limits reached and respected (with and without drag),
//! waypoints passed exactly, continuity, rest to rest, and the paper's PMM files.
#![cfg(feature = "sim")]

use std::path::{Path, PathBuf};

use lolnmpc::traj::{
    generate_pmm, pmm_min_time, pmm_with_duration, read_trajectory, thrust_acceleration,
    AxisLimits, PmmOptions, PmmTrajectory, Shape, TrajStats, FIG8_LOOPS_PMM, G,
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

/// The waypoints of the paper's PMM files: 4 figure-8 loops, 7 hypotrochoid tips.
fn pmm_waypoints(shape: Shape) -> Vec<Vector3<f64>> {
    shape.waypoints_with(if shape == Shape::Hypotrochoid {
        7
    } else {
        FIG8_LOOPS_PMM
    })
}

fn plan(shape: Shape, n: f64, v_max: Option<f64>, drag: Option<Vector3<f64>>) -> PmmTrajectory {
    generate_pmm(
        &pmm_waypoints(shape),
        &PmmOptions {
            thrust_g: n,
            v_max,
            drag,
        },
    )
    .expect("plans")
}

const AXIS: AxisLimits = AxisLimits {
    a_max: 4.0,
    a_min: -2.0,
    v_max: f64::INFINITY,
};

#[test]
fn one_axis_minimum_times_match_hand_computed_cases() {
    // Rest to rest over 9 m with +4 / -2 m/s^2: the peak speed v solves
    // v^2/8 + v^2/4 = 9, v = sqrt(24); T = v/4 + v/2.
    let v = 24f64.sqrt();
    let p = pmm_min_time(0.0, 0.0, 9.0, 0.0, &AXIS).unwrap();
    assert!((p.duration() - (v / 4.0 + v / 2.0)).abs() < 1e-12);
    // Capped at 3 m/s: ramps 3/4 s (1.125 m) and 3/2 s (2.25 m), cruise 5.625 m / 3 m/s.
    let capped = AxisLimits { v_max: 3.0, ..AXIS };
    let p = pmm_min_time(0.0, 0.0, 9.0, 0.0, &capped).unwrap();
    assert!((p.duration() - (0.75 + 1.5 + 5.625 / 3.0)).abs() < 1e-12);
    // Backwards: -9 m uses the -2 ramp first: same ramps with roles swapped.
    let p = pmm_min_time(0.0, 0.0, -9.0, 0.0, &AXIS).unwrap();
    assert!((p.duration() - (v / 2.0 + v / 4.0)).abs() < 1e-12);
    // Already moving at 2 m/s, stop at 1 m: braking at -2 takes exactly 1 s.
    let p = pmm_min_time(0.0, 2.0, 1.0, 0.0, &AXIS).unwrap();
    assert!((p.duration() - 1.0).abs() < 1e-12);
}

#[test]
fn stretched_profiles_end_at_the_target_within_the_limits() {
    for (p0, v0, p1, v1) in [
        (0.0, 0.0, 9.0, 0.0),
        (0.0, 2.0, 5.0, -1.0),
        (1.0, -3.0, -4.0, 2.5),
        (0.0, 3.0, 3.0, 3.0),
    ] {
        let lim = AxisLimits { v_max: 4.0, ..AXIS };
        let fastest = pmm_min_time(p0, v0, p1, v1, &lim).unwrap();
        for factor in [1.0, 1.1, 1.5, 2.0] {
            let duration = fastest.duration() * factor;
            let Some(p) = pmm_with_duration(p0, v0, p1, v1, &lim, duration) else {
                continue;
            };
            assert!((p.duration() - duration).abs() < 1e-9);
            let (pe, ve, _) = p.eval(duration);
            assert!(
                (pe - p1).abs() < 1e-9 && (ve - v1).abs() < 1e-9,
                "{p0} {v0} {p1} {v1} x{factor}: ended at {pe}, {ve}"
            );
            for &(_, a) in &p.phases {
                assert!(
                    a <= lim.a_max * (1.0 + 1e-7) && a >= lim.a_min * (1.0 + 1e-7),
                    "acceleration {a}"
                );
            }
        }
    }
}

#[test]
fn waypoints_passed_exactly_continuous_rest_to_rest() {
    for shape in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        let w = pmm_waypoints(shape);
        let p = plan(shape, 3.5, Some(17.0), None);
        let times = p.waypoint_times();
        assert_eq!(times.len(), w.len());
        for (i, (t, wp)) in times.iter().zip(&w).enumerate() {
            let (pos, vel, _) = p.eval(*t);
            assert!(
                (pos - wp).norm() < 1e-9,
                "{shape:?} waypoint {i}: {pos:?} vs {wp:?}"
            );
            if i > 0 && i + 1 < w.len() {
                let (pl, vl, _) = p.eval(t - 1e-9);
                let (pr, vr, _) = p.eval(t + 1e-9);
                assert!(
                    (pl - pr).norm() < 1e-6 && (vl - vr).norm() < 1e-6 && (vl - vel).norm() < 1e-6,
                    "{shape:?} knot {i} discontinuous"
                );
            }
        }
        let (_, v0, _) = p.eval(0.0);
        let (_, v1, _) = p.eval(p.duration());
        assert!(
            v0.norm() < 1e-12 && v1.norm() < 1e-9,
            "{shape:?} not rest to rest"
        );
    }
}

/// Peak thrust acceleration (incl. drag) and max speed over a fine grid.
fn peaks(p: &PmmTrajectory, drag: &Vector3<f64>) -> (f64, f64) {
    let n = 400_000;
    (0..=n)
        .map(|k| p.eval(p.duration() * k as f64 / n as f64))
        .fold((0.0, 0.0), |(pk, sp), (_, v, a)| {
            (
                f64::max(pk, thrust_acceleration(&a, &v, drag).norm()),
                f64::max(sp, v.norm()),
            )
        })
}

#[test]
fn thrust_and_speed_limits_reached_and_respected() {
    let drag = Vector3::new(0.28, 0.35, 0.70) / 1.21;
    for shape in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        for (n, v_max, d) in [
            (2.5, Some(15.0), None),
            (3.5, None, None),
            (3.5, Some(20.0), Some(drag)),
        ] {
            let p = plan(shape, n, v_max, d);
            let (peak, speed) = peaks(&p, &d.unwrap_or_else(Vector3::zeros));
            assert!(
                peak <= n * G * (1.0 + 1e-3) && peak >= 0.97 * n * G,
                "{shape:?} {n} {v_max:?}: peak {} g",
                peak / G
            );
            if let Some(v) = v_max {
                assert!(
                    speed <= v * (1.0 + 1e-6) && speed >= 0.97 * v,
                    "{shape:?} {n}: speed {speed} with cap {v}"
                );
            }
        }
    }
}

#[test]
fn against_the_papers_pmm_files() {
    let Some(dir) = shared_trajectories() else {
        return;
    };
    // (shape, n, the file's apparent speed cap): the files top out at 15, 13 and 17 m/s.
    for (shape, n, cap) in [
        (Shape::Fig8, 2.5, 15.0),
        (Shape::Hypotrochoid, 2.5, 13.0),
        (Shape::Hypotrochoid, 3.5, 17.0),
    ] {
        let file = dir.join(format!("pmm_{}_drag_{n}g.csv", shape.name()));
        let (paper, _) = read_trajectory(&file).unwrap();
        let paper = TrajStats::of(&paper);
        // The paper's files have piecewise-constant acceleration at varying
        // speed and |a - g| up to n g: drag is not in their kinematics or their limit.
        let ours = TrajStats::of(
            &plan(shape, n, Some(cap), None)
                .to_trajectory(0.001)
                .unwrap(),
        );
        println!(
            "{}: duration ours {:.2} s paper {:.2} s (ratio {:.3}); max speed ours {:.2} paper {:.2}",
            file.display(),
            ours.duration,
            paper.duration,
            ours.duration / paper.duration,
            ours.max_speed,
            paper.max_speed
        );
        assert!(
            (ours.max_speed / paper.max_speed - 1.0).abs() <= 0.05,
            "max speed {} vs {}",
            ours.max_speed,
            paper.max_speed
        );
        // Same thrust limit, same cap, same waypoints: a minimum-time plan must not be slower.
        assert!(
            ours.duration <= paper.duration * 1.05,
            "duration {} vs {}",
            ours.duration,
            paper.duration
        );
    }
}

#[test]
fn plans_a_sweep_of_limits_caps_and_drag_within_the_limits() {
    let drag = Vector3::new(0.28, 0.35, 0.70) / 1.21;
    for shape in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        for n in [1.5, 2.0, 3.0, 4.0, 6.0] {
            for v_max in [None, Some(8.0), Some(13.0), Some(25.0)] {
                for d in [None, Some(drag)] {
                    let p = generate_pmm(
                        &shape.waypoints(),
                        &PmmOptions {
                            thrust_g: n,
                            v_max,
                            drag: d,
                        },
                    )
                    .unwrap_or_else(|e| {
                        panic!("{shape:?} n {n} cap {v_max:?} drag {}: {e}", d.is_some())
                    });
                    let (peak, speed) = peaks(&p, &d.unwrap_or_else(Vector3::zeros));
                    assert!(
                        peak <= n * G * (1.0 + 1e-3),
                        "{shape:?} {n} {v_max:?}: peak {} g",
                        peak / G
                    );
                    assert!(
                        speed <= v_max.unwrap_or(f64::INFINITY) * (1.0 + 1e-6),
                        "{shape:?} {n}: speed {speed}"
                    );
                }
            }
        }
    }
}
