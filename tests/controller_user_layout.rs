//! A model whose reference, measurement, command and rotor count are not the
//! quadrotor's (the linear test model: 3 / 3 / 3 values, 2 rotors) gets a
//! controller that runs, while the tools that need what it lacks refuse it by
//! name: the torque observer (no inertia, not the quad-x's four rotors), the
//! integral relaxation (no rate integrator), and the quadrotor layers above
//! the core (the simulator, trajectories and PX4 bridge).

mod common;

use common::linear_model::{reference_window, Linear, LINEAR_NREF};
use lolnmpc::controller::{Nmpc, NmpcSettings, TorqueObserver};
use lolnmpc::experiment::check_vehicle_layout;
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;

#[test]
fn the_controller_runs_a_model_with_its_own_lengths() {
    assert_ne!((Linear::NREF, Linear::NCMD, Linear::NROTORS), (17, 4, 4), "the fixture must not have the quadrotor's layout");
    let mut nmpc = Nmpc::<Linear>::new(&NmpcSettings::builder().build().unwrap()).unwrap();
    let n = nmpc.config().horizon();
    let reference = reference_window(n + 1, [1.0, 0.0, 0.0]);
    assert_eq!(reference.len(), (n + 1) * LINEAR_NREF);
    let mut x = [0.0; 3];
    for _ in 0..200 {
        let out = nmpc.tick(&x, &reference, 0.01).unwrap();
        assert!(out.status.is_solved(), "{out:?}");
        let command: [f64; 3] = out.command;
        assert!(command.iter().all(|v| v.is_finite()));
        let mut next = [0.0; 3];
        Linear::step(&x, &nmpc.planned_inputs()[..2], Linear::PARAM_DEFAULTS, 0.01, &mut next).unwrap();
        x = next;
    }
    assert!((x[0] - 1.0).abs() < 0.05, "the linear model did not reach its target: {x:?}");
    // A reference window of the quadrotor's length is the wrong length here.
    let err = nmpc.tick(&x, &vec![0.0; (n + 1) * 17], 0.01).unwrap_err();
    assert_eq!((err.argument, err.expected, err.found), ("reference", (n + 1) * 3, (n + 1) * 17));
}

#[test]
fn tools_that_need_what_a_model_lacks_refuse_it_by_name() {
    let err = TorqueObserver::new::<Linear>(Linear::PARAM_DEFAULTS, 0.1).unwrap_err().to_string();
    assert!(err.contains("model `linear` has no parameter `inertia_x`"), "{err}");
    let err = Nmpc::<Linear>::new(&NmpcSettings::builder().integral_relaxation(3).build().unwrap()).err().expect("refused").to_string();
    assert!(err.contains("integral_relaxation") && err.contains("model `linear` has no parameter `ki_x`"), "{err}");
    let err = Nmpc::<Standard>::new(&NmpcSettings::builder().integral_relaxation(3).build().unwrap()).err().expect("refused").to_string();
    assert!(err.contains("model `standard` has no parameter `ki_x`"), "{err}");
}

#[test]
fn the_quadrotor_layers_refuse_another_layout_by_name() {
    let err = check_vehicle_layout::<Linear>().unwrap_err();
    assert!(err.contains("model `linear` declares NROTORS = 2") && err.contains("4-rotor quad-x layout with NROTORS = 4"), "{err}");
    assert_eq!(check_vehicle_layout::<Lol>(), Ok(()));
    assert_eq!(check_vehicle_layout::<Standard>(), Ok(()));
}
