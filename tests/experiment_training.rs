//! The tuning protocol's training set: seeded, both kinds, within the
//! thrust limits it states, and disjoint from the study's trajectories.
#![cfg(feature = "cli")]

use lolnmpc::experiment::{training_set, Method, SHAPES};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::{FIG8_LOOPS_PMM, G};

#[test]
fn training_set_is_seeded_alternates_kinds_and_keeps_its_limits() {
    let vehicle = VehicleConfig::paper();
    let set = training_set(0, 4, &vehicle).unwrap();
    let again = training_set(0, 4, &vehicle).unwrap();
    let other = training_set(1, 4, &vehicle).unwrap();
    assert_eq!(set.len(), 4);
    for (i, t) in set.iter().enumerate() {
        assert_eq!(t.method, if i % 2 == 0 { Method::Poly } else { Method::Pmm }, "{}", t.name);
        assert!((2.0..=3.5).contains(&t.thrust_g), "{}", t.name);
        assert_eq!(t.waypoints, again[i].waypoints, "same seed, same trajectory");
        assert_ne!(t.waypoints, other[i].waypoints, "another seed, another trajectory");
        assert_eq!(t.waypoints.first(), Some(&nalgebra::Vector3::zeros()));
        assert_eq!(t.waypoints.last(), Some(&nalgebra::Vector3::zeros()));
        // Poly bounds the acceleration norm by n g (ThrustLimit::AccelerationNorm), checked
        // here on the samples by finite differences of the velocity.
        if t.method == Method::Poly {
            let samples = t.trajectory.samples();
            let worst = samples
                .windows(2)
                .map(|w| ((w[1].v - w[0].v) / (w[1].t - w[0].t)).norm())
                .fold(0.0, f64::max);
            assert!(worst <= t.thrust_g * G * 1.02, "{}: acceleration {worst} above {} g", t.name, t.thrust_g);
        }
        assert!(t.trajectory.duration() > 2.0, "{}", t.name);
    }
}

#[test]
fn training_set_shares_no_waypoints_with_the_studys_shapes() {
    let set = training_set(0, 8, &VehicleConfig::paper()).unwrap();
    for shape in SHAPES {
        for count in [shape.default_count(), FIG8_LOOPS_PMM] {
            let study = shape.waypoints_with(count);
            for t in &set {
                let shared = t.waypoints[1..t.waypoints.len() - 1]
                    .iter()
                    .filter(|w| study.iter().any(|s| (*w - s).norm() < 0.5))
                    .count();
                assert_eq!(shared, 0, "{} comes within 0.5 m of a {} waypoint", t.name, shape.name());
            }
        }
    }
}
