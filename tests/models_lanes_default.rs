//! `Model::step_sens_x4`'s default (models without a 4-lane build, such as
//! the hand-written test model) evaluates the lanes one by one with
//! `step_sens`: each lane equals `step_sens` at its point, and a slice of
//! the wrong length in any lane is a `DimensionError` before anything is
//! written.

mod common;

use common::linear_model::Linear;
use lolnmpc::models::Model;

/// Lane `l`'s point: `x`, `u`, `dt`.
fn point(l: usize) -> ([f64; 3], [f64; 2], f64) {
    let s = l as f64;
    ([1.0 - s, 0.5 * s, -2.0 + s * s], [0.3 * s, -1.0], 0.01 * (s + 1.0))
}

#[test]
fn the_default_evaluates_each_lane_with_step_sens() {
    let points: [_; 4] = std::array::from_fn(point);
    let p = [1.5, 9.8];
    let mut out = [([f64::NAN; 3], [f64::NAN; 9], [f64::NAN; 6]); 4];
    let [o0, o1, o2, o3] = &mut out;
    Linear::step_sens_x4(
        points.each_ref().map(|q| &q.0[..]),
        points.each_ref().map(|q| &q.1[..]),
        [&p[..]; 4],
        points.map(|q| q.2),
        [&mut o0.0[..], &mut o1.0[..], &mut o2.0[..], &mut o3.0[..]],
        [&mut o0.1[..], &mut o1.1[..], &mut o2.1[..], &mut o3.1[..]],
        [&mut o0.2[..], &mut o1.2[..], &mut o2.2[..], &mut o3.2[..]],
    )
    .expect("sizes");
    for (l, (x, u, dt)) in points.iter().enumerate() {
        let (mut x_next, mut a, mut b) = ([0.0; 3], [0.0; 9], [0.0; 6]);
        Linear::step_sens(x, u, &p, *dt, &mut x_next, &mut a, &mut b).expect("sizes");
        assert_eq!((out[l].0, out[l].1, out[l].2), (x_next, a, b), "lane {l}");
    }
}

#[test]
fn the_default_checks_every_lane_before_writing() {
    let (x, u, p) = ([0.1, 0.2, 0.3], [1.0, 2.0], [1.5, 9.8]);
    let mut out = [([f64::NAN; 3], [f64::NAN; 9], [f64::NAN; 6]); 4];
    let [o0, o1, o2, o3] = &mut out;
    let error = Linear::step_sens_x4(
        [&x[..]; 4],
        [&u[..]; 4],
        [&p[..]; 4],
        [0.01; 4],
        [&mut o0.0[..], &mut o1.0[..], &mut o2.0[..], &mut o3.0[..]],
        [&mut o0.1[..], &mut o1.1[..], &mut o2.1[..], &mut o3.1[..]],
        [&mut o0.2[..], &mut o1.2[..], &mut o2.2[..], &mut o3.2[..5]],
    )
    .expect_err("lane 3's b is short");
    assert_eq!((error.function, error.argument, error.expected, error.found), ("Model::step_sens_x4", "b", 6, 5), "{error}");
    for (l, (x_next, a, b)) in out.iter().enumerate() {
        assert!(x_next.iter().chain(a).chain(b).all(|v| v.is_nan()), "lane {l} was written");
    }
}
