//! Between the bridge's and the plant's plain values and the `mavlink`
//! crate's `common` dialect messages: the only file that builds or reads a
//! MAVLink message.

use mavlink::dialects::common::{
    AttitudeTargetTypemask, HilSensorUpdatedFlags, MavAutopilot, MavCmd, MavMessage, MavModeFlag, MavResult, MavState,
    MavType, COMMAND_LONG_DATA, HEARTBEAT_DATA, HIL_GPS_DATA, HIL_SENSOR_DATA, HIL_STATE_QUATERNION_DATA,
    SET_ATTITUDE_TARGET_DATA,
};
use mavlink::Message;
use nalgebra::Vector3;

use super::config::HomeConfig;
use super::frames::{attitude_enu_flu_to_ned_frd, enu_to_ned, flu_to_frd, quaternion_to_wxyz};
use super::geodesy::global_from_local;
use super::offboard::{Incoming, Outgoing, PX4_MAIN_MODE_OFFBOARD};
use super::px4_state::Odometry;
use super::sitl_plant::{GpsFix, ImuSample};
use crate::sim::VehicleState;

/// ODOMETRY's MAVLink message id (for SET_MESSAGE_INTERVAL).
pub const ODOMETRY_ID: u32 = 331;

/// What the bridge reads in a message from PX4.
pub fn incoming(message: &MavMessage) -> Incoming {
    match message {
        MavMessage::HEARTBEAT(h) => Incoming::Heartbeat {
            px4: h.autopilot == MavAutopilot::MAV_AUTOPILOT_PX4,
            quadrotor: h.mavtype == MavType::MAV_TYPE_QUADROTOR,
            mav_type: h.mavtype as u32,
            armed: h.base_mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED),
            custom_mode: h.custom_mode,
        },
        MavMessage::ODOMETRY(o) => Incoming::Odometry(Odometry {
            time_usec: o.time_usec,
            position_ned: [o.x, o.y, o.z],
            q: o.q,
            velocity_frd: [o.vx, o.vy, o.vz],
            rates_frd: [o.rollspeed, o.pitchspeed, o.yawspeed],
        }),
        MavMessage::COMMAND_ACK(a) => Incoming::CommandAck {
            command: a.command as u32,
            accepted: a.result == MavResult::MAV_RESULT_ACCEPTED,
            result: a.result as u32,
        },
        _ => Incoming::Other,
    }
}

