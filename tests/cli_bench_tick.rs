//! `lolnmpc bench-tick`: the JSON of both loops (the model on a circle, a
//! case in the simulator) holds what it promises, and a bad trajectory name
//! is rejected naming the flag.

use std::process::Command;

use serde_json::Value;

/// Runs `lolnmpc bench-tick <args>`; returns (success, stdout, stderr).
fn bench_tick(args: &[&str]) -> (bool, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_lolnmpc")).arg("bench-tick").args(args).output().expect("lolnmpc runs");
    (output.status.success(), String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

/// The phase medians of one formulation's result, checked to be ordered
/// median <= p99 <= max and the parts not to exceed the total. The Riccati
/// solver reads the stage-wise QP as it is: no assemble phase at all.
fn check_phases(f: &Value) {
    let get = |phase: &str, q: &str| f[phase][q].as_f64().unwrap_or_else(|| panic!("{phase}.{q} in {f}"));
    for phase in ["total_us", "linearise_us", "assemble_us", "solve_us"] {
        if phase == "assemble_us" && f["formulation"] == "riccati" {
            assert_eq!(get(phase, "max"), 0.0, "{phase}: {f}");
            continue;
        }
        assert!(0.0 < get(phase, "median") && get(phase, "median") <= get(phase, "p99"), "{phase}: {f}");
        assert!(get(phase, "p99") <= get(phase, "max"), "{phase}: {f}");
    }
    let parts = get("linearise_us", "median") + get("assemble_us", "median") + get("solve_us", "median");
    assert!(parts <= 1.2 * get("total_us", "median"), "{f}");
}

#[test]
fn a_case_is_flown_in_the_simulator_and_every_trajectory_tick_timed() {
    let (ok, stdout, stderr) = bench_tick(&["--model", "standard", "--formulation", "riccati", "--trajectory", "poly_fig8_2.5g"]);
    assert!(ok, "{stderr}");
    let report: Value = serde_json::from_str(&stdout).unwrap();
    assert!(report["plant"].as_str().unwrap().starts_with("simulator"), "{report}");
    assert!(report["trajectory"].as_str().unwrap().starts_with("poly_fig8_2.5g"), "{report}");
    assert!(report["timed_ticks"].is_null() && report["warmup_ticks"].is_null(), "{report}");
    let f = &report["formulations"][0];
    assert_eq!(f["formulation"], "riccati");
    check_phases(f);
    // The trajectory's ticks at 100 Hz: it lasts several seconds.
    let ticks = f["timed_ticks"].as_u64().unwrap();
    assert!(ticks > 300, "{f}");
    assert_eq!(f["crashed"], false, "{f}");
    assert_eq!(f["ticks_not_solved"], 0, "{f}");
    let it = &f["iterations"];
    assert!(it["median"].as_u64().unwrap() >= 1 && it["median"].as_u64() <= it["p99"].as_u64(), "{it}");
    assert!(it["p99"].as_u64() <= it["max"].as_u64(), "{it}");
    assert!(f["position_rmse_m"].as_f64().unwrap() < 0.5, "{f}");
}

#[test]
fn the_circle_times_the_requested_ticks() {
    let (ok, stdout, stderr) =
        bench_tick(&["--model", "lol", "--formulation", "riccati", "--ticks", "50", "--warmup", "20"]);
    assert!(ok, "{stderr}");
    let report: Value = serde_json::from_str(&stdout).unwrap();
    assert!(report["plant"].as_str().unwrap().starts_with("model itself"), "{report}");
    assert_eq!(report["timed_ticks"], 50);
    assert_eq!(report["warmup_ticks"], 20);
    check_phases(&report["formulations"][0]);
}

#[test]
fn an_unknown_trajectory_is_rejected_naming_the_flag() {
    let (ok, _, stderr) = bench_tick(&["--model", "lol", "--trajectory", "square_3g"]);
    assert!(!ok);
    assert!(stderr.contains("--trajectory square_3g") && stderr.contains("circle"), "{stderr}");
}
