//! PX4 1.13 MultirotorMixer, quad_x: hand-computed cases for each airmode,
//! saturation at both ends, the half-gain second pass, the yaw headroom,
//! THR_MDL_FAC and the saturation flags. (PX4's own outputs:
//! tests/sim_px4_golden.rs.)
#![cfg(feature = "sim")]

use std::f64::consts::FRAC_1_SQRT_2;

use lolnmpc::sim::{Airmode, Mixer, MixerStatus, Saturation, VehicleConfig};

/// Hand arithmetic below is carried to 5 decimals.
const TOL: f64 = 1e-4;

/// The paper vehicle's mixer with the given airmode.
fn mixer(airmode: Airmode) -> Mixer {
    let mut config = VehicleConfig::paper();
    config.px4.mc_airmode = airmode;
    Mixer::new(&config)
}

/// Mixes in f32 as PX4; returns the outputs mapped back to [0, 1] and every
/// per-axis flag the mixer raised.
fn mixed(mixer: &Mixer, torque: [f64; 3], thrust: f64) -> ([f64; 4], Saturation) {
    let (out, status) = mix_status(mixer, torque, thrust);
    (out, status.axes())
}

fn mix_status(mixer: &Mixer, torque: [f64; 3], thrust: f64) -> ([f64; 4], MixerStatus) {
    let (out, status) = mixer.mix(torque.map(|t| t as f32), thrust as f32);
    (out.map(|o| (f64::from(o) + 1.0) / 2.0), status)
}

fn assert_outputs(found: [f64; 4], expected: [f64; 4]) {
    for (f, e) in found.iter().zip(expected) {
        assert!(
            (f - e).abs() < TOL,
            "outputs {found:?}, expected {expected:?}"
        );
    }
}

const NONE: Saturation = Saturation {
    positive: [false; 3],
    negative: [false; 3],
};

#[test]
fn unsaturated_mix_is_the_table_in_every_airmode() {
    // roll 0.1, pitch 0.05, yaw 0.02, thrust 0.5 through the rows
    // m1 (-h, h, 1), m2 (h, -h, 1), m3 (h, h, -1), m4 (-h, -h, -1), h = 0.70711.
    for airmode in [Airmode::Disabled, Airmode::RollPitch, Airmode::RollPitchYaw] {
        let (out, sat) = mixed(&mixer(airmode), [0.1, 0.05, 0.02], 0.5);
        assert_outputs(out, [0.48464, 0.55536, 0.58607, 0.37393]);
        assert_eq!(sat, NONE);
    }
}

#[test]
fn airmode_2_shifts_thrust_down_at_the_top() {
    // thrust 0.9, roll 0.3: m2, m3 at 1.11213 -> thrust shifted by -0.11213.
    let (out, sat) = mixed(&mixer(Airmode::RollPitchYaw), [0.3, 0.0, 0.0], 0.9);
    assert_outputs(out, [0.57574, 1.0, 1.0, 0.57574]);
    assert_eq!(sat, NONE);
}

#[test]
fn low_end_each_airmode() {
    // thrust 0.1, roll 0.3: raw (-0.11213, 0.31213, 0.31213, -0.11213).
    // Disabled: thrust may not rise; roll is cut by 0.15858 -> (0, 0.2, 0.2, 0).
    let (out, sat) = mixed(&mixer(Airmode::Disabled), [0.3, 0.0, 0.0], 0.1);
    assert_outputs(out, [0.0, 0.2, 0.2, 0.0]);
    // m1 (-h, h, 1) and m4 (-h, -h, -1) at the lower limit.
    assert_eq!(
        sat,
        Saturation {
            positive: [true, true, true],
            negative: [false, true, true]
        }
    );
    // Roll/pitch airmodes raise the thrust by 0.11213 and keep the roll.
    let (out, sat) = mixed(&mixer(Airmode::RollPitch), [0.3, 0.0, 0.0], 0.1);
    assert_outputs(out, [0.0, 0.42426, 0.42426, 0.0]);
    assert_eq!(
        sat,
        Saturation {
            positive: [false, false, true],
            negative: [false, false, true]
        }
    );
    let (out, sat) = mixed(&mixer(Airmode::RollPitchYaw), [0.3, 0.0, 0.0], 0.1);
    assert_outputs(out, [0.0, 0.42426, 0.42426, 0.0]);
    assert_eq!(sat, NONE);
}

#[test]
fn status_bits_and_anti_windup_flags_are_px4s() {
    // The low-end case of airmode 0 above: valid (bit 0), motor_neg (2), roll_pos (3),
    // pitch_pos (5), pitch_neg (6), yaw_pos (7), yaw_neg (8), thrust_pos (9).
    let (_, status) = mix_status(&mixer(Airmode::Disabled), [0.3, 0.0, 0.0], 0.1);
    assert_eq!(status.bits(), 1 + 4 + 8 + 32 + 64 + 128 + 256 + 512);
    // The rate controller gets one direction per axis, positive first.
    assert_eq!(
        status.anti_windup(),
        Saturation {
            positive: [true, true, true],
            negative: [false; 3]
        }
    );
    // Airmode 2 at the top: thrust shifted, motor_pos only.
    let (_, status) = mix_status(&mixer(Airmode::RollPitchYaw), [0.3, 0.0, 0.0], 0.9);
    assert_eq!(status.bits(), 1 + 2);
}

