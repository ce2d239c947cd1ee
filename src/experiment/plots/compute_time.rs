//! The paper's violin plot: the distribution of per-tick compute time per
//! controller on a log axis, with the median, the 1st and 99th percentiles
//! and the 10 ms budget of the 100 Hz loop.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::density::{gaussian_kde, silverman_bandwidth};
use super::font::register_system_font;
use super::style::{padded, series_color, PlotError, SINGLE};
use crate::experiment::percentile;

/// The compute budget of one tick (ms): the control period.
pub const BUDGET_MS: f64 = 10.0;
/// Points along the time axis at which each violin's density is evaluated.
const VIOLIN_POINTS: usize = 120;
/// Half the width of the widest violin (category units).
const HALF_WIDTH: f64 = 0.4;

/// One controller's per-tick compute times.
pub struct TickTimes<'a> {
    /// Legend label (controller name).
    pub label: &'a str,
    /// Per-tick compute time (us).
    pub times_us: &'a [f64],
}

/// `ms` with three significant digits.
fn significant(ms: f64) -> String {
    let decimals = (2.0 - ms.abs().log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{ms:.decimals$}")
}

/// Draws one violin per controller into the PNG `out` (1000 x 620); the
/// density is estimated on log10(ms). Returns whether text was drawn.
pub fn plot_compute_time(
    out: &Path,
    title: &str,
    controllers: &[TickTimes],
) -> Result<bool, PlotError> {
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, SINGLE).into_drawing_area();
    root.fill(&WHITE)?;
    let titled = if labelled {
        root.titled(title, ("sans-serif", 26))?
    } else {
        root.clone()
    };
    let logs: Vec<Vec<f64>> = controllers
        .iter()
        .map(|c| {
            c.times_us
                .iter()
                .filter(|t| **t > 0.0)
                .map(|t| (t * 1e-3).log10())
                .collect()
        })
        .collect();
    let yr = padded(
        logs.iter().flatten().copied().chain([BUDGET_MS.log10()]),
        0.08,
        0.1,
    );
    let xr = -0.6..controllers.len() as f64 - 0.4;
    let mut builder = ChartBuilder::on(&titled);
    builder.margin(20);
    if labelled {
        builder.x_label_area_size(45).y_label_area_size(80);
    }
    let mut chart = builder.build_cartesian_2d(xr, yr.clone())?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18));
    mesh.disable_x_mesh().x_labels(0);
    if labelled {
        mesh.y_desc("compute time per tick (ms, log scale)")
            .y_label_formatter(&|v| significant(10f64.powf(*v)));
    } else {
        mesh.y_labels(0);
    }
    mesh.draw()?;
    for (k, log_ms) in logs.iter().enumerate() {
        let color = series_color(k);
        let x = k as f64;
        if let Some(h) = silverman_bandwidth(log_ms) {
            // The violin spans the samples' range, as usual.
            let (lo, hi) = log_ms
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), v| {
                    (l.min(*v), u.max(*v))
                });
            let grid: Vec<f64> = (0..VIOLIN_POINTS)
                .map(|i| lo + (hi - lo) * i as f64 / (VIOLIN_POINTS - 1) as f64)
                .collect();
            let density = gaussian_kde(log_ms, h, &grid);
            let peak = density.iter().copied().fold(0.0, f64::max);
            let width = |d: f64| HALF_WIDTH * d / peak;
            let outline: Vec<(f64, f64)> = grid
                .iter()
                .zip(&density)
                .map(|(y, d)| (x + width(*d), *y))
                .chain(
                    grid.iter()
                        .zip(&density)
                        .rev()
                        .map(|(y, d)| (x - width(*d), *y)),
                )
                .collect();
            chart.draw_series([Polygon::new(outline.clone(), color.mix(0.35).filled())])?;
            chart.draw_series([PathElement::new(outline, color.stroke_width(2))])?;
        }
        let mut sorted = log_ms.clone();
        sorted.sort_by(f64::total_cmp);
        if sorted.is_empty() {
            continue;
        }
        let (p1, median, p99) = (
            percentile(&sorted, 0.01),
            percentile(&sorted, 0.5),
            percentile(&sorted, 0.99),
        );
        chart.draw_series([PathElement::new([(x, p1), (x, p99)], BLACK.stroke_width(2))])?;
        for (y, half) in [(p1, 0.06), (p99, 0.06), (median, 0.15)] {
            chart.draw_series([PathElement::new(
                [(x - half, y), (x + half, y)],
                BLACK.stroke_width(3),
            )])?;
        }
        if labelled {
            let (px, _) = chart.backend_coord(&(x, yr.start));
            let label = format!(
                "{} (median {:.2} ms)",
                controllers[k].label,
                10f64.powf(median)
            );
            let style = ("sans-serif", 20)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            root.draw(&Text::new(label, (px, SINGLE.1 as i32 - 50), style))?;
        }
    }
    let budget = BUDGET_MS.log10();
    let red = RGBColor(200, 0, 0);
    chart.draw_series(DashedLineSeries::new(
        [(-0.6, budget), (controllers.len() as f64 - 0.4, budget)],
        10,
        6,
        red.stroke_width(2),
    ))?;
    if labelled {
        let (px, py) = chart.backend_coord(&(-0.55, budget));
        root.draw(&Text::new(
            format!("budget {BUDGET_MS} ms (100 Hz)"),
            (px, py - 24),
            ("sans-serif", 18).into_font().color(&red),
        ))?;
        let (px, py) = chart.backend_coord(&(controllers.len() as f64 - 0.45, yr.end));
        let note = "bars: 1st-99th percentile, wide mark: median";
        let style = ("sans-serif", 16)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Right, VPos::Top));
        root.draw(&Text::new(note, (px, py + 6), style))?;
    }
    root.present()?;
    Ok(labelled)
}
