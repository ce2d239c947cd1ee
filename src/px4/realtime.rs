//! The offboard bridge on a real link, in wall-clock time: the loop of
//! `lolnmpc px4-offboard`. Every 10 ms of wall time it reads what PX4 sent,
//! runs the bridge ([`super::offboard`]: setpoint stream, OFFBOARD, arming,
//! the deadline, hold-then-land, link loss, refusals) and, flying, the
//! controller's tick ([`ControlLoop::command`]) on PX4's latest state, and
//! sends what the bridge asks for. PX4's state is taken as sampled when it
//! arrived (our clock; PX4's own clock is not ours), and carried to now
//! through the model like every state sample of the study.
//!
//! At the trajectory's end the bridge holds, then commands PX4 to land. The
//! loop ends when the bridge stops (a refusal, a lost link, PX4 leaving
//! OFFBOARD or disarming) or has commanded the landing.

use std::time::{Duration, Instant};

use crate::controller::NmpcSettings;
use crate::experiment::{ControlLoop, FlightSpec, CONTROL_DT};
use crate::models::Model;
use crate::sim::VehicleState;

use super::config::OffboardConfig;
use super::link::Link;
use super::messages::{incoming, outgoing};
use super::offboard::{OffboardBridge, Outgoing, Phase};

/// What a real-time offboard run did.
#[derive(Debug)]
pub struct RealTimeRun {
    /// The bridge's failures and fallbacks, with their times (s since the start).
    pub events: Vec<(f64, String)>,
    /// Where the bridge ended.
    pub phase: Phase,
    /// Controller ticks flown.
    pub ticks_flown: usize,
    /// Ticks the bridge missed.
    pub missed_ticks: u64,
    /// Whether the whole trajectory was flown.
    pub completed: bool,
}

/// How a real-time run is set up.
#[derive(Debug, Clone, Copy)]
pub struct RealTimeOptions {
    /// The bridge's timings.
    pub offboard: OffboardConfig,
    /// Whether the bridge may arm the vehicle (`--arm`); without it the run
    /// stops after the link, the state and the setpoint stream are checked.
    pub arm: bool,
    /// Wall time allowed from the start until the vehicle is flying (s).
    pub flying_within_s: f64,
}

/// Flies `spec`'s reference on PX4 at the other end of `link`, in wall-clock
/// time, with an NMPC for `M` from `settings`.
pub fn fly_realtime<M: Model>(spec: &FlightSpec, settings: &NmpcSettings, options: RealTimeOptions, link: &mut Link) -> Result<RealTimeRun, String> {
    let mut control = ControlLoop::<M>::new(spec, settings)?;
    let start = spec.trajectory.sample(spec.trajectory.start_time());
    let mut bridge = OffboardBridge::new(options.offboard, VehicleState::hover_throttle(spec.vehicle), start.p)?;
    if !options.arm {
        bridge = bridge.without_arming();
    }
    let clock = Instant::now();
    let now = || clock.elapsed().as_secs_f64();
    let mut target = (1u8, 1u8);
    let mut next_tick_s = 0.0;
    let mut ticks_flown = 0usize;
    let mut completed = false;
    let mut reported = 0;
    loop {
        loop {
            let wait = next_tick_s - now();
            if wait <= 0.0 {
                break;
            }
            if let Some((header, message)) = link.recv_timeout(Duration::from_secs_f64(wait.min(0.002)))? {
                if header.component_id == 1 {
                    target = (header.system_id as u8, header.component_id);
                }
                bridge.receive(now(), &incoming(&message));
            }
        }
        let now_s = now();
        // A tick that starts a whole period late is dropped, not run twice.
        next_tick_s = if now_s - next_tick_s > CONTROL_DT { now_s + CONTROL_DT } else { next_tick_s + CONTROL_DT };
        let mut solve_s = 0.0;
        let command = match (bridge.phase(), bridge.state().copied()) {
            (Phase::Flying, Some(state)) if ticks_flown < control.total_ticks() => {
                match control.command(ticks_flown, &state.measurement(), state.received_s, now_s) {
                    Ok(command) => {
                        ticks_flown += 1;
                        solve_s = command.solve_s;
                        Some((command.throttle, command.rates))
                    }
                    Err(error) => {
                        bridge.end(now_s, format!("the controller failed: {error}"));
                        None
                    }
                }
            }
            (Phase::Flying, _) if ticks_flown >= control.total_ticks() => {
                completed = true;
                bridge.end(now_s, "the trajectory is flown".to_string());
                None
            }
            _ => None,
        };
        let requests = bridge.tick(now_s, command, solve_s);
        if command.is_some() {
            control.applied(now_s, requests.iter().any(|r| matches!(r, Outgoing::Rates { .. })))?;
        }
        let time_boot_ms = (now_s * 1e3) as u32;
        for request in &requests {
            link.send(&outgoing(request, target, time_boot_ms))?;
        }
        for (t, event) in &bridge.events()[reported..] {
            eprintln!("px4-offboard: {t:.2} s: {event}");
        }
        reported = bridge.events().len();
        match bridge.phase() {
            Phase::Stopped | Phase::Landing => break,
            Phase::Flying | Phase::Holding => {}
            phase if now_s > options.flying_within_s => {
                return Err(format!("not flying after {} s (bridge {phase:?}; events: {})", options.flying_within_s, joined(bridge.events())));
            }
            _ => {}
        }
    }
    Ok(RealTimeRun { events: bridge.events().to_vec(), phase: bridge.phase(), ticks_flown, missed_ticks: bridge.missed_ticks(), completed })
}

fn joined(events: &[(f64, String)]) -> String {
    if events.is_empty() {
        return "none".into();
    }
    events.iter().map(|(t, e)| format!("{t:.2} s: {e}")).collect::<Vec<_>>().join("; ")
}
