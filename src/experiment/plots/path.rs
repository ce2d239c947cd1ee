//! Flown paths against the reference: an x-y panel and an x-z panel.

use std::path::Path;

use plotters::prelude::*;

use super::font::register_system_font;
use super::style::{draw_legend, padded, series_color, PlotError, REFERENCE, WIDE};

/// One flown path and its legend label.
pub struct FlownPath<'a> {
    /// Legend label (controller name).
    pub label: &'a str,
    /// Positions (world ENU, m), one per tick.
    pub points: &'a [[f64; 3]],
}

/// Draws the `reference` path (m) and every `flown` path as x-y and x-z
/// panels into the PNG `out` (1400 x 700), the legend in the x-z panel
/// (where the height leaves room); returns whether text was drawn.
pub fn plot_paths(
    out: &Path,
    title: &str,
    reference: &[[f64; 3]],
    flown: &[FlownPath],
) -> Result<bool, PlotError> {
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, WIDE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 28))?
    } else {
        root
    };
    let panels = root.split_evenly((1, 2));
    let all = || {
        reference
            .iter()
            .chain(flown.iter().flat_map(|f| f.points.iter()))
    };
    let xr = padded(all().map(|p| p[0]), 0.05, 0.5);
    for (index, (panel, (axis, name))) in panels
        .iter()
        .zip([(1usize, "y"), (2usize, "z")])
        .enumerate()
    {
        let yr = padded(all().map(|p| p[axis]), 0.05, 0.5);
        let mut builder = ChartBuilder::on(panel);
        builder.margin(20);
        if labelled {
            builder
                .caption(format!("x-{name} plane"), ("sans-serif", 22))
                .x_label_area_size(45)
                .y_label_area_size(60);
        }
        let mut chart = builder.build_cartesian_2d(xr.clone(), yr)?;
        let mut mesh = chart.configure_mesh();
        mesh.label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18));
        if labelled {
            mesh.x_desc("x (m)").y_desc(format!("{name} (m)"));
        } else {
            mesh.x_labels(0).y_labels(0);
        }
        mesh.draw()?;
        chart
            .draw_series(LineSeries::new(
                reference.iter().map(|p| (p[0], p[axis])),
                REFERENCE.stroke_width(3),
            ))?
            .label("reference")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], REFERENCE.stroke_width(3)));
        for (k, path) in flown.iter().enumerate() {
            let color = series_color(k);
            chart
                .draw_series(LineSeries::new(
                    path.points.iter().map(|p| (p[0], p[axis])),
                    color.stroke_width(2),
                ))?
                .label(path.label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        if labelled && index == 1 {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
    }
    root.present()?;
    Ok(labelled)
}
