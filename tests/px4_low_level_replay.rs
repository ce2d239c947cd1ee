//! PX4 v1.13.3 SITL's own low level against src/sim's: the gyro samples our
//! plant sent PX4 (HIL_SENSOR) and the rate setpoints the bridge sent it
//! (SET_ATTITUDE_TARGET), recorded in a lockstep flight
//! (`tests/data/px4/README.md`), replayed through `LowLevelController`, whose
//! ESC inputs must be the ones PX4 answered with (HIL_ACTUATOR_CONTROLS).
//! The recording is lol flying into the mixer's lower limit, where PX4's
//! airmode decides the outputs.
#![cfg(feature = "px4")]

use std::path::Path;

use lolnmpc::px4::messages::actuator_controls;
use lolnmpc::px4::recording::{read_recording, Channel};
use lolnmpc::sim::{Airmode, LowLevelController, VehicleConfig};
use mavlink::dialects::common::MavMessage;

const RECORDING: &str = "tests/data/px4/sitl_v1.13.3_poly_hypotrochoid_2.5g_lol_low_level.mavlog";

/// Outputs compared from this long after arming (s): PX4's first outputs
/// after arming follow its arming transition, not the setpoint.
const SETTLED_S: f64 = 0.1;

/// One lockstep step: PX4's ESC inputs and the replay's.
struct Step {
    px4: [f32; 4],
    replay: [f32; 4],
}

impl Step {
    fn error(&self) -> f32 {
        (0..4).map(|i| (self.px4[i] - self.replay[i]).abs()).fold(0.0, f32::max)
    }

    /// Whether PX4 drove a motor to the mixer's lower limit.
    fn saturated(&self) -> bool {
        self.px4.iter().any(|&u| u <= 0.01)
    }
}

/// Replays the recording through the paper vehicle's low level with `airmode`.
fn replay(airmode: Airmode) -> Vec<Step> {
    let records = read_recording(Path::new(RECORDING)).unwrap();
    let mut vehicle = VehicleConfig::paper();
    vehicle.px4.mc_airmode = airmode;
    let mut low_level: Option<LowLevelController> = None;
    let (mut setpoint, mut thrust) = ([0.0f32; 3], 0.0f32);
    let mut replayed = None;
    let mut armed_at = None;
    let mut steps = Vec::new();
    for r in &records {
        match &r.message {
            MavMessage::SET_ATTITUDE_TARGET(s) if !r.from_px4 => {
                setpoint = [s.body_roll_rate, s.body_pitch_rate, s.body_yaw_rate];
                thrust = s.thrust;
            }
            MavMessage::HIL_SENSOR(s) if r.channel == Channel::Simulator && !r.from_px4 => {
                if let Some(low_level) = low_level.as_mut() {
                    replayed = Some(low_level.update_frd(s.time_usec, [s.xgyro, s.ygyro, s.zgyro], setpoint, thrust).esc);
                }
            }
            message if r.channel == Channel::Simulator && r.from_px4 => {
                let Some((controls, armed)) = actuator_controls(message) else { continue };
                // PX4 arms (its integrator reset) on the first armed, spinning output.
                if low_level.is_none() && armed && controls[..4].iter().any(|&u| u > 0.0) {
                    low_level = Some(LowLevelController::new_frd(&vehicle, [0.0; 3]));
                    armed_at = Some(r.time_us);
                }
                if let (Some(replay), Some(armed_at)) = (replayed.take(), armed_at) {
                    if (r.time_us - armed_at) as f64 * 1e-6 >= SETTLED_S {
                        steps.push(Step { px4: [controls[0], controls[1], controls[2], controls[3]], replay });
                    }
                }
            }
            _ => {}
        }
    }
    steps
}

fn percentile(mut values: Vec<f32>, p: f64) -> f32 {
    values.sort_by(f32::total_cmp);
    values[((values.len() - 1) as f64 * p).round() as usize]
}

#[test]
fn px4s_outputs_are_the_replayed_low_levels_with_yaw_airmode() {
    let steps = replay(Airmode::RollPitchYaw);
    assert!(steps.len() > 900, "only {} steps compared", steps.len());
    let saturated: Vec<f32> = steps.iter().filter(|s| s.saturated()).map(Step::error).collect();
    assert!(saturated.len() > 50, "only {} steps at the lower limit", saturated.len());
    // ESC inputs step by 0.001 (1 us of PWM). Measured: median 0.001, p95
    // 0.002; at the lower limit (67 steps) median 0.003. The rest is a roll/pitch integrator drift of
    // a few thousandths and single steps where PX4 took a setpoint one
    // lockstep step later than the replay.
    let p95 = percentile(steps.iter().map(Step::error).collect(), 0.95);
    assert!(p95 <= 0.005, "95th percentile of the largest motor error per step: {p95}");
    let median = percentile(saturated, 0.5);
    assert!(median <= 0.005, "at the lower limit: median {median}");
}

#[test]
fn roll_pitch_airmode_does_not_fit_px4_at_the_lower_limit() {
    // What PX4 flew before the airframe kept its MC_AIRMODE 2 (Commander
    // turned it into 1): yaw mixed apart, cut at the limit. Measured: median
    // 0.026, against 0.003 with yaw airmode.
    let steps = replay(Airmode::RollPitch);
    let median = percentile(steps.iter().filter(|s| s.saturated()).map(Step::error).collect(), 0.5);
    assert!(median > 0.01, "roll/pitch airmode fits PX4's saturated steps: median {median}");
}
