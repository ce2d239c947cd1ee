//! Identification against the simulated plant reduces the prediction error
//! and brings the model's step response towards the plant's.

use lolnmpc::ident::{fit_error, identify, record, Excitation, LowLevelParams, Shape};
use lolnmpc::sim::VehicleConfig;

#[test]
fn identification_on_the_plant_reduces_the_fit_error() {
    let vehicle = VehicleConfig::paper();
    let recordings: Vec<_> = Excitation::default_set()
        .into_iter()
        .map(|e| record(&vehicle, 0, e).unwrap())
        .collect();
    let paper = LowLevelParams::paper();
    let result = identify(&recordings, paper, [true, true, false, false, true]).unwrap();
    assert_eq!(result.start_error, fit_error(&recordings, &paper).unwrap());
    assert!(
        result.fitted_error < 0.7 * result.start_error,
        "{} -> {}",
        result.start_error,
        result.fitted_error
    );
    // The paper's gains predict a faster roll response than the plant's
    // (PARAMETERS.md: rise 0.040 s vs 0.080 s); the fit must slow it.
    assert!(result.fitted.kp_xy < paper.kp_xy, "{:?}", result.fitted);
}

#[test]
fn recording_holds_one_window_of_true_rates_and_thrusts() {
    let vehicle = VehicleConfig::paper();
    let step = Excitation {
        axis: 0,
        magnitude: 3.0,
        thrust_n: 20.0,
        shape: Shape::Step,
    };
    let recording = record(&vehicle, 0, step).unwrap();
    assert_eq!(recording.rates.len(), 80);
    assert_eq!(recording.commands[0], [3.0, 0.0, 0.0]);
    // Before the step the plant was settled at 20 N: rotors near 5 N each.
    let total: f64 = recording.measurement[13..17].iter().sum();
    assert!((total - 20.0).abs() < 0.5, "{total}");
    // The roll rate ends near the command.
    assert!(
        (recording.rates[79][0] - 3.0).abs() < 0.3,
        "{:?}",
        recording.rates[79]
    );
}
