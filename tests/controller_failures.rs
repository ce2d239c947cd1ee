//! Failure injection: NaN measurements, an infeasible bound set, a 1 us
//! time limit and absurd model parameters never produce a non-finite or
//! out-of-bounds command, and the status and the statistics say which
//! fallback was taken.

mod common;

use common::closed_loop::{hover_reference, hover_state};
use common::linear_model::{reference_window, BoundedLinear};
use lolnmpc::controller::{Failure, Nmpc, NmpcSettings, TickOutput, TickStatus};
use lolnmpc::models::lol::Lol;
use lolnmpc::models::standard::Standard;
use lolnmpc::models::Model;
use lolnmpc::qp::{QpStatus, SolverSettings};

const N: usize = 8;

fn nmpc(settings: lolnmpc::controller::NmpcSettingsBuilder) -> Nmpc<BoundedLinear> {
    Nmpc::new(&settings.uniform_grid(N, 0.05).build().unwrap()).unwrap()
}

fn refs() -> Vec<f64> {
    reference_window(N + 1, [1.0, 0.0, 0.0])
}

/// The command of `BoundedLinear` is `[m (g + u0), x1 at node 1, u1]` (three
/// values: not the quadrotor's four): in bounds means `|u0| <= 1`,
/// `|x1| <= 0.8`, `|u1| <= 2`.
fn assert_command_ok(out: &TickOutput<[f64; 3]>) {
    let (m, g) = (BoundedLinear::PARAM_DEFAULTS[0], BoundedLinear::PARAM_DEFAULTS[1]);
    let c = out.command;
    assert!(c.iter().all(|v| v.is_finite()), "{out:?}");
    assert!(c[0] >= m * (g - 1.0) - 1e-9 && c[0] <= m * (g + 1.0) + 1e-9, "{out:?}");
    assert!(c[1].abs() <= 0.8 + 1e-9 && c[2].abs() <= 2.0 + 1e-9, "{out:?}");
}

#[test]
fn nan_state_without_a_plan_sends_the_safe_command() {
    let mut c = nmpc(NmpcSettings::builder());
    let out = c.tick(&[f64::NAN, 0.0, 0.0], &refs(), 0.01).unwrap();
    assert_eq!(out.status, TickStatus::SafeCommand(Failure::NonFiniteInput));
    assert_eq!(out.command, [1.5 * 9.8, 0.0, 0.0]);
    assert_eq!(out.command, c.safe_command());
    assert!(!c.has_plan());
}

#[test]
fn nan_state_with_a_plan_uses_the_shifted_previous_plan() {
    let mut c = nmpc(NmpcSettings::builder());
    let first = c.tick(&[0.0, 0.0, 0.0], &refs(), 0.0).unwrap();
    assert_eq!(first.status, TickStatus::Solved);
    // The plan's input at t = 0.05 s is the old u_1: what the fallback must send.
    let u1 = c.planned_inputs()[2..4].to_vec();
    let x2 = c.planned_states()[6..9].to_vec();
    let out = c.tick(&[0.0, f64::INFINITY, 0.0], &refs(), 0.05).unwrap();
    assert_eq!(out.status, TickStatus::PreviousPlan(Failure::NonFiniteInput));
    assert_command_ok(&out);
    let (m, g) = (1.5, 9.8);
    assert!((out.command[0] - m * (g + u1[0])).abs() < 1e-12);
    assert!((out.command[1] - x2[1]).abs() < 1e-12);
    assert!((out.command[2] - u1[1]).abs() < 1e-12);
    // A NaN reference is caught the same way.
    let mut bad = refs();
    bad[5] = f64::NAN;
    let out = c.tick(&[0.0; 3], &bad, 0.01).unwrap();
    assert_eq!(out.status, TickStatus::PreviousPlan(Failure::NonFiniteInput));
    assert_command_ok(&out);
    let s = c.stats();
    assert_eq!((s.ticks, s.solved, s.previous_plan, s.non_finite_input), (3, 1, 2, 2));
}

