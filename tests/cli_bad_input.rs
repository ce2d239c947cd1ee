//! Bad input against the `lolnmpc` command, one test per class of issue
//! #21: every run ends within its time limit (no hang), with a clear error
//! naming the file, line, field or option (exact message asserted), or with
//! a correct result; never a panic, and never a crash or a controller that
//! never solved reported as success.
#![cfg(feature = "cli")]

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What one run of the command gave.
struct Run {
    status: i32,
    stdout: String,
    stderr: String,
}

/// Runs `lolnmpc args` (stdin empty) and fails the test if it takes longer
/// than `limit_s` seconds: a hang.
fn run_within(limit_s: u64, args: &[&str]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lolnmpc"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs lolnmpc");
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        stdout.read_to_string(&mut s).map(|_| s)
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        stderr.read_to_string(&mut s).map(|_| s)
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(limit_s) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("lolnmpc {args:?} ran longer than {limit_s} s: a hang");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let run = Run {
        status: status.code().unwrap_or_else(|| panic!("lolnmpc {args:?} was killed by a signal: {status}")),
        stdout: out_reader.join().unwrap().unwrap(),
        stderr: err_reader.join().unwrap().unwrap(),
    };
    assert!(!run.stderr.contains("panicked"), "lolnmpc {args:?} panicked: {}", run.stderr);
    run
}

/// Runs a command that must fail fast (before any work) with `message`, exit status 2.
fn rejects(args: &[&str], message: &str) {
    let run = run_within(30, args);
    assert_eq!(run.status, 2, "lolnmpc {args:?}: {}{}", run.stdout, run.stderr);
    assert!(run.stderr.contains(message), "lolnmpc {args:?}:\nexpected {message}\nfound {}", run.stderr);
}

