//! The ablation's plant variants: each switches its element to the simplest
//! form it names and leaves the rest of the vehicle file as it is.
#![cfg(feature = "cli")]

use lolnmpc::experiment::ablation_variants;
use lolnmpc::sim::VehicleConfig;

fn variant(name: &str) -> VehicleConfig {
    let v = ablation_variants().into_iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variant {name}"));
    v.vehicle(&VehicleConfig::paper())
}

#[test]
fn every_variant_is_a_valid_vehicle_and_names_are_unique() {
    let variants = ablation_variants();
    assert_eq!(variants[0].name, "nominal");
    assert_eq!(variants[0].vehicle(&VehicleConfig::paper()), VehicleConfig::paper());
    for (i, v) in variants.iter().enumerate() {
        v.vehicle(&VehicleConfig::paper()).validate().unwrap_or_else(|e| panic!("{}: {e}", v.name));
        assert!(variants[..i].iter().all(|w| w.name != v.name), "{} twice", v.name);
    }
}

#[test]
fn variants_change_what_they_name_and_nothing_else() {
    let paper = VehicleConfig::paper();
    let mut expected = paper.clone();
    expected.propulsion.rotor_drag_n_s_m = 0.0;
    assert_eq!(variant("no_rotor_drag"), expected);

    let mut expected = paper.clone();
    for axis in [&mut expected.px4.roll, &mut expected.px4.pitch, &mut expected.px4.yaw] {
        axis.d = 0.0;
    }
    assert_eq!(variant("no_d_term"), expected);

    // PARAMETERS.md section 3: the lol model's motor lag k_mot = 0.05 s, f_max = 17 N; the
    // NMPC's rotors at (+-0.15, +-0.15) m.
    let mut expected = paper.clone();
    expected.propulsion.motor_tau_up_s = 0.05;
    expected.propulsion.motor_tau_down_s = 0.05;
    expected.propulsion.esc_idle = 0.0;
    expected.propulsion.esc_gain = 1.0;
    assert_eq!(variant("symmetric_motors"), expected);

    let geometry = variant("model_geometry");
    assert_eq!(geometry.propulsion.max_thrust_n, 17.0);
    for (rotor, original) in geometry.rotors.iter().zip(&paper.rotors) {
        assert_eq!(rotor.position_m[0], 0.15_f64.copysign(original.position_m[0]), "{}", rotor.name);
        assert_eq!(rotor.position_m[1], 0.15_f64.copysign(original.position_m[1]), "{}", rotor.name);
    }
    let mut rest = geometry.clone();
    rest.rotors = paper.rotors.clone();
    rest.propulsion.max_thrust_n = paper.propulsion.max_thrust_n;
    assert_eq!(rest, paper);

    let filtered = variant("no_gyro_filter");
    assert!(filtered.px4.gyro_cutoff_hz > 100.0 && filtered.px4.gyro_cutoff_hz < 0.5 * paper.px4.rate_loop_hz);
    let sensing = variant("ideal_sensing").sensing;
    assert_eq!(sensing.rpm_telemetry_rate_hz, paper.simulation.physics_rate_hz);
    assert_eq!((sensing.latency_s, sensing.position_noise_m, sensing.rotor_speed_noise), (0.0, 0.0, 0.0));
}
