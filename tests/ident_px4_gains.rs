//! PX4's rate loop mapped into the lol model: the torque gains against the
//! hand computation from PARAMETERS.md's vehicle, and the mapped model's
//! prediction of the plant's rate steps against the paper's and the
//! identified parameters (the plant is the independent source).

use lolnmpc::ident::{prediction_error, lol_param_index, px4_mapped_overrides, record, Excitation};
use lolnmpc::models::{lol::Lol, Model};
use lolnmpc::sim::VehicleConfig;

fn mapped(vehicle: &VehicleConfig) -> Vec<(&'static str, f64)> {
    px4_mapped_overrides(vehicle, Lol::PARAM_DEFAULTS).unwrap()
}

fn value(overrides: &[(&str, f64)], name: &str) -> f64 {
    overrides.iter().find(|(n, _)| *n == name).unwrap_or_else(|| panic!("no {name}")).1
}

#[test]
fn torque_gains_carry_px4_torque_through_the_esc_thrust_law_and_arms() {
    // PARAMETERS.md section 1: ESC gain 0.85, 20.21 N, arms 0.095 / 0.117 m,
    // km 0.012 m; the model: f_max 17 N, arms 0.15 m, kappa 0.012 m.
    let speed = 0.85 * (20.21f64 / 17.0).sqrt();
    let o = mapped(&VehicleConfig::paper());
    for (name, expected) in [
        ("torque_gain_x", speed * 0.117 / 0.15),
        ("torque_gain_y", speed * 0.095 / 0.15),
        ("torque_gain_z", speed),
    ] {
        assert!((value(&o, name) - expected).abs() < 1e-12, "{name}: {} vs {expected}", value(&o, name));
    }
    // PX4's own gains (K = 1): roll/pitch P 0.042, I 0.08, D 0.0015; yaw P 0.2, I 0.1, D 0.
    for (name, expected) in [("kp_x", 0.042), ("ki_y", 0.08), ("kd_x", 0.0015), ("kp_z", 0.2), ("ki_z", 0.1), ("kd_z", 0.0)] {
        assert_eq!(value(&o, name), expected, "{name}");
    }
    assert!((value(&o, "k_mot") - 0.5 * (0.0486 + 0.0545)).abs() < 1e-15);
}

#[test]
fn a_bad_parameter_vector_is_an_error_naming_the_count() {
    let err = px4_mapped_overrides(&VehicleConfig::paper(), &[1.0; 3]).unwrap_err();
    assert!(err.contains("found 3") && err.contains(&Lol::NP.to_string()), "{err}");
}

#[test]
fn px4_mapped_model_predicts_the_plants_rate_steps_better_than_the_papers_parameters_do() {
    let vehicle = VehicleConfig::paper();
    let recordings: Vec<_> = Excitation::default_set().into_iter().map(|e| record(&vehicle, 0, e).unwrap()).collect();
    let mut px4 = Lol::PARAM_DEFAULTS.to_vec();
    for (name, v) in mapped(&vehicle) {
        px4[lol_param_index(name).unwrap()] = v;
    }
    let paper = prediction_error(&recordings, Lol::PARAM_DEFAULTS).unwrap();
    let ours = prediction_error(&recordings, &px4).unwrap();
    // About half the paper's error on the PX4-exact plant (0.51 of it).
    assert!(ours < 0.6 * paper, "prediction error (rates and thrusts): px4-mapped {ours}, paper {paper}");
}
