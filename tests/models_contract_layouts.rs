//! The contract constants on `Model` (`REFERENCE`, `MEASUREMENT`, `COMMAND`,
//! the lengths `NREF`, `NMEAS`, `NCMD`, `NROTORS`, the parameter roles
//! `DIST_TORQUE_PARAMS`, `HOVER_PARAMS`, `RIGID_BODY_PARAMS`,
//! `RATE_INTEGRATOR`, and `TELEMETRY_STATES`) against the codegen's own record in
//! `generated/<model>.ir.json` (read here as plain JSON, not through the
//! loader the renderer uses), and against what the CasADi-generated maps do:
//! values written into a measurement or a reference through the layout come
//! back in the state groups of the same name.

mod model_support;

use lolnmpc::models::{self, visit_model, Model, ModelVisitor, Span, MODEL_NAMES, NMEAS, NREF};
use model_support::generated;
use serde_json::Value;

/// The group `name` of the group list at `path` in `doc`.
fn group(doc: &Value, path: &[&str], name: &str) -> Span {
    let list = path.iter().fold(doc, |v, key| &v[key]);
    let g = list.as_array().and_then(|groups| groups.iter().find(|g| g["name"] == name));
    let g = g.unwrap_or_else(|| panic!("{path:?}: no group `{name}`"));
    let index = |key: &str| usize::try_from(g[key].as_u64().expect("an index")).expect("fits");
    Span { start: index("start"), len: index("len") }
}

/// A bound end of the IR (`null`: unbounded, as `fallback`).
fn end(value: &Value, fallback: f64) -> f64 {
    value.as_f64().unwrap_or(fallback)
}

struct AgainstIr;

impl ModelVisitor for AgainstIr {
    type Output = ();

    fn visit<M: Model>(self) {
        let path = generated(&format!("{}.ir.json", M::NAME));
        let doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("IR file")).expect("JSON");
        let name = M::NAME;
        let (r, m, c) = (M::REFERENCE, M::MEASUREMENT, M::COMMAND);
        for (group_name, span) in [("p", r.p), ("q", r.q), ("v", r.v), ("w", r.w), ("f", r.f)] {
            assert_eq!(span, group(&doc, &["reference", "groups"], group_name), "{name}: REFERENCE.{group_name}");
        }
        let measured = [("p", m.p), ("q", m.q), ("v", m.v), ("w", m.w), ("f_esc", m.f_esc), ("i_rate", m.i_rate)];
        for (group_name, span) in measured {
            assert_eq!(span, group(&doc, &["measurement", "groups"], group_name), "{name}: MEASUREMENT.{group_name}");
        }
        for (group_name, span) in [("collective", c.collective), ("w_c", c.w_c)] {
            assert_eq!(span, group(&doc, &["command", "groups"], group_name), "{name}: COMMAND.{group_name}");
        }
        let components = doc["command"]["components"].as_array().expect("command components");
        assert_eq!(components.len(), c.bounds.len(), "{name}: COMMAND.bounds");
        for (i, (component, bound)) in components.iter().zip(c.bounds).enumerate() {
            assert_eq!(bound.lower, end(&component["lower"], f64::NEG_INFINITY), "{name}: COMMAND.bounds[{i}].lower");
            assert_eq!(bound.upper, end(&component["upper"], f64::INFINITY), "{name}: COMMAND.bounds[{i}].upper");
        }
        let params: Vec<&str> = doc["params"].as_array().expect("params").iter().map(|p| p["name"].as_str().expect("a name")).collect();
        let torque = ["dist_torque_x", "dist_torque_y", "dist_torque_z"].map(|n| params.iter().position(|p| *p == n));
        let expected = match torque {
            [Some(x), Some(y), Some(z)] => Some([x, y, z]),
            _ => None,
        };
        assert_eq!(M::DIST_TORQUE_PARAMS, expected, "{name}: DIST_TORQUE_PARAMS");
        let index = |n: &str| params.iter().position(|p| *p == n).unwrap_or_else(|| panic!("{name}: no parameter `{n}` in the IR"));
        let hover = M::HOVER_PARAMS.unwrap_or_else(|m| panic!("{m}"));
        assert_eq!((hover.mass, hover.gravity), (index("mass"), index("gravity")), "{name}: HOVER_PARAMS");
        let body = M::RIGID_BODY_PARAMS.unwrap_or_else(|m| panic!("{m}"));
        assert_eq!(body.inertia, ["inertia_x", "inertia_y", "inertia_z"].map(index), "{name}: RIGID_BODY_PARAMS.inertia");
        assert_eq!(body.drag, ["drag_x", "drag_y", "drag_z"].map(index), "{name}: RIGID_BODY_PARAMS.drag");
        assert_eq!([body.arm_x, body.arm_y, body.kappa], ["arm_x", "arm_y", "kappa"].map(index), "{name}: RIGID_BODY_PARAMS");
        let gains = ["ki_x", "ki_y", "ki_z"].map(|n| params.iter().position(|p| *p == n));
        let z = doc["state_groups"].as_array().expect("state groups").iter().any(|g| g["name"] == "z");
        match (M::RATE_INTEGRATOR, gains, z) {
            (Ok(i), [Some(x), Some(y), Some(w)], true) => {
                assert_eq!(i.gains, [x, y, w], "{name}: RATE_INTEGRATOR.gains");
                assert_eq!(i.states, group(&doc, &["state_groups"], "z"), "{name}: RATE_INTEGRATOR.states");
            }
            (Err(missing), _, _) if !(z && gains.iter().all(Option::is_some)) => assert_eq!(missing.model, name),
            (found, _, _) => panic!("{name}: RATE_INTEGRATOR {found:?}, IR gains {gains:?}, group z {z}"),
        }
        let sets = doc["measurement"]["sets"].as_array().expect("measurement sets");
        let set_by = |channel: &str| -> Vec<Span> {
            let set = sets.iter().find(|s| s["group"] == channel).unwrap_or_else(|| panic!("{name}: no set of `{channel}`"));
            set["states"].as_array().expect("states").iter().map(|s| group(&doc, &["state_groups"], s.as_str().expect("a name"))).collect()
        };
        assert_eq!(M::TELEMETRY_STATES.esc, set_by("f_esc"), "{name}: TELEMETRY_STATES.esc");
        assert_eq!(M::TELEMETRY_STATES.rate_integrator, set_by("i_rate"), "{name}: TELEMETRY_STATES.rate_integrator");
        let dims = &doc["dims"];
        let dim = |key: &str| usize::try_from(dims[key].as_u64().expect("a dimension")).expect("fits");
        assert_eq!([M::NREF, M::NMEAS, M::NCMD, M::NROTORS], ["nref", "nmeas", "ncmd", "nrotors"].map(dim), "{name}: lengths");
        // What the registry re-exports for the code serving every model is each model's.
        assert_eq!(models::REFERENCE, r, "{name}: registry REFERENCE");
        assert_eq!(models::MEASUREMENT, m, "{name}: registry MEASUREMENT");
        assert_eq!(models::COMMAND, c, "{name}: registry COMMAND");
    }
}

