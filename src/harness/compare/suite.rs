//! A case file's whole comparison: every point of its sweep in gbpm and in each reference
//! code, one `compare.csv` row per run and observable, a summary table, and for a sweep of
//! one parameter a plot of each observable against it, one line per code and the closed form.

#[cfg(feature = "cli")]
use super::observe::Quantity;
use super::{Code, Metric};
use crate::case::Case;
use crate::harness::codes::Outputs;
#[cfg(feature = "cli")]
use crate::harness::plot::{Axis, Chart, Series, figure_files};
use crate::integrate::IntegratorKind;
use crate::io::out_dir::OutDir;
use crate::io::summary::{ClosedForm, Summary};
use crate::neighbour::SearchKind;
use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

/// The shipped cases' folder.
pub fn shipped() -> PathBuf {
    crate::case::shipped_dir()
}

/// A case file by path, or a shipped case by name (`two-sphere`, `chung-ooi/test4`).
pub fn find(name: &str) -> Result<PathBuf> {
    let path = PathBuf::from(name);
    if path.is_file() {
        return Ok(path);
    }
    let shipped_path = shipped().join(format!("{name}.toml"));
    if shipped_path.is_file() {
        return Ok(shipped_path);
    }
    let expected = match list() {
        // The shipped cases are read where gbpm was built; a copy of the binary elsewhere
        // (or a build folder since removed) has none.
        names if names.is_empty() => format!(
            "a case file's path (this gbpm finds no shipped cases: they are read from the \
             cases/ folder of the source tree it was built in, {})",
            shipped().display()
        ),
        names => names.join(", "),
    };
    Err(Error::UnknownName {
        kind: "case file or shipped case",
        name: name.into(),
        expected,
    })
}

/// The shipped cases' names, sorted.
pub fn list() -> Vec<String> {
    fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().to_string();
            if p.is_dir() {
                walk(&p, &format!("{prefix}{name}/"), out);
            } else if let Some(stem) = name.strip_suffix(".toml") {
                out.push(format!("{prefix}{stem}"));
            }
        }
    }
    let mut out = Vec::new();
    walk(&shipped(), "", &mut out);
    out.sort();
    out
}

/// One row of the suite: the run (case point), and the metric.
#[derive(Debug, Clone)]
pub struct Row {
    /// The case point's name.
    pub run: String,
    /// Its swept parameters.
    pub point: Vec<(String, Real)>,
    /// The comparison.
    pub metric: Metric,
}

/// Where a code's outputs come from: a live run into a folder, or recorded outputs.
pub type Reference<'a> = dyn Fn(Code, &Case, &Path) -> Result<Outputs> + 'a;

/// Compares every case with every code; `reference` yields each code's outputs.
pub fn run(
    cases: &[Case],
    codes: &[Code],
    out: &Path,
    integrator: Option<IntegratorKind>,
    search: Option<SearchKind>,
    reference: &Reference,
) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for case in cases {
        let dir = out.join(case.folder_name());
        let gbpm = super::run_gbpm(
            case,
            integrator.unwrap_or(case.integrator),
            search.unwrap_or(case.search),
        )?;
        let mut theirs = Vec::new();
        for &code in codes {
            let o = match reference(code, case, &dir.join(code.name())) {
                Err(Error::NotExpressible { code: _, reason }) => {
                    // Shown in the table, counted as skipped: never a pass of that code.
                    rows.push(row(case, skipped(code, reason)));
                    continue;
                }
                o => o?,
            };
            for m in super::compare(case, code, &gbpm, &o)? {
                rows.push(row(case, m));
            }
            theirs.push((code, o));
        }
        let others: Vec<(Code, &Outputs)> = theirs.iter().map(|(c, o)| (*c, o)).collect();
        for m in super::closed_forms(case, &gbpm, &others)? {
            rows.push(row(case, m));
        }
    }
    Ok(rows)
}

/// The row of a code that cannot run a case.
fn skipped(code: Code, reason: String) -> Metric {
    Metric {
        metric: format!("skipped: {} ({reason})", code.name()),
        gbpm: Real::NAN,
        reference: Real::NAN,
        abs_error: Real::NAN,
        rel_error: Real::NAN,
        tolerance: None,
    }
}

fn row(case: &Case, metric: Metric) -> Row {
    Row {
        run: case.name.clone(),
        point: case.point.clone(),
        metric,
    }
}

