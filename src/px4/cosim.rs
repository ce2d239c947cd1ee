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

use crate::controller::NmpcSettings;
use crate::experiment::{ControlLoop, FlightLog, FlightSpec, PlantTick, CONTROL_DT};
use crate::models::Model;
use crate::sim::VehicleState;

use super::config::SitlConfig;
use super::link::Link;
use super::messages::{incoming, outgoing};
use super::sim_endpoint::SimEndpoint;
use super::offboard::{OffboardBridge, Outgoing, Phase};
use super::recording::{Channel, Recorder};

/// The two links to a running PX4 SITL and an optional recording of them.
#[derive(Debug)]
pub struct Px4Links {
    /// The simulator link PX4 connected to (`tcpin:...:4560`).
    pub simulator: SimEndpoint,
    /// The offboard link (`udpin:...:14540`).
    pub offboard: Link,
    /// Records the traffic up to `record_until_s` of plant time: on the
    /// offboard link all the bridge sends and PX4's HEARTBEAT, COMMAND_ACK,
    /// STATUSTEXT and ODOMETRY (thinned to 20 Hz); on the simulator link
    /// everything for `record_simulator_s` after PX4 arms (250 Hz of sensors
    /// fill a file fast; armed, PX4 answers every sensor sample), the truth
    /// (HIL_STATE_QUATERNION) at 10 Hz otherwise.
    pub recorder: Option<Recorder<BufWriter<File>>>,
    /// Plant time after which nothing more is recorded on the offboard link (s).
    pub record_until_s: f64,
    /// Seconds after PX4 arms during which the simulator link is recorded in full.
    pub record_simulator_s: f64,
    /// A link-loss drill: this long after arming, the bridge's messages stop
    /// reaching PX4, and the run ends [`DRILL_TAIL_S`] later, PX4's own
    /// failsafe flying meanwhile.
    pub drop_link_after_s: Option<f64>,
}

/// How long a link-loss drill runs on after the link drops (s).
pub const DRILL_TAIL_S: f64 = 3.0;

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
    /// Age of PX4's state (EKF2's sample time to the tick) at every flying tick (s).
    pub state_ages_s: Vec<f64>,
}

/// Longest wall-time wait for PX4's state stream to catch up with the plant at a tick.
const FRESH_STATE_WAIT: std::time::Duration = std::time::Duration::from_millis(200);
/// Wall time without a message from PX4 after which its stream has sent all it
/// will send before the plant steps on (a waiting tick stops waiting).
const STREAM_QUIET: std::time::Duration = std::time::Duration::from_millis(20);
/// Plant time allowed from start until PX4 is armed in OFFBOARD (EKF2 needs
/// about 10 s of GPS before it sets its origin).
const ARMING_TIMEOUT_S: f64 = 90.0;

