//! Position RMSE per case: one group of horizontal bars per case, one bar per
//! controller (mean over seeds) with a +-1 std error bar.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::font::register_system_font;
use super::style::{from_zero, series_color, PlotError};

/// Mean and standard deviation over seeds of one (case, controller) cell;
/// `None` if that controller has no flight of the case.
pub type MeanStd = Option<(f64, f64)>;

/// Width of the figure (pixels).
const WIDTH: u32 = 1100;

/// The size of the figure for `cases` cases (pixels): 1100 wide, 160 plus
/// 45 per case high, at least 400.
pub fn rmse_bars_size(cases: usize) -> (u32, u32) {
    (WIDTH, (160 + 45 * cases as u32).max(400))
}

/// Draws the bars into the PNG `out`: `cells[case][controller]` in the order
/// of `cases` and `controllers`. Returns whether text was drawn.
pub fn plot_rmse_bars(
    out: &Path,
    title: &str,
    cases: &[String],
    controllers: &[String],
    cells: &[Vec<MeanStd>],
) -> Result<bool, PlotError> {
    if cells.len() != cases.len() || cells.iter().any(|row| row.len() != controllers.len()) {
        return Err(format!(
            "rmse bars: {} x {} cells expected (cases x controllers), found {} rows",
            cases.len(),
            controllers.len(),
            cells.len()
        )
        .into());
    }
    let labelled = register_system_font();
    let size = rmse_bars_size(cases.len());
    let root = BitMapBackend::new(out, size).into_drawing_area();
    root.fill(&WHITE)?;
    let titled = if labelled {
        root.titled(title, ("sans-serif", 26))?
    } else {
        root.clone()
    };
    // Headroom on the right for the legend.
    let xr = from_zero(cells.iter().flatten().flatten().map(|(m, s)| m + s), 0.3);
    let yr = -0.1..cases.len() as f64 + 0.1;
    let mut builder = ChartBuilder::on(&titled);
    builder.margin(20);
    if labelled {
        builder.x_label_area_size(45).y_label_area_size(220);
    }
    let mut chart = builder.build_cartesian_2d(xr.clone(), yr)?;
    let mut mesh = chart.configure_mesh();
    mesh.label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18));
    mesh.disable_y_mesh().y_labels(0);
    if labelled {
        mesh.x_desc("position RMSE (m), mean +- std over seeds");
    } else {
        mesh.x_labels(0);
    }
    mesh.draw()?;
    let bar = 0.8 / controllers.len().max(1) as f64;
    for (c, row) in cells.iter().enumerate() {
        // Case 0 at the top.
        let top = cases.len() as f64 - c as f64 - 0.1;
        for (k, cell) in row.iter().enumerate() {
            let Some((mean, std)) = *cell else { continue };
            let (y0, y1) = (top - bar * (k as f64 + 1.0), top - bar * k as f64);
            let color = series_color(k);
            chart.draw_series([Rectangle::new(
                [(0.0, y0), (mean, y1)],
                color.mix(0.8).filled(),
            )])?;
            let mid = 0.5 * (y0 + y1);
            let cap = 0.3 * bar;
            let (lo, hi) = ((mean - std).max(xr.start), mean + std);
            chart.draw_series([
                PathElement::new([(lo, mid), (hi, mid)], BLACK.stroke_width(2)),
                PathElement::new([(lo, mid - cap), (lo, mid + cap)], BLACK.stroke_width(2)),
                PathElement::new([(hi, mid - cap), (hi, mid + cap)], BLACK.stroke_width(2)),
            ])?;
        }
        if labelled {
            let (px, py) = chart.backend_coord(&(0.0, top - 0.4));
            let style = ("sans-serif", 17)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(HPos::Right, VPos::Center));
            root.draw(&Text::new(cases[c].clone(), (px - 8, py), style))?;
        }
    }
    if labelled {
        for (k, name) in controllers.iter().enumerate() {
            let color = series_color(k);
            chart
                .draw_series(std::iter::empty::<Rectangle<(f64, f64)>>())?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 7), (x + 18, y + 7)], color.mix(0.8).filled())
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 18))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    root.present()?;
    Ok(labelled)
}
