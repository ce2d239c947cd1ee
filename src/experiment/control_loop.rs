//! The controller's side of a flight, one 100 Hz tick at a time, shared by
//! the simulator's flight loop ([`super::flight`]) and PX4's lockstep loop
//! (`px4::cosim`): the estimate from the measurement (carried to now through
//! the model), the torque observer, the reference window, the RTI tick, the
//! thrust curve, the command invariants, and the flight log of what the
//! plant did. The loops differ only in where the measurement comes from and
//! where the command goes.

use std::time::Instant;

use nalgebra::{Vector3, Vector4};

use crate::controller::{Nmpc, NmpcSettings, TickOutput, TorqueObserver};
use crate::models::{Model, NCMD, NMEAS, NREF, NROTORS};
use crate::sim::{ThrottleModel, VehicleState};
use crate::traj::{FlatnessParams, TrajError};

use super::crash::Crash;
use super::estimator::Estimator;
use super::feasible_reference::FeasibleReference;
use super::flight::{FlightSpec, ReferenceDrag, CONTROL_DT};
use super::invariants::check_command;
use super::log::{FlightLog, TickRecord};
use super::vehicle_layout::{check_vehicle_layout, vehicle_command};

/// What one tick commands.
#[derive(Debug, Clone, Copy)]
pub struct TickCommand {
    /// The controller's output (its command: collective thrust (N) and body rates (rad/s)).
    pub out: TickOutput<[f64; NCMD]>,
    /// The throttle the thrust curve gives for the collective, clamped to [0, 1], finite.
    pub throttle: f64,
    /// Body rates commanded (rad/s, FLU).
    pub rates: [f64; 3],
    /// Wall time of the RTI tick (s).
    pub solve_s: f64,
}

/// The plant's side of a tick, for the log: its true state and actuators.
#[derive(Debug, Clone, Copy)]
pub struct PlantTick {
    /// The true state at the tick.
    pub truth: VehicleState,
    /// True rotor thrusts (N).
    pub rotor_thrusts: Vector4<f64>,
    /// Motor outputs the low-level controller commanded.
    pub motor_outputs: [f64; NROTORS],
}

/// The controller for one flight of `spec`, and its log.
pub struct ControlLoop<'a, M: Model> {
    spec: &'a FlightSpec<'a>,
    nmpc: Nmpc<M>,
    /// The configuration's parameters as built (the estimate's).
    params: Vec<f64>,
    estimator: Estimator<M>,
    observer: Option<TorqueObserver>,
    windows: FeasibleReference<'a>,
    throttle_model: ThrottleModel,
    node_times: Vec<f64>,
    x: Vec<f64>,
    /// The input of the last command that reached the vehicle (NU; empty before the first).
    last_sent: Vec<f64>,
    reference: Vec<f64>,
    thrusts: [f64; NROTORS],
    rates_at: usize,
    t0: f64,
    settle_ticks: usize,
    ticks: usize,
    log: FlightLog,
}

