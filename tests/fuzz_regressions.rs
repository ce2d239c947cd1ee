//! Every bad input the fuzzers (or the review of their harness) found, with
//! the precise error it now gets. The inputs live in
//! `fuzz/regressions/<target>/` and go through the fuzz targets' own entry
//! points (`fuzz/src/lib.rs`); `tests/fuzz_corpus.rs` replays them too.
#![cfg(feature = "cli")]

// Only the entry points of the targets with regressions are used here.
#[allow(dead_code)]
#[path = "../fuzz/src/lib.rs"]
mod entries;

use std::path::Path;

use lolnmpc::ident::parse_tuning_file;
use lolnmpc::traj::{parse_trajectory, Sample, TrajFormat, Trajectory};
use nalgebra::{Vector3, Vector4};

/// The bytes of regression input `target/name`.
fn input(target: &str, name: &str) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions").join(target).join(name);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn rejection(entry: fn(&[u8]) -> Result<(), String>, target: &str, name: &str) -> String {
    match entry(&input(target, name)) {
        Ok(()) => panic!("{target}/{name} was accepted"),
        Err(message) => message,
    }
}

#[test]
fn a_trajectory_file_longer_than_an_hour_is_rejected_at_the_row() {
    // Was: resampling to the 10 ms reference grid tried to allocate 800 GB.
    assert_eq!(
        rejection(entries::traj_csv, "traj_csv", "duration_1e9_s.csv"),
        "fuzz-input:3:1: found t = 1e9, expected |t| <= 1000000 s (the physical range of a quadrotor's reference)"
    );
    // Within the time range, the duration is checked at the row as before.
    assert_eq!(
        parse_trajectory(Path::new("f.csv"), "0,0,0,0,0,0,0,0,0,0\n5000,0,0,0,0,0,0,0,0,0\n").unwrap_err().to_string(),
        "f.csv:2:1: found time 5000, 5000 s after the first row's 0, expected a trajectory of at most 3600 s"
    );
}

#[test]
fn a_trajectory_file_whose_duration_overflows_is_rejected_at_the_row() {
    // Was: accepted with an infinite duration (t from -1e308 to 1e308), which
    // made every interpolated sample NaN; now its first time is out of range.
    assert_eq!(
        rejection(entries::traj_csv, "traj_csv", "duration_overflows.csv"),
        "fuzz-input:2:1: found t = -1e308, expected |t| <= 1000000 s (the physical range of a quadrotor's reference)"
    );
}

#[test]
fn a_position_of_1e308_is_rejected_at_its_row_and_column() {
    // Was: accepted; `traj plot` and `fly` then hung on the infinite plot range.
    assert_eq!(
        rejection(entries::traj_csv, "traj_csv", "position_1e308.csv"),
        "fuzz-input:2:2: found p_x = -1e308, expected |p_x| <= 10000 m (the physical range of a quadrotor's reference)"
    );
}

#[test]
fn a_pmm_acceleration_of_1e9_is_rejected_at_its_row_and_column() {
    // Was: accepted; the reference asked for 1e8 g.
    assert_eq!(
        rejection(entries::traj_csv, "traj_csv", "pmm_acceleration_1e9.csv"),
        "fuzz-input:2:8: found a_x = 1e9, expected |a_x| <= 200 m/s^2 (the physical range of a quadrotor's reference)"
    );
}

#[test]
fn a_native_file_with_a_byte_order_mark_is_read() {
    // Was: the header was read as data ("found `\u{feff}t`, expected a number").
    let data = input("traj_csv", "native_with_bom.csv");
    assert_eq!(entries::traj_csv(&data), Ok(()));
    let (traj, format) = parse_trajectory(Path::new("f.csv"), std::str::from_utf8(&data).unwrap()).unwrap();
    assert_eq!(format, TrajFormat::Native);
    assert_eq!(traj.samples()[1].p, Vector3::new(1.0, 0.0, 1.0));
}

