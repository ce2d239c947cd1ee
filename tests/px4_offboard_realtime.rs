//! `lolnmpc px4-offboard` in real time against a scripted PX4 on localhost
//! UDP. The peer speaks with PX4 v1.13.3's own messages, taken from the
//! recorded SITL traffic (tests/data/px4): its heartbeats (disarmed, in
//! OFFBOARD, armed in OFFBOARD) and an EKF2 estimate on the pad, and answers
//! the bridge's mode and arming commands as PX4 did. Checked: no arming
//! without `--arm`, the refusal on a non-finite state, link loss, and missed
//! deadlines falling back to hold, then land.
#![cfg(feature = "px4")]

use std::net::{SocketAddr, UdpSocket};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use lolnmpc::px4::messages::incoming;
use lolnmpc::px4::recording::{read_recording, Channel, Record};
use lolnmpc::px4::Incoming;
use mavlink::dialects::common::{MavCmd, MavMessage, MavResult, COMMAND_ACK_DATA};
use mavlink::{MavHeader, MavlinkReader};

const RECORDING: &str = "tests/data/px4/sitl_v1.13.3_poly_fig8_2.5g_lol.mavlog";

/// PX4's messages from the recording: its header, its heartbeats disarmed
/// (not in OFFBOARD), in OFFBOARD disarmed, armed in OFFBOARD, and an estimate on the pad.
struct Px4Messages {
    header: MavHeader,
    idle: MavMessage,
    offboard: MavMessage,
    armed: MavMessage,
    odometry: MavMessage,
}

fn px4_messages() -> Px4Messages {
    let records: Vec<Record> = read_recording(Path::new(RECORDING)).unwrap();
    let from_px4: Vec<&Record> = records.iter().filter(|r| r.channel == Channel::Offboard && r.from_px4).collect();
    let heartbeat = |want: &dyn Fn(bool, bool) -> bool| {
        from_px4
            .iter()
            .find(|r| matches!(incoming(&r.message), Incoming::Heartbeat { armed, custom_mode, .. } if want(armed, (custom_mode >> 16) & 0xff == 6)))
            .map(|r| (r.header, r.message.clone()))
            .expect("the recording has the heartbeat")
    };
    let (header, idle) = heartbeat(&|armed, offboard| !armed && !offboard);
    let (_, offboard) = heartbeat(&|armed, offboard| !armed && offboard);
    let (_, armed) = heartbeat(&|armed, offboard| armed && offboard);
    let odometry = from_px4.iter().find(|r| matches!(r.message, MavMessage::ODOMETRY(_))).unwrap().message.clone();
    Px4Messages { header, idle, offboard, armed, odometry }
}

/// How the scripted PX4 behaves.
#[derive(Clone, Copy)]
struct Script {
    /// Whether its estimate's position turns NaN once OFFBOARD is asked for.
    non_finite_state: bool,
    /// Goes silent this long after it armed (s).
    silent_after_armed_s: Option<f64>,
}

/// What the scripted PX4 received.
#[derive(Default)]
struct Received {
    commands: Vec<MavCmd>,
    rate_setpoints: usize,
    attitude_setpoints: usize,
}

/// Runs a scripted PX4 on a localhost UDP port until `stop`; returns the port and what it received.
fn scripted_px4(script: Script, stop: Arc<AtomicBool>) -> (u16, Arc<Mutex<Received>>) {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    socket.set_read_timeout(Some(Duration::from_millis(2))).unwrap();
    let port = socket.local_addr().unwrap().port();
    let received = Arc::new(Mutex::new(Received::default()));
    let log = received.clone();
    std::thread::spawn(move || {
        let px4 = px4_messages();
        let mut non_finite = px4.odometry.clone();
        if let MavMessage::ODOMETRY(o) = &mut non_finite {
            o.x = f32::NAN;
        }
        let (mut offboard, mut armed_at) = (false, None::<Instant>);
        let mut peer: Option<SocketAddr> = None;
        let mut sequence = 0u8;
        let mut last_sent = Instant::now() - Duration::from_secs(1);
        let mut buffer = [0u8; 512];
        while !stop.load(Ordering::Relaxed) {
            if let Ok((n, from)) = socket.recv_from(&mut buffer) {
                peer = Some(from);
                // One message per datagram, as the bridge's link sends them.
                if let Ok((_, message)) = MavlinkReader::new(&buffer[..n]).read_any_message::<MavMessage>() {
                    let mut log = log.lock().unwrap();
                    match &message {
                        MavMessage::COMMAND_LONG(c) => {
                            // The ODOMETRY rate request is no mode or arming command.
                            if c.command != MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL {
                                log.commands.push(c.command);
                            }
                            match c.command {
                                MavCmd::MAV_CMD_DO_SET_MODE => offboard = true,
                                MavCmd::MAV_CMD_COMPONENT_ARM_DISARM => armed_at = armed_at.or(Some(Instant::now())),
                                _ => {}
                            }
                            let ack = MavMessage::COMMAND_ACK(COMMAND_ACK_DATA { command: c.command, result: MavResult::MAV_RESULT_ACCEPTED, ..Default::default() });
                            send(&socket, from, &px4.header, &mut sequence, &ack);
                        }
                        // Attitude ignored (bit 7): body rates; body rates ignored (bits 0-2): an attitude.
                        MavMessage::SET_ATTITUDE_TARGET(s) if s.type_mask.bits() & 0x80 != 0 => log.rate_setpoints += 1,
                        MavMessage::SET_ATTITUDE_TARGET(s) if s.type_mask.bits() & 0x07 == 0x07 => log.attitude_setpoints += 1,
                        _ => {}
                    }
                }
            }
            let silent = match (script.silent_after_armed_s, armed_at) {
                (Some(after), Some(at)) => at.elapsed().as_secs_f64() > after,
                _ => false,
            };
            if let (Some(to), false) = (peer, silent) {
                if last_sent.elapsed() >= Duration::from_millis(10) {
                    last_sent = Instant::now();
                    let heartbeat = match (armed_at.is_some(), offboard) {
                        (true, _) => &px4.armed,
                        (false, true) => &px4.offboard,
                        (false, false) => &px4.idle,
                    };
                    send(&socket, to, &px4.header, &mut sequence, heartbeat);
                    let odometry = if script.non_finite_state && offboard { &non_finite } else { &px4.odometry };
                    send(&socket, to, &px4.header, &mut sequence, odometry);
                }
            }
        }
    });
    (port, received)
}

