//! MAVLink traffic recorded from a real PX4 v1.13.3 SITL run (`lolnmpc
//! px4-fly --record`, command in `tests/data/px4/README.md`): arming, OFFBOARD
//! entry, a short flight and a link-loss drill, replayed against the bridge
//! and the simulator endpoint without PX4. PX4's replies are the independent
//! source: its heartbeats, acknowledgements, estimates and actuator outputs.
#![cfg(feature = "px4")]

use std::path::Path;

use lolnmpc::px4::frames::{attitude_ned_frd_to_enu_flu, ned_to_enu, quaternion_from_wxyz};
use lolnmpc::px4::geodesy::local_from_global;
use lolnmpc::px4::messages::{actuator_controls, incoming};
use lolnmpc::px4::recording::{read_recording, Channel, Record};
use lolnmpc::px4::{Incoming, OffboardBridge, Outgoing, Phase, SitlConfig};
use mavlink::dialects::common::{MavCmd, MavMessage, MavResult};
use nalgebra::{UnitQuaternion, Vector3};

const RECORDING: &str = "tests/data/px4/sitl_v1.13.3_poly_fig8_2.5g_lol.mavlog";

fn recording() -> Vec<Record> {
    read_recording(Path::new(RECORDING)).unwrap()
}

fn offboard_mode(custom_mode: u32) -> bool {
    (custom_mode >> 16) & 0xff == 6
}

/// PX4's heartbeats on the offboard link: (time s, armed, custom mode).
fn heartbeats(records: &[Record]) -> Vec<(f64, bool, u32)> {
    records
        .iter()
        .filter(|r| r.channel == Channel::Offboard && r.from_px4)
        .filter_map(|r| match incoming(&r.message) {
            Incoming::Heartbeat { armed, custom_mode, .. } => Some((r.time_us as f64 * 1e-6, armed, custom_mode)),
            _ => None,
        })
        .collect()
}

#[test]
fn px4_entered_offboard_and_armed_after_our_requests_and_accepted_them() {
    let records = recording();
    let sent = |command: MavCmd| {
        records
            .iter()
            .find(|r| !r.from_px4 && matches!(&r.message, MavMessage::COMMAND_LONG(c) if c.command == command))
            .map(|r| r.time_us as f64 * 1e-6)
            .unwrap_or_else(|| panic!("{command:?} never sent"))
    };
    let (mode_at, arm_at) = (sent(MavCmd::MAV_CMD_DO_SET_MODE), sent(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM));
    let setpoints_before = records
        .iter()
        .filter(|r| !r.from_px4 && (r.time_us as f64 * 1e-6) < mode_at && matches!(r.message, MavMessage::SET_ATTITUDE_TARGET(_)))
        .count();
    assert!(setpoints_before >= 20, "only {setpoints_before} setpoints before OFFBOARD was asked for");
    let beats = heartbeats(&records);
    let offboard_at = beats.iter().find(|(_, _, m)| offboard_mode(*m)).expect("PX4 never reported OFFBOARD").0;
    let armed_at = beats.iter().find(|(_, a, _)| *a).expect("PX4 never reported armed").0;
    assert!(mode_at <= offboard_at && offboard_at <= arm_at && arm_at <= armed_at, "{mode_at} {offboard_at} {arm_at} {armed_at}");
    for command in [MavCmd::MAV_CMD_DO_SET_MODE, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM] {
        let accepted = records.iter().any(|r| {
            r.from_px4 && matches!(&r.message, MavMessage::COMMAND_ACK(a) if a.command == command && a.result == MavResult::MAV_RESULT_ACCEPTED)
        });
        assert!(accepted, "PX4 did not accept {command:?}");
    }
}

#[test]
fn the_bridge_replayed_on_px4s_messages_arms_and_flies() {
    let records = recording();
    let sitl = SitlConfig::shipped();
    let mut bridge = OffboardBridge::new(sitl.offboard, 0.5, Vector3::zeros()).unwrap();
    let mut next_tick = 0.0;
    let mut rates_sent = 0;
    let mut requested = Vec::new();
    for r in records.iter().filter(|r| r.channel == Channel::Offboard && r.from_px4) {
        let t = r.time_us as f64 * 1e-6;
        while next_tick <= t {
            for out in bridge.tick(next_tick, Some((0.5, [0.0; 3])), 0.0) {
                rates_sent += usize::from(matches!(out, Outgoing::Rates { .. }));
                requested.push(out);
            }
            next_tick += 0.01;
        }
        bridge.receive(t, &incoming(&r.message));
        if bridge.phase() == Phase::Flying && rates_sent > 100 {
            break;
        }
    }
    assert!(requested.contains(&Outgoing::EnterOffboard) && requested.contains(&Outgoing::Arm));
    assert_eq!(bridge.phase(), Phase::Flying, "events: {:?}", bridge.events());
    assert!(rates_sent > 100);
}

