//! The path plot of `lolnmpc traj plot`: x-y and x-z panels, drawn with
//! plotters' bitmap backend; text only when a system font can be loaded.

use std::path::Path;

use plotters::prelude::*;

use crate::cli::CliError;
use crate::experiment::plots::{padded, register_system_font};
use crate::traj::Trajectory;

/// Draws `traj`'s path to the PNG `out`; returns whether text was drawn.
pub(super) fn plot_path(traj: &Trajectory, out: &Path) -> Result<bool, CliError> {
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, (1400, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((1, 2));
    let s = traj.samples();
    // Padded by 5 % (at least 1 m), finite whatever the positions.
    let xr = padded(s.iter().map(|x| x.p.x), 0.05, 1.0);
    for (panel, (second, name)) in panels.iter().zip([(1usize, "y"), (2usize, "z")]) {
        let yr = padded(s.iter().map(|x| x.p[second]), 0.05, 1.0);
        let mut builder = ChartBuilder::on(panel);
        builder.margin(20);
        if labelled {
            builder
                .caption(format!("path x-{name} (m)"), ("sans-serif", 24))
                .x_label_area_size(40)
                .y_label_area_size(50);
        }
        let mut chart = builder.build_cartesian_2d(xr.clone(), yr)?;
        if labelled {
            chart
                .configure_mesh()
                .x_desc("x (m)")
                .y_desc(format!("{name} (m)"))
                .draw()?;
        } else {
            chart
                .configure_mesh()
                .disable_x_mesh()
                .disable_y_mesh()
                .x_labels(0)
                .y_labels(0)
                .draw()?;
        }
        chart.draw_series(LineSeries::new(
            s.iter().map(|x| (x.p.x, x.p[second])),
            &BLUE,
        ))?;
    }
    root.present()?;
    Ok(labelled)
}
