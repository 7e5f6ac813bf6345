//! Line charts written as PNG and SVG with `plotters`, one or several panels side by side.
//!
//! Each axis is linear or logarithmic (a true log axis: decades apart, ticks read as the
//! values); the legend sits beside the plot, never over the data; the lines take the
//! Okabe-Ito colours, which colour-blind readers tell apart (yellow left out: it vanishes on
//! white), dashed past the seventh series or where a series asks for it. Text is drawn with
//! DejaVu Sans embedded from the `dejavu` crate through plotters' `ab_glyph` feature, so no
//! system font (fontconfig) is needed.

use crate::{Error, Real, Result};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;

/// One axis: its label (name and unit, as "time (s)") and its scale.
#[derive(Debug, Clone)]
pub struct Axis {
    /// The label, with the unit in brackets.
    pub label: String,
    /// Logarithmic scale (points with a value <= 0 on this axis are left out).
    pub log: bool,
}

impl Axis {
    /// A linear axis.
    pub fn linear(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: false,
        }
    }

    /// A logarithmic axis.
    pub fn log(label: impl Into<String>) -> Self {
        Self {
            label: label.into(),
            log: true,
        }
    }
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Its legend entry.
    pub label: String,
    /// (x, y) points; non-finite points are left out.
    pub points: Vec<(Real, Real)>,
    /// Drawn dashed (e.g. a reference code beside gbpm's solid lines).
    pub dashed: bool,
}

impl Series {
    /// A solid line.
    pub fn new(label: impl Into<String>, points: Vec<(Real, Real)>) -> Self {
        Self {
            label: label.into(),
            points,
            dashed: false,
        }
    }

    /// The same line, dashed.
    pub fn dashed(self) -> Self {
        Self {
            dashed: true,
            ..self
        }
    }
}

/// One line chart.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title drawn above the plot.
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// The lines, in legend order.
    pub series: Vec<Series>,
    /// Mark every point with a dot (for sweeps; off for long time series).
    pub markers: bool,
}

/// The Okabe-Ito palette without its yellow: blue, vermillion, bluish green, reddish purple,
/// orange, sky blue, black.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Colour and dashing of series `i`.
fn style(i: usize, s: &Series) -> (RGBColor, bool) {
    (PALETTE[i % PALETTE.len()], s.dashed || i >= PALETTE.len())
}

/// A tick label as a reader writes the value: "35000", "0.25", "1e-5", never "35000.0".
pub(crate) fn tick_label(v: Real) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            v.to_string()
        };
    }
    // Six significant digits, then the shortest form that reads back to them.
    let v: Real = format!("{v:.5e}").parse().unwrap_or(v);
    if (1e-3..1e7).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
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

/// The padded range of `values` on `axis` (positive values only on a log axis).
fn range(values: impl Iterator<Item = Real>, log: bool) -> (Real, Real) {
    let (lo, hi) = values
        .filter(|v| !log || *v > 0.0)
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let pad = (hi / lo).powf(0.05).max(1.1);
        return (lo / pad, hi * pad);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// The finite points of `s` that the two axes can show.
fn shown(chart: &Chart, s: &Series) -> Vec<(Real, Real)> {
    let ok = |v: Real, log: bool| v.is_finite() && (!log || v > 0.0);
    (s.points.iter().copied())
        .filter(|&(x, y)| ok(x, chart.x.log) && ok(y, chart.y.log))
        .collect()
}

fn draw_in<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    series: &[Vec<(Real, Real)>],
    x: X,
    y: Y,
) -> std::result::Result<(), String>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: AsRangedCoord<Value = Real>,
    Y: AsRangedCoord<Value = Real>,
    X::CoordDescType: Ranged<ValueType = Real> + ValueFormatter<Real>,
    Y::CoordDescType: Ranged<ValueType = Real> + ValueFormatter<Real>,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let mut c = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(e)?;
    let label = |v: &Real| tick_label(*v);
    c.configure_mesh()
        .x_desc(&chart.x.label)
        .y_desc(&chart.y.label)
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()
        .map_err(e)?;
    for (i, (s, points)) in chart.series.iter().zip(series).enumerate() {
        let (color, dashed) = style(i, s);
        let line = color.stroke_width(2);
        if dashed {
            c.draw_series(DashedLineSeries::new(points.iter().copied(), 10, 6, line))
                .map_err(e)?;
        } else {
            c.draw_series(LineSeries::new(points.iter().copied(), line))
                .map_err(e)?;
        }
        if chart.markers {
            c.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(e)?;
        }
    }
    Ok(())
}

