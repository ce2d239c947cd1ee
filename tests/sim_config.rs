//! The vehicle configuration: the shipped paper vehicle, the throttle model,
//! and the errors bad files get (naming the file and the key).
#![cfg(feature = "sim")]

use std::path::PathBuf;

use lolnmpc::sim::{Airmode, BodyRateSource, Spin, ThrottleModel, VehicleConfig};

const PAPER: &str = include_str!("../config/vehicle/paper.toml");

/// Writes `text` to a fresh file in the temp dir and returns its path.
fn vehicle_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc-sim-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The paper file with one line replaced (the old line must exist).
fn paper_with(old: &str, new: &str) -> String {
    assert!(
        PAPER.contains(old),
        "fixture line `{old}` not in paper.toml"
    );
    PAPER.replacen(old, new, 1)
}

/// Loads the edited file and returns the error message.
fn load_error(name: &str, text: &str) -> (String, String) {
    let path = vehicle_file(name, text);
    let message = VehicleConfig::from_file(&path)
        .expect_err("the file must be rejected")
        .to_string();
    (message, path.display().to_string())
}

#[test]
fn paper_vehicle_has_the_reference_numbers() {
    // PARAMETERS.md sections 1 and 2.
    let c = VehicleConfig::paper();
    assert_eq!(c.body.mass_kg, 1.21);
    assert_eq!(c.body.inertia_kg_m2, [0.007, 0.007, 0.010]);
    assert_eq!(c.body.drag_n_s_m, [0.28, 0.35, 0.70]);
    assert_eq!(c.simulation.gravity_m_s2, 9.8066);
    assert!(c.simulation.physics_rate_hz >= 1000.0);
    assert_eq!(c.propulsion.max_thrust_n, 20.21);
    assert_eq!((c.propulsion.esc_idle, c.propulsion.esc_gain), (0.15, 0.85));
    assert_eq!(
        (c.propulsion.motor_tau_up_s, c.propulsion.motor_tau_down_s),
        (0.0486, 0.0545)
    );
    assert_eq!(c.propulsion.yaw_moment_arm_m, 0.012);
    assert_eq!(c.propulsion.rotor_drag_n_s_m, 0.1);
    let positions: Vec<[f64; 3]> = c.rotors.iter().map(|r| r.position_m).collect();
    assert_eq!(
        positions,
        [
            [0.095, -0.117, 0.0],
            [-0.095, 0.117, 0.0],
            [0.095, 0.117, 0.0],
            [-0.095, -0.117, 0.0]
        ]
    );
    let spins: Vec<Spin> = c.rotors.iter().map(|r| r.spin).collect();
    assert_eq!(spins, [Spin::Ccw, Spin::Ccw, Spin::Cw, Spin::Cw]);
    assert_eq!(c.px4.rate_loop_hz, 250.0);
    assert_eq!(c.px4.mc_airmode, Airmode::RollPitchYaw);
    assert_eq!(
        (c.px4.roll.p, c.px4.roll.i, c.px4.roll.d),
        (0.042, 0.08, 0.0015)
    );
    assert_eq!(
        (c.px4.pitch.p, c.px4.pitch.i, c.px4.pitch.d),
        (0.042, 0.08, 0.0015)
    );
    assert_eq!((c.px4.yaw.p, c.px4.yaw.i, c.px4.yaw.d), (0.2, 0.1, 0.0));
    assert_eq!(
        (c.px4.roll.int_lim, c.px4.pitch.int_lim, c.px4.yaw.int_lim),
        (0.3, 0.3, 0.3)
    );
    assert_eq!((c.px4.gyro_cutoff_hz, c.px4.dgyro_cutoff_hz), (30.0, 30.0));
    // SITL's PWM range (PWM_DEFAULT_MIN/MAX), no command latency.
    assert_eq!((c.px4.pwm_min_us, c.px4.pwm_max_us), (1000, 2000));
    assert_eq!(c.px4.command_latency_s, 0.0);
    assert_eq!(c.sensing.state_rate_hz, 100.0);
    assert_eq!(c.sensing.rpm_telemetry_rate_hz, 65.0);
}

#[test]
fn throttle_model_matches_the_reference_formula() {
    // PARAMETERS.md: throttle = 0.26 sqrt(F/4) - 0.1765, constants rounded to ~3 digits.
    let model = ThrottleModel::new(&VehicleConfig::paper());
    for thrust in [2.0, 5.0, 11.87, 20.0, 40.0, 53.4, 80.0] {
        let reference = 0.26 * (thrust / 4.0f64).sqrt() - 0.1765;
        let throttle = model.throttle(thrust);
        assert!(
            (throttle - reference).abs() < 0.01 * (thrust / 4.0f64).sqrt() * 0.26 + 1e-3,
            "F = {thrust}: {throttle} vs {reference}"
        );
        assert!(
            (model.thrust(throttle) - thrust).abs() < 1e-9 * thrust,
            "round trip at F = {thrust}"
        );
    }
    // Full throttle gives the four rotors' maximum thrust.
    assert!((model.thrust(1.0) - 4.0 * 20.21).abs() < 1e-9);
}

