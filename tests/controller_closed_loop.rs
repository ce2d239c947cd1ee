//! Closed loop on the generated models as their own plant: hover holds, a
//! 2 m step settles, a 45 deg tilt is recovered, and every planned mixer row
//! of lol stays within its bounds.

mod common;

use common::closed_loop::{fly, group, hover_reference, hover_state, position_error, tilt, Flight};
use lolnmpc::controller::NmpcSettings;
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;

const START: [f64; 3] = [0.0, 0.0, 1.0];

fn all_solved(f: &Flight) -> bool {
    f.statuses.iter().all(|s| s.is_solved())
}

fn hover_holds<M: Model>() {
    let f = fly::<M>(&NmpcSettings::default(), &hover_state::<M>(START), &hover_reference::<M>(START), 2.0);
    assert!(all_solved(&f), "{}: {:?}", M::NAME, f.statuses.iter().find(|s| !s.is_solved()));
    let worst = f.states.iter().map(|x| position_error::<M>(x, START)).fold(0.0, f64::max);
    assert!(worst < 1e-3, "{}: hover drifted {worst} m", M::NAME);
}

fn step_settles<M: Model>() {
    let target = [2.0, 0.0, 1.0];
    let f = fly::<M>(&NmpcSettings::default(), &hover_state::<M>(START), &hover_reference::<M>(target), 4.0);
    assert!(all_solved(&f), "{}", M::NAME);
    // Settled: within 5 cm from 3 s on, and no more than 20 % overshoot.
    for x in &f.states[300..] {
        let e = position_error::<M>(x, target);
        assert!(e < 0.05, "{}: {e} m from the target after 3 s", M::NAME);
    }
    let px = group::<M>("p");
    let max_x = f.states.iter().map(|x| x[px]).fold(f64::MIN, f64::max);
    assert!(max_x < 2.4, "{}: overshoot to {max_x}", M::NAME);
}

fn tilt_recovers<M: Model>() {
    let mut x0 = hover_state::<M>(START);
    let q = group::<M>("q");
    let half = std::f64::consts::FRAC_PI_8; // 45 deg about body x
    x0[q..q + 4].copy_from_slice(&[half.cos(), half.sin(), 0.0, 0.0]);
    assert!((tilt::<M>(&x0) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    let f = fly::<M>(&NmpcSettings::default(), &x0, &hover_reference::<M>(START), 3.0);
    assert!(all_solved(&f), "{}", M::NAME);
    let last = f.states.last().unwrap();
    assert!(tilt::<M>(last) < 2f64.to_radians(), "{}: tilt {} deg", M::NAME, tilt::<M>(last).to_degrees());
    assert!(position_error::<M>(last, START) < 0.05, "{}", M::NAME);
    let lowest = f.states.iter().map(|x| x[group::<M>("p") + 2]).fold(f64::MAX, f64::min);
    assert!(lowest > 0.5, "{}: fell to z = {lowest}", M::NAME);
}

#[test]
fn standard_hover_holds() {
    hover_holds::<Standard>();
}

#[test]
fn lol_hover_holds() {
    hover_holds::<Lol>();
}

#[test]
fn standard_two_metre_step_settles() {
    step_settles::<Standard>();
}

#[test]
fn lol_two_metre_step_settles() {
    step_settles::<Lol>();
}

#[test]
fn standard_recovers_from_45_degrees_tilt() {
    tilt_recovers::<Standard>();
}

#[test]
fn lol_recovers_from_45_degrees_tilt() {
    tilt_recovers::<Lol>();
}

#[test]
fn lol_planned_mixer_rows_and_inputs_stay_within_bounds() {
    // An aggressive manoeuvre: 2 m sideways and 1 m up at once, from a 30 deg tilt.
    let mut x0 = hover_state::<Lol>(START);
    let q = group::<Lol>("q");
    let half = 15f64.to_radians();
    x0[q..q + 4].copy_from_slice(&[half.cos(), 0.0, half.sin(), 0.0]);
    let f = fly::<Lol>(&NmpcSettings::default(), &x0, &hover_reference::<Lol>([2.0, 0.0, 2.0]), 2.0);
    assert!(all_solved(&f));
    assert!(f.worst_path_violation < 1e-6, "mixer rows out of bounds by {}", f.worst_path_violation);
    assert!(f.worst_input_violation < 1e-6, "inputs out of bounds by {}", f.worst_input_violation);
}

#[test]
fn lol_integral_relaxation_zeroes_ki_and_opens_z_bounds_from_its_node() {
    // The model declares no z bounds; give it the paper's +-1 so their removal shows.
    let settings = NmpcSettings::builder()
        .state_bound("z_x", -1.0, 1.0)
        .state_bound("z_y", -1.0, 1.0)
        .state_bound("z_z", -1.0, 1.0)
        .integral_relaxation(3)
        .build()
        .unwrap();
    let nmpc = lolnmpc::controller::Nmpc::<Lol>::new(&settings).unwrap();
    let cfg = nmpc.config();
    let ki: Vec<usize> = ["ki_x", "ki_y", "ki_z"].iter().map(|n| Lol::PARAM_NAMES.iter().position(|p| p == n).unwrap()).collect();
    let z = group::<Lol>("z");
    for k in 0..=cfg.horizon() {
        let relaxed = k >= 3;
        for &i in &ki {
            assert_eq!(cfg.stage_params(k)[i] == 0.0, relaxed, "node {k}");
        }
        let has_z = cfg.node_state_bounds[k].iter().any(|(i, _)| (z..z + 3).contains(i));
        assert_eq!(has_z, k > 0 && !relaxed, "node {k}");
    }
    let f = fly::<Lol>(&settings, &hover_state::<Lol>(START), &hover_reference::<Lol>([1.0, 0.0, 1.0]), 3.0);
    assert!(all_solved(&f));
    assert!(position_error::<Lol>(f.states.last().unwrap(), [1.0, 0.0, 1.0]) < 0.05);
}
