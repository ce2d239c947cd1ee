//! src/sim's low-level controller against PX4 v1.13.3's own outputs: every
//! sequence of ../shared/reference/px4 (`<case>.in.csv`: a `# key=value`
//! settings line, then gyro, rate setpoint and thrust per 4 ms step, FRD;
//! `<case>.px4.csv`: what PX4's own code computed from them, see that
//! folder's README) is replayed through [`LowLevelController`] and must match:
//! filtered rate, D input, torque, integrator and mixer outputs within 1e-5
//! (the D input relative to its size), PWM, SITL outputs and saturation flags
//! exactly. Skips, saying so, where ../shared is absent.
#![cfg(feature = "sim")]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use lolnmpc::sim::{Airmode, AxisGains, LowLevelController, VehicleConfig};

/// Tolerance of the continuous outputs (f32 round-off, the 1e-5).
const TOL: f64 = 1e-5;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/px4")
}

/// The cases of the folder: every `<case>.in.csv`, sorted.
fn cases(dir: &Path) -> Vec<String> {
    let mut cases: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".in.csv").map(str::to_owned)
        })
        .collect();
    cases.sort();
    cases
}

/// A CSV file: its `# key=value` settings (if any), header and rows.
struct Table {
    settings: HashMap<String, String>,
    columns: HashMap<String, usize>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines().peekable();
        let mut settings = HashMap::new();
        if let Some(comment) = lines.peek().and_then(|l| l.strip_prefix('#')) {
            for pair in comment.split_whitespace() {
                let (key, value) = pair
                    .split_once('=')
                    .unwrap_or_else(|| panic!("{}: line 1: `{pair}` is not key=value", path.display()));
                settings.insert(key.to_owned(), value.to_owned());
            }
            lines.next();
        }
        let header = lines.next().unwrap_or_else(|| panic!("{}: no header", path.display()));
        let columns = header.split(',').enumerate().map(|(i, c)| (c.to_owned(), i)).collect();
        let rows = lines.map(|l| l.split(',').map(str::to_owned).collect()).collect();
        Self { settings, columns, rows }
    }

    fn setting(&self, key: &str) -> &str {
        self.settings.get(key).unwrap_or_else(|| panic!("settings line has no `{key}`"))
    }

    fn number(&self, key: &str) -> f64 {
        self.setting(key).parse().unwrap_or_else(|e| panic!("setting {key}: {e}"))
    }

    fn triple(&self, key: &str) -> [f64; 3] {
        let values: Vec<f64> = self.setting(key).split(',').map(|v| v.parse().unwrap()).collect();
        values.try_into().unwrap_or_else(|_| panic!("setting {key}: expected 3 values"))
    }

    fn value(&self, row: usize, column: &str) -> &str {
        let index = self.columns.get(column).unwrap_or_else(|| panic!("no column `{column}`"));
        &self.rows[row][*index]
    }

    fn f32(&self, row: usize, column: &str) -> f32 {
        let value: f64 = self.value(row, column).parse().unwrap();
        value as f32
    }

    fn f64(&self, row: usize, column: &str) -> f64 {
        self.value(row, column).parse().unwrap()
    }

    fn int(&self, row: usize, column: &str) -> u32 {
        self.value(row, column).parse().unwrap()
    }
}

/// The paper vehicle with the case's low-level settings. `i_attenuation_rad_s`
/// on the settings line records the vehicle file of the time (6.98); the PX4
/// code that computed the outputs uses its hard-coded radians(400), and so
/// does src/sim (reference/px4/README.md, difference 3).
fn configured(input: &Table) -> VehicleConfig {
    let mut config = VehicleConfig::paper();
    let px4 = &mut config.px4;
    px4.mc_airmode = Airmode::try_from(input.number("airmode") as i64).unwrap();
    px4.thr_mdl_fac = input.number("thr_mdl_fac");
    px4.rate_loop_hz = input.number("rate_hz");
    px4.gyro_cutoff_hz = input.number("gyro_cutoff");
    px4.dgyro_cutoff_hz = input.number("dgyro_cutoff");
    // SITL's PWM range, as the golden outputs were computed.
    (px4.pwm_min_us, px4.pwm_max_us) = (1000, 2000);
    let [p, i, d, k, ff, lim] = ["p", "i", "d", "k", "ff", "int_lim"].map(|key| input.triple(key));
    for (axis, gains) in [&mut px4.roll, &mut px4.pitch, &mut px4.yaw].into_iter().enumerate() {
        *gains = AxisGains { p: p[axis], i: i[axis], d: d[axis], k: k[axis], ff: ff[axis], int_lim: lim[axis] };
    }
    config
}

