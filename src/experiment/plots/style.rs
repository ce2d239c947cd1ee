//! What every figure shares: sizes, colours per series, axis ranges and the
//! error type.

use plotters::style::RGBColor;

/// The error of a figure (file or drawing).
pub type PlotError = Box<dyn std::error::Error + Send + Sync>;

/// Size of a two-panel figure (pixels).
pub const WIDE: (u32, u32) = (1400, 700);
/// Size of a one-panel figure (pixels).
pub const SINGLE: (u32, u32) = (1000, 620);
/// Size of a two-panel stacked figure (pixels).
pub const TALL: (u32, u32) = (1000, 800);

/// The reference (dashed-looking grey-black).
pub const REFERENCE: RGBColor = RGBColor(40, 40, 40);

/// Distinct colours for series (controllers) in order; repeats after six.
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// The colour of series `index`.
pub fn series_color(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// The largest magnitude an axis reaches: values beyond it are drawn at the
/// edge, so that any finite input gives a finite axis (plotters loops
/// forever on an infinite one).
pub const AXIS_LIMIT: f64 = 1e12;

/// The range of `values` padded by `fraction` of its span on both sides (at
/// least `min_pad`), within +-[`AXIS_LIMIT`]; `0..1` if there are no finite values.
pub fn padded(
    values: impl Iterator<Item = f64>,
    fraction: f64,
    min_pad: f64,
) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .map(|v| v.clamp(-AXIS_LIMIT, AXIS_LIMIT))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if lo > hi {
        return 0.0..1.0;
    }
    let pad = (fraction * (hi - lo)).max(min_pad);
    (lo - pad)..(hi + pad)
}

/// `0..` the largest finite value plus `fraction` headroom (`0..1` if none is positive).
pub fn from_zero(values: impl Iterator<Item = f64>, fraction: f64) -> std::ops::Range<f64> {
    let hi = values.filter(|v| v.is_finite()).fold(0.0, f64::max).min(AXIS_LIMIT);
    if hi <= 0.0 {
        0.0..1.0
    } else {
        0.0..hi * (1.0 + fraction)
    }
}

/// Draws the series legend of `chart` at `position`, on a translucent white
/// box with a black border (every line figure's legend).
pub fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    position: plotters::prelude::SeriesLabelPosition,
) -> Result<(), PlotError>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::prelude::{BLACK, WHITE};
    use plotters::style::Color;
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 18))
        .position(position)
        .draw()?;
    Ok(())
}
