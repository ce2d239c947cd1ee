//! Bounds follow the parameters the controller is built with: the input and
//! path-constraint bounds of every model, at the default and at other
//! `f_max`, `f_min` and collective limits, against their closed forms
//! (PARAMETERS.md: per-rotor thrust in [f_min, f_max], lol's collective
//! 4 f_max t_c^2 in [2.0, 53.4] N and mixer rows in [sqrt(f_min / f_max), 1]).

use lolnmpc::controller::{Nmpc, NmpcSettings};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::motor_force::MotorForce;
use lolnmpc::models::motor_speed::MotorSpeed;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::{Bound, Model};

/// The resolved (input, path-constraint) bounds of a controller of `M` built with `params`.
fn bounds<M: Model>(params: &[(&str, f64)]) -> (Vec<Bound>, Vec<Bound>) {
    let settings = params.iter().fold(NmpcSettings::builder(), |b, (name, value)| b.param(name, *value)).build().unwrap();
    let nmpc = Nmpc::<M>::new(&settings).unwrap();
    (nmpc.config().input_bounds.clone(), nmpc.config().constraint_bounds.clone())
}

fn ends(bounds: &[Bound]) -> Vec<(f64, f64)> {
    bounds.iter().map(|b| (b.lower, b.upper)).collect()
}

const RATES: [(f64, f64); 3] = [(-6.0, 6.0), (-6.0, 6.0), (-3.0, 3.0)];

fn lol_expected(f_max: f64, f_min: f64, collective: (f64, f64)) -> (Vec<(f64, f64)>, Vec<(f64, f64)>) {
    let throttle = ((collective.0 / (4.0 * f_max)).sqrt(), (collective.1 / (4.0 * f_max)).sqrt());
    (std::iter::once(throttle).chain(RATES).collect(), vec![((f_min / f_max).sqrt(), 1.0); 4])
}

#[test]
fn lol_bounds_follow_f_max_f_min_and_the_collective_limits() {
    for (params, f_max, f_min, collective) in [
        (vec![], 17.0, 0.5, (2.0, 53.4)),
        (vec![("f_max", 20.0)], 20.0, 0.5, (2.0, 53.4)),
        (vec![("f_max", 12.5), ("f_min", 0.8)], 12.5, 0.8, (2.0, 53.4)),
        (vec![("collective_min", 4.0), ("collective_max", 40.0)], 17.0, 0.5, (4.0, 40.0)),
    ] {
        let (inputs, rows) = bounds::<Lol>(&params);
        let (inputs_expected, rows_expected) = lol_expected(f_max, f_min, collective);
        for ((found, wanted), what) in ends(&inputs).iter().zip(&inputs_expected).zip(["t_c", "w_c_x", "w_c_y", "w_c_z"]) {
            assert!((found.0 - wanted.0).abs() <= 1e-15 && (found.1 - wanted.1).abs() <= 1e-15, "{params:?} {what}: {found:?}, expected {wanted:?}");
        }
        for (r, (found, wanted)) in ends(&rows).iter().zip(&rows_expected).enumerate() {
            assert!((found.0 - wanted.0).abs() <= 1e-15 && found.1 == wanted.1, "{params:?} row {r}: {found:?}, expected {wanted:?}");
        }
        // The throttle bounds are the collective limits in newtons: 4 f_max t_c^2.
        let collective_found = (4.0 * f_max * inputs[0].lower.powi(2), 4.0 * f_max * inputs[0].upper.powi(2));
        assert!((collective_found.0 - collective.0).abs() < 1e-12 && (collective_found.1 - collective.1).abs() < 1e-12, "{collective_found:?}");
    }
}

#[test]
fn the_thrust_models_bounds_follow_f_min_and_f_max() {
    for params in [vec![], vec![("f_max", 21.0)], vec![("f_min", 1.0), ("f_max", 9.0)]] {
        let f_max = params.iter().find(|(n, _)| *n == "f_max").map_or(17.0, |p| p.1);
        let f_min = params.iter().find(|(n, _)| *n == "f_min").map_or(0.5, |p| p.1);
        for (model, (inputs, rows)) in [("standard", bounds::<Standard>(&params)), ("motor_force", bounds::<MotorForce>(&params))] {
            assert_eq!(ends(&inputs), vec![(f_min, f_max); 4], "{model} {params:?}");
            assert!(rows.is_empty());
        }
        let (inputs, _) = bounds::<MotorSpeed>(&params);
        let lower = (f_min / f_max).sqrt();
        assert!(ends(&inputs).iter().all(|&(l, u)| (l - lower).abs() <= 1e-15 && u == 1.0), "motor_speed {params:?}: {inputs:?}");
    }
}

#[test]
fn settings_overrides_still_replace_the_models_bounds() {
    let settings = NmpcSettings::builder().param("f_max", 20.0).input_bound("t_c", 0.2, 0.7).build().unwrap();
    let nmpc = Nmpc::<Lol>::new(&settings).unwrap();
    assert_eq!((nmpc.config().input_bounds[0].lower, nmpc.config().input_bounds[0].upper), (0.2, 0.7));
}

#[test]
fn parameters_that_empty_a_bound_are_rejected_naming_it() {
    let settings = NmpcSettings::builder().param("f_min", 2.0).param("f_max", 1.5).build().unwrap();
    let message = Nmpc::<Standard>::new(&settings).err().expect("f_min > f_max must be rejected").to_string();
    assert!(message.contains("input_bound.f_1") && message.contains("f_min = 2") && message.contains("f_max = 1.5"), "{message}");
    let settings = NmpcSettings::builder().param("collective_min", 60.0).build().unwrap();
    let message = Nmpc::<Lol>::new(&settings).err().expect("collective_min > collective_max must be rejected").to_string();
    assert!(message.contains("input_bound.t_c") && message.contains("collective_min = 60"), "{message}");
}