fn send(socket: &UdpSocket, to: SocketAddr, header: &MavHeader, sequence: &mut u8, message: &MavMessage) {
    let mut frame = Vec::new();
    *sequence = sequence.wrapping_add(1);
    mavlink::write_v2_msg(&mut frame, MavHeader { sequence: *sequence, ..*header }, message).unwrap();
    socket.send_to(&frame, to).unwrap();
}

/// Runs `lolnmpc px4-offboard` against a scripted PX4: (exit code, stdout, stderr, what PX4 received).
fn fly(script: Script, extra: &[&str]) -> (i32, String, String, Arc<Mutex<Received>>) {
    let stop = Arc::new(AtomicBool::new(false));
    let (port, received) = scripted_px4(script, stop.clone());
    let connect = format!("udpout:127.0.0.1:{port}");
    let mut args = vec![
        "px4-offboard", "--connect", &connect, "--model", "lol", "--trajectory", "poly_fig8_2.5g",
        "--vehicle", "config/vehicle/paper.toml", "--flying-within-s", "20",
    ];
    args.extend_from_slice(extra);
    let child: Child = Command::new(env!("CARGO_BIN_EXE_lolnmpc")).args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let started = Instant::now();
    let out = child.wait_with_output().unwrap();
    stop.store(true, Ordering::Relaxed);
    assert!(started.elapsed() < Duration::from_secs(60), "px4-offboard ran {:?}", started.elapsed());
    let (stdout, stderr) = (String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap());
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code().expect("exits"), stdout, stderr, received)
}

const NOMINAL: Script = Script { non_finite_state: false, silent_after_armed_s: None };

#[test]
fn without_arm_it_checks_the_link_and_stops_before_offboard() {
    let (status, _, stderr, received) = fly(NOMINAL, &[]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("not arming: `--arm` not given (the link, PX4's state and the setpoint stream are checked)"), "{stderr}");
    let received = received.lock().unwrap();
    assert!(received.commands.is_empty(), "no mode or arming command without --arm: {:?}", received.commands);
    assert!(received.attitude_setpoints >= 20, "the setpoint stream was primed: {}", received.attitude_setpoints);
}

#[test]
fn a_state_turning_non_finite_is_refused_before_arming() {
    let script = Script { non_finite_state: true, ..NOMINAL };
    let (status, _, stderr, received) = fly(script, &["--arm"]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("refusing to arm: non-finite state"), "{stderr}");
    assert!(!received.lock().unwrap().commands.contains(&MavCmd::MAV_CMD_COMPONENT_ARM_DISARM));
}

#[test]
fn link_loss_in_flight_stops_the_bridge_with_its_cause() {
    let script = Script { silent_after_armed_s: Some(1.0), ..NOMINAL };
    let (status, _, stderr, received) = fly(script, &["--arm"]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("link lost: nothing from PX4 for"), "{stderr}");
    let received = received.lock().unwrap();
    assert_eq!(received.commands, [MavCmd::MAV_CMD_DO_SET_MODE, MavCmd::MAV_CMD_COMPONENT_ARM_DISARM]);
    assert!(received.rate_setpoints >= 50, "the NMPC flew about 1 s at 100 Hz before the loss: {}", received.rate_setpoints);
}

#[test]
fn missed_deadlines_hold_then_land() {
    let sitl = std::fs::read_to_string("config/px4/sitl.toml").unwrap();
    let deadline = sitl.lines().find(|l| l.trim_start().starts_with("deadline_s")).expect("the shipped file sets deadline_s");
    let tight = sitl.replace(deadline, "deadline_s = 0.000001");
    let path = std::env::temp_dir().join(format!("lolnmpc_offboard_deadline_{}.toml", std::process::id()));
    std::fs::write(&path, tight).unwrap();
    let (status, _, stderr, received) = fly(NOMINAL, &["--arm", "--sitl", path.to_str().unwrap()]);
    assert_eq!(status, 2, "{stderr}");
    for expected in ["missed tick: solve took", "hold: 3 missed ticks in a row", "commanding PX4 to land"] {
        assert!(stderr.contains(expected), "{expected}: {stderr}");
    }
    let received = received.lock().unwrap();
    assert_eq!(received.commands.last(), Some(&MavCmd::MAV_CMD_NAV_LAND), "{:?}", received.commands);
    assert_eq!(received.rate_setpoints, 0, "no late command reached PX4");
}