/// The largest deviation of each output of one case, and the exact mismatches.
#[derive(Default)]
struct Deviation {
    worst: HashMap<&'static str, f64>,
    mismatches: Vec<String>,
    /// Continuous values compared, and how many equal PX4's f32 bit for bit
    /// (9 printed digits identify an f32).
    compared: usize,
    identical: usize,
}

impl Deviation {
    fn close(&mut self, step: usize, what: &'static str, found: f32, expected: f64, scale: f64) {
        let error = (f64::from(found) - expected).abs() / scale;
        self.compared += 1;
        self.identical += usize::from(found.to_bits() == (expected as f32).to_bits());
        let worst = self.worst.entry(what).or_default();
        *worst = worst.max(error);
        if error.is_nan() || error > TOL {
            self.mismatches.push(format!("step {step}: {what} {found} vs PX4 {expected}"));
        }
    }

    fn exact(&mut self, step: usize, what: &'static str, found: u32, expected: u32) {
        if found != expected {
            self.mismatches.push(format!("step {step}: {what} {found} vs PX4 {expected}"));
        }
    }
}

/// Replays one case and compares every step.
fn replay(dir: &Path, case: &str) -> Deviation {
    let input = Table::read(&dir.join(format!("{case}.in.csv")));
    let px4 = Table::read(&dir.join(format!("{case}.px4.csv")));
    assert_eq!(input.rows.len(), px4.rows.len(), "{case}: step counts differ");
    let config = configured(&input);
    let gyro = |row: usize| ["gyro_x", "gyro_y", "gyro_z"].map(|c| input.f32(row, c));
    let mut controller = LowLevelController::new_frd(&config, gyro(0));
    let period_us = (1e6 / config.px4.rate_loop_hz).round() as u64;
    let mut deviation = Deviation::default();
    for step in 0..input.rows.len() {
        let setpoint = ["sp_x", "sp_y", "sp_z"].map(|c| input.f32(step, c));
        let thrust = input.f32(step, "thrust");
        let cycle = *controller.update_frd(step as u64 * period_us, gyro(step), setpoint, thrust);
        let d = &mut deviation;
        for (axis, name) in ["x", "y", "z"].into_iter().enumerate() {
            let column = |prefix: &str| format!("{prefix}_{name}");
            d.close(step, "rate", cycle.rate[axis], px4.f64(step, &column("rate")), 1.0);
            let accel = px4.f64(step, &column("accel"));
            d.close(step, "accel", cycle.angular_acceleration[axis], accel, accel.abs().max(1.0));
            d.close(step, "torque", cycle.torque[axis], px4.f64(step, &column("torque")), 1.0);
            d.close(step, "integ", cycle.integrator[axis], px4.f64(step, &column("integ")), 1.0);
            let flags = controller.saturation();
            d.exact(step, "sat_pos", u32::from(flags.positive[axis]), px4.int(step, &column("sat_pos")));
            d.exact(step, "sat_neg", u32::from(flags.negative[axis]), px4.int(step, &column("sat_neg")));
        }
        for motor in 0..4 {
            let mix = cycle.mix[motor];
            d.close(step, "mix", mix, px4.f64(step, &format!("mix{motor}")), 1.0);
            d.close(step, "u", (mix + 1.0) / 2.0, px4.f64(step, &format!("u{motor}")), 1.0);
            d.exact(step, "pwm", u32::from(cycle.pwm_us[motor]), px4.int(step, &format!("pwm{motor}")));
            let sitl = px4.f32(step, &format!("sitl{motor}"));
            d.exact(step, "sitl (f32 bits)", cycle.esc[motor].to_bits(), sitl.to_bits());
        }
        d.exact(step, "sat_flags", u32::from(cycle.status.bits()), px4.int(step, "sat_flags"));
    }
    deviation
}

#[test]
fn every_golden_sequence_matches_px4() {
    let dir = golden_dir();
    if !dir.is_dir() {
        println!("skipping PX4's golden sequences: {} is absent", dir.display());
        return;
    }
    let cases = cases(&dir);
    assert_eq!(cases.len(), 24, "expected the 24 sequences of the README, found {cases:?}");
    let mut failures = Vec::new();
    for case in &cases {
        let deviation = replay(&dir, case);
        let mut worst: Vec<_> = deviation.worst.iter().map(|(what, v)| format!("{what} {v:.1e}")).collect();
        worst.sort();
        println!(
            "{case}: max deviation {}; {} of {} values bit-identical to PX4's f32; {} mismatches",
            worst.join(", "),
            deviation.identical,
            deviation.compared,
            deviation.mismatches.len()
        );
        if let Some(first) = deviation.mismatches.first() {
            failures.push(format!("{case}: {} mismatches, first {first}", deviation.mismatches.len()));
        }
    }
    assert!(failures.is_empty(), "outputs differ from PX4's:\n{}", failures.join("\n"));
}
