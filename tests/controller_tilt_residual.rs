//! The tilt residual (a soft upright constraint every model declares in
//! `codegen/lolnmpc_codegen/models/rigid_body.py`): its value against the
//! analytic tilt of a rotation about one axis, and its effect in closed loop
//! on the stretch of our CPC slanted figure-8 at 3.5 g that flies inverted,
//! where standard used to overshoot the reference's roll past the 120 deg
//! crash criterion (docs/flips.md).
#![cfg(feature = "cli")]

use std::path::Path;

use lolnmpc::experiment::{fly_model, CrashLimits, FlightProtocol, FlightSpec, Perturbation, Scenario, Tuning};
use lolnmpc::models::{visit_model, Model, ModelVisitor, MODEL_NAMES};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::traj::{read_trajectory, Trajectory};
use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};

/// The tilt residual of model `M` at a hover state rotated by `tilt` (rad)
/// about body x and rolling at `roll_rate` (rad/s), against a reference
/// rotated by `reference_tilt` about x and rolling at `reference_rate`:
/// (stage, terminal).
struct TiltResidual {
    tilt: f64,
    roll_rate: f64,
    reference_tilt: f64,
    reference_rate: f64,
}

fn index(names: &[&str], name: &str, what: &str) -> usize {
    names.iter().position(|n| *n == name).unwrap_or_else(|| panic!("no {what} {name} in {names:?}"))
}

impl ModelVisitor for TiltResidual {
    type Output = (f64, f64);

    fn visit<M: Model>(self) -> (f64, f64) {
        let p = M::PARAM_DEFAULTS.to_vec();
        let state = |angle: f64, rate: f64| {
            let mut x = vec![0.0; M::NX];
            x[index(M::STATE_NAMES, "q_w", "state")] = (angle / 2.0).cos();
            x[index(M::STATE_NAMES, "q_x", "state")] = (angle / 2.0).sin();
            x[index(M::STATE_NAMES, "w_x", "state")] = rate;
            x
        };
        let (x, xref) = (state(self.tilt, self.roll_rate), state(self.reference_tilt, self.reference_rate));
        let (u, uref) = (vec![0.0; M::NU], vec![0.0; M::NU]);
        let (mut y, mut ye) = (vec![0.0; M::NY], vec![0.0; M::NYE]);
        M::residual(&x, &u, &p, &xref, &uref, &mut y).unwrap();
        M::terminal_residual(&x, &p, &xref, &mut ye).unwrap();
        let stage = y[index(M::RESIDUAL_NAMES, "tilt", "residual")];
        let terminal = ye[index(M::TERMINAL_RESIDUAL_NAMES, "tilt", "terminal residual")];
        (stage, terminal)
    }
}

/// For rolls about x (d cos(tilt)/dt = -sin(tilt) roll_rate) the residual is
/// max(0, cos(allowed) - ahead(vehicle)) with ahead = cos(tilt) +
/// tilt_lookahead min(0, -sin(tilt) roll_rate) and allowed = min(pi,
/// max(max_tilt, r + min(tilt_margin, max(0, r - max_tilt)))), r the
/// reference's acos(ahead), in every model, stage and terminal.
#[test]
fn the_residual_is_the_looked_ahead_upright_deficit() {
    let cases = [
        // (tilt deg, roll rate rad/s, reference tilt deg, reference roll rate rad/s)
        (30.0, 0.0, 0.0, 0.0),
        (84.0, 0.0, 10.0, 0.0),
        (80.0, 3.0, 10.0, 0.0),
        (80.0, -3.0, 10.0, 0.0),
        (100.0, 0.0, 0.0, 0.0),
        (100.0, 0.0, 86.0, 1.0),
        (100.0, 0.0, 108.0, 0.0),
        (110.0, 3.0, 100.0, 3.0),
        (125.0, 2.0, 108.0, -1.0),
        (175.0, 0.0, 178.0, 5.0),
        (-100.0, -1.0, 0.0, 0.0),
    ];
    for name in MODEL_NAMES {
        let limit = param_default(name, "max_tilt");
        let (margin, lookahead) = (param_default(name, "tilt_margin"), param_default(name, "tilt_lookahead"));
        let ahead = |tilt: f64, rate: f64| tilt.cos() + lookahead * (-tilt.sin() * rate).min(0.0);
        for (tilt, rate, reference, reference_rate) in cases {
            let (tilt, reference) = (f64::to_radians(tilt), f64::to_radians(reference));
            let visitor = TiltResidual { tilt, roll_rate: rate, reference_tilt: reference, reference_rate };
            let (stage, terminal) = visit_model(name, visitor).unwrap();
            let r = ahead(reference, reference_rate).clamp(-1.0, 1.0).acos();
            let allowed = limit.max(r + margin.min((r - limit).max(0.0))).min(std::f64::consts::PI);
            let expected = (allowed.cos() - ahead(tilt, rate)).max(0.0);
            for (what, value) in [("stage", stage), ("terminal", terminal)] {
                assert!(
                    (value - expected).abs() < 1e-12,
                    "{name} {what}: tilt {:.0} deg, rate {rate}, reference {:.0} deg: {value}, expected {expected}",
                    tilt.to_degrees(),
                    reference.to_degrees()
                );
            }
        }
    }
}

