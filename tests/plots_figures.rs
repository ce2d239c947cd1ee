//! Every figure of `lolnmpc fly` / `lolnmpc paper` writes a valid PNG of its
//! documented size from small synthetic data, carries text whenever the
//! system font exists, and rejects inconsistent input naming what is wrong.
#![cfg(feature = "cli")]

use std::path::{Path, PathBuf};

use lolnmpc::experiment::plots::{
    plot_compute_time, plot_flight_error, plot_paths, plot_rmse_bars, plot_step_response,
    plot_thrust_prediction, register_system_font, rmse_bars_size, ErrorSeries, FlownPath,
    PredictionCurve, StepSeries, TickTimes, SINGLE, TALL, WIDE,
};

/// A fresh output path under the target's temporary folder.
fn out(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plots_figures");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

/// Width and height from the PNG signature and IHDR chunk (PNG spec 11.2.2);
/// panics if the file is not a PNG.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{}: no PNG signature",
        path.display()
    );
    assert_eq!(
        &bytes[12..16],
        b"IHDR",
        "{}: first chunk is not IHDR",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    assert!(
        bytes.windows(4).any(|w| w == b"IEND"),
        "{}: no IEND chunk",
        path.display()
    );
    (be(16), be(20))
}

/// Whether the font the figures look for first is on this machine.
fn font_installed() -> bool {
    Path::new("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").exists()
}

/// A circle of radius 5 m at 2 m height, `n` points.
fn circle(n: usize, radius: f64) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [radius * a.cos(), radius * a.sin(), 2.0 + 0.1 * a.sin()]
        })
        .collect()
}

#[test]
fn font_loads_when_installed() {
    if font_installed() {
        assert!(
            register_system_font(),
            "DejaVuSans.ttf exists but was not registered"
        );
    }
}

#[test]
fn paths_figure_is_wide() {
    let path = out("paths.png");
    let (reference, a, b) = (circle(200, 5.0), circle(180, 5.2), circle(180, 4.9));
    let flown = [
        FlownPath {
            label: "standard",
            points: &a,
        },
        FlownPath {
            label: "lol",
            points: &b,
        },
    ];
    let labelled = plot_paths(&path, "circle", &reference, &flown).unwrap();
    assert_eq!(labelled, font_installed());
    assert_eq!(png_size(&path), WIDE);
}

#[test]
fn flight_error_figure_is_tall() {
    let path = out("error.png");
    let t: Vec<f64> = (0..300).map(|i| 0.01 * i as f64).collect();
    let series = ErrorSeries {
        error_m: t.iter().map(|t| 0.1 + 0.05 * t.sin()).collect(),
        thrust_command_n: t.iter().map(|t| 14.0 + t.cos()).collect(),
        thrust_true_n: t.iter().map(|t| 14.0 + (t - 0.05).cos()).collect(),
        t,
    };
    plot_flight_error(&path, "synthetic flight", &series).unwrap();
    assert_eq!(png_size(&path), TALL);
}

#[test]
fn rmse_bars_grow_with_the_cases() {
    let cases: Vec<String> = ["poly_fig8_2.5g", "pmm_fig8_3.5g", "cpc_hypotrochoid_2.5g"]
        .map(String::from)
        .to_vec();
    let controllers = vec!["standard".to_string(), "lol".to_string()];
    let cells = vec![
        vec![Some((0.21, 0.005)), Some((0.15, 0.004))],
        vec![Some((0.40, 0.02)), None],
        vec![Some((0.30, 0.01)), Some((0.25, 0.0))],
    ];
    let path = out("bars.png");
    plot_rmse_bars(&path, "RMSE", &cases, &controllers, &cells).unwrap();
    assert_eq!(png_size(&path), rmse_bars_size(3));
    assert_eq!(
        rmse_bars_size(3),
        (1100, 400),
        "small studies keep the minimum height"
    );
    assert_eq!(rmse_bars_size(18), (1100, 160 + 45 * 18));
    let err = plot_rmse_bars(
        &out("bad_bars.png"),
        "RMSE",
        &cases,
        &controllers,
        &cells[..2],
    )
    .unwrap_err();
    assert!(err.to_string().contains("3 x 2 cells expected"), "{err}");
}

#[test]
fn compute_time_violins_are_single_panel() {
    // Two log-normal-ish bimodal sets and one degenerate (constant) set.
    let a: Vec<f64> = (0..2000)
        .map(|i| 800.0 + 400.0 * ((i % 97) as f64 / 97.0).powi(2))
        .collect();
    let b: Vec<f64> = (0..2000)
        .map(|i| {
            if i % 5 == 0 {
                12_000.0
            } else {
                2500.0 + (i % 13) as f64 * 40.0
            }
        })
        .collect();
    let c = vec![1500.0; 50];
    let sets = [
        TickTimes {
            label: "standard",
            times_us: &a,
        },
        TickTimes {
            label: "lol",
            times_us: &b,
        },
        TickTimes {
            label: "motor_speed",
            times_us: &c,
        },
    ];
    let path = out("violins.png");
    plot_compute_time(&path, "compute time", &sets).unwrap();
    assert_eq!(png_size(&path), SINGLE);
}

#[test]
fn thrust_prediction_is_single_panel_and_checks_lengths() {
    let nodes: Vec<f64> = (0..21).map(|k| 0.04 * k as f64).collect();
    let lol: Vec<f64> = nodes.iter().map(|t| 0.8 * t).collect();
    let standard: Vec<f64> = nodes.iter().map(|t| 0.15 + 1.2 * t).collect();
    let curves = [
        PredictionCurve {
            label: "standard",
            node_times: &nodes,
            rmse_n: &standard,
        },
        PredictionCurve {
            label: "lol",
            node_times: &nodes,
            rmse_n: &lol,
        },
    ];
    let path = out("thrust.png");
    plot_thrust_prediction(&path, "thrust prediction", &curves).unwrap();
    assert_eq!(png_size(&path), SINGLE);
    let short = [PredictionCurve {
        label: "lol",
        node_times: &nodes,
        rmse_n: &lol[..5],
    }];
    let err = plot_thrust_prediction(&out("bad_thrust.png"), "x", &short).unwrap_err();
    assert!(
        err.to_string().contains("21 node times but 5 RMSE values"),
        "{err}"
    );
}

#[test]
fn step_response_is_single_panel_and_checks_lengths() {
    let t: Vec<f64> = (0..110).map(|i| 0.01 * i as f64).collect();
    let command: Vec<f64> = t
        .iter()
        .map(|&t| if (0.1..0.6).contains(&t) { 3.0 } else { 0.0 })
        .collect();
    let first_order = |tau: f64| -> Vec<f64> {
        let mut y = 0.0;
        command
            .iter()
            .map(|u| {
                y += (u - y) * (0.01 / tau);
                y
            })
            .collect()
    };
    let series = StepSeries {
        plant: first_order(0.05),
        lol: vec![("paper".to_string(), first_order(0.04)), ("identified".to_string(), first_order(0.06))],
        standard: command.clone(),
        command,
        t,
    };
    let path = out("step.png");
    plot_step_response(&path, "roll step", "roll", &series).unwrap();
    assert_eq!(png_size(&path), SINGLE);
    let mut bad = series.clone();
    bad.lol[1].1.pop();
    let err = plot_step_response(&out("bad_step.png"), "x", "roll", &bad).unwrap_err();
    assert!(err.to_string().contains("110 samples"), "{err}");
}
