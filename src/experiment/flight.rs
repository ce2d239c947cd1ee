//! One closed-loop flight: an NMPC for model `M` tracking a reference
//! trajectory in the simulator, at 100 Hz, with seeded noise and initial
//! perturbation.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector4};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::controller::{Nmpc, NmpcSettings, TorqueObserver, DEFAULT_TORQUE_TIME_CONSTANT_S};
use crate::models::{Model, NREF, NROTORS};
use crate::sim::{Faults, Simulator, ThrottleModel, VehicleConfig, VehicleState};
use crate::traj::{FlatnessParams, Trajectory};

use super::crash::CrashLimits;
use super::estimator::Estimator;
use super::feasible_reference::FeasibleReference;
use super::invariants::check_command;
use super::log::{FlightLog, TickRecord};

/// The control period (s): the paper's 100 Hz.
pub const CONTROL_DT: f64 = 0.01;

/// Seeded deviation of the start state from the reference's first sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Standard deviation of the initial position offset per axis (m); default 0.05.
    pub position_std_m: f64,
    /// Standard deviation of the initial yaw offset (rad); default 0.03.
    pub yaw_std_rad: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Self { position_std_m: 0.05, yaw_std_rad: 0.03 }
    }
}

/// What a flight is: the plant, the reference, the seed and the limits.
#[derive(Debug, Clone)]
pub struct FlightSpec<'a> {
    /// The vehicle file: the nominal plant, which the reference generator
    /// also uses (and its sensing).
    pub vehicle: &'a VehicleConfig,
    /// How the plant and its sensors differ from the vehicle file.
    pub faults: &'a Faults,
    /// The reference to track.
    pub trajectory: &'a Trajectory,
    /// A label for the log (case name or file).
    pub label: String,
    /// Seed of the plant's noise and of the initial perturbation.
    pub seed: u64,
    /// Initial perturbation.
    pub perturbation: Perturbation,
    /// When the flight counts as crashed.
    pub crash: CrashLimits,
    /// How it is flown (the same for every controller of a study).
    pub protocol: FlightProtocol,
}

/// How a flight is flown, whatever the controller: the hover before the
/// trajectory and the estimator's external-torque observer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightProtocol {
    /// Seconds of closed-loop hover at the reference's first sample before
    /// the trajectory starts (in [0, 60]; default [`DEFAULT_SETTLE_S`]). Settle
    /// ticks are flown under the same crash limits and counted in the
    /// controller's statistics, but not logged or scored.
    pub settle_s: f64,
    /// Low-pass time constant (s) of the [`TorqueObserver`] whose estimate
    /// every tick hands the controller ([`Nmpc::set_external_torque`]);
    /// `None` flies without it (default [`DEFAULT_TORQUE_TIME_CONSTANT_S`]).
    pub torque_observer_s: Option<f64>,
    /// Whether the estimator carries each state sample from its sample time
    /// to now through the controller's model ([`Estimator::predict`]: latency
    /// and dropout compensation; default on).
    pub state_prediction: bool,
    /// Largest tilt (rad) of the reference's thrust vector: the flat
    /// reference of a sample that asks for more (a downward acceleration
    /// beyond gravity, as PMM references do) is projected onto it
    /// ([`FlatnessParams::with_max_tilt`]) and the window's positions and
    /// velocities follow the projected thrust ([`FeasibleReference`]); `None`
    /// leaves the reference as it is (default [`DEFAULT_REFERENCE_MAX_TILT_DEG`]).
    pub reference_max_tilt_rad: Option<f64>,
    /// Whose drag the reference's flatness (its attitude, body rates and
    /// thrust) assumes (default [`ReferenceDrag::VehicleBody`]: on the
    /// training set it tracks better than [`ReferenceDrag::Model`] for both
    /// controllers, docs/tuning.md).
    pub reference_drag: ReferenceDrag,
}

/// The linear drag the flat reference is computed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceDrag {
    /// The controller's model drag (`drag_x`, `drag_y`, `drag_z`): the
    /// reference asks for the thrust and attitude the model predicts the
    /// reference's accelerations need.
    Model,
    /// The vehicle file's body drag only (no rotor drag).
    VehicleBody,
}

/// The default hover before the trajectory (s): as on a real vehicle, which
/// takes off and hovers at the start point before it flies, PX4's rate
/// integrators (and every estimate) settle on the vehicle's trim first.
pub const DEFAULT_SETTLE_S: f64 = 2.0;

/// The default tilt limit of the reference's thrust vector (deg): above every
/// tilt a feasible reference of the study asks for (86 deg: the paper's Poly
/// slanted figure-8 at 3.5 g needs 85.6 deg with the plant's drag), so
/// only infeasible stretches are projected, and below the 90 deg past which
/// an upright quadrotor cannot hold its height at any thrust.
pub const DEFAULT_REFERENCE_MAX_TILT_DEG: f64 = 86.0;