#[test]
fn an_infeasible_bound_set_is_reported_and_falls_back() {
    // x2 can rise by at most (0.5 + 4) * 0.05 s per interval: [5, 6] from 0 is unreachable.
    let mut c = nmpc(NmpcSettings::builder().state_bound("x2", 5.0, 6.0));
    let out = c.tick(&[0.0; 3], &refs(), 0.0).unwrap();
    assert_eq!(out.status, TickStatus::SafeCommand(Failure::Solver(QpStatus::PrimalInfeasible)), "{out:?}");
    assert_command_ok(&out);
    assert_eq!(c.stats().solver_failed, 1);
}

#[test]
fn a_measurement_outside_the_state_bounds_falls_back_to_the_previous_plan() {
    let mut c = nmpc(NmpcSettings::builder());
    assert!(c.tick(&[0.0; 3], &refs(), 0.0).unwrap().status.is_solved());
    // x1 = 5 cannot return to |x1| <= 0.8 within one interval.
    let out = c.tick(&[0.0, 5.0, 0.0], &refs(), 0.01).unwrap();
    assert_eq!(out.status, TickStatus::PreviousPlan(Failure::Solver(QpStatus::PrimalInfeasible)), "{out:?}");
    assert_command_ok(&out);
}

#[test]
fn a_one_microsecond_time_limit_is_reported() {
    let solver = SolverSettings { time_limit: 1e-6, ..SolverSettings::default() };
    let mut c = nmpc(NmpcSettings::builder().solver(solver));
    for _ in 0..3 {
        let out = c.tick(&[0.3, 0.1, 0.0], &refs(), 0.01).unwrap();
        assert_eq!(out.status, TickStatus::SafeCommand(Failure::Solver(QpStatus::MaxTime)), "{out:?}");
        assert_command_ok(&out);
    }
    let s = c.stats();
    assert_eq!((s.safe_command, s.solver_failed), (3, 3));
}

#[test]
fn an_iteration_limit_of_one_is_reported() {
    let solver = SolverSettings { max_iter: 1, ..SolverSettings::default() };
    let mut c = nmpc(NmpcSettings::builder().solver(solver));
    let out = c.tick(&[0.3, 0.1, 0.0], &refs(), 0.01).unwrap();
    assert_eq!(out.status, TickStatus::SafeCommand(Failure::Solver(QpStatus::MaxIterations)), "{out:?}");
    assert_command_ok(&out);
}

#[test]
fn wrong_lengths_are_errors_not_statuses() {
    let mut c = nmpc(NmpcSettings::builder());
    let e = c.tick(&[0.0; 2], &refs(), 0.01).unwrap_err();
    assert_eq!((e.argument, e.expected, e.found), ("x_measured", 3, 2));
    let e = c.tick(&[0.0; 3], &refs()[1..], 0.01).unwrap_err();
    assert_eq!(e.argument, "reference");
    assert_eq!(c.stats().ticks, 0);
}

/// The collective thrust range (N) of `M`'s command over its input bounds
/// with `f_max`, from the models' declared bounds and command laws (README,
/// "The models"): standard sum(f) over f in [f_min, f_max] (f_min 0.5 N);
/// lol 4 f_max t_c^2 over a throttle bounded by the collective limits, 2.0
/// and 53.4 N, whatever f_max.
fn declared_collective_range<M: Model>(f_max: f64) -> (f64, f64) {
    match M::NAME {
        "standard" => (4.0 * 0.5, 4.0 * f_max),
        "lol" => (2.0, 53.4),
        other => panic!("no declared command law for {other}"),
    }
}