#[test]
fn throttle_model_inverts_the_thrust_curve() {
    let mut config = VehicleConfig::paper();
    config.px4.thr_mdl_fac = 0.3;
    let model = ThrottleModel::new(&config);
    for throttle in [0.0, 0.1, 0.45, 0.8, 1.0] {
        let thrust = model.thrust(throttle);
        assert!(
            (model.throttle(thrust) - throttle).abs() < 1e-12,
            "throttle {throttle}"
        );
    }
}

#[test]
fn unknown_key_is_named() {
    let (message, file) = load_error(
        "unknown.toml",
        &paper_with("mass_kg = 1.21", "mass_kg = 1.21\nmas_kg = 1.2"),
    );
    assert!(message.contains(&file), "{message}");
    assert!(message.contains("mas_kg"), "{message}");
    assert!(message.contains("unknown field"), "{message}");
}

#[test]
fn missing_key_is_named() {
    let (message, file) = load_error("missing.toml", &paper_with("motor_tau_up_s = 0.0486", ""));
    assert!(message.contains(&file), "{message}");
    assert!(
        message.contains("missing field `motor_tau_up_s`"),
        "{message}"
    );
}

#[test]
fn negative_mass_is_rejected() {
    let (message, file) = load_error(
        "mass.toml",
        &paper_with("mass_kg = 1.21", "mass_kg = -1.21"),
    );
    assert!(message.starts_with(&file), "{message}");
    assert!(message.contains("body.mass_kg = -1.21"), "{message}");
}

#[test]
fn non_positive_time_constant_is_rejected() {
    let (message, file) = load_error(
        "tau.toml",
        &paper_with("motor_tau_down_s = 0.0545", "motor_tau_down_s = 0.0"),
    );
    assert!(message.starts_with(&file), "{message}");
    assert!(
        message.contains("propulsion.motor_tau_down_s = 0"),
        "{message}"
    );
}

#[test]
fn physics_slower_than_1khz_is_rejected() {
    let (message, file) = load_error(
        "rate.toml",
        &paper_with("physics_rate_hz = 1000.0", "physics_rate_hz = 500.0"),
    );
    assert!(message.starts_with(&file), "{message}");
    assert!(
        message.contains("simulation.physics_rate_hz = 500"),
        "{message}"
    );
}

#[test]
fn rate_loop_must_divide_the_physics_rate() {
    let (message, _) = load_error(
        "loop.toml",
        &paper_with("rate_loop_hz = 250.0", "rate_loop_hz = 300.0"),
    );
    assert!(
        message.contains("simulation.physics_rate_hz") && message.contains("px4.rate_loop_hz"),
        "{message}"
    );
}

#[test]
fn airmode_out_of_range_is_rejected() {
    let (message, file) = load_error(
        "airmode.toml",
        &paper_with("mc_airmode = 2", "mc_airmode = 3"),
    );
    assert!(message.contains(&file), "{message}");
    assert!(
        message.contains("mc_airmode") && message.contains("expected 0, 1 or 2"),
        "{message}"
    );
}

#[test]
fn rotor_out_of_px4_order_is_rejected() {
    let text = paper_with(
        "position_m = [0.095, -0.117, 0.0]",
        "position_m = [0.095, 0.117, 0.0]",
    );
    let (message, file) = load_error("order.toml", &text);
    assert!(message.starts_with(&file), "{message}");
    assert!(
        message.contains("rotors[0].position_m") && message.contains("front-right"),
        "{message}"
    );
}

#[test]
fn wrong_spin_is_rejected() {
    let text = paper_with(
        "name = \"m3_front_left\"\nposition_m = [0.095, 0.117, 0.0]\nspin = \"cw\"",
        "name = \"m3_front_left\"\nposition_m = [0.095, 0.117, 0.0]\nspin = \"ccw\"",
    );
    let (message, _) = load_error("spin.toml", &text);
    assert!(message.contains("rotors[2].spin = ccw"), "{message}");
}

#[test]
fn missing_file_is_named() {
    let error = VehicleConfig::from_file("/nonexistent/vehicle.toml")
        .unwrap_err()
        .to_string();
    assert!(error.contains("/nonexistent/vehicle.toml"), "{error}");
}

#[test]
fn every_shipped_vehicle_file_loads() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("config/vehicle");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            VehicleConfig::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 2, "paper.toml and px4_default_gains.toml at least");
    let defaults = VehicleConfig::from_file(dir.join("px4_default_gains.toml")).unwrap();
    assert_eq!(
        (
            defaults.px4.roll.p,
            defaults.px4.roll.i,
            defaults.px4.roll.d
        ),
        (0.15, 0.2, 0.003)
    );
    assert_eq!(defaults.body, VehicleConfig::paper().body);
}

