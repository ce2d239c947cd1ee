//! Controller configuration files (`config/tuning/<config>/<model>.toml`):
//! the `paper` configuration holds the paper code's values (PARAMETERS.md
//! section 3, transcribed below), bad files are errors naming the file, the
//! line and the key, and the `tuned` files differ from `paper` only where the
//! tuning protocol says they may.
#![cfg(feature = "cli")]

use lolnmpc::experiment::{
    parse_config_file, render_config_file, search_groups, ConfigFile, ModelNames, Tuning, TRACKED_GROUPS,
};

/// PARAMETERS.md section 3: "weights Q" pos 100, att_xy 26, att_z 20, vel 2, w 2, integral 0.02,
/// motor thrust 0.2; "weights R" collective thrust 0.2, w_c 12.
fn paper_stage_weight(name: &str) -> f64 {
    match name {
        "p_x" | "p_y" | "p_z" => 100.0,
        "att_x" | "att_y" => 26.0,
        "att_z" => 20.0,
        "v_x" | "v_y" | "v_z" | "w_x" | "w_y" | "w_z" => 2.0,
        "z_x" | "z_y" | "z_z" => 0.02,
        "f_1" | "f_2" | "f_3" | "f_4" | "collective" => 0.2,
        "w_c_x" | "w_c_y" | "w_c_z" => 12.0,
        // Not in the paper: every model's soft upright constraint at its
        // declared weight (docs/flips.md).
        "tilt" => 1e4,
        other => panic!("no paper weight for {other}"),
    }
}

/// PARAMETERS.md section 3: model PID, motor model, model drag; the NMPC's rotor offsets 0.15 m.
const PAPER_PARAMS: [(&str, f64); 13] = [
    ("kp_x", 0.06),
    ("kp_y", 0.06),
    ("kp_z", 0.14),
    ("ki_x", 0.0044),
    ("ki_y", 0.0044),
    ("ki_z", 0.03),
    ("k_mot", 0.05),
    ("f_max", 17.0),
    ("drag_x", 0.38),
    ("drag_y", 0.47),
    ("drag_z", 1.5),
    ("arm_x", 0.15),
    ("arm_y", 0.15),
];

fn value(list: &[(String, f64)], name: &str) -> Option<f64> {
    list.iter().rev().find(|(n, _)| n == name).map(|(_, v)| *v)
}

#[test]
fn paper_configuration_has_the_paper_codes_values() {
    for model in ["standard", "lol"] {
        let tuning = Tuning::load("paper", model).unwrap();
        let names = ModelNames::of(model).unwrap();
        for residual in names.residuals {
            assert_eq!(value(&tuning.stage_weights, residual), Some(paper_stage_weight(residual)), "{model} {residual}");
        }
        for residual in names.terminal {
            assert_eq!(value(&tuning.terminal_weights, residual), Some(paper_stage_weight(residual)), "{model} terminal {residual}");
        }
        for (name, expected) in PAPER_PARAMS {
            if names.params.contains(&name) {
                assert_eq!(value(&tuning.params, name), Some(expected), "{model} {name}");
            }
        }
        // Section 3, "rate limits": w_max = [6, 6, 3] rad/s.
        for (state, limit) in [("w_x", 6.0), ("w_y", 6.0), ("w_z", 3.0)] {
            assert!(tuning.state_bounds.contains(&(state.to_string(), -limit, limit)), "{model} {state}");
        }
        assert!(tuning.settings().is_ok());
    }
    let lol = Tuning::load("paper", "lol").unwrap();
    assert_eq!(lol.integral_relaxation, Some(3), "section 3: relaxation from shooting node 3");
    // Collective 2.0 - 53.4 N = 4 f_max t_c^2 with f_max = 17 N: the
    // controller's throttle bounds follow the file's parameters.
    let nmpc = lolnmpc::controller::Nmpc::<lolnmpc::models::lol::Lol>::new(&lol.settings().unwrap()).unwrap();
    let t_c = nmpc.config().input_bounds[0];
    assert!((4.0 * 17.0 * t_c.lower * t_c.lower - 2.0).abs() < 1e-9 && (4.0 * 17.0 * t_c.upper * t_c.upper - 53.4).abs() < 1e-9);
    let standard = Tuning::load("paper", "standard").unwrap();
    assert_eq!(standard.integral_relaxation, None);
    // Section 3: f in [f_min, f_max] = [0.5, 17] N.
    let nmpc = lolnmpc::controller::Nmpc::<lolnmpc::models::standard::Standard>::new(&standard.settings().unwrap()).unwrap();
    assert!(nmpc.config().input_bounds.iter().all(|b| (b.lower, b.upper) == (0.5, 17.0)));
}

#[test]
fn tuned_configuration_differs_from_paper_only_in_searched_weights_and_stated_parameters() {
    for model in ["standard", "lol"] {
        let paper = Tuning::load("paper", model).unwrap();
        let tuned = Tuning::load("tuned", model).unwrap();
        let searched: Vec<String> = search_groups(model).unwrap().into_iter().flat_map(|g| g.residuals).collect();
        for (name, weight) in &paper.stage_weights {
            if !searched.contains(name) {
                assert_eq!(value(&tuned.stage_weights, name), Some(*weight), "{model}: {name} is not searched");
            }
        }
        assert_eq!(tuned.terminal_weights, paper.terminal_weights, "{model}");
        assert_eq!(tuned.integral_relaxation, paper.integral_relaxation, "{model}");
        assert_eq!(tuned.input_bounds, paper.input_bounds, "{model}");
        assert_eq!(tuned.state_bounds, paper.state_bounds, "{model}");
        let header = tuned.header.join("\n");
        assert!(header.contains("lolnmpc tune --model") && header.contains("Training set"), "{model}: provenance header:\n{header}");
        assert!(tuned.settings().is_ok());
    }
}

