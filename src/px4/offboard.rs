//! The offboard bridge's logic, free of any transport: what PX4 said
//! ([`Incoming`]) and the controller's command each tick go in, what to send
//! PX4 ([`Outgoing`]) comes out, on the caller's clock (wall time on a real
//! link, plant time in lockstep).
//!
//! The sequence PX4 v1.13 requires: a heartbeat from a PX4 quadrotor and a
//! finite state, then a stream of setpoints, then OFFBOARD mode, then arming;
//! then a body-rate + normalised-thrust setpoint every tick. Failures and the
//! fallback:
//! - a tick whose command is missing or came past the deadline is missed
//!   (nothing is sent, PX4 keeps the last setpoint); `missed_ticks_to_hold`
//!   in a row, a stale state or a non-finite one, switch to **hold**: a level
//!   attitude at the current heading with the hover throttle, for `hold_s`,
//!   then a command to **land** (PX4's own land mode);
//! - silence from PX4 for `link_timeout_s` is a lost link: the bridge stops
//!   (PX4's own offboard-loss failsafe, COM_OBL_ACT, flies the vehicle);
//! - it refuses to arm an unknown vehicle (not a PX4 quadrotor) or on a
//!   non-finite state.
//!
//! Every failure is recorded with its cause in [`OffboardBridge::events`].

use nalgebra::{UnitQuaternion, Vector3};

use super::config::OffboardConfig;
use super::px4_state::{Odometry, Px4State};

/// PX4's custom main mode OFFBOARD, in the high half-word's low byte of `custom_mode`.
pub const PX4_MAIN_MODE_OFFBOARD: u32 = 6;

/// What the bridge understood of a message from PX4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Incoming {
    /// HEARTBEAT.
    Heartbeat {
        /// MAV_AUTOPILOT_PX4.
        px4: bool,
        /// MAV_TYPE_QUADROTOR.
        quadrotor: bool,
        /// The MAV_TYPE number, for messages.
        mav_type: u32,
        /// MAV_MODE_FLAG_SAFETY_ARMED.
        armed: bool,
        /// PX4's custom mode.
        custom_mode: u32,
    },
    /// ODOMETRY (EKF2's estimate).
    Odometry(Odometry),
    /// COMMAND_ACK: the command and whether it was accepted.
    CommandAck {
        /// MAV_CMD number.
        command: u32,
        /// MAV_RESULT_ACCEPTED.
        accepted: bool,
        /// MAV_RESULT number.
        result: u32,
    },
    /// Anything else: it still shows the link is up.
    Other,
}

/// What the bridge asks to send.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outgoing {
    /// Our heartbeat (an onboard controller), once a second.
    Heartbeat,
    /// SET_MESSAGE_INTERVAL for ODOMETRY at this rate (Hz).
    OdometryRate(f64),
    /// DO_SET_MODE to OFFBOARD.
    EnterOffboard,
    /// COMPONENT_ARM_DISARM, arm.
    Arm,
    /// NAV_LAND.
    Land,
    /// SET_ATTITUDE_TARGET with body rates (FRD, rad/s) and normalised thrust, attitude ignored.
    Rates {
        /// Body rates, FRD (rad/s).
        rates_frd: [f32; 3],
        /// Collective thrust in [0, 1].
        thrust: f32,
    },
    /// SET_ATTITUDE_TARGET with an attitude (body FRD to NED, `[w, x, y, z]`) and thrust, rates ignored.
    Attitude {
        /// Attitude quaternion.
        q_ned_frd: [f32; 4],
        /// Collective thrust in [0, 1].
        thrust: f32,
    },
}

/// Where the bridge is in the sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// No heartbeat of an acceptable vehicle or no finite state yet.
    WaitingForVehicle,
    /// Streaming setpoints before asking for OFFBOARD.
    Priming,
    /// OFFBOARD asked for, not yet shown in the heartbeat.
    EnteringOffboard,
    /// Arming asked for, not yet shown.
    Arming,
    /// Streaming the controller's commands.
    Flying,
    /// The hold fallback.
    Holding,
    /// Land commanded; PX4 flies.
    Landing,
    /// Stopped for good (lost link, refused vehicle).
    Stopped,
}

