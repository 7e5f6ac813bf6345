//! The chapter's figures from a bench: 7.6 speed and 7.7 false neighbours against simulated
//! time (one panel per N, one line per structure), 7.8 memory per structure and N.

use super::Bench;
use crate::harness::plot::{Chart, SeriesLabelPosition, write_figure};
use crate::{Real, Result};

/// Stems of the figure files (each written as `.png` and `.svg`).
pub const FIGURES: [&str; 3] = [
    "fig-7.6-speed",
    "fig-7.7-false-neighbours",
    "fig-7.8-memory",
];

/// One panel per size: `value` of every traced step against simulated time, per structure.
fn over_time(
    b: &Bench,
    what: &str,
    value: impl Fn(&crate::io::trace::TraceRow) -> Real,
) -> Vec<Chart> {
    b.options
        .sizes
        .iter()
        .map(|&n| Chart {
            title: format!("{n} particles: {what}"),
            x_label: "simulated time (s)".into(),
            y_label: what.into(),
            series: b
                .gbpm
                .iter()
                .filter(|g| g.particles == n)
                .map(|g| {
                    let rows = &g.trace[1.min(g.trace.len())..];
                    (
                        g.search.clone(),
                        rows.iter().map(|t| (t.time_s, value(t))).collect(),
                    )
                })
                .collect(),
            markers: false,
            legend: SeriesLabelPosition::UpperRight,
        })
        .collect()
}

fn speed(b: &Bench) -> Vec<Chart> {
    let mut panels = over_time(b, "steps per wall second", |t| t.steps_per_s);
    for (panel, &n) in panels.iter_mut().zip(&b.options.sizes) {
        let end = panel
            .series
            .iter()
            .flat_map(|(_, p)| p.last().map(|q| q.0))
            .fold(0.0, Real::max);
        for r in b.references.iter().filter(|r| r.particles == n) {
            let v = r.steps_per_s();
            panel.series.push((
                format!("{} (mean)", r.code.name()),
                vec![(0.0, v), (end, v)],
            ));
        }
    }
    panels
}

fn memory(b: &Bench) -> Vec<Chart> {
    let per_structure = |y: &dyn Fn(&super::GbpmRun) -> Real| {
        b.options
            .searches
            .iter()
            .map(|s| {
                let points = b
                    .gbpm
                    .iter()
                    .filter(|g| &g.search == s)
                    .map(|g| ((g.particles as Real).log10(), y(g)))
                    .collect();
                (s.clone(), points)
            })
            .collect()
    };
    vec![
        Chart {
            title: "whole process: peak resident set".into(),
            x_label: "log10(N)".into(),
            y_label: "peak RSS (MB)".into(),
            series: per_structure(&|g| g.summary.peak_rss_bytes as Real / 1e6),
            markers: true,
            legend: SeriesLabelPosition::UpperLeft,
        },
        Chart {
            title: "search structure: heap bytes per particle".into(),
            x_label: "log10(N)".into(),
            y_label: "bytes per particle".into(),
            series: per_structure(&|g| g.search_bytes_per_particle()),
            markers: true,
            legend: SeriesLabelPosition::UpperLeft,
        },
    ]
}

/// Writes the three figures into the bench's output directory.
pub fn write_all(b: &Bench) -> Result<()> {
    let out = &b.options.out;
    write_figure(out, FIGURES[0], &speed(b))?;
    write_figure(
        out,
        FIGURES[1],
        &over_time(b, "false neighbours per step", |t| {
            t.false_neighbours as Real
        }),
    )?;
    write_figure(out, FIGURES[2], &memory(b))
}