/// Ticks `M` with the parameter `overrides` at hover for 30 ticks: every
/// command is finite, its collective within the declared range and its rates
/// within the body-rate bounds (6, 6, 3 rad/s); returns the statuses.
fn absurd_params_keep_the_command_in_bounds<M: Model>(overrides: &[(&str, f64)]) -> Vec<TickStatus> {
    let mut builder = NmpcSettings::builder();
    for &(name, value) in overrides {
        builder = builder.param(name, value);
    }
    let mut nmpc = Nmpc::<M>::new(&builder.build().unwrap()).unwrap();
    let f_max = overrides.iter().find(|(n, _)| *n == "f_max").map_or(17.0, |&(_, v)| v);
    let (lower, upper) = declared_collective_range::<M>(f_max);
    let x = hover_state::<M>([0.0, 0.0, 1.0]);
    let r: Vec<f64> = (0..=nmpc.config().horizon()).flat_map(|_| hover_reference::<M>([0.0, 0.0, 1.0])).collect();
    assert_eq!(r.len() % M::NREF, 0);
    let tolerance = 1e-9 * (1.0 + upper);
    let mut statuses = Vec::new();
    for _ in 0..30 {
        let out = nmpc.tick(&x, &r, 0.01).unwrap();
        let c = out.command.as_ref();
        assert!(c.iter().all(|v| v.is_finite()), "{} {overrides:?}: {out:?}", M::NAME);
        assert!(c[0] >= lower - tolerance && c[0] <= upper + tolerance, "{} {overrides:?}: collective outside [{lower}, {upper}]: {out:?}", M::NAME);
        assert!(c[1].abs() <= 6.0 + 1e-9 && c[2].abs() <= 6.0 + 1e-9 && c[3].abs() <= 3.0 + 1e-9, "{} {overrides:?}: {out:?}", M::NAME);
        statuses.push(out.status);
    }
    statuses
}

#[test]
fn a_one_nanogram_vehicle_gets_the_safe_command_at_the_collective_floor() {
    // Was: the safe command's hover thrust 1e-8 N, below the 2 N the input
    // bounds allow (the plant's throttle -0.176).
    for statuses in [
        absurd_params_keep_the_command_in_bounds::<Lol>(&[("mass", 1e-9)]),
        absurd_params_keep_the_command_in_bounds::<Standard>(&[("mass", 1e-9)]),
    ] {
        assert!(statuses.iter().all(|s| s.is_solved() || matches!(s, TickStatus::PreviousPlan(_) | TickStatus::SafeCommand(_))));
    }
    let nmpc = Nmpc::<Lol>::new(&NmpcSettings::builder().param("mass", 1e-9).build().unwrap()).unwrap();
    let (lower, _) = declared_collective_range::<Lol>(17.0);
    assert!((nmpc.safe_command()[0] - lower).abs() < 1e-12, "{:?}", nmpc.safe_command());
    assert_eq!(nmpc.safe_command()[1..], [0.0; 3]);
}

#[test]
fn absurd_thrusts_gains_and_inertias_never_give_an_out_of_range_command() {
    for overrides in [
        &[("f_max", 1e9)][..],
        &[("kp_x", 1e9)],
        &[("mass", 1e6)],
        &[("inertia_x", 1e-12), ("inertia_y", 1e-12)],
        &[("k_mot", 1e-9)],
        &[("gravity", 1e-9)],
    ] {
        absurd_params_keep_the_command_in_bounds::<Lol>(overrides);
    }
    for overrides in [&[("mass", 1e6)][..], &[("inertia_z", 1e-12)], &[("gravity", 1e4)]] {
        absurd_params_keep_the_command_in_bounds::<Standard>(overrides);
    }
}

#[test]
fn a_command_law_without_a_finite_range_is_a_settings_error() {
    // 4 f_max t_c^2 at the throttle bounds sqrt(collective / (4 f_max)):
    // 4 f_max overflows to inf and t_c^2 underflows to 0, so inf * 0 = NaN.
    let e = Nmpc::<Lol>::new(&NmpcSettings::builder().param("f_max", 1e308).build().unwrap()).err().unwrap().to_string();
    assert_eq!(
        e,
        "invalid NMPC setting `param`: found a collective thrust range [NaN, NaN] N over the input bounds, expected parameters giving a finite collective thrust range"
    );
}
