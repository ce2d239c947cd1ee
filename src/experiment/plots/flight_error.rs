//! One flight over time: the position error norm, and the commanded against
//! the true collective thrust.

use std::path::Path;

use plotters::prelude::*;

use super::font::register_system_font;
use super::style::{draw_legend, from_zero, padded, series_color, PlotError, TALL};
use crate::experiment::FlightLog;

/// The time series of [`plot_flight_error`], one entry per tick.
#[derive(Debug, Clone, Default)]
pub struct ErrorSeries {
    /// Time (s).
    pub t: Vec<f64>,
    /// |p - p_ref| (m).
    pub error_m: Vec<f64>,
    /// Commanded collective thrust (N).
    pub thrust_command_n: Vec<f64>,
    /// True collective thrust, the sum of the rotor thrusts (N).
    pub thrust_true_n: Vec<f64>,
}

impl ErrorSeries {
    /// The series of a flight log.
    pub fn of(log: &FlightLog) -> Self {
        let mut s = Self::default();
        for tick in &log.ticks {
            s.t.push(tick.t);
            s.error_m
                .push((tick.position - tick.reference_position).norm());
            s.thrust_command_n.push(tick.command[0]);
            s.thrust_true_n.push(tick.rotor_thrusts.sum());
        }
        s
    }
}

/// Draws the error (top) and thrust (bottom) panels into the PNG `out`
/// (1000 x 800); returns whether text was drawn.
pub fn plot_flight_error(out: &Path, title: &str, series: &ErrorSeries) -> Result<bool, PlotError> {
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, TALL).into_drawing_area();
    root.fill(&WHITE)?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 26))?
    } else {
        root
    };
    let (top, bottom) = root.split_vertically(TALL.1 as i32 * 45 / 100);
    let tr = padded(series.t.iter().copied(), 0.0, 0.01);
    let thrust = || {
        series
            .thrust_command_n
            .iter()
            .chain(&series.thrust_true_n)
            .copied()
    };
    let panels: [(&DrawingArea<_, _>, &str, std::ops::Range<f64>); 2] = [
        (
            &top,
            "position error |p - p_ref| (m)",
            from_zero(series.error_m.iter().copied(), 0.05),
        ),
        (
            &bottom,
            "collective thrust (N)",
            padded(thrust(), 0.05, 0.5),
        ),
    ];
    for (index, (area, y_desc, yr)) in panels.into_iter().enumerate() {
        let mut builder = ChartBuilder::on(area);
        builder.margin(15);
        if labelled {
            builder.x_label_area_size(45).y_label_area_size(65);
        }
        let mut chart = builder.build_cartesian_2d(tr.clone(), yr)?;
        let mut mesh = chart.configure_mesh();
        mesh.label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18));
        if labelled {
            mesh.x_desc("time (s)").y_desc(y_desc);
        } else {
            mesh.x_labels(0).y_labels(0);
        }
        mesh.draw()?;
        let lines: Vec<(&str, &[f64])> = if index == 0 {
            vec![("position error", &series.error_m)]
        } else {
            vec![
                ("commanded", &series.thrust_command_n),
                ("true (sum of rotor thrusts)", &series.thrust_true_n),
            ]
        };
        for (k, (label, values)) in lines.into_iter().enumerate() {
            let color = series_color(k);
            chart
                .draw_series(LineSeries::new(
                    series.t.iter().copied().zip(values.iter().copied()),
                    color.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        if labelled {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
    }
    root.present()?;
    Ok(labelled)
}