#[test]
fn search_groups_are_each_controllers_effort_terms() {
    let names = |model| search_groups(model).unwrap().into_iter().map(|g| g.name).collect::<Vec<_>>();
    // PARAMETERS.md section 3, cost residual: p, e_att, v, w, z, f, collective, w_c; the
    // standard NMPC's: p, e_att, v, w, f. The tracked p, att, v and z are not searched,
    // nor the tilt residual (a soft constraint).
    assert_eq!(names("standard"), ["w", "f"]);
    assert_eq!(names("lol"), ["w", "f", "collective", "w_c"]);
    assert_eq!(TRACKED_GROUPS, ["p", "att", "v", "z", "tilt"]);
}

const GOOD: &str = "# header line\nmodel = \"lol\"\nintegral_relaxation = 3\n\n[stage_weights]\np_x = 100\nw_c_x = 1.5\n\n[params]\nkp_x = 0.06\n\n[input_bounds]\nt_c = [0.2, 0.8]\n\n[state_bounds]\nz_x = [\"-inf\", \"inf\"]\n";

fn lol() -> ModelNames {
    ModelNames::of("lol").unwrap()
}

#[test]
fn good_file_parses_and_renders_back_to_the_same_configuration() {
    let parsed = parse_config_file("f.toml", GOOD, &lol()).unwrap();
    assert_eq!(parsed.header, ["header line"]);
    assert_eq!(parsed.integral_relaxation, Some(3));
    assert_eq!(parsed.stage_weights, [("p_x".to_string(), 100.0), ("w_c_x".to_string(), 1.5)]);
    assert_eq!(parsed.input_bounds, [("t_c".to_string(), 0.2, 0.8)]);
    assert_eq!(parsed.state_bounds, [("z_x".to_string(), f64::NEG_INFINITY, f64::INFINITY)]);
    let text = render_config_file(&parsed.header, "lol", &parsed);
    assert_eq!(parse_config_file("g.toml", &text, &lol()).unwrap(), parsed);
    let third = ConfigFile { stage_weights: vec![("f_1".into(), 0.1 + 0.2)], ..Default::default() };
    let text = render_config_file(&[], "lol", &third);
    assert_eq!(parse_config_file("h.toml", &text, &lol()).unwrap().stage_weights, third.stage_weights, "exact round trip");
}

/// The error of `text` names `file:line` and every one of `words`.
fn assert_error(text: &str, line: usize, words: &[&str]) {
    let err = parse_config_file("config/tuning/x/lol.toml", text, &lol()).unwrap_err();
    assert!(err.contains(&format!("config/tuning/x/lol.toml:{line}")), "line {line} not named: {err}");
    for word in words {
        assert!(err.contains(word), "`{word}` not named: {err}");
    }
}

#[test]
fn bad_files_are_errors_naming_file_line_and_key() {
    let with = |line: &str| GOOD.replacen("p_x = 100\n", &format!("p_x = 100\n{line}\n"), 1);
    assert_error(&with("w_q = 1.0"), 7, &["stage_weights.w_q", "not a residual of lol"]);
    assert_error(&with("f_1 = -1.0"), 7, &["stage_weights.f_1", "a weight in [0, 1000000]"]);
    assert_error(&with("f_1 = 1e9"), 7, &["stage_weights.f_1 = 1000000000", "a weight in [0, 1000000]"]);
    assert_error(&GOOD.replace("kp_x = 0.06", "kp_x = -1"), 10, &["params.kp_x = -1", "expected a value in [0, 10]"]);
    assert_error(&GOOD.replace("kp_x = 0.06", "kp_x = 1e9"), 10, &["params.kp_x = 1000000000", "expected a value in [0, 10]"]);
    assert_error(&with("f_1 = \"x\""), 7, &["stage_weights.f_1"]);
    assert_error(&GOOD.replace("kp_x = 0.06", "kp_q = 0.06"), 10, &["params.kp_q", "not a parameter"]);
    assert_error(&GOOD.replace("[0.2, 0.8]", "[0.8, 0.2]"), 13, &["input_bounds.t_c", "lower <= upper"]);
    assert_error(&GOOD.replace("t_c = ", "t_q = "), 13, &["input_bounds.t_q", "not an input"]);
    assert_error(&GOOD.replace("z_x = ", "z_q = "), 16, &["state_bounds.z_q", "not a state"]);
    assert_error(&GOOD.replace("model = \"lol\"", "model = \"standard\""), 2, &["model", "expected \"lol\""]);
    assert_error(&GOOD.replace("integral_relaxation = 3", "integral_relaxation = -1"), 3, &["integral_relaxation"]);
    assert_error(&GOOD.replace("[params]", "[parameters]"), 9, &["unknown key `parameters`"]);
    let err = parse_config_file("a.toml", "model = \"lol\"\n[stage_weights\n", &lol()).unwrap_err();
    assert!(err.contains("a.toml") && err.contains("line 2"), "{err}");
    let err = parse_config_file("a.toml", "[params]\nkp_x = 1\n", &lol()).unwrap_err();
    assert!(err.contains("a.toml") && err.contains("model"), "{err}");
}

#[test]
fn unknown_configuration_is_an_error_naming_the_folder() {
    let err = Tuning::load("no_such_config", "lol").unwrap_err();
    assert!(err.contains("config/tuning/no_such_config") && err.contains("paper, tuned"), "{err}");
    let err = Tuning::load("paper", "no_model").unwrap_err();
    assert!(err.contains("no_model"), "{err}");
}