impl<'a, M: Model> ControlLoop<'a, M> {
    /// The controller for `spec` from `settings`; `Err` for a setup that cannot fly.
    /// A model whose layout is not the quadrotor layers' ([`check_vehicle_layout`]) is refused.
    pub fn new(spec: &'a FlightSpec<'a>, settings: &NmpcSettings) -> Result<Self, String> {
        check_vehicle_layout::<M>()?;
        let settle_s = spec.protocol.settle_s;
        if !(settle_s.is_finite() && (0.0..=60.0).contains(&settle_s)) {
            return Err(format!("settle_s: found {settle_s}, expected a time in [0, 60] s"));
        }
        let nmpc = Nmpc::<M>::new(settings).map_err(|e| format!("{}: controller settings: {e}", M::NAME))?;
        let params = nmpc.config().params.clone();
        let node_times = settings.grid().node_times().to_vec();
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
        let observer = match spec.protocol.torque_observer_s {
            Some(tc) => Some(TorqueObserver::new::<M>(&params, tc).map_err(|e| format!("{}: {e}", M::NAME))?),
            None => None,
        };
        let ticks = (spec.trajectory.duration() / CONTROL_DT).round() as usize;
        let settle_ticks = (settle_s / CONTROL_DT).round() as usize;
        let log = FlightLog::started::<M>(&spec.label, spec.seed, ticks, settle_ticks, &node_times, spec.trajectory.duration());
        let rates_at = M::STATE_GROUPS
            .iter()
            .find(|g| g.name == "w" && g.len == 3)
            .ok_or_else(|| format!("{}: no body-rate state group `w`", M::NAME))?
            .start;
        Ok(Self {
            spec,
            nmpc,
            params,
            estimator: Estimator::<M>::default(),
            observer,
            windows: if spec.protocol.reference_anticipation {
                FeasibleReference::anticipating(spec.trajectory, flatness)
            } else {
                FeasibleReference::new(spec.trajectory, flatness)
            },
            throttle_model: ThrottleModel::new(spec.vehicle),
            reference: vec![0.0; node_times.len() * NREF],
            node_times,
            x: vec![0.0; M::NX],
            last_sent: Vec::with_capacity(M::NU),
            thrusts: [0.0; NROTORS],
            rates_at,
            t0: spec.trajectory.start_time(),
            settle_ticks,
            ticks,
            log,
        })
    }

    /// Ticks in the flight: the hover before the trajectory, then the trajectory.
    pub fn total_ticks(&self) -> usize {
        self.settle_ticks + self.ticks
    }

    /// Trajectory time of tick `i` (s from the reference's start; negative in the hover).
    pub fn tick_time(&self, i: usize) -> f64 {
        (i as f64 - self.settle_ticks as f64) * CONTROL_DT
    }

    /// Tick `i` at plant time `now_s` on `measurement`, sampled at `sample_s`:
    /// the estimate, the observer, the reference window, the RTI tick and the
    /// throttle; the command's invariants and throttle clipping go into the log.
    /// [`ControlLoop::applied`] must follow, once the command was or was not sent.
    pub fn command(&mut self, i: usize, measurement: &[f64; NMEAS], sample_s: f64, now_s: f64) -> Result<TickCommand, String> {
        let t = self.tick_time(i);
        self.estimator.estimate(measurement, &self.params, &mut self.x).map_err(|e| e.to_string())?;
        if self.spec.protocol.state_prediction {
            self.estimator.predict(&mut self.x, sample_s, now_s, &self.nmpc.config().params).map_err(|e| e.to_string())?;
        }
        if let Some(observer) = &mut self.observer {
            let torque = observer.update(measurement, sample_s).map_err(|e| e.to_string())?;
            self.nmpc.set_external_torque(torque).map_err(|e| e.to_string())?;
        }
        self.windows.window(self.t0 + t, &self.node_times, &mut self.reference);
        let started = Instant::now();
        let tick = self.nmpc.tick(&self.x, &self.reference, if i == 0 { 0.0 } else { CONTROL_DT }).map_err(|e| e.to_string())?;
        let solve_s = started.elapsed().as_secs_f64();
        let out = TickOutput { command: vehicle_command(tick.command.as_ref())?, status: tick.status, iterations: tick.iterations, timing: tick.timing };
        let [thrust, wx, wy, wz] = out.command;
        let raw_throttle = self.throttle_model.throttle(thrust.max(0.0));
        if let Err(violation) = check_command(&out.command, raw_throttle) {
            self.log.invariant_violations += 1;
            self.log.first_violation.get_or_insert_with(|| format!("tick {i} (t = {t:.2} s): {violation}"));
        }
        let throttle = raw_throttle.clamp(0.0, 1.0);
        if throttle != raw_throttle || !raw_throttle.is_finite() {
            self.log.throttle_clipped += 1;
        }
        let throttle = if throttle.is_finite() { throttle } else { 0.0 };
        Ok(TickCommand { out, throttle, rates: [wx, wy, wz], solve_s })
    }