/// The legend in its own column: a line sample and the label of each series.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let font = ("sans-serif", 14).into_font().color(&BLACK);
    for (i, s) in chart.series.iter().enumerate() {
        let (color, dashed) = style(i, s);
        let y = 60 + 24 * i as i32;
        let line = color.stroke_width(2);
        if dashed {
            area.draw(&DashedPathElement::new(vec![(6, y), (38, y)], 8, 5, line))
                .map_err(e)?;
        } else {
            area.draw(&PathElement::new(vec![(6, y), (38, y)], line))
                .map_err(e)?;
        }
        if chart.markers {
            area.draw(&Circle::new((22, y), 3, color.filled()))
                .map_err(e)?;
        }
        area.draw(&Text::new(s.label.clone(), (46, y - 8), font.clone()))
            .map_err(e)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    chart: &Chart,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|x| x.to_string())?;
    let longest = (chart.series.iter())
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let width = root.dim_in_pixel().0 as i32;
    let legend = (56 + 8 * longest as i32).clamp(120, width / 3);
    let (plot, side) = root.split_horizontally(width - legend);
    let series: Vec<_> = chart.series.iter().map(|s| shown(chart, s)).collect();
    let xs = range(series.iter().flatten().map(|p| p.0), chart.x.log);
    let ys = range(series.iter().flatten().map(|p| p.1), chart.y.log);
    let (x, y) = (xs.0..xs.1, ys.0..ys.1);
    match (chart.x.log, chart.y.log) {
        (false, false) => draw_in(&plot, chart, &series, x, y)?,
        (true, false) => draw_in(&plot, chart, &series, x.log_scale(), y)?,
        (false, true) => draw_in(&plot, chart, &series, x, y.log_scale())?,
        (true, true) => draw_in(&plot, chart, &series, x.log_scale(), y.log_scale())?,
    }
    draw_legend(&side, chart)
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

/// Writes `STEM.png` and `STEM.svg` in `dir` ([`figure_files`]), each whole.
pub fn write_figure(dir: &Path, stem: &str, panels: &[Chart]) -> Result<()> {
    for (name, bytes) in figure_files(stem, panels)? {
        crate::fs::write_atomic(&dir.join(name), &bytes)?;
    }
    Ok(())
}

/// The files of a figure, `STEM.png` and `STEM.svg`, by name: the panels side by side,
/// 1120 x 640 pixels each (the legend column included). Drawn in memory (the PNG through a
/// temporary file, as the encoder writes only files), so that the caller writes them where
/// it names its outputs ([`crate::io::out_dir::OutDir::write`]).
pub fn figure_files(stem: &str, panels: &[Chart]) -> Result<[(String, Vec<u8>); 2]> {
    register_font();
    let size = (1120 * panels.len().max(1) as u32, 640);
    let png_name = format!("{stem}.png");
    let tmp = tempfile::Builder::new()
        .prefix("gbpm-plot-")
        .suffix(".png")
        .tempfile()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    draw_panels(
        BitMapBackend::new(tmp.path(), size).into_drawing_area(),
        panels,
    )
    .map_err(|m| Error::io(&png_name, std::io::Error::other(m)))?;
    let png = std::fs::read(tmp.path()).map_err(|e| Error::io(tmp.path(), e))?;
    let mut svg = String::new();
    draw_panels(
        SVGBackend::with_string(&mut svg, size).into_drawing_area(),
        panels,
    )
    .map_err(|m| Error::io(format!("{stem}.svg"), std::io::Error::other(m)))?;
    Ok([(png_name, png), (format!("{stem}.svg"), svg.into_bytes())])
}

/// Writes one chart as `STEM.png` and `STEM.svg` in `dir`.
pub fn write_chart(dir: &Path, stem: &str, chart: &Chart) -> Result<()> {
    write_figure(dir, stem, std::slice::from_ref(chart))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_read_as_written() {
        for (v, s) in [
            (35000.0, "35000"),
            (0.25, "0.25"),
            (0.30000000000000004, "0.3"),
            (-2.0, "-2"),
            (1e-5, "1e-5"),
            (2.5e9, "2.5e9"),
            (0.0, "0"),
            (1234567.0, "1234570"),
        ] {
            assert_eq!(tick_label(v), s, "{v}");
        }
    }

    #[test]
    fn a_log_axis_leaves_out_what_it_cannot_show() {
        let chart = Chart {
            title: "t".into(),
            x: Axis::log("n"),
            y: Axis::linear("y"),
            series: vec![Series::new(
                "a",
                vec![(0.0, 1.0), (-1.0, 2.0), (10.0, 3.0), (100.0, Real::NAN)],
            )],
            markers: true,
        };
        assert_eq!(shown(&chart, &chart.series[0]), vec![(10.0, 3.0)]);
        let (lo, hi) = range([10.0, 1000.0, -5.0].into_iter(), true);
        assert!(lo > 0.0 && lo < 10.0 && hi > 1000.0, "{lo} {hi}");
    }
}