#[test]
fn filter_cutoffs_are_zero_or_below_nyquist() {
    // 0 turns a filter off (PX4's semantics); below 1 Hz or at or above half the 250 Hz loop is an error.
    for key in ["gyro_cutoff_hz", "dgyro_cutoff_hz"] {
        let line = format!("{key} = 30.0");
        let off = paper_with(&line, &format!("{key} = 0.0"));
        VehicleConfig::from_toml_str(&off, "off.toml").unwrap_or_else(|e| panic!("{e}"));
        let (message, file) = load_error("cutoff.toml", &paper_with(&line, &format!("{key} = 125.0")));
        assert!(message.starts_with(&file), "{message}");
        assert!(message.contains(&format!("px4.{key} = 125")) && message.contains("0 (filter off)"), "{message}");
        // A filter that passes nothing the loop needs (Butterworth delay sqrt(2) / (2 pi f) > 0.2 s) is a broken file.
        let (message, _) = load_error("cutoff.toml", &paper_with(&line, &format!("{key} = 1e-9")));
        assert!(message.contains(&format!("px4.{key} = 0.000000001")) && message.contains("[1, 125)"), "{message}");
        let lowest = paper_with(&line, &format!("{key} = 1.0"));
        VehicleConfig::from_toml_str(&lowest, "lowest.toml").unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn pwm_range_latency_and_rate_source_are_checked() {
    let (message, _) = load_error("pwm.toml", &paper_with("pwm_min_us = 1000", "pwm_min_us = 1500"));
    assert!(message.contains("px4.pwm_min_us = 1500: expected a value in [800, 1400]"), "{message}");
    let (message, _) = load_error("pwm.toml", &paper_with("pwm_max_us = 2000", "pwm_max_us = 2500"));
    assert!(message.contains("px4.pwm_max_us = 2500"), "{message}");
    let (message, _) = load_error(
        "latency.toml",
        &paper_with("command_latency_s = 0.0", "command_latency_s = -0.01"),
    );
    assert!(message.contains("px4.command_latency_s = -0.01"), "{message}");
    let (message, _) = load_error(
        "source.toml",
        &paper_with("body_rate_source = \"true\"", "body_rate_source = \"gyro\""),
    );
    assert!(message.contains("body_rate_source") && message.contains("px4_filtered"), "{message}");
    let (message, _) = load_error(
        "correlation.toml",
        &paper_with("estimate_error_correlation_s = [0.0, 0.0, 0.0]", "estimate_error_correlation_s = [1.2, -0.3, 0.0]"),
    );
    let line = PAPER.lines().position(|l| l.starts_with("estimate_error_correlation_s")).unwrap() + 1;
    assert!(
        message.contains(&format!("correlation.toml:{line}: sensing.estimate_error_correlation_s[1] = -0.3: expected a value in [0, 60]")),
        "{message}"
    );
}

#[test]
fn every_simplest_form_of_docs_plant_fidelity_is_a_valid_vehicle() {
    // The table "Simplest form of each plant element" in docs/plant-fidelity.md.
    let forms: [(&str, &[(&str, &str)]); 8] = [
        ("D term off", &[("d = 0.0015", "d = 0.0"), ("d = 0.0015", "d = 0.0")]),
        ("raw derivative", &[("dgyro_cutoff_hz = 30.0", "dgyro_cutoff_hz = 0.0")]),
        ("gyro filter off", &[("gyro_cutoff_hz = 30.0", "gyro_cutoff_hz = 0.0")]),
        ("symmetric motors", &[("motor_tau_down_s = 0.0545", "motor_tau_down_s = 0.0486")]),
        ("no ESC offset", &[("esc_idle = 0.15", "esc_idle = 0.0"), ("esc_gain = 0.85", "esc_gain = 1.0")]),
        ("no rotor drag", &[("rotor_drag_n_s_m = 0.1", "rotor_drag_n_s_m = 0.0")]),
        ("no estimator lag", &[("rpm_telemetry_rate_hz = 65.0", "rpm_telemetry_rate_hz = 1000.0")]),
        (
            "model arm length and f_max",
            &[
                ("[0.095, -0.117, 0.0]", "[0.15, -0.15, 0.0]"),
                ("[-0.095, 0.117, 0.0]", "[-0.15, 0.15, 0.0]"),
                ("[0.095, 0.117, 0.0]", "[0.15, 0.15, 0.0]"),
                ("[-0.095, -0.117, 0.0]", "[-0.15, -0.15, 0.0]"),
                ("max_thrust_n = 20.21", "max_thrust_n = 17.0"),
            ],
        ),
    ];
    for (name, edits) in forms {
        let mut text = PAPER.to_string();
        for (old, new) in edits {
            assert!(text.contains(old), "{name}: `{old}` not in paper.toml");
            text = text.replacen(old, new, 1);
        }
        let config = VehicleConfig::from_toml_str(&text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_ne!(config, VehicleConfig::paper(), "{name}: changed nothing");
    }
    // The other simplest forms are the shipped file's own values.
    let shipped = VehicleConfig::paper();
    let s = &shipped.sensing;
    assert_eq!(shipped.px4.command_latency_s, 0.0);
    assert_eq!(s.body_rate_source, BodyRateSource::True);
    assert_eq!(
        [s.latency_s, s.position_noise_m, s.attitude_noise_rad, s.velocity_noise_m_s, s.rate_noise_rad_s, s.rotor_speed_noise],
        [0.0; 6]
    );
}