/// A fresh folder for this test's files.
fn folder(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lolnmpc-bad-input-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `bytes` to `dir/name` and returns its path as text.
fn file(dir: &std::path::Path, name: &str, bytes: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path.to_str().unwrap().to_string()
}

/// The shipped vehicle file with `key = old` replaced by `key = new` (the
/// first such line).
fn vehicle_with(dir: &std::path::Path, line_start: &str, replacement: &str) -> String {
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/vehicle/paper.toml")).unwrap();
    let mut found = false;
    let text: Vec<String> = shipped
        .lines()
        .map(|l| {
            if !found && l.starts_with(line_start) {
                found = true;
                replacement.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no line starting with {line_start}");
    file(dir, "vehicle.toml", (text.join("\n") + "\n").as_bytes())
}

/// The 1-based line of the shipped vehicle file that starts with `start`.
fn vehicle_line(start: &str) -> usize {
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config/vehicle/paper.toml")).unwrap();
    shipped.lines().position(|l| l.starts_with(start)).unwrap() + 1
}

const NATIVE_HEADER: &str = "t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_z\n";

#[test]
fn a_position_of_1e308_is_rejected_at_its_line_and_column() {
    // Was: accepted by `traj info`; `traj plot` and `fly` then hung (the plot range overflowed).
    let dir = folder("huge_position");
    let path = file(&dir, "huge.csv", format!("{NATIVE_HEADER}0,-1e308,0,1,0,0,0,0,0,0\n1,1e308,0,1,0,0,0,0,0,0\n").as_bytes());
    let expected = format!("{path}:2:2: found p_x = -1e308, expected |p_x| <= 10000 m (the physical range of a quadrotor's reference)");
    for args in [vec!["traj", "info", &path], vec!["fly", "--trajectory", &path, "--out", dir.to_str().unwrap()]] {
        rejects(&args, &expected);
    }
    let png = dir.join("p.png");
    rejects(&["traj", "plot", &path, "--out", png.to_str().unwrap()], &expected);
}

#[test]
fn a_path_at_the_edge_of_the_range_plots_in_bounded_time() {
    let dir = folder("edge_plot");
    let path = file(&dir, "edge.csv", format!("{NATIVE_HEADER}0,-10000,10000,-10000,0,0,0,0,0,0\n1,10000,-10000,10000,0,0,0,0,0,0\n").as_bytes());
    let png = dir.join("edge.png");
    let run = run_within(60, &["traj", "plot", &path, "--out", png.to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert!(std::fs::metadata(&png).unwrap().len() > 0);
}

#[test]
fn a_utf8_byte_order_mark_is_accepted_and_invalid_utf8_is_named_with_its_line() {
    let dir = folder("encodings");
    let rows = "0,0,0,1,0,0,0,0,0,0\n1,1,0,1,1,0,0,0,0,0\n";
    let bom = file(&dir, "bom.csv", format!("\u{feff}{NATIVE_HEADER}{rows}").as_bytes());
    let run = run_within(30, &["traj", "info", &bom]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    assert_eq!(run.stdout.lines().next().unwrap(), format!("{bom}: format Native, 2 samples"));
    // A Latin-1 "é" (0xe9) in a column name on line 1, and in a number on line 3.
    let mut latin1 = b"t,p_x,p_y,p_z,v_x,v_y,v_z,a_x,a_y,a_\xe9\n".to_vec();
    latin1.extend_from_slice(rows.as_bytes());
    let path = file(&dir, "latin1_header.csv", &latin1);
    rejects(
        &["traj", "info", &path],
        &format!("{path}:1:0: found the byte 0xe9 (byte 37 of the line), which is not UTF-8, expected UTF-8 text (ASCII numbers and column names)"),
    );
    let mut latin1 = format!("{NATIVE_HEADER}0,0,0,1,0,0,0,0,0,0\n").into_bytes();
    latin1.extend_from_slice(b"1,1\xb0,0,1,1,0,0,0,0,0\n");
    let path = file(&dir, "latin1_row.csv", &latin1);
    rejects(&["traj", "info", &path], &format!("{path}:3:0: found the byte 0xb0 (byte 4 of the line), which is not UTF-8"));
    // The vehicle file: a BOM is accepted, a Latin-1 byte named with its line.
    let shipped = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/config/vehicle/paper.toml")).unwrap();
    let mut with_bom = "\u{feff}".as_bytes().to_vec();
    with_bom.extend_from_slice(&shipped);
    let vehicle = file(&dir, "bom.toml", &with_bom);
    let run = run_within(60, &["step-response", "--config", &vehicle, "--output", dir.join("s.csv").to_str().unwrap()]);
    assert_eq!(run.status, 0, "{}", run.stderr);
    let mut latin1 = shipped.clone();
    let at = latin1.windows(7).position(|w| w == b"mass_kg").unwrap();
    latin1.insert(at, 0xe9);
    let line = latin1[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let vehicle = file(&dir, "latin1.toml", &latin1);
    rejects(
        &["fly", "--vehicle", &vehicle, "--out", dir.to_str().unwrap()],
        &format!("{vehicle}:{line}: found the byte 0xe9, which is not UTF-8; expected a UTF-8 TOML file"),
    );
}

#[test]
fn sizes_are_checked_before_anything_is_allocated() {
    // Were: a capacity-overflow panic and aborts on allocations of 0.2-10 TB.
    rejects(
        &["bench-tick", "--model", "lol", "--horizon", "18446744073709551615"],
        "invalid value '18446744073709551615' for '--horizon <HORIZON>': found 18446744073709551615, expected a whole number in [2, 200]",
    );
    rejects(
        &["bench-tick", "--model", "lol", "--horizon", "10000000"],
        "invalid value '10000000' for '--horizon <HORIZON>': found 10000000, expected a whole number in [2, 200]",
    );
    rejects(
        &["bench-tick", "--model", "lol", "--ticks", "0"],
        "invalid value '0' for '--ticks <TICKS>': found 0, expected a whole number in [1, 1000000]",
    );
    let out = folder("sizes").join("t.csv");
    let out = out.to_str().unwrap();
    let generate = ["traj", "generate", "--method", "pmm", "--shape", "fig8", "--g", "2.5", "--out", out];
    rejects(&[&generate[..], &["--dt", "1e-9"]].concat(), "invalid value '1e-9' for '--dt <DT>': found 0.000000001, expected a number in [0.0001, 1] s");
    rejects(&[&generate[..], &["--vmax", "1e-6"]].concat(), "invalid value '1e-6' for '--vmax <VMAX>': found 0.000001, expected a number in [1, 100] m/s");
    rejects(
        &["step-response", "--duration", "1e9"],
        "invalid value '1e9' for '--duration <DURATION>': found 1000000000, expected a number in [0, 60] s",
    );
    // In range, but 50 figure-8s at 1 m/s last longer than an hour: refused before sampling.
    let run = run_within(60, &[&generate[..], &["--vmax", "1", "--count", "50"]].concat());
    assert_eq!(run.status, 2, "{}", run.stdout);
    assert!(run.stderr.contains("invalid duration: the plan lasts "), "{}", run.stderr);
    assert!(run.stderr.contains(" s, expected a trajectory of more than 0 and at most 3600 s"), "{}", run.stderr);
}

#[test]
fn a_thrust_limit_beyond_any_quadrotor_is_rejected() {
    // Was: `--g 1e10` wrote a 2-sample "figure 8" lasting 0.6 ms.
    let out = folder("thrust_g").join("t.csv");
    rejects(
        &["traj", "generate", "--method", "poly", "--shape", "fig8", "--g", "1e10", "--out", out.to_str().unwrap()],
        "invalid value '1e10' for '--g <THRUST_G>': found 10000000000, expected a number in [1.1, 10] (thrust-to-weight n)",
    );
}

#[test]
fn vehicle_values_outside_their_physical_range_name_file_line_and_key() {
    // Were: accepted; `fly` printed `rmse position -0.0000 m`, a crash, and exited 0.
    let dir = folder("vehicle");
    for (line_start, replacement, message) in [
        ("mass_kg", "mass_kg = 1e-9", "body.mass_kg = 0.000000001: expected a value in [0.01, 100]"),
        ("mass_kg", "mass_kg = 1e308", &format!("body.mass_kg = {}: expected a value in [0.01, 100]", 1e308)),
        ("p = 0.042", "p = 1e9", "px4.roll.p = 1000000000: expected a value in [0, 1]"),
        ("motor_tau_up_s", "motor_tau_up_s = 1e-6", "propulsion.motor_tau_up_s = 0.000001: expected a value in [0.001, 1]"),
        ("position_noise_m", "position_noise_m = 1e9", "sensing.position_noise_m = 1000000000: expected a value in [0, 1]"),
        ("max_thrust_n", "max_thrust_n = 0.5", "propulsion.max_thrust_n = 0.5: expected rotors that lift the weight"),
    ] {
        let vehicle = vehicle_with(&dir, line_start, replacement);
        let line = vehicle_line(line_start);
        rejects(&["fly", "--vehicle", &vehicle, "--out", dir.to_str().unwrap()], &format!("{vehicle}:{line}: {message}"));
    }
    let vehicle = vehicle_with(&dir, "inertia_kg_m2", "inertia_kg_m2 = [0.007, 0.0, 0.010]");
    rejects(
        &["step-response", "--config", &vehicle],
        &format!("{vehicle}:{}: body.inertia_kg_m2[1] = 0: expected a value in [0.000001, 100]", vehicle_line("inertia_kg_m2")),
    );
}

#[test]
fn tuning_overrides_outside_their_range_are_rejected() {
    // Were: flown; the controller fell back on 500 of 500 ticks and `fly` printed `crashed no`, exit 0.
    let dir = folder("overrides");
    let out = dir.to_str().unwrap();
    for (set, message) in [
        ("w.f_1=1e308", format!("--set `w.f_1=1e308`: f_1 = {}: expected a weight in [0, 1000000]", 1e308)),
        ("p.mass=1e-9", "--set `p.mass=1e-9`: mass = 0.000000001: expected a value in [0.01, 100] kg".to_string()),
        ("p.f_max=1e9", "--set `p.f_max=1e9`: f_max = 1000000000: expected a value in [0.1, 1000] N".to_string()),
        ("p.kp_x=1e9", "--set `p.kp_x=1e9`: kp_x = 1000000000: expected a value in [0, 10] 1/(rad/s)".to_string()),
        ("p.nope=1", "--set `p.nope=1`: nope = 1: not a model parameter with a known physical range".to_string()),
    ] {
        rejects(&["fly", "--set", set, "--out", out], &message);
    }
}

#[test]
fn a_controller_that_never_solves_exits_4_and_reports_no_rmse() {
    // A 1e-6 kg m^2 roll inertia (in range: a micro quadrotor's) with this
    // vehicle's rotors: no tick's QP is usable.
    let dir = folder("never_solved");
    let run = run_within(300, &["fly", "--set", "p.inertia_x=1e-6", "--out", dir.to_str().unwrap()]);
    assert_eq!(run.status, 4, "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("rmse position   none (no tracking result)\n"), "{}", run.stdout);
    assert!(!run.stdout.contains("-0.0000") && !run.stdout.contains("NaN"), "{}", run.stdout);
    assert!(
        run.stderr.starts_with("lolnmpc: the controller never produced a solved command (it fell back on every tick): "),
        "{}",
        run.stderr
    );
}

#[test]
fn a_crash_exits_3_and_says_when_it_happened() {
    let dir = folder("crash");
    let out = dir.to_str().unwrap();
    // No rate gain in lol's model: it flips in the hover before the trajectory.
    let run = run_within(300, &["fly", "--set", "p.kp_x=0", "--set", "p.kp_y=0", "--set", "p.kp_z=0", "--out", out]);
    assert_eq!(run.status, 3, "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("outcome         crashed before the trajectory started (in the hover before it)\n"), "{}", run.stdout);
    assert!(run.stdout.contains("rmse position   none (no tracking result)\n"), "{}", run.stdout);
    assert!(
        run.stderr.starts_with("lolnmpc: crashed before the trajectory started (in the hover before it): "),
        "{}",
        run.stderr
    );
    // A body drag of 100 N s/m in the model and its tilt residual off: it
    // flies, then flips during the trajectory (with the residual it lags
    // 0.9 m instead).
    let run = run_within(300, &["fly", "--set", "p.drag_x=100", "--set", "w.tilt=0", "--set", "we.tilt=0", "--out", out]);
    assert_eq!(run.status, 3, "{}{}", run.stdout, run.stderr);
    assert!(run.stdout.contains("outcome         crashed during the trajectory\n"), "{}", run.stdout);
    assert!(run.stderr.starts_with("lolnmpc: crashed during the trajectory: "), "{}", run.stderr);
}

#[test]
fn output_paths_are_checked_before_the_work_and_named() {
    // Were: bare OS errors without the path, after the flight.
    let dir = folder("outputs");
    let taken = file(&dir, "taken", b"");
    let started = Instant::now();
    rejects(&["fly", "--out", &taken], &format!("--out {taken}: exists and is not a folder; expected a folder for the output files"));
    assert!(started.elapsed() < Duration::from_secs(20), "checked after the flight");
    let missing = dir.join("no/such/folder/t.csv");
    let missing = missing.to_str().unwrap();
    rejects(
        &["traj", "generate", "--method", "pmm", "--shape", "fig8", "--g", "2.5", "--out", missing],
        &format!("--out {missing}: its folder {} does not exist", dir.join("no/such/folder").display()),
    );
    rejects(&["step-response", "--output", dir.to_str().unwrap()], &format!("--output {}: is a folder; expected a file to write", dir.display()));
    rejects(&["paper", "--cases", "poly_fig8_2.5g", "--out", &taken], &format!("--out {taken}: exists and is not a folder"));
}

#[test]
fn degenerate_study_options_are_rejected() {
    // Were: empty or NaN tables, and a case flown twice.
    rejects(&["paper", "--seeds", "0"], "invalid value '0' for '--seeds <SEEDS>': found 0, expected a whole number in [1, 100]");
    rejects(&["robustness", "--seeds", "0"], "invalid value '0' for '--seeds <SEEDS>': found 0, expected a whole number in [1, 100]");
    rejects(
        &["paper", "--cases", "poly_fig8_2.5g,poly_fig8_2.5g"],
        "--cases: `poly_fig8_2.5g` is given twice; expected each at most once",
    );
    rejects(&["robustness", "--scenarios", "nominal,nominal"], "--scenarios: `nominal` is given twice; expected each at most once");
    rejects(&["robustness", "--models", "lol,lol"], "--models: `lol` is given twice; expected each at most once");
    rejects(
        &["fly", "--torque-observer", "1e9"],
        "--torque-observer: found `1e9`, expected a time constant in [0.001, 10] s or `off`",
    );
    rejects(&["diagnose", "--window", "1e308"], "expected a number in [0.1, 3600] s");
    rejects(&["diagnose", "--window", "0.01"], "invalid value '0.01' for '--window <WINDOW>': found 0.01, expected a number in [0.1, 3600] s");
    rejects(&["diagnose", "--worst", "0"], "invalid value '0' for '--worst <WORST>': found 0, expected a whole number in [1, 1000]");
    let no_paper_files = folder("no_paper_files");
    let expected = format!("{}: is a folder; expected a trajectory CSV file", no_paper_files.display());
    rejects(&["traj", "info", no_paper_files.to_str().unwrap()], &expected);
    rejects(&["fly", "--trajectory", no_paper_files.to_str().unwrap()], &expected);
    rejects(
        &["paper", "--cases", "cpc_fig8_9.9g", "--paper-trajectories", no_paper_files.to_str().unwrap()],
        &format!(
            "--cases: none of the selected cases (cpc_fig8_9.9g) has a paper file in {} (looked for cpc_fig8_drag_9.9g.csv)",
            no_paper_files.display()
        ),
    );
}

#[test]
fn tune_checks_its_options_and_base_before_flying() {
    // Were: a full search run on `--set w.nope=1` (every candidate failing) that then overwrote
    // config/tuning/tuned/lol.toml, an unbounded budget, and unwritable outputs found after the search.
    let dir = folder("tune");
    let out = dir.join("lol.toml");
    let out = out.to_str().unwrap();
    let trace = dir.to_str().unwrap();
    let tune = |extra: &[&str]| -> Vec<String> {
        ["tune", "--model", "lol", "--out", out, "--trace-dir", trace].iter().chain(extra).map(|s| s.to_string()).collect()
    };
    let started = Instant::now();
    for (extra, message) in [
        (vec!["--set", "w.nope=1"], "--base / --params / --set: the base configuration gives no lol controller: invalid NMPC setting `stage_weight.nope`"),
        (vec!["--budget", "0"], "invalid value '0' for '--budget <BUDGET>': found 0, expected a whole number in [1, 1000]"),
        (vec!["--budget", "18446744073709551615"], "expected a whole number in [1, 1000]"),
        (vec!["--trajectories", "100000"], "invalid value '100000' for '--trajectories <TRAJECTORIES>'"),
        (vec!["--base", "nope"], "--base / --model: configuration `nope`: no folder"),
        (vec!["--params", "/nonexistent.toml"], "--params /nonexistent.toml: cannot read the file"),
    ] {
        let args = tune(&extra);
        rejects(&args.iter().map(String::as_str).collect::<Vec<_>>(), message);
    }
    rejects(&["tune", "--model", "lol", "--trace-dir", trace, "--out", trace], &format!("--out {trace}: is a folder"));
    assert!(started.elapsed() < Duration::from_secs(60), "an option was checked only after flying");
    assert!(!std::path::Path::new(out).exists(), "a rejected tune wrote its configuration");
}
