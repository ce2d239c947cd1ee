//! The optimiser recovers known parameters from data the lol model itself
//! generated (the model is then exactly right, so the fit must find the
//! generating parameters), and an analytic check of the prediction's
//! initial state.

use lolnmpc::ident::{fit_error, identify, predict, Excitation, LowLevelParams, Recording, Shape};
use lolnmpc::models::NMEAS;

/// A hover measurement at collective thrust `thrust_n` with PX4 integrator `i_rate`.
fn hover_measurement(thrust_n: f64, i_rate: [f64; 3]) -> [f64; NMEAS] {
    let mut m = [0.0; NMEAS];
    m[2] = 10.0; // p_z
    m[3] = 1.0; // q_w
    for f in &mut m[13..17] {
        *f = thrust_n / 4.0;
    }
    m[17..20].copy_from_slice(&i_rate);
    m
}

/// Recordings of the lol model with `truth` for a small experiment set.
fn model_recordings(truth: &LowLevelParams) -> Vec<Recording> {
    let params = truth.model_params();
    let mut recordings = Vec::new();
    for thrust_n in [12.0, 30.0] {
        for (axis, magnitude) in [(0, 3.0), (1, -2.0), (2, 1.5)] {
            for shape in [Shape::Step, Shape::Doublet] {
                let excitation = Excitation {
                    axis,
                    magnitude,
                    thrust_n,
                    shape,
                };
                let commands: Vec<[f64; 3]> = (0..80)
                    .map(|k| excitation.command(k as f64 * 0.01))
                    .collect();
                let mut recording = Recording {
                    excitation,
                    measurement: hover_measurement(thrust_n, [0.002, -0.001, 0.003]),
                    commands,
                    rates: Vec::new(),
                    thrusts: Vec::new(),
                };
                let (rates, thrusts) = predict(&recording, &params).unwrap();
                recording.rates = rates;
                recording.thrusts = thrusts;
                recordings.push(recording);
            }
        }
    }
    recordings
}

#[test]
fn fit_recovers_the_generating_parameters() {
    let paper = LowLevelParams::paper();
    let truth = LowLevelParams {
        kp_xy: 0.03,
        kp_z: 0.2,
        ki_xy: 0.012,
        ki_z: 0.06,
        k_mot: 0.035,
        f_max: paper.f_max,
    };
    let recordings = model_recordings(&truth);
    let result = identify(&recordings, paper, [true; 5]).unwrap();
    assert!(
        result.start_error > 1e-3,
        "the paper's values should not fit: {}",
        result.start_error
    );
    assert!(
        result.fitted_error < 1e-10,
        "fit error {}",
        result.fitted_error
    );
    for (name, (fitted, true_value)) in ["kp_xy", "kp_z", "ki_xy", "ki_z", "k_mot"]
        .iter()
        .zip(result.fitted.to_vector().iter().zip(truth.to_vector()))
    {
        assert!(
            (fitted / true_value - 1.0).abs() < 1e-3,
            "{name}: fitted {fitted}, true {true_value}"
        );
    }
}

#[test]
fn held_parameters_stay_and_the_free_ones_are_recovered() {
    let paper = LowLevelParams::paper();
    let truth = LowLevelParams {
        kp_xy: 0.025,
        kp_z: 0.1,
        k_mot: 0.06,
        ..paper
    };
    let result = identify(
        &model_recordings(&truth),
        paper,
        [true, true, false, false, true],
    )
    .unwrap();
    assert_eq!(
        (result.fitted.ki_xy, result.fitted.ki_z),
        (paper.ki_xy, paper.ki_z)
    );
    assert!(
        (result.fitted.kp_xy / 0.025 - 1.0).abs() < 1e-3,
        "{:?}",
        result.fitted
    );
    assert!(
        (result.fitted.kp_z / 0.1 - 1.0).abs() < 1e-3,
        "{:?}",
        result.fitted
    );
    assert!(
        (result.fitted.k_mot / 0.06 - 1.0).abs() < 1e-3,
        "{:?}",
        result.fitted
    );
}

#[test]
fn zero_command_from_trimmed_hover_predicts_hover() {
    // No rate command, no integrator: the mixer holds t_c on every rotor, so
    // each rotor keeps T/4 and the rates stay zero (hand-derived trim).
    let paper = LowLevelParams::paper();
    let excitation = Excitation {
        axis: 0,
        magnitude: 1.0,
        thrust_n: 20.0,
        shape: Shape::Step,
    };
    let recording = Recording {
        excitation,
        measurement: hover_measurement(20.0, [0.0; 3]),
        commands: vec![[0.0; 3]; 10],
        rates: Vec::new(),
        thrusts: Vec::new(),
    };
    let (rates, thrusts) = predict(&recording, &paper.model_params()).unwrap();
    for (w, f) in rates.iter().zip(&thrusts) {
        assert!(w.iter().all(|v| v.abs() < 1e-12), "{w:?}");
        assert!(f.iter().all(|v| (v - 5.0).abs() < 1e-9), "{f:?}");
    }
    assert_eq!(fit_error(&[], &paper).unwrap(), 0.0);
}
