//! `lolnmpc traj`: generate writes a native file whose figures `info`
//! reports identically, the figures match the file's content, `plot` writes
//! a PNG, and bad arguments and files are errors naming what is wrong.
#![cfg(feature = "cli")]

use std::path::PathBuf;
use std::process::Command;

use lolnmpc::traj::{read_native_csv, TrajStats, G};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc-traj-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lolnmpc"))
        .args(args)
        .output()
        .expect("runs lolnmpc");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The number after `key` in the printed report.
fn figure(report: &str, key: &str) -> f64 {
    let line = report
        .lines()
        .find(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no `{key}` in {report}"));
    line[key.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn generate_then_info_report_the_files_figures() {
    let file = temp("pmm.csv");
    let path = file.to_str().unwrap();
    let (ok, generated, err) = run(&[
        "traj",
        "generate",
        "--method",
        "pmm",
        "--shape",
        "hypotrochoid",
        "--g",
        "2.5",
        "--vmax",
        "13",
        "--out",
        path,
    ]);
    assert!(ok, "{err}");
    let (ok, info, err) = run(&["traj", "info", path]);
    assert!(ok, "{err}");
    let stats = TrajStats::of(&read_native_csv(&file).unwrap());
    for report in [&generated, &info] {
        assert!((figure(report, "duration") - stats.duration).abs() < 1e-3);
        assert!((figure(report, "max speed") - stats.max_speed).abs() < 1e-3);
        assert!((figure(report, "peak |a - g|") - stats.peak_thrust_acc).abs() < 1e-3);
    }
    assert!(
        (stats.max_speed - 13.0).abs() < 1e-6 && (stats.peak_thrust_acc / G - 2.5).abs() < 1e-3
    );
    let png = temp("pmm.png");
    let (ok, _, err) = run(&["traj", "plot", path, "--out", png.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
}

#[test]
fn bad_arguments_and_files_are_reported() {
    let out = temp("x.csv");
    let out = out.to_str().unwrap();
    let (ok, _, err) = run(&[
        "traj", "generate", "--method", "poly", "--shape", "circle", "--g", "2.5", "--out", out,
    ]);
    assert!(!ok && err.contains("circle"), "{err}");
    let (ok, _, err) = run(&[
        "traj", "generate", "--method", "poly", "--shape", "fig8", "--g", "0.5", "--out", out,
    ]);
    assert!(!ok && err.contains("--g") && err.contains("expected a number in [1.1, 10]"), "{err}");
    let (ok, _, err) = run(&[
        "traj", "generate", "--method", "poly", "--shape", "fig8", "--g", "2.5", "--vmax", "10",
        "--out", out,
    ]);
    assert!(!ok && err.contains("--vmax"), "{err}");
    let bad = temp("bad.csv");
    std::fs::write(
        &bad,
        "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_z\n0,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0,0,x\n",
    )
    .unwrap();
    let (ok, _, err) = run(&["traj", "info", bad.to_str().unwrap()]);
    assert!(
        !ok && err.contains(&format!("{}:3:10:", bad.display())),
        "{err}"
    );
}
