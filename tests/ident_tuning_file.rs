//! Tuning files: bad keys and values are errors naming file and key; the
//! shipped file parses, names real parameters, and the `tuned` configuration flies them.

use lolnmpc::experiment::Tuning;
use lolnmpc::ident::{lol_param_index, parse_tuning_file, px4_mapped_overrides};
use lolnmpc::sim::VehicleConfig;
use lolnmpc::models::{lol::Lol, Model};

#[test]
fn unknown_key_is_an_error_naming_file_and_key() {
    let err = parse_tuning_file(
        "config/tuning/x.toml",
        "[params]\nkp_x = 1.0\n[weights]\nz = 2.0\n",
    )
    .unwrap_err();
    assert!(
        err.contains("config/tuning/x.toml") && err.contains("weights"),
        "{err}"
    );
    let err = parse_tuning_file("a.toml", "kp_x = 1.0\n").unwrap_err();
    assert!(err.contains("a.toml") && err.contains("kp_x"), "{err}");
}

#[test]
fn non_numeric_value_is_an_error_naming_file_and_key() {
    let err =
        parse_tuning_file("config/tuning/lol.toml", "[params]\nk_mot = \"fast\"\n").unwrap_err();
    assert!(
        err.contains("config/tuning/lol.toml") && err.contains("params.k_mot"),
        "{err}"
    );
    let err = parse_tuning_file("f.toml", "[params]\nkp_z = nan\n").unwrap_err();
    assert!(
        err.contains("f.toml") && err.contains("params.kp_z"),
        "{err}"
    );
}

#[test]
fn good_file_parses_integers_and_floats() {
    let params =
        parse_tuning_file("f.toml", "# header\n[params]\nkp_x = 2\nk_mot = 4.5e-2\n").unwrap();
    assert_eq!(
        params,
        vec![("k_mot".to_string(), 0.045), ("kp_x".to_string(), 2.0)]
    );
}

#[test]
fn shipped_lol_file_names_lol_parameters_and_the_tuned_configuration_flies_them() {
    let path = "config/tuning/lol.toml";
    let text = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap();
    let params = parse_tuning_file(path, &text).unwrap();
    for (name, _) in &params {
        assert!(
            Lol::PARAM_NAMES.contains(&name.as_str()),
            "{path}: {name} is not a lol parameter"
        );
    }
    // The tuning protocol flies lol's identified low-level parameters, or
    // PX4's rate loop mapped from the vehicle file over them (`tune
    // --px4-gains`), whichever scored better on the training set (docs/tuning.md).
    let tuned = Tuning::load("tuned", "lol").unwrap();
    let flown = |name: &str| tuned.params.iter().rev().find(|(n, _)| n == name).map(|(_, v)| *v);
    let mut full = Lol::PARAM_DEFAULTS.to_vec();
    for (name, value) in &tuned.params {
        full[lol_param_index(name).unwrap()] = *value;
    }
    let px4 = px4_mapped_overrides(&VehicleConfig::paper(), &full).unwrap();
    let on_px4 = px4.iter().all(|(name, value)| flown(name) == Some(*value));
    for (name, value) in &params {
        if on_px4 && px4.iter().any(|(n, _)| n == name) {
            continue;
        }
        assert_eq!(flown(name), Some(*value), "config/tuning/tuned/lol.toml: {name} is neither the identified nor the PX4-mapped value");
    }
    assert!(tuned.settings().is_ok());
}