/// The bridge.
#[derive(Debug, Clone)]
pub struct OffboardBridge {
    config: OffboardConfig,
    hover_throttle: f64,
    origin: Vector3<f64>,
    phase: Phase,
    state: Option<Px4State>,
    state_error: Option<String>,
    armed: bool,
    offboard: bool,
    last_heard_s: Option<f64>,
    last_heartbeat_sent_s: Option<f64>,
    last_request_s: f64,
    setpoints_sent: u32,
    missed_in_row: u32,
    missed_total: u64,
    hold_since_s: f64,
    arming_allowed: bool,
    events: Vec<(f64, String)>,
}

impl OffboardBridge {
    /// A bridge flying with `config`; `hover_throttle` is the vehicle file's
    /// (its thrust curve at the weight), `origin` the world ENU position of
    /// PX4's local origin.
    pub fn new(config: OffboardConfig, hover_throttle: f64, origin: Vector3<f64>) -> Result<Self, String> {
        if !(hover_throttle.is_finite() && hover_throttle > 0.0 && hover_throttle < 1.0) {
            return Err(format!("hover throttle: found {hover_throttle}, expected a value in (0, 1) (the vehicle file's thrust curve at its weight)"));
        }
        Ok(Self {
            config,
            hover_throttle,
            origin,
            phase: Phase::WaitingForVehicle,
            state: None,
            state_error: None,
            armed: false,
            offboard: false,
            last_heard_s: None,
            last_heartbeat_sent_s: None,
            last_request_s: f64::NEG_INFINITY,
            setpoints_sent: 0,
            missed_in_row: 0,
            missed_total: 0,
            hold_since_s: 0.0,
            arming_allowed: true,
            events: Vec::new(),
        })
    }

    /// The bridge without arming: it checks the link, PX4's state and the
    /// setpoint stream, then stops before asking for OFFBOARD.
    pub fn without_arming(mut self) -> Self {
        self.arming_allowed = false;
        self
    }

    /// Ends a flight for `reason`: hold (level, hover throttle) for
    /// `hold_s`, then land, as the fallback does.
    pub fn end(&mut self, now_s: f64, reason: String) {
        if self.phase == Phase::Flying {
            self.fail(now_s, Phase::Holding, format!("hold: {reason}"));
            self.hold_since_s = now_s;
        }
    }

    /// Takes in one message from PX4 received at `now_s`.
    pub fn receive(&mut self, now_s: f64, message: &Incoming) {
        self.last_heard_s = Some(now_s);
        match *message {
            Incoming::Heartbeat { px4, quadrotor, mav_type, armed, custom_mode } => {
                if self.phase == Phase::WaitingForVehicle && !(px4 && quadrotor) {
                    self.fail(now_s, Phase::Stopped, format!(
                        "refusing to arm: unknown vehicle (autopilot PX4: {px4}, MAV_TYPE {mav_type}), expected a PX4 quadrotor (MAV_TYPE 2)"
                    ));
                    return;
                }
                if self.armed && !armed && matches!(self.phase, Phase::Flying | Phase::Holding) {
                    self.fail(now_s, Phase::Stopped, "PX4 disarmed in flight".to_string());
                }
                self.armed = armed;
                let offboard = (custom_mode >> 16) & 0xff == PX4_MAIN_MODE_OFFBOARD;
                if self.offboard && !offboard && self.phase == Phase::Flying {
                    self.fail(now_s, Phase::Stopped, format!("PX4 left OFFBOARD mode (custom_mode {custom_mode:#x})"));
                }
                self.offboard = offboard;
                if self.phase == Phase::WaitingForVehicle && self.state.is_some() {
                    self.phase = Phase::Priming;
                }
            }
            Incoming::Odometry(odometry) => match Px4State::from_odometry(&odometry, now_s, &self.origin) {
                Ok(state) => {
                    self.state = Some(state);
                    self.state_error = None;
                }
                Err(error) => self.state_error = Some(error),
            },
            Incoming::CommandAck { command, accepted, result } => {
                if !accepted {
                    self.events.push((now_s, format!("PX4 refused command {command} (MAV_RESULT {result})")));
                }
            }
            Incoming::Other => {}
        }
    }

