//! The PX4 airframe a vehicle file describes: a quad_x mixer (the paper's
//! vehicle; PX4's stock SITL quads use quad_w) and the vehicle file's rate
//! controller, mixer and filter parameters, written as a PX4 SITL airframe
//! script that `px4-fly` installs into PX4's ROMFS copy for its run; plus the
//! SITL settings a flight without RC, with our simulated sensors, needs.

use crate::sim::VehicleConfig;

/// The airframe's name (`PX4_SIM_MODEL`) and its autostart id.
pub const AIRFRAME_NAME: &str = "lolnmpc_quad_x";
/// SYS_AUTOSTART of [`AIRFRAME_NAME`] (a free id in PX4 v1.13's SITL range).
pub const AIRFRAME_ID: u32 = 22_001;

/// The airframe script for `vehicle`.
///
/// Rotor geometry must be PX4's quad_x (motor order m1 front-right, m2
/// rear-left, m3 front-left, m4 rear-right, with the sign pattern of the
/// vehicle file's positions); anything else is an error naming the rotor.
pub fn airframe_script(vehicle: &VehicleConfig) -> Result<String, String> {
    const QUAD_X_SIGNS: [(f64, f64); 4] = [(1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (-1.0, -1.0)];
    if vehicle.rotors.len() != 4 {
        return Err(format!("rotors: found {}, expected 4 (PX4 quad_x)", vehicle.rotors.len()));
    }
    for (i, (rotor, (sx, sy))) in vehicle.rotors.iter().zip(QUAD_X_SIGNS).enumerate() {
        let [x, y, _] = rotor.position_m;
        if x * sx <= 0.0 || y * sy <= 0.0 {
            return Err(format!(
                "rotors[{i}] ({}): position {:?} is not PX4 quad_x motor {} (x sign {sx}, y sign {sy} in FLU)",
                rotor.name, rotor.position_m, i + 1
            ));
        }
    }
    let px4 = &vehicle.px4;
    let mut lines = vec![
        "#!/bin/sh".to_string(),
        "#".to_string(),
        format!("# @name {AIRFRAME_NAME}: written by lolnmpc px4-fly from its vehicle file"),
        "# @type Quadrotor x".to_string(),
        "#".to_string(),
        ". ${R}etc/init.d/rc.mc_defaults".to_string(),
        "set MIXER quad_x".to_string(),
    ];
    let mut set = |name: &str, value: String| lines.push(format!("param set-default {name} {value}"));
    for (axis, gains, limit) in [("ROLLRATE", &px4.roll, "RR"), ("PITCHRATE", &px4.pitch, "PR"), ("YAWRATE", &px4.yaw, "YR")] {
        set(&format!("MC_{axis}_P"), format!("{}", gains.p));
        set(&format!("MC_{axis}_I"), format!("{}", gains.i));
        set(&format!("MC_{axis}_D"), format!("{}", gains.d));
        set(&format!("MC_{axis}_K"), format!("{}", gains.k));
        set(&format!("MC_{axis}_FF"), format!("{}", gains.ff));
        set(&format!("MC_{limit}_INT_LIM"), format!("{}", gains.int_lim));
    }
    set("MC_AIRMODE", format!("{}", px4.mc_airmode as u8));
    // PX4 v1.13's Commander rewrites MC_AIRMODE 2 to 1 at start-up while the
    // stick arm gesture is on (its default; Commander.cpp, "Yaw Airmode
    // requires disabling the stick arm gesture"): without this line PX4 SITL
    // mixes yaw apart from roll and pitch, unlike the vehicle file and the
    // plant. There is no RC stick to arm with here.
    set("MAN_ARM_GESTURE", "0".into());
    set("THR_MDL_FAC", format!("{}", px4.thr_mdl_fac));
    set("IMU_GYRO_CUTOFF", format!("{}", px4.gyro_cutoff_hz));
    set("IMU_DGYRO_CUTOFF", format!("{}", px4.dgyro_cutoff_hz));
    set("PWM_MAIN_MIN", format!("{}", px4.pwm_min_us));
    set("PWM_MAIN_MAX", format!("{}", px4.pwm_max_us));
    // Flying without RC or a ground station, from an offboard computer.
    set("COM_RC_IN_MODE", "4".into());
    set("NAV_RCL_ACT", "0".into());
    set("NAV_DLL_ACT", "0".into());
    set("COM_OF_LOSS_T", "0.5".into());
    set("COM_OBL_ACT", "0".into());
    // No RC is not a failsafe in OFFBOARD (bit 2 of the RC-loss exceptions).
    set("COM_RCL_EXCEPT", "4".into());
    set("COM_DISARM_PRFLT", "-1".into());
    // The plant's GPS fixes carry no delay (EKF2 assumes 110 ms by default,
    // which would put its position 110 ms of motion ahead of the truth).
    set("EKF2_GPS_DELAY", "0".into());
    // The simulated field has zero declination and is not the world magnetic model's.
    set("EKF2_DECL_TYPE", "0".into());
    set("EKF2_MAG_DECL", "0".into());
    set("EKF2_MAG_CHECK", "0".into());
    set("COM_ARM_MAG_STR", "0".into());
    lines.push(String::new());
    Ok(lines.join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_vehicle_is_a_quad_x_with_its_gains() {
        let vehicle = VehicleConfig::paper();
        let script = airframe_script(&vehicle).unwrap();
        assert!(script.contains("set MIXER quad_x\n"));
        assert!(script.contains(&format!("param set-default MC_ROLLRATE_P {}\n", vehicle.px4.roll.p)));
        assert!(script.contains(&format!("param set-default MC_YR_INT_LIM {}\n", vehicle.px4.yaw.int_lim)));
        assert!(script.contains(&format!("param set-default IMU_GYRO_CUTOFF {}\n", vehicle.px4.gyro_cutoff_hz)));
    }

    #[test]
    fn yaw_airmode_survives_px4s_arm_gesture_rule() {
        // The paper's MC_AIRMODE 2 stands only with the stick arm gesture off.
        let vehicle = VehicleConfig::paper();
        let script = airframe_script(&vehicle).unwrap();
        assert!(script.contains("param set-default MC_AIRMODE 2\n"), "{script}");
        assert!(script.contains("param set-default MAN_ARM_GESTURE 0\n"), "{script}");
    }

    #[test]
    fn a_rotor_out_of_quad_x_order_is_named() {
        let mut vehicle = VehicleConfig::paper();
        vehicle.rotors.swap(0, 2);
        let error = airframe_script(&vehicle).unwrap_err();
        assert!(error.starts_with("rotors[0] (m3_front_left)") && error.contains("quad_x motor 1"), "{error}");
    }
}