impl Default for FlightProtocol {
    fn default() -> Self {
        Self {
            settle_s: DEFAULT_SETTLE_S,
            torque_observer_s: Some(DEFAULT_TORQUE_TIME_CONSTANT_S),
            state_prediction: true,
            reference_max_tilt_rad: Some(DEFAULT_REFERENCE_MAX_TILT_DEG.to_radians()),
            reference_drag: ReferenceDrag::VehicleBody,
        }
    }
}

impl std::fmt::Display for FlightProtocol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} s hover at the start before the trajectory; ", self.settle_s)?;
        match self.torque_observer_s {
            Some(tc) => write!(f, "external-torque observer (time constant {tc} s) feeding every controller's dist_torque parameters"),
            None => write!(f, "no external-torque observer"),
        }?;
        if self.state_prediction {
            write!(f, "; each state sample carried to now through the controller's model (latency and dropout compensation)")
        } else {
            write!(f, "; state samples used as they arrive")
        }?;
        match self.reference_max_tilt_rad {
            Some(tilt) => write!(
                f,
                "; reference thrust direction projected onto tilts up to {:.0} deg, the window's positions and velocities following it",
                tilt.to_degrees()
            ),
            None => write!(f, "; reference used as it is, feasible or not"),
        }?;
        match self.reference_drag {
            ReferenceDrag::Model => write!(f, "; reference attitude and thrust by flatness with the controller's model drag"),
            ReferenceDrag::VehicleBody => write!(f, "; reference attitude and thrust by flatness with the vehicle's body drag"),
        }
    }
}

/// The model's linear body drag `drag_x, drag_y, drag_z` in `params` (N s/m):
/// the drag the reference's flatness uses, so that the thrust and attitude
/// the reference asks for are the ones the controller's model predicts the
/// reference's accelerations need.
fn model_drag<M: Model>(params: &[f64]) -> Result<Vector3<f64>, crate::traj::TrajError> {
    let mut drag = Vector3::zeros();
    for (axis, name) in ["drag_x", "drag_y", "drag_z"].iter().enumerate() {
        let i = M::PARAM_NAMES.iter().position(|n| n == name).ok_or_else(|| {
            crate::traj::TrajError::invalid(*name, format!("model `{}` has no parameter `{name}`, expected its linear drag", M::NAME))
        })?;
        drag[axis] = params[i];
    }
    Ok(drag)
}

/// Flies `spec` with an NMPC for `M` built from `settings`; `Err` for a setup
/// that cannot fly (bad settings or vehicle), never for what happens in flight.
pub fn fly<M: Model>(spec: &FlightSpec, settings: &NmpcSettings) -> Result<FlightLog, String> {
    fly_reporting::<M>(spec, settings, &mut |_, _| {})
}

