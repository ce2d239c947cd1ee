//! The paper's Fig. 7: the plant's body-rate step response next to what the
//! lol and standard models predict for the same command.

use std::path::Path;

use plotters::prelude::*;

use super::font::register_system_font;
use super::style::{draw_legend, padded, series_color, PlotError, SINGLE};

/// The samples of one step response on one axis (rad/s), all as long as `t`.
#[derive(Debug, Clone, Default)]
pub struct StepSeries {
    /// Time (s).
    pub t: Vec<f64>,
    /// The commanded rate.
    pub command: Vec<f64>,
    /// The plant's true rate.
    pub plant: Vec<f64>,
    /// The lol model's open-loop predictions, one per parameter set: (label, rates).
    pub lol: Vec<(String, Vec<f64>)>,
    /// The standard model's prediction.
    pub standard: Vec<f64>,
}

/// Draws the curves into the PNG `out` (1000 x 620); `axis` names the
/// body axis (e.g. "roll"). Returns whether text was drawn.
pub fn plot_step_response(
    out: &Path,
    title: &str,
    axis: &str,
    s: &StepSeries,
) -> Result<bool, PlotError> {
    let n = s.t.len();
    if [&s.command, &s.plant, &s.standard]
        .into_iter()
        .chain(s.lol.iter().map(|(_, v)| v))
        .any(|v| v.len() != n)
    {
        return Err(
            format!("step response: every series must have {n} samples, as many as t").into(),
        );
    }
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, SINGLE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 26))?
    } else {
        root
    };
    let xr = padded(s.t.iter().copied(), 0.0, 0.01);
    let yr = padded(
        [&s.command, &s.plant, &s.standard]
            .into_iter()
            .chain(s.lol.iter().map(|(_, v)| v))
            .flatten()
            .copied(),
        0.08,
        0.1,
    );
    let mut builder = ChartBuilder::on(&root);
    builder.margin(20);
    if labelled {
        builder.x_label_area_size(45).y_label_area_size(70);
    }
    let mut chart = builder.build_cartesian_2d(xr, yr)?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18));
    if labelled {
        mesh.x_desc("time (s)")
            .y_desc(format!("{axis} rate (rad/s)"));
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw()?;
    let lol_labels: Vec<String> = s.lol.iter().map(|(label, _)| format!("lol model prediction, {label}")).collect();
    let mut lines: Vec<(&str, &[f64], RGBColor, u32)> = vec![
        ("command", &s.command, RGBColor(120, 120, 120), 2),
        ("plant (PX4 rate loop)", &s.plant, BLACK, 3),
        ("standard model prediction", &s.standard, series_color(0), 2),
    ];
    for (i, ((_, values), label)) in s.lol.iter().zip(&lol_labels).enumerate() {
        lines.push((label, values, series_color(i + 1), 2));
    }
    for (label, values, color, width) in lines {
        chart
            .draw_series(LineSeries::new(
                s.t.iter().copied().zip(values.iter().copied()),
                color.stroke_width(width),
            ))?
            .label(label)
            .legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 20, y)], color.stroke_width(width))
            });
    }
    if labelled {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present()?;
    Ok(labelled)
}
