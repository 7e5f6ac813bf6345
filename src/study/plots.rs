//! The study's figures, each written as PNG and SVG with `plotters`.
//!
//! Text is drawn with DejaVu Sans embedded from the `dejavu` crate through plotters'
//! `ab_glyph` feature, so no system font (fontconfig) is needed. Log axes are drawn as
//! log10 of the value on a linear axis, which the axis label says.

use super::driver::{CaseSweep, Study};
use crate::{Error, Real, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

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
        c.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))
            .map_err(e)?;
    }
    c.configure_series_labels()
        .position(chart.legend.clone())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    root.present().map_err(e)?;
    Ok(())
}

/// Writes `STEM.png` and `STEM.svg` in `dir`.
pub fn write_chart(dir: &Path, stem: &str, chart: &Chart) -> Result<()> {
    register_font();
    let size = (960, 640);
    let png = dir.join(format!("{stem}.png"));
    draw(BitMapBackend::new(&png, size).into_drawing_area(), chart)
        .map_err(|m| Error::io(&png, std::io::Error::other(m)))?;
    let svg = dir.join(format!("{stem}.svg"));
    draw(SVGBackend::new(&svg, size).into_drawing_area(), chart)
        .map_err(|m| Error::io(&svg, std::io::Error::other(m)))?;
    Ok(())
}

fn error_vs_dt(c: &CaseSweep) -> Chart {
    Chart {
        title: format!("{}: {} against dt", c.name, c.metrics[0]),
        x_label: "log10(dt / t_c)".into(),
        y_label: format!("log10({})", c.metrics[0]),
        series: c
            .variants
            .iter()
            .map(|v| {
                (
                    v.variant.label(),
                    v.rows
                        .iter()
                        .filter(|(_, m)| m[0] > 0.0)
                        .map(|(n, m)| ((1.0 / n).log10(), m[0].log10()))
                        .collect(),
                )
            })
            .collect(),
        markers: true,
        legend: SeriesLabelPosition::LowerRight,
    }
}

fn error_vs_cost(c: &CaseSweep, s: &Study) -> Chart {
    Chart {
        title: format!("{}: {} against cost", c.name, c.metrics[0]),
        x_label: "log10(n x ns per particle-step), cost per contact time".into(),
        y_label: format!("log10({})", c.metrics[0]),
        series: c
            .variants
            .iter()
            .zip(&s.cost)
            .map(|(v, cost)| {
                (
                    v.variant.label(),
                    v.rows
                        .iter()
                        .filter(|(_, m)| m[0] > 0.0)
                        .map(|(n, m)| ((n * cost.step_ns).log10(), m[0].log10()))
                        .collect(),
                )
            })
            .collect(),
        markers: true,
        legend: SeriesLabelPosition::UpperRight,
    }
}

/// Writes every figure of the study into `dir`.
pub fn write_all(s: &Study, dir: &Path) -> Result<()> {
    for c in &s.cases {
        write_chart(dir, &format!("error-vs-dt-{}", c.name), &error_vs_dt(c))?;
    }
    for name in ["oscillator", "collision"] {
        if let Some(c) = s.cases.iter().find(|c| c.name == name) {
            write_chart(dir, &format!("error-vs-cost-{name}"), &error_vs_cost(c, s))?;
        }
    }
    write_chart(dir, "gas-energy", &gas_chart(s, &s.gas, s.options.gas_dt))?;
    if let Some(dt) = s.options.gas_fine_dt {
        write_chart(dir, "gas-energy-fine", &gas_chart(s, &s.gas_fine, dt))?;
    }
    Ok(())
}

fn gas_chart(s: &Study, runs: &[super::cases::GasRun], dt: Real) -> Chart {
    Chart {
        title: format!("elastic gas, dt = {dt:.1e} s: energy against time"),
        x_label: "time (s)".into(),
        y_label: "(E - E0) / E0".into(),
        series: s
            .variants
            .iter()
            .zip(runs)
            .map(|(v, g)| {
                (
                    v.label(),
                    g.time
                        .iter()
                        .copied()
                        .zip(g.relative_error.iter().copied())
                        .collect(),
                )
            })
            .collect(),
        markers: false,
        legend: SeriesLabelPosition::LowerLeft,
    }
}