/// [`fly`], calling `progress(ticks done, ticks in all)` after every control
/// tick (the hover before the trajectory included), so that a long flight can
/// show how far it is.
pub fn fly_reporting<M: Model>(
    spec: &FlightSpec,
    settings: &NmpcSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<FlightLog, String> {
    let settle_s = spec.protocol.settle_s;
    if !(settle_s.is_finite() && (0.0..=60.0).contains(&settle_s)) {
        return Err(format!("settle_s: found {settle_s}, expected a time in [0, 60] s"));
    }
    let mut nmpc = Nmpc::<M>::new(settings).map_err(|e| format!("{}: controller settings: {e}", M::NAME))?;
    let params = nmpc.config().params.clone();
    let node_times = settings.grid().node_times().to_vec();
    let nodes = node_times.len();
    let flatness = FlatnessParams::new(spec.vehicle.body.mass_kg)
        .and_then(|f| match spec.protocol.reference_drag {
            ReferenceDrag::Model => f.with_drag(model_drag::<M>(&params)?),
            ReferenceDrag::VehicleBody => f.with_drag(Vector3::from(spec.vehicle.body.drag_n_s_m)),
        })
        .and_then(|f| match spec.protocol.reference_max_tilt_rad {
            Some(tilt) => f.with_max_tilt(tilt),
            None => Ok(f),
        })
        .map_err(|e| format!("flatness parameters: {e}"))?;
    let windows = FeasibleReference::new(spec.trajectory, flatness);
    let throttle_model = ThrottleModel::new(spec.vehicle);
    let mut sim =
        Simulator::with_faults(spec.vehicle, &spec.faults.delayed(settle_s), spec.seed, initial_state(spec)?).map_err(|e| e.to_string())?;
    let mut estimator = Estimator::<M>::default();
    let mut observer = match spec.protocol.torque_observer_s {
        Some(tc) => Some(TorqueObserver::new::<M>(&params, tc).map_err(|e| format!("{}: {e}", M::NAME))?),
        None => None,
    };

    let t0 = spec.trajectory.start_time();
    let ticks = (spec.trajectory.duration() / CONTROL_DT).round() as usize;
    let settle_ticks = (settle_s / CONTROL_DT).round() as usize;
    let mut log = FlightLog::started::<M>(&spec.label, spec.seed, ticks, settle_ticks, &node_times, spec.trajectory.duration());
    let mut x = vec![0.0; M::NX];
    let mut reference = vec![0.0; nodes * NREF];
    let mut thrusts = [0.0; NROTORS];
    let rates_at = M::STATE_GROUPS
        .iter()
        .find(|g| g.name == "w" && g.len == 3)
        .ok_or_else(|| format!("{}: no body-rate state group `w`", M::NAME))?
        .start;
    for i in 0..settle_ticks + ticks {
        let t = (i as f64 - settle_ticks as f64) * CONTROL_DT;
        estimator.estimate(sim.measurement(), &params, &mut x).map_err(|e| e.to_string())?;
        if spec.protocol.state_prediction {
            estimator.predict(&mut x, sim.measurement_time(), sim.time(), &nmpc.config().params).map_err(|e| e.to_string())?;
        }
        if let Some(observer) = &mut observer {
            let torque = observer.update(sim.measurement(), sim.measurement_time()).map_err(|e| e.to_string())?;
            nmpc.set_external_torque(torque).map_err(|e| e.to_string())?;
        }
        windows.window(t0 + t, &node_times, &mut reference);
        let out = nmpc.tick(&x, &reference, if i == 0 { 0.0 } else { CONTROL_DT }).map_err(|e| e.to_string())?;
        let [thrust, wx, wy, wz] = out.command;
        let raw_throttle = throttle_model.throttle(thrust.max(0.0));
        if let Err(violation) = check_command(&out.command, raw_throttle) {
            log.invariant_violations += 1;
            log.first_violation.get_or_insert_with(|| format!("tick {i} (t = {t:.2} s): {violation}"));
        }
        let throttle = raw_throttle.clamp(0.0, 1.0);
        if throttle != raw_throttle || !raw_throttle.is_finite() {
            log.throttle_clipped += 1;
        }
        let throttle = if throttle.is_finite() { throttle } else { 0.0 };
        sim.set_command(throttle, [wx, wy, wz]).map_err(|e| format!("tick {i}: {e}"))?;

        let (xs, us) = (nmpc.planned_states(), nmpc.planned_inputs());
        estimator.applied(sim.time(), &x, &us[..M::NU], nmpc.config().stage_params(0), CONTROL_DT).map_err(|e| e.to_string())?;
        let state = *sim.true_state();
        let here = spec.trajectory.sample(t0 + t);
        if i >= settle_ticks {
            for k in 0..nodes {
                let u = &us[k.min(nodes - 2) * M::NU..][..M::NU];
                M::rotor_thrusts(&xs[k * M::NX..(k + 1) * M::NX], u, nmpc.config().stage_params(k), &mut thrusts)
                    .map_err(|e| e.to_string())?;
                log.predicted_thrusts.extend_from_slice(&thrusts);
                log.predicted_rates.extend_from_slice(&xs[k * M::NX + rates_at..][..3]);
            }
            log.ticks.push(TickRecord {
                t,
                position: state.position,
                attitude: Vector4::new(state.attitude.w, state.attitude.i, state.attitude.j, state.attitude.k),
                velocity: state.velocity,
                body_rate: state.body_rate,
                reference_position: here.p,
                reference_velocity: here.v,
                command: out.command,
                throttle,
                rotor_thrusts: sim.rotor_thrusts(),
                motor_outputs: sim.motor_outputs(),
                status: out.status,
                iterations: out.iterations,
                timing: out.timing,
            });
        }
        if let Some(crash) = spec.crash.check(&state, &here.p) {
            log.crash = Some(crash);
            break;
        }
        sim.advance(CONTROL_DT).map_err(|e| format!("tick {i}: {e}"))?;
        progress(i + 1, settle_ticks + ticks);
    }
    log.stats = *nmpc.stats();
    log.open_loop_estimate_ticks = estimator.open_loop_ticks();
    log.predicted_estimate_ticks = estimator.predicted_ticks();
    Ok(log)
}

/// Hover at the reference's first position and heading, offset by the seeded perturbation.
fn initial_state(spec: &FlightSpec) -> Result<VehicleState, String> {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed ^ 0x5eed_0f_f1_1e);
    let position_noise = Normal::new(0.0, spec.perturbation.position_std_m).map_err(|e| format!("position_std_m: {e}"))?;
    let yaw_noise = Normal::new(0.0, spec.perturbation.yaw_std_rad).map_err(|e| format!("yaw_std_rad: {e}"))?;
    let start = spec.trajectory.sample(spec.trajectory.start_time());
    let offset = Vector3::from_fn(|_, _| position_noise.sample(&mut rng));
    let mut state = VehicleState::hover(spec.vehicle, start.p + offset, start.heading + yaw_noise.sample(&mut rng));
    if let Some(q) = start.q {
        let reference = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_noise.sample(&mut rng));
        state.attitude = yaw * reference;
    }
    Ok(state)
}
