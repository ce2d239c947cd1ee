//! The paper's shapes: waypoint sequences against the definitions in
//! TRAJECTORIES.md, computed by hand.
#![cfg(feature = "sim")]

use lolnmpc::traj::{hypotrochoid, Shape, FIG8_LOOPS, HYPOTROCHOID_SIDE_DEG};
use nalgebra::Vector3;

#[test]
fn figure_eight_loops_alternate_and_return_to_the_origin() {
    let w = Shape::Fig8.waypoints();
    assert_eq!(w.len(), 1 + 4 * FIG8_LOOPS);
    assert_eq!(w[0], Vector3::zeros());
    assert_eq!(
        &w[1..5],
        &[
            Vector3::new(15.0, -15.0, 0.0),
            Vector3::new(20.0, 0.0, 0.0),
            Vector3::new(15.0, 15.0, 0.0),
            Vector3::zeros()
        ]
    );
    assert_eq!(
        &w[5..9],
        &[
            Vector3::new(-15.0, -15.0, 0.0),
            Vector3::new(-20.0, 0.0, 0.0),
            Vector3::new(-15.0, 15.0, 0.0),
            Vector3::zeros()
        ]
    );
    assert_eq!(w[9], w[1]);
    assert_eq!(*w.last().unwrap(), Vector3::zeros());
    assert_eq!(Shape::Fig8.waypoints_with(4).len(), 17);
}

#[test]
fn slanted_figure_eight_has_z_minus_y_over_three() {
    let flat = Shape::Fig8.waypoints();
    let slanted = Shape::Fig8Slanted.waypoints();
    for (f, s) in flat.iter().zip(&slanted) {
        assert_eq!((s.x, s.y), (f.x, f.y));
        assert!((s.z + s.y / 3.0).abs() < 1e-15 && s.z.abs() <= 5.0);
    }
}

#[test]
fn hypotrochoid_tips_are_the_outer_extremes_with_side_points_on_the_curve() {
    // Radius^2 = 261 + 180 cos(5 s / 3): 21 m at the tips s = 6 pi k / 5.
    for k in 0..5 {
        let s = 6.0 * std::f64::consts::PI * k as f64 / 5.0;
        assert!((hypotrochoid(s).norm() - 21.0).abs() < 1e-12);
    }
    let w = Shape::Hypotrochoid.waypoints();
    assert_eq!(w.len(), 1 + 3 * 7);
    // First tip flown is tip 1: (21 cos(-2 pi / 5 * 2)...), computed by hand
    // from x = 6 cos s + 15 cos(2 s / 3) at s = 6 pi / 5.
    let s1 = 6.0 * std::f64::consts::PI / 5.0;
    let tip1 = Vector3::new(
        6.0 * s1.cos() + 15.0 * (2.0 * s1 / 3.0).cos(),
        6.0 * s1.sin() - 15.0 * (2.0 * s1 / 3.0).sin(),
        0.0,
    );
    assert!(
        (w[2] - tip1).norm() < 1e-12 && (tip1 - Vector3::new(-16.989, -12.343, 0.0)).norm() < 1e-3
    );
    // Side points: 60.92 deg of s either side, radius 261 + 180 cos(5/3 * 60.92 deg).
    let side_r = (261.0 + 180.0 * (5.0 / 3.0 * HYPOTROCHOID_SIDE_DEG.to_radians()).cos()).sqrt();
    for (i, p) in w.iter().enumerate().skip(1) {
        let expected = if i % 3 == 2 { 21.0 } else { side_r };
        assert!(
            (p.norm() - expected).abs() < 1e-9,
            "waypoint {i}: {}",
            p.norm()
        );
    }
    // Ends at tip 2's trailing side point, as the paper's files do.
    assert!(
        (w[21] - Vector3::new(8.719, 12.206, 0.0)).norm() < 1e-3,
        "{:?}",
        w[21]
    );
}

#[test]
fn shape_names_parse_and_unknown_names_are_errors() {
    for s in [Shape::Fig8, Shape::Fig8Slanted, Shape::Hypotrochoid] {
        assert_eq!(Shape::parse(s.name()).unwrap(), s);
    }
    assert!(Shape::parse("circle")
        .unwrap_err()
        .to_string()
        .contains("circle"));
}