/// Claims `out`, the root of a case's runs, for its `compare.csv` and figures: an
/// [`OutDir`] whose manifest lists them, refused when it holds an earlier run's (or files of
/// those names no manifest lists) unless `replace`. With `resume` (of the same case: every
/// run the root's `compare.csv` lists is one of `runs`) the root is re-opened instead. The
/// points' folders below it are their own [`OutDir`]s; the root's claim reads only its own
/// files.
pub fn claim_root(out: &Path, runs: &[String], replace: bool, resume: bool) -> Result<OutDir> {
    if !resume || !out.join(crate::io::out_dir::MANIFEST).exists() {
        return OutDir::claim(out, replace);
    }
    let root = OutDir::reopen(out)?;
    if root.owns(COMPARE) {
        let path = root.file(COMPARE);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let mut rows = csv::Reader::from_reader(text.as_bytes());
        for record in rows.records() {
            let run = record.map_err(|e| Error::Format {
                path: path.clone(),
                reason: e.to_string(),
            })?;
            let run = run.get(0).unwrap_or_default();
            if !runs.iter().any(|r| r == run) {
                return Err(Error::field(
                    "--resume",
                    format!(
                        "{} holds the comparison of another case (run `{run}`): resume only \
                         the case that wrote it, or pass --replace instead of --resume",
                        path.display()
                    ),
                ));
            }
        }
    }
    Ok(root)
}

/// The comparison's file name.
pub const COMPARE: &str = "compare.csv";

/// Writes `compare.csv` (`run,metric,gbpm,reference,abs_error,rel_error,tolerance,pass`) and,
/// for a sweep of one parameter, a plot per observable (`plot-QUANTITY.png/svg`, with the
/// feature `cli`), each named in `out`'s manifest first.
pub fn write(out: &mut OutDir, rows: &[Row]) -> Result<()> {
    let quoted = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut s = String::from("run,metric,gbpm,reference,abs_error,rel_error,tolerance,pass\n");
    for r in rows {
        let m = &r.metric;
        let tol = m
            .tolerance
            .map_or("report".to_string(), |t| format!("{t:e}"));
        let _ = writeln!(
            s,
            "{},{},{:e},{:e},{:e},{:e},{tol},{}",
            quoted(&r.run),
            quoted(&m.metric),
            m.gbpm,
            m.reference,
            m.abs_error,
            m.rel_error,
            m.pass()
        );
    }
    out.write(COMPARE, |w| w.write_all(s.as_bytes()))?;
    #[cfg(feature = "cli")]
    plots(out, rows)?;
    Ok(())
}

/// Per observable, its value against the swept parameter: gbpm, each code, the closed form.
#[cfg(feature = "cli")]
fn plots(out: &mut OutDir, rows: &[Row]) -> Result<()> {
    let Some(first) = rows.first() else {
        return Ok(());
    };
    let [(param, _)] = &first.point[..] else {
        return Ok(());
    };
    let param = param.clone();
    let mut quantities: Vec<String> = Vec::new();
    for r in rows {
        let q = quantity_of(&r.metric.metric);
        // Only quantities by name (a skipped code's row names none).
        let known = Quantity::by_name(&q).is_some();
        if known && !quantities.contains(&q) && !r.metric.metric.contains("closed form") {
            quantities.push(q);
        }
    }
    for q in quantities {
        let mut series: Vec<Series> = Vec::new();
        let mut add =
            |name: String, x: Real, y: Real| match series.iter_mut().find(|s| s.label == name) {
                Some(s) => s.points.push((x, y)),
                None => {
                    // gbpm solid, the reference codes and the closed form dashed.
                    let s = Series::new(name.clone(), vec![(x, y)]);
                    series.push(if name == "gbpm" { s } else { s.dashed() })
                }
            };
        for r in rows.iter().filter(|r| quantity_of(&r.metric.metric) == q) {
            let x = r.point[0].1;
            let m = &r.metric;
            if let Some(code) = m.metric.strip_prefix(&format!("{q} vs ")) {
                if let Some(who) = code.strip_prefix("closed form (") {
                    if who.starts_with("gbpm") {
                        add("closed form".into(), x, m.reference);
                    }
                } else if !Quantity::by_name(&q).is_some_and(|q| q.is_trajectory()) {
                    add("gbpm".into(), x, m.gbpm);
                    add(code.to_string(), x, m.reference);
                } else {
                    add(format!("gbpm - {code}"), x, m.gbpm);
                }
            }
        }
        // gbpm appears once per code: keep its first series.
        let unit = Quantity::by_name(&q).map_or("", |q| q.unit());
        let chart = Chart {
            title: format!("{q} against {param}"),
            x: Axis::linear(param.clone()),
            y: Axis::linear(format!("{q} ({unit})")),
            series: dedup(series),
            markers: true,
        };
        for (name, bytes) in figure_files(&format!("plot-{q}"), std::slice::from_ref(&chart))? {
            out.write(&name, |w| w.write_all(&bytes))?;
        }
    }
    Ok(())
}