    /// One tick at `now_s`: `command` is the controller's (throttle in
    /// [0, 1], body rates FLU rad/s) or `None` when it produced none, and
    /// `solve_s` how long it took. Returns what to send now.
    pub fn tick(&mut self, now_s: f64, command: Option<(f64, [f64; 3])>, solve_s: f64) -> Vec<Outgoing> {
        let mut out = Vec::new();
        if self.phase == Phase::Stopped {
            return out;
        }
        if self.last_heartbeat_sent_s.map_or(true, |t| now_s - t >= 1.0) {
            out.push(Outgoing::Heartbeat);
            self.last_heartbeat_sent_s = Some(now_s);
        }
        if let Some(heard) = self.last_heard_s {
            if now_s - heard > self.config.link_timeout_s {
                self.fail(now_s, Phase::Stopped, format!("link lost: nothing from PX4 for {:.3} s (limit {} s)", now_s - heard, self.config.link_timeout_s));
                return out;
            }
        }
        match self.phase {
            Phase::WaitingForVehicle | Phase::Stopped | Phase::Landing => {}
            Phase::Priming => {
                if self.setpoints_sent == 0 {
                    out.push(Outgoing::OdometryRate(self.config.state_rate_hz));
                }
                out.push(self.hold_setpoint());
                self.setpoints_sent += 1;
                if self.setpoints_sent >= self.config.setpoints_before_offboard {
                    if self.arming_allowed {
                        self.phase = Phase::EnteringOffboard;
                    } else {
                        let cause = match self.unusable_state(now_s) {
                            Some(reason) => format!("refusing to arm: {reason}"),
                            None => "not arming: `--arm` not given (the link, PX4's state and the setpoint stream are checked)".to_string(),
                        };
                        self.fail(now_s, Phase::Stopped, cause);
                    }
                }
            }
            Phase::EnteringOffboard => {
                out.push(self.hold_setpoint());
                if self.offboard {
                    if let Some(reason) = self.unusable_state(now_s) {
                        self.fail(now_s, Phase::Stopped, format!("refusing to arm: {reason}"));
                        return out;
                    }
                    self.phase = Phase::Arming;
                    self.last_request_s = f64::NEG_INFINITY;
                } else if now_s - self.last_request_s >= 1.0 {
                    out.push(Outgoing::EnterOffboard);
                    self.last_request_s = now_s;
                }
            }
            Phase::Arming => {
                out.push(self.hold_setpoint());
                if self.armed {
                    self.phase = Phase::Flying;
                } else if let Some(reason) = self.unusable_state(now_s) {
                    self.fail(now_s, Phase::Stopped, format!("refusing to arm: {reason}"));
                } else if now_s - self.last_request_s >= 1.0 {
                    out.push(Outgoing::Arm);
                    self.last_request_s = now_s;
                }
            }
            Phase::Flying => self.fly(now_s, command, solve_s, &mut out),
            Phase::Holding => {
                if now_s - self.hold_since_s >= self.config.hold_s {
                    self.events.push((now_s, format!("hold for {} s over: commanding PX4 to land", self.config.hold_s)));
                    self.phase = Phase::Landing;
                    out.push(Outgoing::Land);
                } else {
                    out.push(self.hold_setpoint());
                }
            }
        }
        out
    }

