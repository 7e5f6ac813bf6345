//! The chapter's figures from a bench: 7.6 speed and 7.7 false neighbours against simulated
//! time (one panel per N, one line per structure), 7.8 memory per structure and N.

use super::Bench;
use crate::harness::plot::{Axis, Chart, Series, write_figure};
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
    unit: &str,
    value: impl Fn(&crate::io::trace::TraceRow) -> Real,
) -> Vec<Chart> {
    b.options
        .sizes
        .iter()
        .map(|&n| Chart {
            title: format!("{n} particles: {what}"),
            x: Axis::linear("simulated time (s)"),
            y: Axis::linear(format!("{what} ({unit})")),
            series: b
                .gbpm
                .iter()
                .filter(|g| g.particles == n)
                .map(|g| {
                    let rows = &g.trace[1.min(g.trace.len())..];
                    let points = rows.iter().map(|t| (t.time_s, value(t))).collect();
                    Series::new(b.label(g), points)
                })
                .collect(),
            markers: false,
        })
        .collect()
}

fn speed(b: &Bench) -> Vec<Chart> {
    let mut panels = over_time(b, "speed", "steps per wall second", |t| t.steps_per_s);
    for (panel, &n) in panels.iter_mut().zip(&b.options.sizes) {
        let dt = super::scenario(n).time.dt;
        for r in b.references.iter().filter(|r| r.particles == n) {
            let points = (r.steps_per_s_over_steps().into_iter())
                .map(|(step, v)| (step as Real * dt, v))
                .collect();
            panel
                .series
                .push(Series::new(b.reference_label(r), points).dashed());
        }
    }
    panels
}

fn memory(b: &Bench) -> Vec<Chart> {
    let mut labels: Vec<String> = Vec::new();
    for g in &b.gbpm {
        if !labels.contains(&b.label(g)) {
            labels.push(b.label(g));
        }
    }
    let per_structure = |y: &dyn Fn(&super::GbpmRun) -> Real| {
        (labels.iter())
            .map(|label| {
                let points = (b.gbpm.iter())
                    .filter(|g| &b.label(g) == label)
                    .map(|g| (g.particles as Real, y(g)))
                    .collect();
                Series::new(label.clone(), points)
            })
            .collect()
    };
    vec![
        Chart {
            title: "whole process: peak resident set".into(),
            x: Axis::log("particles N (1)"),
            y: Axis::log("peak resident set (MB)"),
            series: per_structure(&|g| g.summary.peak_rss_bytes as Real / 1e6),
            markers: true,
        },
        Chart {
            title: "search structure: heap bytes per particle".into(),
            x: Axis::log("particles N (1)"),
            y: Axis::linear("search structure's heap (bytes per particle)"),
            series: per_structure(&|g| g.search_bytes_per_particle()),
            markers: true,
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
        &over_time(b, "false neighbours", "pairs per step", |t| {
            t.false_neighbours as Real
        }),
    )?;
    write_figure(out, FIGURES[2], &memory(b))
}
