//! The external-torque path: the observer recovers a torque the generated
//! model (CasADi's dynamics, as its own plant) was given, and lol, told that
//! torque (by hand or by the observer), hovers much closer to its target than
//! when it does not know it.

mod common;

use common::closed_loop::{group, hover_reference, hover_state, position_error, PERIOD};
use lolnmpc::controller::{Nmpc, NmpcSettings, TorqueObserver};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::{Model, NMEAS, NROTORS};

const START: [f64; 3] = [0.0, 0.0, 1.0];
const TORQUE: [f64; 3] = [0.03, -0.05, 0.01];

fn param_index<M: Model>(name: &str) -> usize {
    M::PARAM_NAMES.iter().position(|n| *n == name).unwrap()
}

/// Default parameters with the external torque set to `torque`.
fn plant_params<M: Model>(torque: [f64; 3]) -> Vec<f64> {
    let mut p = M::PARAM_DEFAULTS.to_vec();
    for (axis, value) in ["x", "y", "z"].iter().zip(torque) {
        p[param_index::<M>(&format!("dist_torque_{axis}"))] = value;
    }
    p
}

/// What the vehicle would report for model state `x` flown with input `u`:
/// the rigid-body part, the rotor thrusts the model produces, and lol's
/// integrator as PX4 publishes it (ki z).
fn measurement<M: Model>(x: &[f64], u: &[f64], p: &[f64]) -> [f64; NMEAS] {
    let mut m = [0.0; NMEAS];
    m[..13].copy_from_slice(&x[..13]);
    let mut f = [0.0; NROTORS];
    M::rotor_thrusts(x, u, p, &mut f).unwrap();
    m[13..17].copy_from_slice(&f);
    if let Some(z) = M::STATE_GROUPS.iter().find(|g| g.name == "z") {
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            m[17 + i] = p[param_index::<M>(&format!("ki_{axis}"))] * x[z.start + i];
        }
    }
    m
}

