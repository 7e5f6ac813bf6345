//! The study's files: one CSV per case, the gas energy histories, stability and cost, and
//! `summary.md`, the Markdown table docs/integrators.md quotes.

use super::driver::{CaseSweep, Study};
use super::problems::Variant;
use crate::{Error, Real, Result};
use std::fmt::Write as _;
use std::path::Path;

fn corrector(v: &Variant) -> &'static str {
    match (v.scheme, v.set) {
        (crate::integrate::IntegratorKind::Verlet, _) => "",
        (_, crate::integrate::CorrectorSet::VelocityDependent) => "velocity-dependent",
        (_, crate::integrate::CorrectorSet::PositionOnly) => "position-only",
    }
}

fn write_csv(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<()> {
    let io = |e: std::io::Error| Error::io(path, e);
    let mut w = csv::Writer::from_path(path).map_err(|e| Error::io(path, e.into()))?;
    w.write_record(header)
        .map_err(|e| Error::io(path, e.into()))?;
    for r in rows {
        w.write_record(r).map_err(|e| Error::io(path, e.into()))?;
    }
    w.flush().map_err(io)
}

fn num(x: Real) -> String {
    format!("{x:.9e}")
}

/// `CASE.csv`: variant, scheme, corrector, steps_per_tc, dt_s, then one column per metric.
fn case_csv(dir: &Path, c: &CaseSweep) -> Result<()> {
    let mut header: Vec<String> = ["variant", "scheme", "corrector", "steps_per_tc", "dt_s"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(c.metrics.iter().map(|m| m.to_string()));
    let mut rows = Vec::new();
    for s in &c.variants {
        for (n, m) in &s.rows {
            let mut r = vec![
                s.variant.label(),
                s.variant.scheme.name().into(),
                corrector(&s.variant).into(),
                num(*n),
                num(c.t_c / n),
            ];
            r.extend(m.iter().map(|x| num(*x)));
            rows.push(r);
        }
    }
    write_csv(&dir.join(format!("{}.csv", c.name)), &header, &rows)
}

fn fmt_order(o: Option<Real>) -> String {
    o.map_or("-".into(), |o| format!("{o:.2}"))
}

/// The ratio of `x` to Verlet's entry of `xs` (the last variant).
fn ratio(xs: &[Real], i: usize) -> Real {
    xs[i] / xs[xs.len() - 1]
}

/// Largest dt (smallest n) of the sweep at which metric `k` is at or below `target`, and
/// the cost per contact time n * step_ns there.
pub(crate) fn cheapest(c: &CaseSweep, k: usize, variant: usize, target: Real) -> Option<Real> {
    c.variants[variant]
        .rows
        .iter()
        .filter(|(_, m)| m[k].is_finite() && m[k] <= target)
        .map(|(n, _)| *n)
        .fold(None, |a: Option<Real>, n| Some(a.map_or(n, |a| a.min(n))))
}

/// The Markdown summary.
pub fn summary_markdown(s: &Study, command: &str) -> String {
    let mut md = String::new();
    let labels: Vec<String> = s.variants.iter().map(|v| v.label()).collect();
    let _ = writeln!(md, "# Integrator study\n\nMade by `{command}`.\n");
    let _ = writeln!(
        md,
        "Variants: `-vd` is the chapter's velocity-dependent corrector set (c0 = 19/90, 3/16), \
         `-po` the position-only set (19/120, 3/20); gear4 has one set. n = t_c / dt is steps per \
         contact time (for the oscillator t_c = pi / omega). Orders are minus the log-log slope of \
         the error against dt, least squares over the case's fit window. The largest stable \
         omega dt is where the oscillator's energy first doubles within 20 000 steps (bisection); \
         rho is the spectral radius of one step on the oscillator (rho > 1: the energy grows \
         at every dt, only slowly).\n"
    );
    let _ = writeln!(md, "## Accuracy, stability, drift, cost\n");
    let _ = writeln!(
        md,
        "| variant | order osc. (chapter start) | order osc. (exact start) | order Hertz energy | order collision e | order collision t_c | order wall-impact spin | largest stable omega dt | min steps per t_c | rho - 1 at n = 16 | rho - 1 at n = 50 | gas drift (dE/E per s) | gas max abs dE/E | step ns/particle (ratio to verlet) | integrator-only ns/particle (ratio) |"
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let find = |name: &str| s.cases.iter().find(|c| c.name == name);
    let order = |name: &str, i: usize, k: usize| {
        find(name).map_or("-".to_string(), |c| fmt_order(c.variants[i].orders[k]))
    };
    let step: Vec<Real> = s.cost.iter().map(|c| c.step_ns).collect();
    let integ: Vec<Real> = s.cost.iter().map(|c| c.integrator_ns).collect();
    for (i, l) in labels.iter().enumerate() {
        let g = &s.gas[i];
        let drift = match &g.failed {
            Some(_) => "blew up".into(),
            None => format!("{:+.2e}", g.drift_per_s),
        };
        let _ = writeln!(
            md,
            "| {l} | {} | {} | {} | {} | {} | {} | {:.4} | {:.2} | {:+.1e} | {:+.1e} | {drift} | {:.2e} | {:.1} ({:.3}) | {:.2} ({:.2}) |",
            order("oscillator", i, 0),
            order("oscillator-exact-start", i, 0),
            order("hertz", i, 0),
            order("collision", i, 0),
            order("collision", i, 1),
            order("wall-impact", i, 0),
            s.omega_dt_max[i],
            super::sweep::min_steps_per_contact(s.omega_dt_max[i]),
            s.rho_minus_one[i].0,
            s.rho_minus_one[i].1,
            g.max_error,
            step[i],
            ratio(&step, i),
            integ[i],
            ratio(&integ, i),
        );
    }
    let o = &s.options;
    let _ = writeln!(
        md,
        "\nGas: {} spheres, dt = {:.1e} s (t_c / {:.1}), {} steps ({:.2} s simulated). Cost: sand fill of {} spheres, {} steps, brute-force search, min of {} interleaved rounds; integrator-only: {} predict+correct steps with the forces held fixed.\n",
        o.gas_side.pow(3),
        o.gas_dt,
        super::problems::Gas::pair_contact_time() / o.gas_dt,
        o.gas_steps,
        o.gas_steps as Real * o.gas_dt,
        o.cost.particles,
        o.cost.steps,
        o.cost.rounds,
        o.cost.integrator_steps,
    );

    if let Some(dt) = o.gas_fine_dt {
        let _ = writeln!(md, "## Gas energy drift against dt\n");
        let _ = writeln!(
            md,
            "Same gas, {} steps at each dt. Drift = least-squares slope of (E - E0) / E0 against time.\n",
            o.gas_steps
        );
        let _ = writeln!(
            md,
            "| variant | drift per s at dt = {:.1e} s (n = {:.1}) | max abs dE/E | drift per s at dt = {dt:.1e} s (n = {:.1}) | max abs dE/E |\n|---|---|---|---|---|",
            o.gas_dt,
            super::problems::Gas::pair_contact_time() / o.gas_dt,
            super::problems::Gas::pair_contact_time() / dt,
        );
        for (i, l) in labels.iter().enumerate() {
            let (a, b) = (&s.gas[i], &s.gas_fine[i]);
            let _ = writeln!(
                md,
                "| {l} | {:+.2e} | {:.2e} | {:+.2e} | {:.2e} |",
                a.drift_per_s, a.max_error, b.drift_per_s, b.max_error
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "## Cheapest for a required accuracy\n");
    let _ = writeln!(
        md,
        "Fewest steps per contact time n reaching the error (sweep resolution {} points per factor 2 in dt), and the cost per contact time n x step ns/particle.\n",
        o.per_octave
    );
    let targets: [(&str, usize, &str, Real); 4] = [
        ("collision", 0, "collision restitution error", 1e-2),
        ("collision", 0, "collision restitution error", 1e-3),
        ("oscillator", 0, "oscillator phase error", 1e-4),
        ("oscillator", 0, "oscillator phase error", 1e-8),
    ];
    let mut header = "| target |".to_string();
    let mut rule = "|---|".to_string();
    for l in &labels {
        let _ = write!(header, " {l} n (cost) |");
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{header}\n{rule}");
    for (name, k, what, target) in targets {
        let Some(c) = find(name) else { continue };
        let mut row = format!("| {what} <= {target:.0e} |");
        for i in 0..labels.len() {
            match cheapest(c, k, i, target) {
                Some(n) => {
                    let _ = write!(row, " {n:.0} ({:.0}) |", n * step[i]);
                }
                None => row.push_str(" not reached |"),
            }
        }
        let _ = writeln!(md, "{row}");
    }

    let _ = writeln!(md, "\n## Cases\n");
    for c in &s.cases {
        let _ = writeln!(
            md,
            "- `{}.csv`: {}; t_c = {:.4e} s; fit window n in [{}, {}].",
            c.name, c.title, c.t_c, c.fit.0, c.fit.1
        );
    }
    let _ = writeln!(
        md,
        "- `gas.csv`: relative energy error (E - E0) / E0 against time, every variant (`gas-fine.csv`: the same at the finer dt, full study only).\n\
         - `stability.csv`, `cost.csv`, `orders.csv`: the columns of the table above.\n"
    );
    let _ = writeln!(md, "## Plots\n");
    let _ = writeln!(
        md,
        "Each as PNG and SVG, labelled with an embedded DejaVu Sans font (no system fonts).\n\n\
         - `error-vs-dt-CASE`: x = dt / t_c (log), y = the case's headline error (log), one line per variant;\n\
         - `gas-energy` (and `gas-energy-fine`, full study): x = simulated time (s), y = (E - E0) / E0, one line per variant;\n\
         - `error-vs-cost-CASE`: x = cost per contact time, n x ns per particle-step (log), y = error (log): the lowest line at a given cost is the cheapest integrator for that accuracy.\n"
    );
    md
}

/// Writes every CSV and `summary.md` into `dir`.
pub fn write_all(s: &Study, dir: &Path, command: &str) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for c in &s.cases {
        case_csv(dir, c)?;
    }
    let labels: Vec<String> = s.variants.iter().map(|v| v.label()).collect();
    let h = |cols: &[&str]| cols.iter().map(|c| c.to_string()).collect::<Vec<_>>();

    let mut rows = Vec::new();
    for (l, g) in labels.iter().zip(&s.gas) {
        for (t, e) in g.time.iter().zip(&g.relative_error) {
            rows.push(vec![l.clone(), num(*t), num(*e)]);
        }
    }
    write_csv(
        &dir.join("gas.csv"),
        &h(&["variant", "time_s", "relative_energy_error"]),
        &rows,
    )?;
    if !s.gas_fine.is_empty() {
        let mut rows = Vec::new();
        for (l, g) in labels.iter().zip(&s.gas_fine) {
            for (t, e) in g.time.iter().zip(&g.relative_error) {
                rows.push(vec![l.clone(), num(*t), num(*e)]);
            }
        }
        write_csv(
            &dir.join("gas-fine.csv"),
            &h(&["variant", "time_s", "relative_energy_error"]),
            &rows,
        )?;
    }

    let rows: Vec<Vec<String>> = labels
        .iter()
        .zip(&s.omega_dt_max)
        .zip(&s.gas)
        .map(|((l, w), g)| {
            vec![
                l.clone(),
                num(*w),
                num(super::sweep::min_steps_per_contact(*w)),
                num(g.drift_per_s),
                num(g.max_error),
                g.failed.clone().unwrap_or_default(),
            ]
        })
        .collect();
    write_csv(
        &dir.join("stability.csv"),
        &h(&[
            "variant",
            "omega_dt_max",
            "min_steps_per_tc",
            "gas_drift_per_s",
            "gas_max_abs_error",
            "gas_failure",
        ]),
        &rows,
    )?;

    let step: Vec<Real> = s.cost.iter().map(|c| c.step_ns).collect();
    let integ: Vec<Real> = s.cost.iter().map(|c| c.integrator_ns).collect();
    let rows: Vec<Vec<String>> = (0..labels.len())
        .map(|i| {
            vec![
                labels[i].clone(),
                num(step[i]),
                num(ratio(&step, i)),
                num(integ[i]),
                num(ratio(&integ, i)),
            ]
        })
        .collect();
    write_csv(
        &dir.join("cost.csv"),
        &h(&[
            "variant",
            "step_ns_per_particle",
            "step_ratio_to_verlet",
            "integrator_ns_per_particle",
            "integrator_ratio_to_verlet",
        ]),
        &rows,
    )?;

    let mut rows = Vec::new();
    for c in &s.cases {
        for v in &c.variants {
            for (m, o) in c.metrics.iter().zip(&v.orders) {
                rows.push(vec![
                    c.name.to_string(),
                    m.to_string(),
                    v.variant.label(),
                    o.map_or(String::new(), num),
                ]);
            }
        }
    }
    write_csv(
        &dir.join("orders.csv"),
        &h(&["case", "metric", "variant", "order"]),
        &rows,
    )?;

    let md = summary_markdown(s, command);
    let path = dir.join("summary.md");
    std::fs::write(&path, md).map_err(|e| Error::io(&path, e))
}