#[test]
fn airmode_2_sacrifices_yaw_first() {
    // thrust 0.5, roll 0.5, yaw 0.5: raw (0.64645, 1.35355, 0.35355, -0.35355);
    // the thrust shift cancels (k_min + k_max = 0), the yaw shift is -0.35355.
    let (out, sat) = mixed(&mixer(Airmode::RollPitchYaw), [0.5, 0.0, 0.5], 0.5);
    assert_outputs(out, [1.0 - FRAC_1_SQRT_2, 1.0, FRAC_1_SQRT_2, 0.0]);
    assert_eq!(sat, NONE);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let roll = h * (-out[0] + out[1] + out[2] - out[3]) / 2.0;
    let yaw = (out[0] + out[1] - out[2] - out[3]) / 4.0;
    assert!((roll - 0.5).abs() < TOL, "roll kept: {roll}");
    assert!((yaw - 0.14645).abs() < TOL, "yaw reduced: {yaw}");
}

#[test]
fn yaw_headroom_above_full_thrust() {
    // thrust 0.9, yaw 0.3: (1.2, 1.2, 0.6, 0.6).
    // Airmode 2 lowers the thrust and keeps the yaw.
    let (out, _) = mixed(&mixer(Airmode::RollPitchYaw), [0.0, 0.0, 0.3], 0.9);
    assert_outputs(out, [1.0, 1.0, 0.4, 0.4]);
    // Airmodes 0 and 1: yaw cut to the 1.15 headroom (-0.05), then thrust reduced (-0.15).
    for airmode in [Airmode::Disabled, Airmode::RollPitch] {
        let (out, sat) = mixed(&mixer(airmode), [0.0, 0.0, 0.3], 0.9);
        assert_outputs(out, [1.0, 1.0, 0.5, 0.5]);
        assert_eq!(sat, NONE);
    }
}

#[test]
fn half_gain_second_pass_equilibrates() {
    // Disabled, thrust 0.5, roll 0.2, pitch 1.0: raw (1.06569, -0.06569, 1.34853, -0.34853).
    // Roll pass: k1 = -0.4 flips the imbalance, k2 = 0.5 * 0.4 = 0.2 levels it (roll -> 0);
    // pitch pass: k1 = -0.29289 -> (1, 0, 1, 0). Without the half pass it would end at
    // (1, 0, 0.71716, 0.28284).
    let (out, sat) = mixed(&mixer(Airmode::Disabled), [0.2, 1.0, 0.0], 0.5);
    assert_outputs(out, [1.0, 0.0, 1.0, 0.0]);
    // m2 (h, -h, 1) and m4 (-h, -h, -1) at the lower limit.
    assert_eq!(
        sat,
        Saturation {
            positive: [true, true, true],
            negative: [true, false, true]
        }
    );
}

#[test]
fn saturation_at_both_ends_airmode_2() {
    // thrust 0.9, roll 1.0: raw (0.19289, 1.60711, 1.60711, 0.19289); thrust k1 = -0.60711,
    // k2 = 0.5 * 0.41421 -> (-0.20711, 1.20711, 1.20711, -0.20711), clipped to [0, 1].
    let (out, sat) = mixed(&mixer(Airmode::RollPitchYaw), [1.0, 0.0, 0.0], 0.9);
    assert_outputs(out, [0.0, 1.0, 1.0, 0.0]);
    assert_eq!(sat, NONE);
}

#[test]
fn inputs_are_clamped_as_px4_does() {
    // Torques beyond +-1 and thrust beyond [0, 1] are constrained before mixing.
    let m = mixer(Airmode::RollPitchYaw);
    assert_eq!(m.mix([3.0, 0.0, 0.0], 2.0), m.mix([1.0, 0.0, 0.0], 1.0));
    let (out, _) = m.mix([0.0; 3], -0.5);
    assert_eq!(out, [-1.0; 4]);
}

#[test]
fn thrust_model_factor_inverts_the_quadratic() {
    // THR_MDL_FAC a: the output pwm solves (1 - a) pwm + a pwm^2 = u.
    let mut config = VehicleConfig::paper();
    config.px4.thr_mdl_fac = 0.3;
    let (out, _) = mixed(&Mixer::new(&config), [0.0; 3], 0.5);
    for pwm in out {
        assert!((0.7 * pwm + 0.3 * pwm * pwm - 0.5).abs() < 1e-6);
        assert!((pwm - 0.57338).abs() < TOL);
    }
}

#[test]
fn rate_commands_make_torques_of_their_sign_on_the_plant() {
    // End to end through the FLU/FRD boundary: a positive FLU rate command on
    // a test stand (gyro reads 0) -> PX4 -> mixer -> ESC -> rotor speeds ->
    // the plant's torque has that sign on that axis and none on the others.
    use lolnmpc::sim::{LowLevelController, Propulsion, Vehicle, VehicleState};
    use nalgebra::{UnitQuaternion, Vector3, Vector4};
    let config = VehicleConfig::paper();
    let propulsion = Propulsion::new(&config.propulsion);
    let vehicle = Vehicle::new(&config);
    for axis in 0..3 {
        let mut px4 = LowLevelController::new(&config, Vector3::zeros());
        let outputs = px4.update(0, Vector3::zeros(), Vector3::ith(axis, 1.0), 0.5);
        let state = VehicleState {
            position: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            velocity: Vector3::zeros(),
            body_rate: Vector3::zeros(),
            rotor_speed: Vector4::from(outputs.map(|u| propulsion.speed_reference(u))),
        };
        let (_, torque) = vehicle.wrench(&state);
        assert!(torque[axis] > 1e-3, "axis {axis}: torque {torque}");
        for other in (0..3).filter(|&o| o != axis) {
            assert!(torque[other].abs() < 1e-12, "axis {axis}: torque {torque}");
        }
    }
}