#[test]
fn a_cpc_row_with_a_zero_quaternion_is_rejected() {
    // Was: accepted, and the interpolated attitude reference was 0/0 = NaN.
    assert_eq!(
        rejection(entries::traj_csv, "traj_csv", "cpc_zero_quaternion.csv"),
        "fuzz-input:2:5: found a quaternion of norm 0, expected a unit quaternion (norm 1 within 0.001)"
    );
}

#[test]
fn a_trajectory_with_a_non_unit_quaternion_cannot_be_built() {
    let mut samples: Vec<Sample> =
        [0.0, 1.0].iter().map(|&t| Sample::kinematic(t, Vector3::zeros(), Vector3::zeros(), Vector3::zeros())).collect();
    samples[0].q = Some(Vector4::new(1.0, 0.0, 0.0, 0.0));
    samples[1].q = Some(Vector4::new(0.5, 0.5, 0.5, 0.0));
    let error = Trajectory::new(samples, false).unwrap_err();
    assert_eq!(
        error.to_string(),
        format!("invalid samples[1].q: norm {}, expected a unit quaternion (norm 1 within 0.001)", 0.75f64.sqrt())
    );
}

#[test]
fn a_native_header_not_starting_with_t_is_detected_as_native() {
    // Was: "found 21 fields and no header" although docs/trajectory-csv.md
    // lets native columns come in any order.
    let data = input("traj_csv", "native_t_not_first.csv");
    assert_eq!(entries::traj_csv(&data), Ok(()));
    let text = std::str::from_utf8(&data).unwrap();
    let (traj, format) = parse_trajectory(Path::new("f.csv"), text).unwrap();
    assert_eq!(format, TrajFormat::Native);
    let times: Vec<f64> = traj.samples().iter().map(|s| s.t).collect();
    assert_eq!(times, [0.0, 0.5, 1.0]);
    assert_eq!(traj.samples()[1].p, Vector3::new(0.1, 0.0, 1.0));
}