/// Flies `spec` through PX4 with an NMPC for `M` from `settings`.
pub fn fly_px4<M: Model>(spec: &FlightSpec, settings: &NmpcSettings, sitl: &SitlConfig, links: &mut Px4Links) -> Result<Px4Flight, String> {
    let vehicle = spec.vehicle;
    let mut control = ControlLoop::<M>::new(spec, settings)?;
    let start = spec.trajectory.sample(spec.trajectory.start_time());
    let pad = VehicleState::hover(vehicle, start.p, start.heading);
    let mut plant = super::SitlPlant::new(vehicle, sitl, pad, spec.seed)?;
    let mut bridge = OffboardBridge::new(sitl.offboard, VehicleState::hover_throttle(vehicle), start.p)?;
    let mut target = (1u8, 1u8);
    let mut state_ages_s = Vec::new();
    let mut next_tick_s = 0.0;
    let mut flying_ticks = 0usize;
    let mut armed_at_s = f64::NAN;
    let mut thinning = Thinning::default();
    let (mut phase, mut reported) = (bridge.phase(), 0);
    loop {
        let now_s = plant.time() + plant.imu_period();
        {
            let simulator_window = (armed_at_s, armed_at_s + links.record_simulator_s);
            let (recorder, thinning, until) = (&mut links.recorder, &mut thinning, (links.record_until_s, simulator_window));
            links.simulator.exchange(&mut plant, sitl, &mut |from_px4, header, message| {
                record(recorder, thinning, until.0, until.1, now_s, Channel::Simulator, from_px4, header, message)
            })?;
        }
        while let Some((header, message)) = links.offboard.poll()? {
            record(&mut links.recorder, &mut thinning, links.record_until_s, (f64::NAN, f64::NAN), now_s, Channel::Offboard, true, &header, &message)?;
            if header.component_id == 1 {
                target = (header.system_id as u8, header.component_id);
            }
            bridge.receive(now_s, &incoming(&message));
        }
        if now_s + 1e-9 < next_tick_s {
            continue;
        }
        next_tick_s += CONTROL_DT;
        // PX4's MAVLink thread streams on PX4's (the plant's) clock but is not
        // part of its lockstep: on a loaded machine it falls behind in wall
        // time. Wait for it so the tick reads the state PX4 has published by
        // now, as it would in real time, while it is still sending: once it
        // is quiet for STREAM_QUIET it has sent what it had for this step
        // (its sleeps run on PX4's clock, which waits for the plant), and the
        // tick takes the state it has, older, carried to now by the estimator.
        let fresh_after_s = now_s - 1.5 / sitl.offboard.state_rate_hz;
        let waiting_since = Instant::now();
        let mut last_message = Instant::now();
        while matches!(bridge.phase(), Phase::EnteringOffboard | Phase::Arming | Phase::Flying | Phase::Holding)
            && bridge.state().is_some_and(|s| (s.sample_us as f64) * 1e-6 < fresh_after_s)
            && waiting_since.elapsed() < FRESH_STATE_WAIT
            && last_message.elapsed() < STREAM_QUIET
        {
            if let Some((header, message)) = links.offboard.recv_timeout(std::time::Duration::from_millis(5))? {
                last_message = Instant::now();
                record(&mut links.recorder, &mut thinning, links.record_until_s, (f64::NAN, f64::NAN), now_s, Channel::Offboard, true, &header, &message)?;
                bridge.receive(now_s, &incoming(&message));
            }
        }
        let command = if bridge.phase() == Phase::Flying || bridge.phase() == Phase::Holding {
            if armed_at_s.is_nan() {
                armed_at_s = now_s;
            }
            let Some(state) = bridge.state().copied() else { return Err("flying without a state".into()) };
            let i = flying_ticks;
            let sample_s = state.sample_us as f64 * 1e-6;
            state_ages_s.push(now_s - sample_s);
            let command = control.command(i, &state.measurement(), sample_s, now_s)?;
            let truth = PlantTick { truth: *plant.state(), rotor_thrusts: plant.rotor_thrusts(), motor_outputs: links.simulator.motor_outputs() };
            if control.record(i, &command, &truth)?.is_some() {
                break;
            }
            flying_ticks += 1;
            if flying_ticks >= control.total_ticks() {
                break;
            }
            Some((command.throttle, command.rates))
        } else {
            None
        };
        // Lockstep: the plant, and PX4's clock with it, stand still while the
        // controller solves, so a solve costs no plant time and the bridge's
        // real-time deadline is not judged on this machine's wall clock (it
        // would count the machine's load against the slower tick; px4-offboard
        // judges it). The wall time of every solve stays in the flight log.
        let requests = bridge.tick(now_s, command, 0.0);
        if command.is_some() {
            control.applied(now_s, requests.iter().any(|r| matches!(r, Outgoing::Rates { .. })))?;
        }
        let dropped_at = links.drop_link_after_s.map(|after| armed_at_s + after);
        if dropped_at.is_some_and(|at| now_s >= at + DRILL_TAIL_S) {
            break;
        }
        if dropped_at.is_some_and(|at| now_s >= at) {
            continue;
        }
        let time_boot_ms = (now_s * 1e3) as u32;
        for request in &requests {
            let message = outgoing(request, target, time_boot_ms);
            let header = links.offboard.send(&message)?;
            record(&mut links.recorder, &mut thinning, links.record_until_s, (f64::NAN, f64::NAN), now_s, Channel::Offboard, false, &header, &message)?;
        }
        if bridge.phase() != phase || bridge.events().len() > reported {
            phase = bridge.phase();
            for (t, event) in &bridge.events()[reported..] {
                eprintln!("px4-fly: {t:.2} s: {event}");
            }
            reported = bridge.events().len();
            eprintln!("px4-fly: {now_s:.2} s: bridge {phase:?}");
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
    if let Some(recorder) = &mut links.recorder {
        recorder.flush()?;
    }
    Ok(Px4Flight { log: control.finish(), events: bridge.events().to_vec(), armed_at_s, missed_ticks: bridge.missed_ticks(), state_ages_s })
}

/// What of the traffic goes into a recording (see [`Px4Links::recorder`]):
/// ODOMETRY and the truth (HIL_STATE_QUATERNION) thinned to 20 Hz and 10 Hz
/// outside the simulator link's full window, to keep recordings small.
#[derive(Debug, Default)]
struct Thinning {
    last_odometry_s: f64,
    last_truth_s: f64,
}

#[allow(clippy::too_many_arguments)]
fn record(
    recorder: &mut Option<Recorder<BufWriter<File>>>,
    thinning: &mut Thinning,
    until_s: f64,
    simulator_window: (f64, f64),
    now_s: f64,
    channel: Channel,
    from_px4: bool,
    header: &MavHeader,
    message: &MavMessage,
) -> Result<(), String> {
    let Some(recorder) = recorder else { return Ok(()) };
    let kept = match (channel, message) {
        (Channel::Simulator, _) if simulator_window.0 <= now_s && now_s <= simulator_window.1 => true,
        (Channel::Simulator, MavMessage::HIL_STATE_QUATERNION(_)) if now_s <= until_s && now_s - thinning.last_truth_s >= 0.1 - 1e-9 => {
            thinning.last_truth_s = now_s;
            true
        }
        (Channel::Simulator, _) => false,
        (Channel::Offboard, _) if now_s > until_s => false,
        (Channel::Offboard, _) if !from_px4 => true,
        (Channel::Offboard, MavMessage::ODOMETRY(_)) if now_s - thinning.last_odometry_s >= 0.05 - 1e-9 => {
            thinning.last_odometry_s = now_s;
            true
        }
        (Channel::Offboard, MavMessage::HEARTBEAT(_) | MavMessage::COMMAND_ACK(_) | MavMessage::STATUSTEXT(_)) => true,
        (Channel::Offboard, _) => false,
    };
    if kept {
        recorder.record((now_s * 1e6).round() as u64, channel, from_px4, header, message)
    } else {
        Ok(())
    }
}