#[cfg(feature = "cli")]
fn dedup(mut series: Vec<Series>) -> Vec<Series> {
    for s in &mut series {
        s.points.dedup_by(|a, b| a.0 == b.0);
    }
    series
}

#[cfg(feature = "cli")]
fn quantity_of(metric: &str) -> String {
    metric.split(" vs ").next().unwrap_or(metric).to_string()
}

/// The summary table: one line per row, and a last line with the counts.
pub fn table(rows: &[Row]) -> String {
    let mut s = format!(
        "{:<44} {:<44} {:>14} {:>14} {:>10} {:>9} {:>5}\n",
        "run", "metric", "gbpm", "reference", "rel_error", "tolerance", "pass"
    );
    for r in rows {
        let m = &r.metric;
        let tol = m
            .tolerance
            .map_or("report".to_string(), |t| format!("{t:.1e}"));
        let _ = writeln!(
            s,
            "{:<44} {:<44} {:>14.7e} {:>14.7e} {:>10.2e} {:>9} {:>5}",
            r.run,
            m.metric,
            m.gbpm,
            m.reference,
            m.rel_error,
            tol,
            match (m.pass(), m.metric.starts_with("skipped:")) {
                (_, true) => "skip",
                (true, false) => "ok",
                (false, false) => "FAIL",
            }
        );
    }
    let tested = rows.iter().filter(|r| r.metric.tolerance.is_some()).count();
    let failed = rows.iter().filter(|r| !r.metric.pass()).count();
    let skipped = rows
        .iter()
        .filter(|r| r.metric.metric.starts_with("skipped:"))
        .count();
    let _ = writeln!(
        s,
        "{} rows: {} tested, {} reported, {} failed, {} code runs skipped",
        rows.len(),
        tested,
        rows.len() - tested - skipped,
        failed,
        skipped
    );
    s
}

/// The verdict on `rows` and the word that says it: every row within its bound, and, for a
/// comparison (`gbpm compare`), at least one row tested: a comparison whose codes were all
/// skipped, or whose case bounds none of its observables for them, compared nothing and
/// fails. A case run alone (`gbpm run`) without a tested closed form is not a comparison,
/// and passes saying so.
pub fn verdict(rows: &[Row], comparison: bool) -> (bool, String) {
    let failed = rows.iter().filter(|r| !r.metric.pass()).count();
    let tested = rows.iter().filter(|r| r.metric.tolerance.is_some()).count();
    match (failed, tested, comparison) {
        (0, 0, true) => (
            false,
            "FAIL: no row tested (every code was skipped, or the case bounds none of its \
             observables for the codes run): nothing was compared"
                .into(),
        ),
        (0, 0, false) => (
            true,
            "no row tested: the case has no closed form to check: not a comparison".into(),
        ),
        (0, _, _) => (true, "pass".into()),
        (n, _, _) => (false, format!("FAIL ({n} of {tested} tested rows)")),
    }
}

/// How `gbpm run` runs each point: its outputs, checkpoints and resumption.
#[derive(Debug, Clone, Default)]
pub struct Alone {
    /// A VTK snapshot every this many steps (0: the case file's `[output]` `vtk_every`).
    pub vtk_every: u64,
    /// Replace an earlier run's outputs in the point's directory.
    pub replace: bool,
    /// A checkpoint every this many steps and at the end (0: only when interrupted) [default:
    /// a resumed point's own cadence, or 0].
    pub checkpoint_every: Option<u64>,
    /// Holds a signal's number once the run is to stop after the current step.
    pub stop: Option<Arc<AtomicUsize>>,
    /// Continue an earlier run of the same case: a completed point is kept (its rows read
    /// back), a point with a checkpoint goes on from it, any other is run afresh.
    pub resume: bool,
    /// What the cases were loaded from (the file's text, the `--set` overrides): a resumed
    /// point must come from the same.
    pub identity: String,
    /// The case file (resolved), which a checkpoint records for `gbpm resume DIR`.
    pub file: PathBuf,
    /// The `--set` overrides as given, recorded beside it.
    pub set: Vec<String>,
    /// No progress bar.
    pub quiet: bool,
}

