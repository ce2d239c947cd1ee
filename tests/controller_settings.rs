//! Settings validation: defaults, and errors that name the bad field.

mod common;

use common::linear_model::{BoundedLinear, Linear};
use lolnmpc::controller::{Nmpc, NmpcError, NmpcSettings, Substeps};
use lolnmpc::ocp::QpFormulation;
use lolnmpc::qp::SolverSettings;

fn field_of(e: NmpcError) -> String {
    match e {
        NmpcError::InvalidSetting { field, .. } => field,
        other => panic!("expected an invalid setting, got {other}"),
    }
}

#[test]
fn defaults_are_the_papers_grid_and_auto_substeps() {
    let s = NmpcSettings::default();
    assert_eq!(s.grid().len(), 20);
    assert!((s.grid().duration() - 0.8).abs() < 1e-12);
    // MAX_SUBSTEP = 0.05: 0.02 -> 1, 0.04 -> 1, 0.08 -> 2.
    let c = Nmpc::<Linear>::new(&s).unwrap();
    let sub = &c.config().substeps;
    assert_eq!((sub[0], sub[10], sub[15]), (1, 1, 2));
}

#[test]
fn bad_numbers_name_their_field() {
    let b = NmpcSettings::builder;
    assert_eq!(field_of(b().intervals(vec![0.02, -0.1]).build().unwrap_err()), "intervals[1]");
    assert_eq!(field_of(b().intervals(vec![]).build().unwrap_err()), "intervals");
    assert_eq!(field_of(b().substeps(Substeps::Uniform(0)).build().unwrap_err()), "substeps");
    assert_eq!(field_of(b().substeps(Substeps::PerInterval(vec![1; 3])).build().unwrap_err()), "substeps");
    assert_eq!(field_of(b().stage_weight("e0", -1.0).build().unwrap_err()), "stage_weight.e0");
    assert_eq!(field_of(b().input_bound("u0", 1.0, -1.0).build().unwrap_err()), "input_bound.u0");
    assert_eq!(field_of(b().state_bound("x1", f64::NAN, 1.0).build().unwrap_err()), "state_bound.x1");
    assert_eq!(field_of(b().integral_relaxation(21).build().unwrap_err()), "integral_relaxation");
    assert_eq!(field_of(b().param("mass", f64::INFINITY).build().unwrap_err()), "param.mass");
    let f = QpFormulation::PartialCondensing { block_size: 0 };
    assert_eq!(field_of(b().formulation(f).build().unwrap_err()), "formulation.block_size");
    let s = SolverSettings { tol_feas: 0.0, ..SolverSettings::default() };
    assert_eq!(field_of(b().solver(s).build().unwrap_err()), "solver.tol_feas");
}

#[test]
fn unknown_names_are_rejected_by_the_model() {
    let build = |b: lolnmpc::controller::NmpcSettingsBuilder| Nmpc::<BoundedLinear>::new(&b.build().unwrap()).err().map(field_of);
    let b = NmpcSettings::builder;
    assert_eq!(build(b().stage_weight("pos_x", 1.0)).as_deref(), Some("stage_weight.pos_x"));
    assert_eq!(build(b().terminal_weight("eu0", 1.0)).as_deref(), Some("terminal_weight.eu0"));
    assert_eq!(build(b().input_bound("thrust", 0.0, 1.0)).as_deref(), Some("input_bound.thrust"));
    assert_eq!(build(b().state_bound("wx", 0.0, 1.0)).as_deref(), Some("state_bound.wx"));
    assert_eq!(build(b().constraint_bound(1, 0.0, 1.0)).as_deref(), Some("constraint_bound[1]"));
    assert_eq!(build(b().param("ki_x", 0.0)).as_deref(), Some("param.ki_x"));
    // No rate integrator (`ki_x`, ..., group `z`): the relaxation cannot apply.
    assert_eq!(build(b().integral_relaxation(3)).as_deref(), Some("integral_relaxation"));
}

#[test]
fn overrides_reach_the_resolved_problem() {
    let s = NmpcSettings::builder()
        .stage_weight("e1", 7.0)
        .terminal_weight("e2", 9.0)
        .input_bound("u1", -0.5, 0.25)
        .state_bound("x1", f64::NEG_INFINITY, f64::INFINITY)
        .state_bound("x0", -3.0, 3.0)
        .constraint_bound(0, -0.1, 0.1)
        .param("mass", 2.0)
        .substeps(Substeps::Uniform(3))
        .build()
        .unwrap();
    let c = Nmpc::<BoundedLinear>::new(&s).unwrap();
    let cfg = c.config();
    assert_eq!(cfg.stage_weights, vec![10.0, 7.0, 0.5, 0.3, 0.2]);
    assert_eq!(cfg.terminal_weights, vec![40.0, 4.0, 9.0]);
    assert_eq!((cfg.input_bounds[1].lower, cfg.input_bounds[1].upper), (-0.5, 0.25));
    assert!(cfg.node_state_bounds[0].is_empty());
    assert_eq!(cfg.node_state_bounds[5].len(), 1);
    assert_eq!(cfg.node_state_bounds[5][0].0, 0);
    assert_eq!(cfg.constraint_bounds[0].upper, 0.1);
    assert_eq!(cfg.params, vec![2.0, 9.8]);
    assert_eq!(c.safe_command(), [2.0 * 9.8, 0.0, 0.0]);
    assert!(cfg.substeps.iter().all(|&s| s == 3));
}
