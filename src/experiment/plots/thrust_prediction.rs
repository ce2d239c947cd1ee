//! The paper's Fig. 6: the RMSE of the predicted rotor thrusts against the
//! plant's, per horizon node, against the node's time ahead.

use std::path::Path;

use plotters::prelude::*;

use super::font::register_system_font;
use super::style::{draw_legend, from_zero, padded, series_color, PlotError, SINGLE};

/// One controller's thrust prediction RMSE (N) at each horizon node time (s).
pub struct PredictionCurve<'a> {
    /// Legend label (controller name).
    pub label: &'a str,
    /// Node times (s ahead of the tick).
    pub node_times: &'a [f64],
    /// RMSE per node (N), as long as `node_times`.
    pub rmse_n: &'a [f64],
}

/// The node-wise mean of equally long curves (`None` if empty or of unequal
/// length): the average over flights of one controller.
pub fn mean_curve(curves: &[&[f64]]) -> Option<Vec<f64>> {
    let n = curves.first()?.len();
    if curves.iter().any(|c| c.len() != n) {
        return None;
    }
    Some(
        (0..n)
            .map(|i| curves.iter().map(|c| c[i]).sum::<f64>() / curves.len() as f64)
            .collect(),
    )
}

/// Draws one line per controller into the PNG `out` (1000 x 620); returns
/// whether text was drawn.
pub fn plot_thrust_prediction(
    out: &Path,
    title: &str,
    curves: &[PredictionCurve],
) -> Result<bool, PlotError> {
    for c in curves {
        if c.node_times.len() != c.rmse_n.len() {
            let (t, r) = (c.node_times.len(), c.rmse_n.len());
            return Err(format!(
                "thrust prediction of {}: {t} node times but {r} RMSE values",
                c.label
            )
            .into());
        }
    }
    let labelled = register_system_font();
    let root = BitMapBackend::new(out, SINGLE).into_drawing_area();
    root.fill(&WHITE)?;
    let root = if labelled {
        root.titled(title, ("sans-serif", 26))?
    } else {
        root
    };
    let xr = padded(
        curves.iter().flat_map(|c| c.node_times.iter().copied()),
        0.02,
        0.005,
    );
    let yr = from_zero(curves.iter().flat_map(|c| c.rmse_n.iter().copied()), 0.1);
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
        mesh.x_desc("time ahead in the horizon (s)")
            .y_desc("rotor thrust prediction RMSE (N)");
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw()?;
    for (k, curve) in curves.iter().enumerate() {
        let color = series_color(k);
        let points: Vec<(f64, f64)> = curve
            .node_times
            .iter()
            .copied()
            .zip(curve.rmse_n.iter().copied())
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?
            .label(curve.label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(
            points
                .into_iter()
                .map(|p| Circle::new(p, 3, color.filled())),
        )?;
    }
    if labelled {
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    }
    root.present()?;
    Ok(labelled)
}
