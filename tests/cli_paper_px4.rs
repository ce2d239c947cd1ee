//! `lolnmpc paper --px4-bin`: the study's PX4 leg. Without a PX4 SITL build
//! the leg is skipped, saying so, and the rest of the study runs; its options
//! are checked before any flight. With `LOLNMPC_PX4_BIN` naming a PX4 v1.13
//! SITL binary the leg flies one case through it (skipped, saying so, otherwise).
#![cfg(feature = "px4")]

use std::path::PathBuf;
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc_paper_px4_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs `lolnmpc args`: (exit code, stdout, stderr).
fn lolnmpc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lolnmpc")).args(args).output().expect("runs lolnmpc");
    (out.status.code().expect("exits"), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

#[test]
fn without_a_sitl_build_the_leg_is_skipped_and_the_study_runs() {
    let out = out_dir("skip");
    let (status, stdout, stderr) = lolnmpc(&[
        "paper", "--px4-bin", "/nonexistent/build/bin/px4", "--cases", "pmm_fig8_3.5g", "--seeds", "1", "--config", "tuned",
        "--no-paper-trajectories", "--out", out.to_str().unwrap(),
    ]);
    assert_eq!(status, 0, "{stderr}");
    let why = "--px4-bin /nonexistent/build/bin/px4: not a PX4 SITL build (expected the binary and \
               /nonexistent/build/etc/init.d-posix/rcS beside it); the PX4 leg is skipped, the rest of the study runs";
    assert!(stderr.contains(&format!("paper: {why}")), "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_eq!(report, stdout);
    assert!(report.contains(&format!("## Through PX4 v1.13 SITL\n\nNot flown: {why}.\n")), "{report}");
    // Our plant's table is there: both controllers flew the case.
    let row = report.lines().find(|l| l.starts_with("| PMM | fig 8 | 3.5g |")).expect("our plant's row");
    assert_eq!(row.matches(" ± ").count(), 4, "standard, lol and the paper's two cells: {row}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary.get("px4").is_none(), "no PX4 results without a PX4 leg");
    // The leg's configuration (default tuned_ekf2) joins the study's, so its table on our plant is there.
    assert!(summary["tuned"]["table"].is_array() && summary["tuned_ekf2"]["table"].is_array(), "{summary}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn without_px4_bin_the_report_names_the_option() {
    let out = out_dir("none");
    let (status, _, stderr) =
        lolnmpc(&["paper", "--cases", "pmm_fig8_3.5g", "--seeds", "1", "--config", "tuned", "--no-paper-trajectories", "--out", out.to_str().unwrap()]);
    assert_eq!(status, 0, "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Through PX4 v1.13 SITL\n\nNot flown: `--px4-bin PATH` (a PX4 v1.13 SITL build's bin/px4) flies it.\n"), "{report}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_legs_options_are_checked_before_any_flight() {
    let out = out_dir("options");
    let out = out.to_str().unwrap();
    let (status, _, stderr) = lolnmpc(&["paper", "--px4-bin", "/nonexistent/bin/px4", "--config", "tuned", "--px4-config", "nowhere", "--out", out]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("configuration `nowhere`: no folder config/tuning/nowhere"), "{stderr}");
    let (status, _, stderr) = lolnmpc(&["paper", "--config", ",", "--out", out]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("--config: `,` names no configuration"), "{stderr}");
    let (status, _, stderr) = lolnmpc(&["paper", "--px4-bin", "/nonexistent/bin/px4", "--scenario", "mass_plus_20", "--out", out]);
    assert_eq!(status, 2, "{stderr}");
    assert!(
        stderr.contains("--px4-bin: the PX4 leg flies the nominal plant only; found --scenario mass_plus_20, expected nominal (or no --px4-bin)"),
        "{stderr}"
    );
    let (status, _, stderr) = lolnmpc(&["paper", "--px4-seeds", "0", "--out", out]);
    assert_eq!(status, 2, "{stderr}");
    assert!(stderr.contains("invalid value '0' for '--px4-seeds <PX4_SEEDS>': found 0, expected a whole number in [1, 100]"), "{stderr}");
    assert!(!PathBuf::from(out).join("report.md").exists(), "nothing flown");
}

#[test]
fn with_px4_the_leg_flies_beside_our_plant() {
    let Some(px4_bin) = std::env::var_os("LOLNMPC_PX4_BIN") else {
        eprintln!("skipped: LOLNMPC_PX4_BIN names no PX4 v1.13 SITL binary, so the PX4 leg cannot fly here");
        return;
    };
    let out = out_dir("flown");
    let (status, stdout, stderr) = lolnmpc(&[
        "paper", "--px4-bin", px4_bin.to_str().unwrap(), "--cases", "pmm_fig8_2.5g", "--seeds", "1", "--config", "tuned",
        "--no-paper-trajectories", "--out", out.to_str().unwrap(),
    ]);
    assert_eq!(status, 0, "{stderr}");
    // The leg flies its own configuration (`--px4-config`, default tuned_ekf2), added to the study's.
    let section = stdout.split("## Through PX4 v1.13 SITL, configuration `tuned_ekf2`").nth(1).expect("the PX4 section");
    let rows: Vec<&str> = section.lines().filter(|l| l.starts_with("| PMM | fig 8 | 2.5g |")).collect();
    assert_eq!(rows.len(), 2, "PX4's row and our plant's: {section}");
    assert!(rows[0].matches(" ± ").count() >= 2, "both controllers tracked through PX4: {}", rows[0]);
    for model in ["standard", "lol"] {
        let log = out.join(format!("flights/tuned_ekf2/px4/pmm_fig8_2.5g_{model}_px4_seed0.csv"));
        assert!(log.is_file(), "{}", log.display());
    }
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["px4"]["configuration"], "tuned_ekf2");
    assert!(summary["tuned"]["table"].is_array() && summary["tuned_ekf2"]["table"].is_array(), "both studies on our plant");
    assert_eq!(summary["px4"]["table"][0]["cases"], 1);
}
