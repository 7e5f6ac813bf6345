//! Line charts written as PNG and SVG with `plotters`, one or several panels side by side.
//!
//! Text is drawn with DejaVu Sans embedded from the `dejavu` crate through plotters'
//! `ab_glyph` feature, so no system font (fontconfig) is needed. Log axes are drawn as
//! log10 of the value on a linear axis, which the axis label says.

use crate::{Error, Real, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub use plotters::prelude::SeriesLabelPosition;

/// One line chart.
pub struct Chart {
    /// Title drawn above the plot.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Y axis label.
    pub y_label: String,
    /// (legend, points); non-finite points are dropped.
    pub series: Vec<(String, Vec<(Real, Real)>)>,
    /// Mark every point with a dot (for sweeps; off for long time series).
    pub markers: bool,
    /// Where the legend goes (a corner the data leave empty).
    pub legend: SeriesLabelPosition,
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid TrueType; a failure would only lose the labels.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

fn range(values: impl Iterator<Item = Real>) -> (Real, Real) {
    let (lo, hi) = values.fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let series: Vec<(String, Vec<(Real, Real)>)> = chart
        .series
        .iter()
        .map(|(l, p)| {
            (
                l.clone(),
                p.iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect(),
            )
        })
        .collect();
    let xs = range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.0)));
    let ys = range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
    let mut c = ChartBuilder::on(&root)
        .caption(&chart.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    for (i, (label, points)) in series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        c.draw_series(LineSeries::new(
            points.iter().copied(),
            color.stroke_width(2),
        ))
        .map_err(e)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        if chart.markers {
            c.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(e)?;
        }
    }
    c.configure_series_labels()
        .position(chart.legend.clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    Ok(())
}

fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    panels: &[Chart],
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    for (area, chart) in root
        .split_evenly((1, panels.len().max(1)))
        .into_iter()
        .zip(panels)
    {
        draw(area, chart)?;
    }
    root.present().map_err(|x| x.to_string())
}

/// Writes `STEM.png` and `STEM.svg` in `dir`: the panels side by side, 960 x 640 pixels each.
pub fn write_figure(dir: &Path, stem: &str, panels: &[Chart]) -> Result<()> {
    register_font();
    let size = (960 * panels.len().max(1) as u32, 640);
    let png = dir.join(format!("{stem}.png"));
    draw_panels(BitMapBackend::new(&png, size).into_drawing_area(), panels)
        .map_err(|m| Error::io(&png, std::io::Error::other(m)))?;
    let svg = dir.join(format!("{stem}.svg"));
    draw_panels(SVGBackend::new(&svg, size).into_drawing_area(), panels)
        .map_err(|m| Error::io(&svg, std::io::Error::other(m)))?;
    Ok(())
}

/// Writes one chart as `STEM.png` and `STEM.svg` in `dir`.
pub fn write_chart(dir: &Path, stem: &str, chart: &Chart) -> Result<()> {
    write_figure(dir, stem, std::slice::from_ref(chart))
}