#[test]
fn px4s_estimate_converted_to_enu_flu_matches_the_truth_we_sent() {
    // EKF2's ODOMETRY (NED/FRD, relative to its origin, the pad) against the
    // true state the plant sent in HIL_STATE_QUATERNION at the same IMU step:
    // a sign or axis error in the frames would show as metres and radians.
    let records = recording();
    let home = SitlConfig::shipped().home;
    let truth: Vec<(u64, UnitQuaternion<f64>, Vector3<f64>)> = records
        .iter()
        .filter_map(|r| match &r.message {
            MavMessage::HIL_STATE_QUATERNION(s) => Some((
                s.time_usec,
                attitude_ned_frd_to_enu_flu(&quaternion_from_wxyz(s.attitude_quaternion)?),
                local_from_global(&home, f64::from(s.lat) * 1e-7, f64::from(s.lon) * 1e-7, f64::from(s.alt) * 1e-3),
            )),
            _ => None,
        })
        .collect();
    assert!(!truth.is_empty(), "no HIL_STATE_QUATERNION recorded");
    let pad = truth[0].2;
    let mut compared = 0;
    for r in &records {
        if let MavMessage::ODOMETRY(o) = &r.message {
            let Some(q) = quaternion_from_wxyz(o.q) else { continue };
            let Some((_, q_true, p_true)) = truth.iter().min_by_key(|(t, _, _)| t.abs_diff(o.time_usec)).filter(|(t, _, _)| t.abs_diff(o.time_usec) < 2_000) else {
                continue;
            };
            let estimate = attitude_ned_frd_to_enu_flu(&q);
            assert!(estimate.angle_to(q_true) < 0.1, "attitude off by {} rad at {} us", estimate.angle_to(q_true), o.time_usec);
            // PX4's local origin is the pad, where the first truth sample is.
            let position = ned_to_enu(&Vector3::new(f64::from(o.x), f64::from(o.y), f64::from(o.z))) + pad;
            assert!((position - p_true).norm() < 1.0, "position {position:?} vs truth {p_true:?} at {} us", o.time_usec);
            compared += 1;
        }
    }
    assert!(compared >= 10, "only {compared} estimates had a truth sample of their IMU step");
}

#[test]
fn the_simulator_link_is_lockstep_and_px4s_outputs_are_valid() {
    let records = recording();
    let sim: Vec<&Record> = records.iter().filter(|r| r.channel == Channel::Simulator).collect();
    let sensors: Vec<u64> = sim
        .iter()
        .filter_map(|r| match &r.message {
            MavMessage::HIL_SENSOR(s) if !r.from_px4 => Some(s.time_usec),
            _ => None,
        })
        .collect();
    assert!(sensors.len() > 100);
    // 250 Hz, 4 ms apart, as the SITL file says.
    assert!(sensors.windows(2).all(|w| w[1] - w[0] == 4000), "HIL_SENSOR not every 4 ms");
    let outputs: Vec<&Record> = sim.iter().copied().filter(|r| r.from_px4 && actuator_controls(&r.message).is_some()).collect();
    assert!(outputs.len() > 100, "only {} HIL_ACTUATOR_CONTROLS", outputs.len());
    for r in &outputs {
        let (controls, _) = actuator_controls(&r.message).unwrap();
        assert!(controls[..4].iter().all(|u| u.is_finite() && (0.0..=1.0).contains(u)), "{controls:?}");
    }
    // Once lockstep runs, PX4 answers each sensor sample with one output stamped at its time.
    let first = outputs[0].time_us;
    let answered = sim.iter().filter(|r| r.time_us > first && r.from_px4 && actuator_controls(&r.message).is_some()).count();
    let asked = sim.iter().filter(|r| r.time_us > first && !r.from_px4 && matches!(r.message, MavMessage::HIL_SENSOR(_))).count();
    assert!(answered.abs_diff(asked) <= 1, "{asked} HIL_SENSOR but {answered} HIL_ACTUATOR_CONTROLS after lockstep began");
}

#[test]
fn after_the_link_drops_px4_leaves_offboard_and_the_bridge_reports_the_loss() {
    let records = recording();
    let last_ours = records.iter().filter(|r| r.channel == Channel::Offboard && !r.from_px4).map(|r| r.time_us).max().unwrap() as f64 * 1e-6;
    let beats = heartbeats(&records);
    let after: Vec<_> = beats.iter().filter(|(t, _, _)| *t > last_ours + 1.0).collect();
    assert!(!after.is_empty(), "no heartbeat recorded after the drop");
    assert!(after.iter().all(|(_, _, mode)| !offboard_mode(*mode)), "PX4 stayed in OFFBOARD without setpoints");
    // Replayed, the bridge sees PX4 leave OFFBOARD while flying, and stops.
    let sitl = SitlConfig::shipped();
    let mut bridge = OffboardBridge::new(sitl.offboard, 0.5, Vector3::zeros()).unwrap();
    let mut next_tick = 0.0;
    for r in records.iter().filter(|r| r.channel == Channel::Offboard && r.from_px4) {
        let t = r.time_us as f64 * 1e-6;
        while next_tick <= t {
            bridge.tick(next_tick, Some((0.5, [0.0; 3])), 0.0);
            next_tick += 0.01;
        }
        bridge.receive(t, &incoming(&r.message));
    }
    assert_eq!(bridge.phase(), Phase::Stopped);
    assert!(bridge.events().iter().any(|(_, e)| e.contains("PX4 left OFFBOARD mode")), "{:?}", bridge.events());
    // Silence after the end of the recording is a lost link.
    let mut silent = OffboardBridge::new(sitl.offboard, 0.5, Vector3::zeros()).unwrap();
    let first = records.iter().find(|r| r.channel == Channel::Offboard && r.from_px4).unwrap();
    silent.receive(0.0, &incoming(&first.message));
    silent.tick(sitl.offboard.link_timeout_s + 0.01, None, 0.0);
    assert!(silent.events().iter().any(|(_, e)| e.contains("link lost")));
}