/// Steps the plant by one control period with `u` held (2 RK4 steps), renormalising q.
fn advance<M: Model>(x: &mut [f64], u: &[f64], p: &[f64]) {
    let mut next = vec![0.0; M::NX];
    for _ in 0..2 {
        M::step(x, u, p, PERIOD / 2.0, &mut next).unwrap();
        x.copy_from_slice(&next);
    }
    let q = group::<M>("q");
    let norm = x[q..q + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
    x[q..q + 4].iter_mut().for_each(|v| *v /= norm);
}

fn observer_recovers<M: Model>(u: &[f64]) {
    let p = plant_params::<M>(TORQUE);
    let mut observer = TorqueObserver::new::<M>(M::PARAM_DEFAULTS, 0.05).unwrap();
    let mut x = hover_state::<M>(START);
    for i in 0..100 {
        let estimate = observer.update(&measurement::<M>(&x, u, &p), i as f64 * PERIOD).unwrap();
        if i >= 60 {
            for (e, t) in estimate.iter().zip(TORQUE) {
                assert!((e - t).abs() < 1e-3, "{} tick {i}: estimate {estimate:?}, true {TORQUE:?}", M::NAME);
            }
        }
        advance::<M>(&mut x, u, &p);
    }
    let w = group::<M>("w");
    assert!(x[w..w + 3].iter().any(|v| v.abs() > 0.05), "{}: the test manoeuvre must turn the vehicle: {:?}", M::NAME, &x[w..w + 3]);
}

#[test]
fn observer_recovers_the_torque_lol_was_given_while_it_turns() {
    // Hover throttle with a rate command: the PI loop turns the vehicle and
    // its integrator works against the external torque.
    let (mut xr, mut ur) = (vec![0.0; Lol::NX], vec![0.0; Lol::NU]);
    Lol::reference(&hover_reference::<Lol>(START), Lol::PARAM_DEFAULTS, &mut xr, &mut ur).unwrap();
    ur[1..4].copy_from_slice(&[0.8, -0.5, 0.3]);
    observer_recovers::<Lol>(&ur);
}

#[test]
fn observer_recovers_the_torque_standard_was_given_while_it_turns() {
    // Rotor thrusts around hover with a differential: body rates build up.
    let hover = 1.21 * 9.8066 / 4.0;
    observer_recovers::<Standard>(&[hover + 0.05, hover - 0.05, hover + 0.02, hover - 0.03]);
}

#[test]
fn observer_holds_its_estimate_over_missing_stale_and_gapped_samples() {
    let p = plant_params::<Lol>(TORQUE);
    let mut observer = TorqueObserver::new::<Lol>(Lol::PARAM_DEFAULTS, 0.05).unwrap();
    let x = hover_state::<Lol>(START);
    let (mut xr, mut ur) = (vec![0.0; Lol::NX], vec![0.0; Lol::NU]);
    Lol::reference(&hover_reference::<Lol>(START), Lol::PARAM_DEFAULTS, &mut xr, &mut ur).unwrap();
    let mut m = measurement::<Lol>(&x, &ur, &p);
    assert_eq!(observer.update(&m, 0.0).unwrap(), [0.0; 3], "one sample says nothing");
    let before = observer.update(&m, 0.01).unwrap();
    assert!(before.iter().all(|v| v.is_finite()));
    assert_eq!(observer.update(&m, 0.01).unwrap(), before, "a republished sample changes nothing");
    m[11] = f64::NAN;
    assert_eq!(observer.update(&m, 0.02).unwrap(), before, "a NaN rate changes nothing");
    m[11] = 5.0;
    assert_eq!(observer.update(&m, 0.03).unwrap(), before, "the first sample after a NaN only restarts");
    m[11] = -5.0;
    assert_eq!(observer.update(&m, 0.2).unwrap(), before, "a 170 ms gap is not differenced");
    let err = observer.update(&m[..19], 0.21).unwrap_err();
    assert_eq!(err.to_string(), "TorqueObserver::update: argument `measurement` has length 19, expected 20");
}

#[test]
fn observer_and_set_external_torque_reject_bad_values() {
    let err = TorqueObserver::new::<Lol>(Lol::PARAM_DEFAULTS, 0.0).unwrap_err();
    assert_eq!(err.to_string(), "invalid NMPC setting `torque_observer.time_constant_s`: found 0, expected a finite time > 0 s");
    let err = TorqueObserver::new::<Lol>(&Lol::PARAM_DEFAULTS[1..], 0.1).unwrap_err();
    assert!(err.to_string().starts_with("invalid NMPC setting `params`"), "{err}");
    let mut nmpc = Nmpc::<Lol>::new(&NmpcSettings::default()).unwrap();
    let err = nmpc.set_external_torque([0.0, f64::NAN, 0.0]).unwrap_err();
    assert_eq!(err.to_string(), "invalid NMPC setting `external_torque.y`: found NaN, expected a finite torque (N m)");
    assert_eq!(nmpc.external_torque(), Some([0.0; 3]), "a refused value changes nothing");
    nmpc.set_external_torque(TORQUE).unwrap();
    assert_eq!(nmpc.external_torque(), Some(TORQUE));
    for k in 0..=nmpc.config().horizon() {
        assert_eq!(nmpc.config().stage_params(k)[param_index::<Lol>("dist_torque_y")], TORQUE[1], "node {k}");
    }
}

/// How lol learns the plant's external torque in a hover flight.
enum Knowledge {
    None,
    Told,
    Observed,
}

/// Largest position error over the last second of a 4 s hover of lol (paper
/// defaults) on a lol plant with [`TORQUE`], and the largest in the whole flight.
fn hover_error(knowledge: Knowledge) -> (f64, f64) {
    let p = plant_params::<Lol>(TORQUE);
    let mut nmpc = Nmpc::<Lol>::new(&NmpcSettings::default()).unwrap();
    let mut observer = TorqueObserver::new::<Lol>(&nmpc.config().params, 0.1).unwrap();
    if let Knowledge::Told = knowledge {
        nmpc.set_external_torque(TORQUE).unwrap();
    }
    let window: Vec<f64> = (0..=nmpc.config().horizon()).flat_map(|_| hover_reference::<Lol>(START)).collect();
    let mut x = hover_state::<Lol>(START);
    let mut u = nmpc.planned_inputs().get(..Lol::NU).map_or(vec![0.0; Lol::NU], <[f64]>::to_vec);
    let (mut last_second, mut worst) = (0.0f64, 0.0f64);
    for i in 0..400 {
        if let Knowledge::Observed = knowledge {
            let torque = observer.update(&measurement::<Lol>(&x, &u, &p), i as f64 * PERIOD).unwrap();
            nmpc.set_external_torque(torque).unwrap();
        }
        let out = nmpc.tick(&x, &window, if i == 0 { 0.0 } else { PERIOD }).unwrap();
        assert!(out.status.is_solved(), "tick {i}: {:?}", out.status);
        u = nmpc.planned_inputs()[..Lol::NU].to_vec();
        advance::<Lol>(&mut x, &u, &p);
        let e = position_error::<Lol>(&x, START);
        worst = worst.max(e);
        if i >= 300 {
            last_second = last_second.max(e);
        }
    }
    (last_second, worst)
}

#[test]
fn lol_told_or_observing_the_external_torque_hovers_far_closer_than_unaware() {
    let (unaware, _) = hover_error(Knowledge::None);
    let (told, told_worst) = hover_error(Knowledge::Told);
    let (observed, observed_worst) = hover_error(Knowledge::Observed);
    eprintln!("last-second error: unaware {unaware:.4} m, told {told:.4} m, observed {observed:.4} m; worst told {told_worst:.4}, observed {observed_worst:.4}");
    // Told or not, the start is the same transient (the plant's integrator
    // starts at 0); after it, lol unaware of the torque keeps an offset
    // (its model credits the integrator's thrust differential with a
    // torque the plant's external torque cancels), lol aware converges.
    assert!(told < unaware / 5.0, "told the torque, lol sits {told} m off (unaware {unaware} m)");
    assert!((observed - told).abs() < 2e-3, "observing: {observed} m off, told: {told} m off");
    assert!((observed_worst - told_worst).abs() < 2e-3, "worst observing: {observed_worst} m, told: {told_worst} m");
}