#[test]
fn layouts_and_parameter_roles_are_the_irs() {
    for name in MODEL_NAMES {
        visit_model(name, AgainstIr).expect("a registered model");
    }
}

/// The state group `name` of `M`.
fn state_group<M: Model>(name: &str) -> std::ops::Range<usize> {
    let g = M::STATE_GROUPS.iter().find(|g| g.name == name).unwrap_or_else(|| panic!("{}: no state group `{name}`", M::NAME));
    g.start..g.start + g.len
}

/// Distinct rigid-body values: position, a unit attitude, velocity, body rates.
const RIGID_BODY: [(&str, &[f64]); 4] =
    [("p", &[1.5, -2.0, 3.25]), ("q", &[0.5, 0.5, -0.5, 0.5]), ("v", &[0.75, -4.0, 2.5]), ("w", &[0.125, -0.25, 0.375])];

struct ThroughTheMaps;

impl ModelVisitor for ThroughTheMaps {
    type Output = ();

    fn visit<M: Model>(self) {
        let params = M::PARAM_DEFAULTS;
        let (m, r) = (M::MEASUREMENT, M::REFERENCE);
        let mut meas = [0.0; NMEAS];
        let mut reference = [0.0; NREF];
        for ((_, values), (ms, rs)) in RIGID_BODY.iter().zip([(m.p, r.p), (m.q, r.q), (m.v, r.v), (m.w, r.w)]) {
            meas[ms.range()].copy_from_slice(values);
            reference[rs.range()].copy_from_slice(values);
        }
        meas[m.f_esc.range()].fill(3.0);
        reference[r.f.range()].fill(3.0);
        let mut x = vec![f64::NAN; M::NX];
        M::state_from_measurement(&meas, params, &mut x).expect("sizes");
        let (mut xref, mut uref) = (vec![f64::NAN; M::NX], vec![f64::NAN; M::NU]);
        M::reference(&reference, params, &mut xref, &mut uref).expect("sizes");
        for (group_name, values) in RIGID_BODY {
            let g = state_group::<M>(group_name);
            for (what, state) in [("state_from_measurement", &x), ("reference", &xref)] {
                let found = &state[g.clone()];
                assert!(
                    found.iter().zip(values).all(|(a, b)| (a - b).abs() <= 1e-12),
                    "{}: {what} put {found:?} in state group `{group_name}`, expected {values:?}",
                    M::NAME
                );
            }
        }
    }
}

#[test]
fn values_written_through_the_layouts_reach_the_state_groups_of_their_name() {
    for name in MODEL_NAMES {
        visit_model(name, ThroughTheMaps).expect("a registered model");
    }
}