    fn fly(&mut self, now_s: f64, command: Option<(f64, [f64; 3])>, solve_s: f64, out: &mut Vec<Outgoing>) {
        if let Some(reason) = self.unusable_state(now_s) {
            self.hold(now_s, reason, out);
            return;
        }
        let usable = command.filter(|(throttle, rates)| {
            throttle.is_finite() && (0.0..=1.0).contains(throttle) && rates.iter().all(|w| w.is_finite())
        });
        let miss = match (command, usable) {
            (None, _) => Some("the controller gave no command".to_string()),
            (Some(c), None) => Some(format!("the controller's command {c:?} is not finite or its throttle is outside [0, 1]")),
            _ if !(solve_s <= self.config.deadline_s) => Some(format!("solve took {solve_s:.4} s, past the {} s deadline", self.config.deadline_s)),
            _ => None,
        };
        match (miss, usable) {
            (None, Some((throttle, rates))) => {
                self.missed_in_row = 0;
                let frd = super::frames::flu_to_frd(&Vector3::from(rates));
                out.push(Outgoing::Rates { rates_frd: [frd.x as f32, frd.y as f32, frd.z as f32], thrust: throttle as f32 });
            }
            (miss, _) => {
                let reason = miss.unwrap_or_else(|| "the controller gave no usable command".to_string());
                self.missed_in_row += 1;
                self.missed_total += 1;
                self.events.push((now_s, format!("missed tick: {reason}")));
                if self.missed_in_row >= self.config.missed_ticks_to_hold {
                    self.hold(now_s, format!("{} missed ticks in a row", self.missed_in_row), out);
                }
            }
        }
    }

    fn hold(&mut self, now_s: f64, reason: String, out: &mut Vec<Outgoing>) {
        self.fail(now_s, Phase::Holding, format!("hold: {reason}"));
        self.hold_since_s = now_s;
        out.push(self.hold_setpoint());
    }

    /// Level at the current heading (identity heading without a state), hover throttle.
    fn hold_setpoint(&self) -> Outgoing {
        let yaw = self.state.map_or(0.0, |s| s.attitude.euler_angles().2);
        let level = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
        let q = super::frames::attitude_enu_flu_to_ned_frd(&level);
        Outgoing::Attitude { q_ned_frd: super::frames::quaternion_to_wxyz(&q), thrust: self.hover_throttle as f32 }
    }

    /// Why the state cannot be flown on now, if it cannot.
    fn unusable_state(&self, now_s: f64) -> Option<String> {
        if let Some(error) = &self.state_error {
            return Some(format!("non-finite state: {error}"));
        }
        match &self.state {
            None => Some("no state from PX4 yet".to_string()),
            Some(s) if now_s - s.received_s > self.config.stale_state_s => {
                Some(format!("stale state: {:.3} s old (limit {} s)", now_s - s.received_s, self.config.stale_state_s))
            }
            Some(_) => None,
        }
    }

    fn fail(&mut self, now_s: f64, phase: Phase, cause: String) {
        self.events.push((now_s, cause));
        self.phase = phase;
    }

    /// The latest usable state PX4 sent.
    pub fn state(&self) -> Option<&Px4State> {
        self.state.as_ref()
    }

    /// Where the bridge is.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Failures and fallbacks so far, each with its time (s) and cause.
    pub fn events(&self) -> &[(f64, String)] {
        &self.events
    }