/// The message for one of the bridge's requests, addressed to PX4's
/// `target` (system, component), stamped `time_boot_ms`.
pub fn outgoing(request: &Outgoing, target: (u8, u8), time_boot_ms: u32) -> MavMessage {
    let command = |command: MavCmd, params: [f32; 7]| {
        MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
            param1: params[0],
            param2: params[1],
            param3: params[2],
            param4: params[3],
            param5: params[4],
            param6: params[5],
            param7: params[6],
            command,
            target_system: target.0,
            target_component: target.1,
            confirmation: 0,
        })
    };
    match *request {
        Outgoing::Heartbeat => MavMessage::HEARTBEAT(HEARTBEAT_DATA {
            custom_mode: 0,
            mavtype: MavType::MAV_TYPE_ONBOARD_CONTROLLER,
            autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
            base_mode: MavModeFlag::empty(),
            system_status: MavState::MAV_STATE_ACTIVE,
            mavlink_version: 3,
        }),
        Outgoing::OdometryRate(hz) => {
            command(MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL, [ODOMETRY_ID as f32, (1e6 / hz) as f32, 0.0, 0.0, 0.0, 0.0, 0.0])
        }
        Outgoing::EnterOffboard => command(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.bits() as f32, PX4_MAIN_MODE_OFFBOARD as f32, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        Outgoing::Arm => command(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Outgoing::Land => command(MavCmd::MAV_CMD_NAV_LAND, [0.0, 0.0, 0.0, f32::NAN, f32::NAN, f32::NAN, f32::NAN]),
        Outgoing::Rates { rates_frd, thrust } => MavMessage::SET_ATTITUDE_TARGET(SET_ATTITUDE_TARGET_DATA {
            time_boot_ms,
            q: [1.0, 0.0, 0.0, 0.0],
            body_roll_rate: rates_frd[0],
            body_pitch_rate: rates_frd[1],
            body_yaw_rate: rates_frd[2],
            thrust,
            target_system: target.0,
            target_component: target.1,
            type_mask: AttitudeTargetTypemask::ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE,
            ..Default::default()
        }),
        Outgoing::Attitude { q_ned_frd, thrust } => MavMessage::SET_ATTITUDE_TARGET(SET_ATTITUDE_TARGET_DATA {
            time_boot_ms,
            q: q_ned_frd,
            thrust,
            target_system: target.0,
            target_component: target.1,
            type_mask: AttitudeTargetTypemask::ATTITUDE_TARGET_TYPEMASK_BODY_ROLL_RATE_IGNORE
                | AttitudeTargetTypemask::ATTITUDE_TARGET_TYPEMASK_BODY_PITCH_RATE_IGNORE
                | AttitudeTargetTypemask::ATTITUDE_TARGET_TYPEMASK_BODY_YAW_RATE_IGNORE,
            ..Default::default()
        }),
    }
}

/// HIL_SENSOR of an IMU sample, with the magnetometer and barometer fields
/// flagged updated only when they were sampled.
pub fn hil_sensor(imu: &ImuSample) -> MavMessage {
    let mut flags = HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XACC
        | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YACC
        | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZACC
        | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XGYRO
        | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YGYRO
        | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZGYRO;
    let mag = imu.mag_frd.unwrap_or_else(Vector3::zeros);
    if imu.mag_frd.is_some() {
        flags |= HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_XMAG
            | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_YMAG
            | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ZMAG;
    }
    let (pressure, pressure_alt, temperature) = imu.baro.unwrap_or((0.0, 0.0, 0.0));
    if imu.baro.is_some() {
        flags |= HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_ABS_PRESSURE
            | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_PRESSURE_ALT
            | HilSensorUpdatedFlags::HIL_SENSOR_UPDATED_TEMPERATURE;
    }
    MavMessage::HIL_SENSOR(HIL_SENSOR_DATA {
        time_usec: imu.time_us,
        xacc: imu.accel_frd.x as f32,
        yacc: imu.accel_frd.y as f32,
        zacc: imu.accel_frd.z as f32,
        xgyro: imu.gyro_frd.x as f32,
        ygyro: imu.gyro_frd.y as f32,
        zgyro: imu.gyro_frd.z as f32,
        xmag: mag.x as f32,
        ymag: mag.y as f32,
        zmag: mag.z as f32,
        abs_pressure: pressure as f32,
        diff_pressure: 0.0,
        pressure_alt: pressure_alt as f32,
        temperature: temperature as f32,
        fields_updated: flags,
        ..Default::default()
    })
}

/// HIL_GPS of a fix (a 3D fix; accuracies and satellites as configured).
pub fn hil_gps(fix: &GpsFix, eph_m: f64, epv_m: f64, satellites: u8) -> MavMessage {
    let (lat, lon, alt) = fix.lat_lon_alt;
    let v = fix.velocity_ned;
    let ground_speed = v.xy().norm();
    let course = v.y.atan2(v.x).to_degrees().rem_euclid(360.0);
    let cm_s = |x: f64| (x * 100.0).round().clamp(-32767.0, 32767.0) as i16;
    MavMessage::HIL_GPS(HIL_GPS_DATA {
        time_usec: fix.time_us,
        lat: (lat * 1e7).round() as i32,
        lon: (lon * 1e7).round() as i32,
        alt: (alt * 1000.0).round() as i32,
        eph: (eph_m * 100.0).round() as u16,
        epv: (epv_m * 100.0).round() as u16,
        vel: (ground_speed * 100.0).round().min(65534.0) as u16,
        vn: cm_s(v.x),
        ve: cm_s(v.y),
        vd: cm_s(v.z),
        cog: (course * 100.0).round().min(35999.0) as u16,
        fix_type: 3,
        satellites_visible: satellites,
        ..Default::default()
    })
}

/// HIL_STATE_QUATERNION: the true state, for PX4's ground-truth topics and logs.
pub fn hil_state(time_us: u64, state: &VehicleState, home: &HomeConfig, accel_frd: &Vector3<f64>) -> MavMessage {
    let (lat, lon, alt) = global_from_local(home, &state.position);
    let rates = flu_to_frd(&state.body_rate);
    let v = enu_to_ned(&state.velocity);
    let cm_s = |x: f64| (x * 100.0).round().clamp(-32767.0, 32767.0) as i16;
    let milli_g = |a: f64| (a / 9.80665 * 1000.0).round().clamp(-32767.0, 32767.0) as i16;
    let speed = (state.velocity.norm() * 100.0).round().min(65534.0) as u16;
    MavMessage::HIL_STATE_QUATERNION(HIL_STATE_QUATERNION_DATA {
        time_usec: time_us,
        attitude_quaternion: quaternion_to_wxyz(&attitude_enu_flu_to_ned_frd(&state.attitude)),
        rollspeed: rates.x as f32,
        pitchspeed: rates.y as f32,
        yawspeed: rates.z as f32,
        lat: (lat * 1e7).round() as i32,
        lon: (lon * 1e7).round() as i32,
        alt: (alt * 1000.0).round() as i32,
        vx: cm_s(v.x),
        vy: cm_s(v.y),
        vz: cm_s(v.z),
        ind_airspeed: speed,
        true_airspeed: speed,
        xacc: milli_g(accel_frd.x),
        yacc: milli_g(accel_frd.y),
        zacc: milli_g(accel_frd.z),
    })
}

/// The ESC inputs and armed flag of HIL_ACTUATOR_CONTROLS, or `None` for another message.
pub fn actuator_controls(message: &MavMessage) -> Option<([f32; 16], bool)> {
    match message {
        MavMessage::HIL_ACTUATOR_CONTROLS(c) => Some((c.controls, c.mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED))),
        _ => None,
    }
}

/// The message's name, for logs.
pub fn name(message: &MavMessage) -> &'static str {
    message.message_name()
}
