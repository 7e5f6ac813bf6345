//! The study's figures (see [`crate::harness::plot`]).

use super::driver::{CaseSweep, Study};
use crate::harness::plot::{Axis, Chart, Series, write_chart};
use crate::{Real, Result};
use std::path::Path;

fn error_vs_dt(c: &CaseSweep) -> Chart {
    Chart {
        title: format!("{}: {} against dt", c.name, c.metrics[0]),
        x: Axis::log("dt / t_c (1)"),
        y: Axis::log(format!("{} (relative)", c.metrics[0])),
        series: c
            .variants
            .iter()
            .map(|v| {
                let points = v.rows.iter().map(|(n, m)| (1.0 / n, m[0])).collect();
                Series::new(v.variant.label(), points)
            })
            .collect(),
        markers: true,
    }
}

fn error_vs_cost(c: &CaseSweep, s: &Study) -> Chart {
    Chart {
        title: format!("{}: {} against cost", c.name, c.metrics[0]),
        x: Axis::log("cost per contact time (steps x ns per particle-step)"),
        y: Axis::log(format!("{} (relative)", c.metrics[0])),
        series: c
            .variants
            .iter()
            .zip(&s.cost)
            .map(|(v, cost)| {
                let points = (v.rows.iter())
                    .map(|(n, m)| (n * cost.step_ns, m[0]))
                    .collect();
                Series::new(v.variant.label(), points)
            })
            .collect(),
        markers: true,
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
        x: Axis::linear("time (s)"),
        y: Axis::linear("(E - E0) / E0 (1)"),
        series: s
            .variants
            .iter()
            .zip(runs)
            .map(|(v, g)| {
                let points = g.time.iter().copied().zip(g.relative_error.iter().copied());
                Series::new(v.label(), points.collect())
            })
            .collect(),
        markers: false,
    }
}
