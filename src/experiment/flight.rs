//! One closed-loop flight: an NMPC for model `M` tracking a reference
//! trajectory in the simulator, at 100 Hz, with seeded noise and initial
//! perturbation.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::controller::{NmpcSettings, DEFAULT_TORQUE_TIME_CONSTANT_S};
use crate::models::Model;
use crate::sim::{Faults, Simulator, VehicleConfig, VehicleState};
use crate::traj::Trajectory;

use super::control_loop::{ControlLoop, PlantTick};
use super::crash::CrashLimits;
use super::log::FlightLog;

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
    /// Whether the reference governor absorbs half of each infeasible
    /// stretch's deficit ahead of it instead of lagging it all after
    /// ([`FeasibleReference::anticipating`]; default on).
    pub reference_anticipation: bool,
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
            reference_anticipation: true,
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
        if self.reference_max_tilt_rad.is_some() {
            if self.reference_anticipation {
                write!(f, ", half of each infeasible stretch's lag taken ahead of it")?;
            } else {
                write!(f, ", lagging each infeasible stretch after it")?;
            }
        }
        match self.reference_drag {
            ReferenceDrag::Model => write!(f, "; reference attitude and thrust by flatness with the controller's model drag"),
            ReferenceDrag::VehicleBody => write!(f, "; reference attitude and thrust by flatness with the vehicle's body drag"),
        }
    }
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
    let mut control = ControlLoop::<M>::new(spec, settings)?;
    let mut sim = Simulator::with_faults(spec.vehicle, &spec.faults.delayed(spec.protocol.settle_s), spec.seed, initial_state(spec)?)
        .map_err(|e| e.to_string())?;
    let total = control.total_ticks();
    for i in 0..total {
        let command = control.command(i, sim.measurement(), sim.measurement_time(), sim.time())?;
        sim.set_command(command.throttle, command.rates).map_err(|e| format!("tick {i}: {e}"))?;
        control.applied(sim.time(), true)?;
        let plant = PlantTick { truth: *sim.true_state(), rotor_thrusts: sim.rotor_thrusts(), motor_outputs: sim.motor_outputs() };
        if control.record(i, &command, &plant)?.is_some() {
            break;
        }
        sim.advance(CONTROL_DT).map_err(|e| format!("tick {i}: {e}"))?;
        progress(i + 1, total);
    }
    Ok(control.finish())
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