/// A parameter's declared default.
struct ParamDefault<'a>(&'a str);

impl ModelVisitor for ParamDefault<'_> {
    type Output = f64;

    fn visit<M: Model>(self) -> f64 {
        M::PARAM_DEFAULTS[index(M::PARAM_NAMES, self.0, "parameter")]
    }
}

fn param_default(model: &str, name: &str) -> f64 {
    visit_model(model, ParamDefault(name)).expect("registered model")
}

fn tilt_deg(q: &Vector4<f64>) -> f64 {
    let body_z = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).transform_vector(&Vector3::z());
    body_z.z.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Our CPC slanted figure-8 at 3.5 g up to `END_S`: its first inverted
/// stretch (the reference up to 108 deg of tilt near t = 6 s).
const END_S: f64 = 7.5;

/// How far (deg) the vehicle may tilt beyond both the residual's limit and
/// the reference's own tilt at that time.
const OVERSHOOT_DEG: f64 = 10.0;

fn inverted_stretch() -> Trajectory {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/trajectories/cpc_fig8_slanted_3.5g.csv");
    let (full, _) = read_trajectory(&path).unwrap();
    let samples: Vec<_> = full.samples().iter().filter(|s| s.t <= END_S).cloned().collect();
    Trajectory::new(samples, false).unwrap()
}

/// Both controllers fly the inverted stretch (the case of the study's crash)
/// with the tuned configuration: neither crashes, and neither tilts more than
/// `OVERSHOOT_DEG` beyond the larger of the residual's limit and the
/// reference's tilt (before the residual, standard overshot the reference's
/// 107 deg by 13 deg to the crash criterion at t = 6.10 s).
#[test]
fn both_controllers_follow_the_inverted_stretch_without_overshooting_it() {
    let vehicle = VehicleConfig::paper();
    let trajectory = inverted_stretch();
    let reference_tilt = |t: f64| tilt_deg(&trajectory.sample(t).q.expect("a CPC sample carries its attitude"));
    let reference_peak = trajectory.samples().iter().map(|s| reference_tilt(s.t)).fold(0.0, f64::max);
    assert!(reference_peak > 100.0, "the stretch flies inverted: {reference_peak:.1} deg");
    let (plant, faults) = Scenario::Nominal.plant(&vehicle, 0);
    for model in ["standard", "lol"] {
        let spec = FlightSpec {
            vehicle: &plant,
            faults: &faults,
            trajectory: &trajectory,
            label: "cpc_inverted_stretch".into(),
            seed: 0,
            perturbation: Perturbation::default(),
            protocol: FlightProtocol::default(),
            crash: CrashLimits::default(),
        };
        let tuning = Tuning::load("tuned", model).unwrap();
        let set = tuning.params.iter().find(|(name, _)| name == "max_tilt").map(|&(_, value)| value);
        let limit = set.unwrap_or_else(|| param_default(model, "max_tilt")).to_degrees();
        let log = fly_model(model, &spec, &tuning.settings().unwrap()).unwrap();
        assert!(log.crash.is_none(), "{model}: {:?}", log.crash);
        let (mut worst, mut at) = (f64::MIN, 0.0);
        for tick in log.ticks.iter().filter(|t| t.t >= 0.0) {
            let allowed = limit.max(reference_tilt(tick.t));
            let excess = tilt_deg(&tick.attitude) - allowed;
            if excess > worst {
                (worst, at) = (excess, tick.t);
            }
        }
        println!("{model}: largest tilt beyond max({limit:.0} deg, the reference's) {worst:.1} deg at t = {at:.2} s");
        assert!(worst < OVERSHOOT_DEG, "{model}: {worst:.1} deg beyond at t = {at:.2} s, below {OVERSHOOT_DEG} expected");
    }
}
