//! The study's figures (see [`crate::harness::plot`]).

use super::driver::{CaseSweep, Study};
use crate::harness::plot::{Chart, SeriesLabelPosition, write_chart};
use crate::{Real, Result};
use std::path::Path;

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

fn gas_chart(s: &Study, runs: &[super::problems::GasRun], dt: Real) -> Chart {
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