    /// Tells the estimator what the last [`ControlLoop::command`] (at `now_s`)
    /// left applied: its own input when `sent`; when the tick's command never
    /// reached the vehicle (a missed deadline: PX4 keeps its last setpoint),
    /// the last input that was sent, so that the open-loop estimates of the
    /// low-level states follow what the vehicle flies.
    pub fn applied(&mut self, now_s: f64, sent: bool) -> Result<(), String> {
        let planned = &self.nmpc.planned_inputs()[..M::NU];
        if sent || self.last_sent.is_empty() {
            self.last_sent.clear();
            self.last_sent.extend_from_slice(planned);
        }
        self.estimator
            .applied(now_s, &self.x, &self.last_sent, self.nmpc.config().stage_params(0), CONTROL_DT)
            .map_err(|e| e.to_string())
    }

    /// Logs tick `i` (from the trajectory's start on: the plan's rotor thrusts
    /// and rates, the plant's truth against the reference) and checks the
    /// crash limits; `Some` when the vehicle crashed (the flight ends).
    pub fn record(&mut self, i: usize, command: &TickCommand, plant: &PlantTick) -> Result<Option<Crash>, String> {
        let t = self.tick_time(i);
        let here = self.spec.trajectory.sample(self.t0 + t);
        if i >= self.settle_ticks {
            let (xs, us) = (self.nmpc.planned_states(), self.nmpc.planned_inputs());
            let nodes = self.node_times.len();
            for k in 0..nodes {
                let u = &us[k.min(nodes - 2) * M::NU..][..M::NU];
                M::rotor_thrusts(&xs[k * M::NX..(k + 1) * M::NX], u, self.nmpc.config().stage_params(k), &mut self.thrusts)
                    .map_err(|e| e.to_string())?;
                self.log.predicted_thrusts.extend_from_slice(&self.thrusts);
                self.log.predicted_rates.extend_from_slice(&xs[k * M::NX + self.rates_at..][..3]);
            }
            let truth = &plant.truth;
            let out = &command.out;
            self.log.ticks.push(TickRecord {
                t,
                position: truth.position,
                attitude: Vector4::new(truth.attitude.w, truth.attitude.i, truth.attitude.j, truth.attitude.k),
                velocity: truth.velocity,
                body_rate: truth.body_rate,
                reference_position: here.p,
                reference_velocity: here.v,
                command: out.command,
                throttle: command.throttle,
                rotor_thrusts: plant.rotor_thrusts,
                motor_outputs: plant.motor_outputs,
                status: out.status,
                iterations: out.iterations,
                timing: out.timing,
            });
        }
        let crash = self.spec.crash.check(&plant.truth, &here.p);
        if let Some(crash) = &crash {
            self.log.crash = Some(crash.clone());
        }
        Ok(crash)
    }

    /// The flight's log, with the controller's and estimator's statistics.
    pub fn finish(mut self) -> FlightLog {
        self.log.stats = *self.nmpc.stats();
        self.log.open_loop_estimate_ticks = self.estimator.open_loop_ticks();
        self.log.predicted_estimate_ticks = self.estimator.predicted_ticks();
        self.log
    }
}

/// The model's linear body drag `drag_x, drag_y, drag_z` in `params` (N s/m,
/// `M::RIGID_BODY_PARAMS`):
/// the drag the reference's flatness uses, so that the thrust and attitude
/// the reference asks for are the ones the controller's model predicts the
/// reference's accelerations need.
fn model_drag<M: Model>(params: &[f64]) -> Result<Vector3<f64>, TrajError> {
    let body = M::RIGID_BODY_PARAMS.map_err(|missing| TrajError::invalid("drag", format!("{missing}, expected its linear drag `drag_x`, `drag_y`, `drag_z`")))?;
    Ok(Vector3::from(body.drag.map(|i| params[i])))
}
