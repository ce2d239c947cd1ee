//! `px4-fly`'s flight: our plant as PX4 SITL's simulator and the offboard
//! bridge flying PX4 with an NMPC, in one lockstep loop on the plant's clock.
//!
//! Each IMU period the plant steps and sends HIL_SENSOR (HIL_GPS when due,
//! HIL_STATE_QUATERNION), then waits for PX4's HIL_ACTUATOR_CONTROLS: PX4's
//! clock is the plant's. The offboard link is drained after every step; at
//! each 100 Hz tick (the first IMU step at or after it: IMU periods of 4 ms do
//! not divide 10 ms) the estimator reads PX4's ODOMETRY (EKF2's estimate,
//! carried to now through the model with the inputs applied since its
//! sample time), the NMPC solves, and the bridge streams its command through
//! PX4's rate controller and mixer. The protocol is the study's: the
//! controller takes over on PX4's pad at the reference's start, hovers
//! `settle_s`, then tracks the reference; the flight is scored on the true
//! plant state, as in the study.

use std::fs::File;
use std::io::BufWriter;
use std::time::Instant;

use mavlink::dialects::common::MavMessage;
use mavlink::MavHeader;
use nalgebra::{Vector3, Vector4};

use crate::controller::{Nmpc, NmpcSettings, TorqueObserver};
use crate::experiment::{Estimator, FeasibleReference, FlightLog, FlightSpec, TickRecord, CONTROL_DT};
use crate::models::{Model, NREF};
use crate::sim::{ThrottleModel, VehicleState};
use crate::traj::FlatnessParams;

use super::config::SitlConfig;
use super::link::Link;
use super::messages::{incoming, outgoing};
use super::sim_endpoint::SimEndpoint;
use super::offboard::{OffboardBridge, Phase};
use super::recording::{Channel, Recorder};

/// The two links to a running PX4 SITL and an optional recording of them.
#[derive(Debug)]
pub struct Px4Links {
    /// The simulator link PX4 connected to (`tcpin:...:4560`).
    pub simulator: SimEndpoint,
    /// The offboard link (`udpin:...:14540`).
    pub offboard: Link,
    /// Records the traffic up to `record_until_s` of plant time.
    pub recorder: Option<Recorder<BufWriter<File>>>,
    /// Plant time after which nothing more is recorded (s).
    pub record_until_s: f64,
}

/// What a flight through PX4 gives.
#[derive(Debug)]
pub struct Px4Flight {
    /// The study's flight log (true plant state).
    pub log: FlightLog,
    /// The bridge's failures and fallbacks, with their plant times (s).
    pub events: Vec<(f64, String)>,
    /// Plant time at which PX4 reported armed in OFFBOARD (s).
    pub armed_at_s: f64,
    /// Ticks the bridge missed.
    pub missed_ticks: u64,
}

/// Plant time allowed from start until PX4 is armed in OFFBOARD (EKF2 needs
/// about 10 s of GPS before it sets its origin).
const ARMING_TIMEOUT_S: f64 = 90.0;