    /// Ticks missed so far.
    pub fn missed_ticks(&self) -> u64 {
        self.missed_total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::px4::SitlConfig;

    fn bridge() -> OffboardBridge {
        OffboardBridge::new(SitlConfig::shipped().offboard, 0.5, Vector3::zeros()).unwrap()
    }

    fn heartbeat(armed: bool, offboard: bool) -> Incoming {
        Incoming::Heartbeat { px4: true, quadrotor: true, mav_type: 2, armed, custom_mode: if offboard { 6 << 16 } else { 0 } }
    }

    fn odometry() -> Incoming {
        Incoming::Odometry(Odometry { time_usec: 1, position_ned: [0.0; 3], q: [1.0, 0.0, 0.0, 0.0], velocity_frd: [0.0; 3], rates_frd: [0.0; 3] })
    }

    /// Runs the bridge to Flying, PX4 answering as v1.13 does.
    fn flying() -> (OffboardBridge, f64) {
        let mut b = bridge();
        let mut t = 0.0;
        b.receive(t, &odometry());
        b.receive(t, &heartbeat(false, false));
        let mut sent = Vec::new();
        while b.phase() != Phase::Flying {
            t += 0.01;
            b.receive(t, &odometry());
            let out = b.tick(t, Some((0.5, [0.0; 3])), 0.001);
            let offboard = sent.contains(&Outgoing::EnterOffboard);
            let armed = sent.contains(&Outgoing::Arm);
            b.receive(t, &heartbeat(armed, offboard));
            sent.extend(out);
            assert!(t < 5.0, "stuck in {:?}", b.phase());
        }
        // The setpoint stream came first, then the mode, then arming.
        let first = |o: &Outgoing| sent.iter().position(|s| s == o).unwrap();
        assert!(first(&Outgoing::EnterOffboard) >= 20 && first(&Outgoing::Arm) > first(&Outgoing::EnterOffboard));
        assert!(matches!(sent[0], Outgoing::Heartbeat) && matches!(sent[1], Outgoing::OdometryRate(r) if r == 100.0));
        (b, t)
    }

    #[test]
    fn streams_rates_in_frd_once_flying() {
        let (mut b, t) = flying();
        b.receive(t + 0.01, &odometry());
        let out = b.tick(t + 0.01, Some((0.6, [0.1, 0.2, 0.3])), 0.001);
        assert!(out.contains(&Outgoing::Rates { rates_frd: [0.1, -0.2, -0.3], thrust: 0.6 }), "{out:?}");
    }

    #[test]
    fn missed_ticks_hold_then_land() {
        let (mut b, mut t) = flying();
        for _ in 0..3 {
            t += 0.01;
            b.receive(t, &odometry());
            let out = b.tick(t, Some((0.6, [0.0; 3])), 0.02);
            assert!(!out.iter().any(|o| matches!(o, Outgoing::Rates { .. })));
        }
        assert_eq!(b.phase(), Phase::Holding);
        assert!(b.events().iter().any(|(_, e)| e.contains("past the 0.008 s deadline")));
        assert!(b.events().iter().any(|(_, e)| e.contains("hold: 3 missed ticks")));
        let mut landed = false;
        for _ in 0..120 {
            t += 0.01;
            b.receive(t, &odometry());
            landed |= b.tick(t, None, 0.0).contains(&Outgoing::Land);
        }
        assert!(landed && b.phase() == Phase::Landing);
    }

    #[test]
    fn a_stale_state_holds_and_a_silent_link_stops() {
        let (mut b, t) = flying();
        b.receive(t + 0.05, &Incoming::Other);
        let out = b.tick(t + 0.2, Some((0.6, [0.0; 3])), 0.001);
        assert_eq!(b.phase(), Phase::Holding);
        assert!(matches!(out.last(), Some(Outgoing::Attitude { thrust, .. }) if *thrust == 0.5));
        assert!(b.events().iter().any(|(_, e)| e.contains("stale state")));
        b.tick(t + 1.0, None, 0.0);
        assert_eq!(b.phase(), Phase::Stopped);
        assert!(b.events().iter().any(|(_, e)| e.contains("link lost")));
    }

    #[test]
    fn refuses_an_unknown_vehicle_and_a_non_finite_state() {
        let mut b = bridge();
        b.receive(0.0, &Incoming::Heartbeat { px4: true, quadrotor: false, mav_type: 1, armed: false, custom_mode: 0 });
        assert_eq!(b.phase(), Phase::Stopped);
        assert!(b.tick(0.01, None, 0.0).is_empty());
        assert!(b.events()[0].1.contains("refusing to arm: unknown vehicle"));

        let mut b = bridge();
        b.receive(0.0, &odometry());
        b.receive(0.0, &heartbeat(false, false));
        let mut t = 0.0;
        while b.phase() == Phase::Priming {
            t += 0.01;
            b.receive(t, &odometry());
            b.tick(t, None, 0.0);
        }
        let bad = Odometry { time_usec: 2, position_ned: [f32::NAN, 0.0, 0.0], q: [1.0, 0.0, 0.0, 0.0], velocity_frd: [0.0; 3], rates_frd: [0.0; 3] };
        b.receive(t, &Incoming::Odometry(bad));
        b.receive(t, &heartbeat(false, true));
        let out = b.tick(t + 0.01, None, 0.0);
        assert!(!out.contains(&Outgoing::Arm));
        assert_eq!(b.phase(), Phase::Stopped);
        assert!(b.events().iter().any(|(_, e)| e.contains("refusing to arm: non-finite state: ODOMETRY x, y, z")));
    }
}