/// What a case point's checkpoint holds besides the simulation's state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseOrigin {
    /// The point's name.
    pub name: String,
    /// CRC-32 of [`Alone::identity`].
    pub identity: u32,
    /// The frames recorded so far for the closed forms.
    pub frames: Outputs,
    /// The case file ([`Alone::file`]): `gbpm resume DIR` loads it again.
    pub file: PathBuf,
    /// Its `--set` overrides ([`Alone::set`]).
    pub set: Vec<String>,
}

/// Runs `case` in gbpm alone into `dir`, with the outputs of `gbpm sandfill` (`trace.csv`
/// every dump, the case's snapshots (VTK every `vtk_every` steps when it is given), `state.csv`, checkpoints) and a `summary.json`
/// (the run, its dt bound, its closed-form rows); returns those rows. A run stopped by an
/// error or a signal writes its last good state and a summary saying why, then returns the
/// error. `dir` is claimed as [`crate::io::out_dir::OutDir::claim`] does.
pub fn run_alone(case: &Case, dir: &Path, a: &Alone) -> Result<Vec<Row>> {
    use super::observe::Target;
    use crate::io::checkpoint::{self, Checkpoint};
    let identity = crc32fast::hash(a.identity.as_bytes());
    let wants_closed_form = case.observables.iter().any(|o| o.names(Target::ClosedForm));
    let mut sim = case.simulation(case.integrator, case.search)?;
    let threads = crate::parallel::threads();
    let path = dir.join(checkpoint::FILE);
    let summary_path = dir.join("summary.json");
    if a.resume
        && let Some(rows) = completed_rows(case, &summary_path, identity)
    {
        return Ok(rows);
    }
    let resumed = a.resume && path.exists();
    // Puts the point's checkpoint at `at` into `sim`, refusing another case's.
    let restore = |sim: &mut crate::simulation::Simulation, at: &Path| {
        let c: Checkpoint<CaseOrigin> = checkpoint::read(at, checkpoint::CASE)?;
        if c.origin.name != case.name || c.origin.identity != identity {
            return Err(Error::Format {
                path: at.into(),
                reason: format!(
                    "the checkpoint of `{}` from another case file or --set: run without \
                     --resume (and with --replace) to start afresh",
                    c.origin.name
                ),
            });
        }
        sim.restore(&c.snapshot).map_err(|reason| Error::Format {
            path: at.into(),
            reason: format!("does not fit the case: {reason}"),
        })?;
        Ok(c)
    };
    // The origin the point's manifest records: its name and case file.
    let origin = format!(
        "case-{:08x}",
        crc32fast::hash(format!("{}\n{identity}", case.name).as_bytes())
    );
    let (mut out, frames, peak, every) = if resumed {
        let c = restore(&mut sim, &path)?;
        let out = crate::io::out_dir::OutDir::reopen(dir)?;
        let instead = "run without --resume (and with --replace) to start afresh";
        checkpoint::check_run(&c, &path, &out, &origin, instead)?;
        let every = a.checkpoint_every.unwrap_or(c.checkpoint_every);
        (out, c.origin.frames, Some(c.peak_kinetic_energy_j), every)
    } else {
        let mut out = crate::io::out_dir::OutDir::claim(dir, a.replace || a.resume)?;
        out.set_origin(&origin);
        let every = a.checkpoint_every.unwrap_or(0);
        (out, Outputs::default(), None, every)
    };
    let output = crate::run::Output {
        steps: case.steps,
        trace_every: case.dump_every,
        snapshots: crate::case::output::Snapshots {
            vtk_every: match a.vtk_every {
                0 => case.snapshots.vtk_every,
                m => m,
            },
            ..case.snapshots
        },
        progress: !a.quiet,
        checkpoint_every: every,
        stop: a.stop.clone(),
    };
    // The closed forms read the frames the comparison would: recorded in the same run (and
    // carried by its checkpoints).
    let recorded = std::sync::Mutex::new(frames);
    let start = sim.step;
    // Counted step by step: a run with insertion or outlets changes its number of spheres.
    let mut particle_steps = 0usize;
    let mut observe = |sim: &crate::simulation::Simulation| {
        if sim.step > start {
            particle_steps += sim.particles.len();
        }
        // A resumed run's first state is its checkpoint's, whose frames are recorded already.
        let resumed_at = peak.is_some() && sim.step == start;
        if wants_closed_form && !resumed_at {
            super::record(case, sim, &mut recorded.lock().expect("not poisoned"));
        }
    };
    let mut write_checkpoint =
        |sim: &crate::simulation::Simulation, out: &mut crate::io::out_dir::OutDir, peak: Real| {
            let origin = CaseOrigin {
                name: case.name.clone(),
                identity,
                frames: recorded.lock().expect("not poisoned").clone(),
                file: a.file.clone(),
                set: a.set.clone(),
            };
            checkpoint::save(out, checkpoint::CASE, origin, case.steps, every, sim, peak)
        };
    // The point at its start (afresh, or at the checkpoint it resumed from), or at `at`.
    let mut rebuild = |at: Option<&Path>| {
        let mut sim = case.simulation(case.integrator, case.search)?;
        if let Some(at) = at.or(resumed.then_some(path.as_path())) {
            restore(&mut sim, at)?;
        }
        Ok(sim)
    };
    let ran = crate::parallel::run_in_pool(threads, || {
        crate::run::step_and_write(
            &mut sim,
            &mut out,
            &output,
            peak,
            &mut observe,
            Some(&mut write_checkpoint),
            &mut rebuild,
        )
    })?;
    let mut frames = recorded.into_inner().expect("not poisoned");
    frames.wall_time_s = ran.wall_time_s;
    // A closed form can fail only now (a discharge the run did not reach): the summary is
    // written first, saying why.
    let closed: Result<Vec<Row>> = if wants_closed_form && ran.outcome.is_ok() {
        super::closed_forms(case, &frames, &[])
            .map(|metrics| metrics.into_iter().map(|m| row(case, m)).collect())
    } else {
        Ok(Vec::new())
    };
    let status = match (&ran.outcome, &closed) {
        (Ok(()), Err(e)) => format!("completed, but its closed forms failed: {e}"),
        (outcome, _) => crate::run::status(outcome),
    };
    let rows: &[Row] = closed.as_deref().unwrap_or(&[]);
    let fraction = case
        .dt_fraction_raised
        .unwrap_or(crate::case::load::DEFAULT_DT_FRACTION);
    let about = crate::run::About {
        status,
        scenario: None,
        case: Some((case.name.clone(), case.source.clone())),
        case_identity: Some(identity),
        point: case.point.clone(),
        dt: case.dt,
        contact_time: case.contact_time.clone(),
        dt_fraction: fraction,
        dt_raised: case.dt_fraction_raised.is_some(),
        width: case.domain.max.x - case.domain.min.x,
        resumed_from_step: peak.map(|_| start),
        particle_steps,
        threads,
    };
    let mut summary = crate::run::summarize(&sim, &ran, about);
    summary.closed_form = (rows.iter())
        .map(|r| ClosedForm {
            metric: r.metric.metric.clone(),
            gbpm: r.metric.gbpm,
            closed_form: r.metric.reference,
            rel_error: r.metric.rel_error,
            tolerance: r.metric.tolerance,
            pass: r.metric.pass(),
        })
        .collect();
    out.write("summary.json", |w| {
        w.write_all(summary.to_json().as_bytes())
    })?;
    ran.outcome.and(closed)
}

/// The closed-form rows of a point that an earlier run of the same case completed, read back
/// from its summary; `None` when it did not complete (or came from another case file).
fn completed_rows(case: &Case, summary: &Path, identity: u32) -> Option<Vec<Row>> {
    let s = Summary::read(summary).ok()?;
    let same = s.status == "completed"
        && s.case.as_deref() == Some(case.name.as_str())
        && s.case_identity_crc32 == Some(identity);
    if !same {
        return None;
    }
    let rows = s.closed_form.into_iter().map(|r| {
        row(
            case,
            Metric {
                metric: r.metric,
                gbpm: r.gbpm,
                reference: r.closed_form,
                abs_error: (r.gbpm - r.closed_form).abs(),
                rel_error: r.rel_error,
                tolerance: r.tolerance,
            },
        )
    });
    Some(rows.collect())
}