/// Flies `spec` through PX4 with an NMPC for `M` from `settings`.
pub fn fly_px4<M: Model>(spec: &FlightSpec, settings: &NmpcSettings, sitl: &SitlConfig, links: &mut Px4Links) -> Result<Px4Flight, String> {
    let vehicle = spec.vehicle;
    let mut nmpc = Nmpc::<M>::new(settings).map_err(|e| format!("{}: controller settings: {e}", M::NAME))?;
    let params = nmpc.config().params.clone();
    let node_times = settings.grid().node_times().to_vec();
    let nodes = node_times.len();
    let flatness = FlatnessParams::new(vehicle.body.mass_kg)
        .and_then(|f| f.with_drag(Vector3::from(vehicle.body.drag_n_s_m)))
        .and_then(|f| match spec.protocol.reference_max_tilt_rad {
            Some(tilt) => f.with_max_tilt(tilt),
            None => Ok(f),
        })
        .map_err(|e| format!("flatness parameters: {e}"))?;
    let windows = FeasibleReference::new(spec.trajectory, flatness);
    let throttle_model = ThrottleModel::new(vehicle);
    let t0 = spec.trajectory.start_time();
    let start = spec.trajectory.sample(t0);
    let pad = VehicleState::hover(vehicle, start.p, start.heading);
    let mut plant = super::SitlPlant::new(vehicle, sitl, pad, spec.seed)?;
    let mut bridge = OffboardBridge::new(sitl.offboard, VehicleState::hover_throttle(vehicle), start.p)?;
    let mut estimator = Estimator::<M>::default();
    let mut observer = match spec.protocol.torque_observer_s {
        Some(tc) => Some(TorqueObserver::new::<M>(&params, tc).map_err(|e| format!("{}: {e}", M::NAME))?),
        None => None,
    };
    let settle_ticks = (spec.protocol.settle_s / CONTROL_DT).round() as usize;
    let ticks = (spec.trajectory.duration() / CONTROL_DT).round() as usize;
    let mut log = FlightLog {
        controller: M::NAME.to_string(),
        trajectory: spec.label.clone(),
        seed: spec.seed,
        ticks: Vec::with_capacity(ticks),
        settle_ticks: settle_ticks as u64,
        node_times: node_times.clone(),
        predicted_thrusts: Vec::new(),
        predicted_rates: Vec::new(),
        crash: None,
        stats: Default::default(),
        throttle_clipped: 0,
        open_loop_estimate_ticks: 0,
        predicted_estimate_ticks: 0,
        invariant_violations: 0,
        first_violation: None,
        reference_duration: spec.trajectory.duration(),
    };
    let mut x = vec![0.0; M::NX];
    let mut reference = vec![0.0; nodes * NREF];
    let mut target = (1u8, 1u8);
    let mut next_tick_s = 0.0;
    let mut flying_ticks = 0usize;
    let mut armed_at_s = f64::NAN;
    loop {
        let now_s = plant.time() + plant.imu_period();
        {
            let (recorder, until) = (&mut links.recorder, links.record_until_s);
            links.simulator.exchange(&mut plant, sitl, &mut |from_px4, header, message| record(recorder, until, now_s, Channel::Simulator, from_px4, header, message))?;
        }
        while let Some((header, message)) = links.offboard.poll()? {
            record(&mut links.recorder, links.record_until_s, now_s, Channel::Offboard, true, &header, &message)?;
            if header.component_id == 1 {
                target = (header.system_id as u8, header.component_id);
            }
            bridge.receive(now_s, &incoming(&message));
        }
        if now_s + 1e-9 < next_tick_s {
            continue;
        }
        next_tick_s += CONTROL_DT;
        let command = if bridge.phase() == Phase::Flying || bridge.phase() == Phase::Holding {
            if armed_at_s.is_nan() {
                armed_at_s = now_s;
            }
            let Some(state) = bridge.state().copied() else { return Err("flying without a state".into()) };
            let measurement = state.measurement();
            estimator.estimate(&measurement, &params, &mut x).map_err(|e| e.to_string())?;
            let sample_s = state.sample_us as f64 * 1e-6;
            if spec.protocol.state_prediction {
                estimator.predict(&mut x, sample_s, now_s, &params).map_err(|e| e.to_string())?;
            }
            if let Some(observer) = &mut observer {
                let torque = observer.update(&measurement, sample_s).map_err(|e| e.to_string())?;
                nmpc.set_external_torque(torque).map_err(|e| e.to_string())?;
            }
            let i = flying_ticks;
            let t = (i as f64 - settle_ticks as f64) * CONTROL_DT;
            windows.window(t0 + t.max(0.0), &node_times, &mut reference);
            let started = Instant::now();
            let out = nmpc.tick(&x, &reference, if i == 0 { 0.0 } else { CONTROL_DT }).map_err(|e| e.to_string())?;
            let solve_s = started.elapsed().as_secs_f64();
            let [thrust, wx, wy, wz] = out.command;
            let raw_throttle = throttle_model.throttle(thrust.max(0.0));
            let throttle = if raw_throttle.is_finite() { raw_throttle.clamp(0.0, 1.0) } else { 0.0 };
            log.throttle_clipped += u64::from(throttle != raw_throttle);
            let us = nmpc.planned_inputs();
            estimator.applied(now_s, &x, &us[..M::NU], nmpc.config().stage_params(0), CONTROL_DT).map_err(|e| e.to_string())?;
            let truth = *plant.state();
            let here = spec.trajectory.sample(t0 + t.max(0.0));
            if i >= settle_ticks {
                log.ticks.push(TickRecord {
                    t,
                    position: truth.position,
                    attitude: Vector4::new(truth.attitude.w, truth.attitude.i, truth.attitude.j, truth.attitude.k),
                    velocity: truth.velocity,
                    body_rate: truth.body_rate,
                    reference_position: here.p,
                    reference_velocity: here.v,
                    command: out.command,
                    throttle,
                    rotor_thrusts: plant.rotor_thrusts(),
                    motor_outputs: links.simulator.motor_outputs(),
                    status: out.status,
                    iterations: out.iterations,
                    timing: out.timing,
                });
            }
            if let Some(crash) = spec.crash.check(&truth, &here.p) {
                log.crash = Some(crash);
                break;
            }
            flying_ticks += 1;
            if flying_ticks >= settle_ticks + ticks {
                break;
            }
            Some(((throttle, [wx, wy, wz]), solve_s))
        } else {
            None
        };
        let requests = bridge.tick(now_s, command.map(|(c, _)| c), command.map_or(0.0, |(_, s)| s));
        let time_boot_ms = (now_s * 1e3) as u32;
        for request in &requests {
            let message = outgoing(request, target, time_boot_ms);
            let header = links.offboard.send(&message)?;
            record(&mut links.recorder, links.record_until_s, now_s, Channel::Offboard, false, &header, &message)?;
        }
        match bridge.phase() {
            Phase::Stopped | Phase::Landing => break,
            _ if armed_at_s.is_nan() && now_s > ARMING_TIMEOUT_S => {
                let events: Vec<String> = bridge.events().iter().map(|(t, e)| format!("{t:.2} s: {e}")).collect();
                return Err(format!("PX4 not armed in OFFBOARD after {ARMING_TIMEOUT_S} s of plant time (bridge {:?}; {})", bridge.phase(), events.join("; ")));
            }
            _ => {}
        }
    }
    log.stats = *nmpc.stats();
    log.open_loop_estimate_ticks = estimator.open_loop_ticks();
    log.predicted_estimate_ticks = estimator.predicted_ticks();
    if let Some(recorder) = &mut links.recorder {
        recorder.flush()?;
    }
    Ok(Px4Flight { log, events: bridge.events().to_vec(), armed_at_s, missed_ticks: bridge.missed_ticks() })
}

fn record(
    recorder: &mut Option<Recorder<BufWriter<File>>>,
    until_s: f64,
    now_s: f64,
    channel: Channel,
    from_px4: bool,
    header: &MavHeader,
    message: &MavMessage,
) -> Result<(), String> {
    match recorder {
        Some(recorder) if now_s <= until_s => recorder.record((now_s * 1e6).round() as u64, channel, from_px4, header, message),
        _ => Ok(()),
    }
}