#[test]
fn a_trajectory_longer_than_an_hour_cannot_be_built() {
    let at = |t: f64| Sample::kinematic(t, Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let error = Trajectory::new(vec![at(0.0), at(3600.5)], false).unwrap_err();
    assert_eq!(error.to_string(), "invalid samples: duration 3600.5 s, expected at most 3600 s");
    assert!(Trajectory::new(vec![at(-1.0), at(3599.0)], false).is_ok());
}

#[test]
fn resampling_to_more_than_the_step_limit_is_an_error() {
    let at = |t: f64| Sample::kinematic(t, Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let traj = Trajectory::new(vec![at(0.0), at(10.0)], false).unwrap();
    let dt = 2f64.powi(-20); // exact: 10 s is 10 * 2^20 steps
    assert_eq!(
        traj.resample(dt).unwrap_err().to_string(),
        format!("invalid dt: {dt} s gives 10485760 steps over 10 s, expected at most 3600000 steps")
    );
    assert_eq!(traj.resample(1e-3).unwrap().samples().len(), 10_001);
}

#[test]
fn a_vehicle_latency_of_1e12_s_is_rejected() {
    // Was: the sensing reserved one snapshot per physics step of latency,
    // 1e15 of them (an allocation of 2.9 PB).
    assert_eq!(
        rejection(entries::vehicle_toml, "vehicle_toml", "latency_1e12_s.toml"),
        "fuzz-input:87: sensing.latency_s = 1000000000000: expected a value in [0, 1]"
    );
}

#[test]
fn a_physics_rate_of_1e12_hz_is_rejected() {
    // Was: accepted; the physics step rounded to 0 ns and the simulator then
    // refused every time step ("a positive whole multiple of the physics step 0 s").
    assert_eq!(
        rejection(entries::vehicle_toml, "vehicle_toml", "physics_rate_1e12_hz.toml"),
        "fuzz-input:8: simulation.physics_rate_hz = 1000000000000: expected a value in [1000, 1000000]"
    );
}

#[test]
fn a_tuning_file_with_a_negative_mass_is_rejected_at_its_line() {
    // Was: accepted; the controller flew a model of mass -1.21 kg (then:
    // rejected by the controller, without the line).
    assert_eq!(
        rejection(entries::tuning_toml, "tuning_toml", "negative_mass.toml"),
        "fuzz-input:2: params.mass = -1.21: expected a value in [0.01, 100] kg"
    );
}

#[test]
fn a_tuning_file_with_a_zero_inertia_is_rejected_at_its_line() {
    // Was: accepted; the model's angular acceleration divides by it (then:
    // rejected by the controller, without the line). Its drag_x = -0.38 is
    // out of range too, and keys are checked in name order.
    assert_eq!(
        rejection(entries::tuning_toml, "tuning_toml", "zero_inertia.toml"),
        "fuzz-input:3: params.drag_x = -0.38: expected a value in [0, 100] N s/m"
    );
    assert_eq!(
        parse_tuning_file("t.toml", "[params]\ninertia_z = 0\n").unwrap_err(),
        "t.toml:2: params.inertia_z = 0: expected a value in [0.000001, 100] kg m^2"
    );
}

#[test]
fn an_ir_column_pointer_past_the_nonzeros_is_rejected() {
    // Was: a panic in the validator (lolnmpc-build shares it): `colind` [0, 5, 0, ...]
    // starts at 0 and ends at the 0 nonzeros, and the first column sliced row[0..5].
    assert_eq!(
        rejection(entries::ir, "ir", "colind_past_the_nonzeros.ir.json"),
        "fuzz-input: field `functions[2].outputs[1].colind[1]`: expected a pointer <= the number of nonzeros (0), found 5"
    );
}

#[test]
fn a_rate_loop_of_1e_6_hz_is_rejected() {
    // Was: accepted (a whole divisor of the physics rate); one rate-loop
    // period was then 1e6 s, 1e12 physics steps.
    assert_eq!(
        rejection(entries::vehicle_toml, "vehicle_toml", "rate_loop_1e-6_hz.toml"),
        "fuzz-input:48: px4.rate_loop_hz = 0.000001: expected a value in [50, 1000000]"
    );
}

#[test]
fn vehicle_values_outside_their_physical_range_are_rejected_at_their_line() {
    // Were: accepted; `lolnmpc fly` then printed `rmse position -0.0000 m` or
    // a crash and exited 0.
    for (name, message) in [
        ("mass_1e-9_kg.toml", "fuzz-input:13: body.mass_kg = 0.000000001: expected a value in [0.01, 100]".to_string()),
        ("mass_1e308_kg.toml", format!("fuzz-input:13: body.mass_kg = {}: expected a value in [0.01, 100]", 1e308)),
        ("rate_p_1e9.toml", "fuzz-input:68: px4.roll.p = 1000000000: expected a value in [0, 1]".to_string()),
        ("motor_tau_1e-6_s.toml", "fuzz-input:46: propulsion.motor_tau_up_s = 0.000001: expected a value in [0.001, 1]".to_string()),
        ("position_noise_1e9_m.toml", "fuzz-input:96: sensing.position_noise_m = 1000000000: expected a value in [0, 1]".to_string()),
    ] {
        assert_eq!(rejection(entries::vehicle_toml, "vehicle_toml", name), message, "{name}");
    }
}

#[test]
fn tuning_values_beyond_their_physical_range_are_rejected_at_their_line() {
    // Were: accepted; the controller fell back on every tick.
    assert_eq!(
        rejection(entries::tuning_toml, "tuning_toml", "kp_x_1e9.toml"),
        "fuzz-input:2: params.kp_x = 1000000000: expected a value in [0, 10] 1/(rad/s)"
    );
    assert_eq!(
        rejection(entries::tuning_toml, "tuning_toml", "f_max_1e9.toml"),
        "fuzz-input:2: params.f_max = 1000000000: expected a value in [0.1, 1000] N"
    );
}
