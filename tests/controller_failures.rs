//! Failure injection: NaN measurements, an infeasible bound set and a 1 us
//! time limit never produce a non-finite or out-of-bounds command, and the
//! status and the statistics say which fallback was taken.

mod common;

use common::linear_model::{reference_window, BoundedLinear};
use lolnmpc::controller::{Failure, Nmpc, NmpcSettings, TickOutput, TickStatus};
use lolnmpc::models::Model;
use lolnmpc::qp::{QpStatus, SolverSettings};

const N: usize = 8;

fn nmpc(settings: lolnmpc::controller::NmpcSettingsBuilder) -> Nmpc<BoundedLinear> {
    Nmpc::new(&settings.uniform_grid(N, 0.05).build().unwrap()).unwrap()
}

fn refs() -> Vec<f64> {
    reference_window(N + 1, [1.0, 0.0, 0.0])
}

/// The command of `BoundedLinear` is `[m (g + u0), x1 at node 1, u1, 0]`: in
/// bounds means `|u0| <= 1`, `|x1| <= 0.8`, `|u1| <= 2`.
fn assert_command_ok(out: &TickOutput) {
    let (m, g) = (BoundedLinear::PARAM_DEFAULTS[0], BoundedLinear::PARAM_DEFAULTS[1]);
    let c = out.command;
    assert!(c.iter().all(|v| v.is_finite()), "{out:?}");
    assert!(c[0] >= m * (g - 1.0) - 1e-9 && c[0] <= m * (g + 1.0) + 1e-9, "{out:?}");
    assert!(c[1].abs() <= 0.8 + 1e-9 && c[2].abs() <= 2.0 + 1e-9 && c[3] == 0.0, "{out:?}");
}

#[test]
fn nan_state_without_a_plan_sends_the_safe_command() {
    let mut c = nmpc(NmpcSettings::builder());
    let out = c.tick(&[f64::NAN, 0.0, 0.0], &refs(), 0.01).unwrap();
    assert_eq!(out.status, TickStatus::SafeCommand(Failure::NonFiniteInput));
    assert_eq!(out.command, [1.5 * 9.8, 0.0, 0.0, 0.0]);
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
