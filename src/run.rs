//! The main job, `gbpm sandfill`: build the scenario, step it, and write trace, state, summary
//! and snapshot files (VTK, LIGGGHTS dumps: [`io::snapshots`]). A run that fails mid-way still writes its last good state and a summary
//! saying why it stopped.

use crate::forces::ForceField;
use crate::io::checkpoint::Checkpoint;
use crate::io::out_dir::OutDir;
use crate::io::summary::Summary;
use crate::io::trace::{TraceRow, TraceWriter};
use crate::scenario::Scenario;
use crate::simulation::Simulation;
use crate::{Error, Real, Result, Vec3, integrate, io, metrics, neighbour, sandfill};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// How to run a sand fill.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The resolved scenario.
    pub scenario: Scenario,
    /// The step to reach (the scenario's duration when `None`).
    pub steps: Option<u64>,
    /// Output directory.
    pub out: PathBuf,
    /// Check every step that the search misses no neighbour.
    pub check_search: bool,
    /// Show a progress bar (it hides itself anyway when stderr is not a terminal).
    pub progress: bool,
    /// Write a checkpoint every this many steps and at the end (0: only when interrupted).
    pub checkpoint_every: u64,
    /// Replace an earlier run's outputs in `out` (only the files its manifest lists).
    pub replace: bool,
    /// Set to a signal's number (by the caller's handler) to stop after the current step.
    pub stop: Option<Arc<AtomicUsize>>,
    /// Threads of the run's pool [default: [`crate::parallel::threads`]].
    pub threads: Option<usize>,
}

impl RunOptions {
    /// Options to run `scenario` into `out`, everything else at its default.
    pub fn new(scenario: Scenario, out: impl Into<PathBuf>) -> Self {
        RunOptions {
            scenario,
            steps: None,
            out: out.into(),
            check_search: false,
            progress: false,
            checkpoint_every: 0,
            replace: false,
            stop: None,
            threads: None,
        }
    }
}

/// Builds the simulation of a sand-fill scenario.
pub fn build_simulation(s: &Scenario) -> Result<(Simulation, Real)> {
    s.validate()?;
    build_validated(s)
}

/// [`build_simulation`] of a scenario already validated: a replay does not check the
/// machine's free memory again while the failed run still holds its own.
fn build_validated(s: &Scenario) -> Result<(Simulation, Real)> {
    let fill = sandfill::build(s);
    let forces = ForceField {
        laws: s.contact_law().into(),
        walls: fill.walls,
        gravity: Vec3::new(0.0, 0.0, -s.time.gravity),
    };
    let integrator = integrate::by_name(&s.run.integrator, s.run.corrector)?;
    let search = neighbour::for_contacts(&s.run.search, &fill.particles, &fill.domain)?;
    let sim = Simulation::new(
        fill.particles,
        forces,
        integrator,
        search,
        fill.domain,
        s.time.dt,
    )?;
    Ok((sim, fill.width))
}

/// A writer appending to `name` in `out`, which keeps the rows a stopped run wrote up to
/// `step` (none for a fresh run), and whether it starts afresh. The rows at `step` itself
/// are kept only when `at_step` (the run's own cadence has a row there): the rows an
/// interrupt wrote at its step go, so the continued file is the one of a run that was never
/// stopped.
fn continued(
    out: &mut OutDir,
    name: &str,
    step: u64,
    at_step: bool,
) -> Result<(TraceWriter, bool)> {
    let kept = match out.owns(name) {
        true => {
            let path = out.file(name);
            let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
            let last = if at_step {
                step
            } else {
                step.saturating_sub(1)
            };
            io::trace::up_to_step(&text, last)
        }
        false => String::new(),
    };
    let fresh = kept.is_empty();
    out.write(name, |w| w.write_all(kept.as_bytes()))?;
    let path = out.file(name);
    Ok((TraceWriter::new(&path, out.append(name)?, fresh)?, fresh))
}

/// The rows of `walls.csv` at the simulation's step: the load on each wall.
fn wall_rows(sim: &Simulation) -> Vec<io::trace::WallRow> {
    (sim.wall_loads.iter().enumerate())
        .map(|(wall, l)| io::trace::WallRow {
            step: sim.step,
            time_s: sim.time,
            wall,
            force_x_n: l.force.x,
            force_y_n: l.force.y,
            force_z_n: l.force.z,
            torque_x_nm: l.torque.x,
            torque_y_nm: l.torque.y,
            torque_z_nm: l.torque.z,
        })
        .collect()
}

fn trace_row(sim: &Simulation, wall_s: Real, steps_per_s: Real) -> TraceRow {
    TraceRow {
        step: sim.step,
        time_s: sim.time,
        wall_s,
        steps_per_s,
        kinetic_energy_j: sim.particles.kinetic_energy(),
        rotational_energy_j: sim.particles.rotational_energy(),
        contacts: sim.stats.contacts,
        wall_contacts: sim.contacts.wall_contacts(),
        candidates: sim.stats.candidates,
        false_neighbours: sim.stats.false_neighbours,
        search_bytes: sim.search.heap_bytes(),
        rss_bytes: metrics::rss_bytes().0,
        particles: sim.particles.len(),
        inserted: sim.flow.inserted,
        missed: sim.flow.missed,
        discharged: sim.flow.discharged,
        discharged_mass_kg: sim.flow.discharged_mass_kg,
    }
}

/// Runs a sand fill and writes its outputs into `opts.out`, a directory the run claims (see
/// [`OutDir::claim`]). Returns the summary; a run stopped by an error or a signal returns that
/// error after writing its last good state and its summary (and, when interrupted, a
/// checkpoint).
pub fn sandfill(opts: &RunOptions) -> Result<Summary> {
    opts.scenario.validate()?;
    check_steps(opts.steps)?;
    let out = OutDir::claim(&opts.out, opts.replace)?;
    let steps = opts.steps.unwrap_or_else(|| opts.scenario.steps());
    in_pool(opts, || fill(opts, &opts.scenario, None, out, steps))
}

/// Continues the run whose checkpoint is `checkpoint` into `opts.out`, the checkpoint's own
/// directory (`gbpm resume DIR`) or a new one. The scenario of `opts` must be the
/// checkpoint's in everything that changes a result (see [`differing_field`]); `opts.steps`
/// (the step to reach) defaults to the stopped run's. In its own directory the checkpoint
/// must be of the run there ([`io::checkpoint::check_run`]), and a run that completed at the
/// step to reach is left alone: its summary is returned (see [`already_complete`]).
pub fn restart(opts: &RunOptions, checkpoint: &Path) -> Result<Summary> {
    check_steps(opts.steps)?;
    let c = read_checkpoint(checkpoint)?;
    if let Some((field, theirs, ours)) = differing_field(&c.origin, &opts.scenario) {
        return Err(Error::Field {
            field,
            reason: format!(
                "the checkpoint {} was written by a run with {theirs}, this command line has \
                 {ours}: a restart continues the same scenario",
                checkpoint.display()
            ),
        });
    }
    let steps = opts.steps.unwrap_or(c.steps);
    let same_dir = checkpoint.parent().is_some_and(|d| same_path(d, &opts.out));
    // In its own directory, the checkpoint must be of the run there (before anything else).
    let reopened = match same_dir {
        true => {
            let out = OutDir::reopen(&opts.out)?;
            let instead = format!(
                "to continue it, restart it into a new directory (`gbpm sandfill --restart {} \
                 --out NEW`), with the same scenario",
                checkpoint.display()
            );
            io::checkpoint::check_run(&c, checkpoint, &out, &origin_hash(&c.origin), &instead)?;
            if let Some(done) = already_complete(&opts.out, steps) {
                return Ok(done);
            }
            Some(out)
        }
        false => None,
    };
    if steps < c.snapshot.step {
        return Err(Error::field(
            "--steps",
            format!(
                "{steps} is before the checkpoint's step {}: a restart goes forward",
                c.snapshot.step
            ),
        ));
    }
    let out = match reopened {
        Some(out) => out,
        None => OutDir::claim(&opts.out, opts.replace)?,
    };
    in_pool(opts, || {
        fill(opts, &opts.scenario, Some((&c, checkpoint)), out, steps)
    })
}

/// The summary of the run in `dir` when it completed at step `steps` (its `summary.json`
/// says so): continuing it to that step has nothing to do, and its files are left alone.
pub fn already_complete(dir: &Path, steps: u64) -> Option<Summary> {
    let summary = Summary::read(&dir.join("summary.json")).ok()?;
    (summary.status == "completed" && summary.steps == steps).then_some(summary)
}

/// The hash of what in `s` changes a result (see [`differing_field`]): the origin a run's
/// manifest records, which a checkpoint continued in its directory must have.
pub fn origin_hash(s: &Scenario) -> String {
    let text = serde_json::to_string(&result_fields(s)).expect("a scenario serialises");
    format!("sandfill-{:08x}", crc32fast::hash(text.as_bytes()))
}

/// `s` as JSON without what gives the same bits: the output cadence, the duration and the
/// search structure.
fn result_fields(s: &Scenario) -> serde_json::Value {
    let mut s = s.clone();
    s.output = Scenario::default().output;
    s.time.duration = 0.0;
    s.run.search = String::new();
    serde_json::to_value(s).expect("a scenario serialises")
}

/// `--steps` within [`crate::limits::MAX_STEPS`].
fn check_steps(steps: Option<u64>) -> Result<()> {
    match steps {
        Some(k) => crate::limits::check_steps(k as Real).map_err(|r| Error::field("--steps", r)),
        None => Ok(()),
    }
}

/// The checkpoint of a sand fill.
pub type FillCheckpoint = Checkpoint<'static, Scenario>;

/// Reads the checkpoint of a sand fill (see [`io::checkpoint::read`]).
pub fn read_checkpoint(path: &Path) -> Result<FillCheckpoint> {
    io::checkpoint::read(path, io::checkpoint::SANDFILL)
}

/// The first field of `b` that differs from `a` and changes a result, with both values: the
/// output cadence, the duration and the search structure (every one gives the same bits) may
/// differ.
pub fn differing_field(a: &Scenario, b: &Scenario) -> Option<(String, String, String)> {
    fn first(
        path: &str,
        a: &serde_json::Value,
        b: &serde_json::Value,
    ) -> Option<(String, String, String)> {
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                x.iter().find_map(|(k, v)| {
                    let path = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    first(&path, v, y.get(k).unwrap_or(&serde_json::Value::Null))
                })
            }
            _ if a != b => Some((
                path.to_string(),
                format!("{path} = {a}"),
                format!("{path} = {b}"),
            )),
            _ => None,
        }
    }
    first("", &result_fields(a), &result_fields(b))
}

fn same_path(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| std::fs::canonicalize(p).ok();
    let a = if a.as_os_str().is_empty() {
        Path::new(".")
    } else {
        a
    };
    canon(a).is_some() && canon(a) == canon(b)
}

fn in_pool<R: Send>(opts: &RunOptions, work: impl FnOnce() -> R + Send) -> R {
    let threads = opts.threads.unwrap_or_else(crate::parallel::threads);
    crate::parallel::run_in_pool(threads, work)
}

/// Builds the fill of `s` (at the checkpoint's state, when given), steps it to `steps` and
/// writes its outputs and summary into `out`.
fn fill(
    opts: &RunOptions,
    s: &Scenario,
    from: Option<(&FillCheckpoint, &Path)>,
    mut out: OutDir,
    steps: u64,
) -> Result<Summary> {
    let threads = rayon::current_num_threads();
    // The fill at its start: built afresh, or from a checkpoint (`at`, or the restart's).
    s.validate()?;
    let build = |at: Option<&Path>| -> Result<(Simulation, Real)> {
        let (mut sim, width) = build_validated(s)?;
        sim.check_search = opts.check_search;
        let read;
        let checkpoint = match at {
            Some(path) => {
                read = read_checkpoint(path)?;
                Some((&read, path))
            }
            None => from,
        };
        if let Some((c, path)) = checkpoint {
            sim.restore(&c.snapshot).map_err(|reason| Error::Format {
                path: path.into(),
                reason: format!("does not fit its own scenario: {reason}"),
            })?;
        }
        Ok((sim, width))
    };
    let (mut sim, width) = build(None)?;
    let peak = from.map(|(c, _)| c.peak_kinetic_energy_j);
    let resumed_from_step = from.map(|(c, _)| c.snapshot.step);
    let integrator = sim.integrator.describe();
    if let Some((c, path)) = from
        && c.integrator != integrator
    {
        return Err(Error::Format {
            path: path.into(),
            reason: format!(
                "written by a {} run; this one is {integrator}",
                c.integrator
            ),
        });
    }
    if out.origin().is_none() {
        out.set_origin(&origin_hash(s));
    }
    let every = opts.checkpoint_every;
    let mut checkpoint = |sim: &Simulation, out: &mut OutDir, peak: Real| {
        io::checkpoint::save(out, io::checkpoint::SANDFILL, s, steps, every, sim, peak)
    };
    let output = Output {
        steps,
        trace_every: s.output.trace_every,
        snapshots: s.output.snapshots(),
        progress: opts.progress,
        checkpoint_every: opts.checkpoint_every,
        stop: opts.stop.clone(),
    };
    let ran = step_and_write(
        &mut sim,
        &mut out,
        &output,
        peak,
        &mut |_| {},
        Some(&mut checkpoint),
        &mut |at| build(at).map(|(sim, _)| sim),
    )?;
    let (tc, how) = s.collision_time();
    let about = About {
        status: status(&ran.outcome),
        scenario: Some(s.clone()),
        case: None,
        case_identity: None,
        point: Vec::new(),
        dt: s.time.dt,
        contact_time: (tc, how),
        dt_fraction: crate::scenario::MAX_DT_FRACTION_OF_COLLISION,
        dt_raised: false,
        width,
        resumed_from_step,
        particle_steps: (sim.step - resumed_from_step.unwrap_or(0)) as usize * sim.particles.len(),
        threads,
    };
    let summary = summarize(&sim, &ran, about);
    let written = out.write("summary.json", |w| {
        w.write_all(summary.to_json().as_bytes())
    });
    ran.outcome.and(written).map(|_| summary)
}

/// What a run's summary says beyond its simulation's state: set by the job that ran it.
#[derive(Debug, Clone)]
pub struct About {
    /// The summary's status ([`status`]).
    pub status: String,
    /// A sand fill's scenario.
    pub scenario: Option<Scenario>,
    /// A case point's name and the file it came from.
    pub case: Option<(String, Option<PathBuf>)>,
    /// CRC-32 of what a case point was loaded from.
    pub case_identity: Option<u32>,
    /// A case point's swept values.
    pub point: Vec<(String, Real)>,
    /// Time step, s.
    pub dt: Real,
    /// The shortest contact time, s, and how it was estimated.
    pub contact_time: (Real, String),
    /// The dt bound as a fraction of the contact time.
    pub dt_fraction: Real,
    /// True when the case raised the bound.
    pub dt_raised: bool,
    /// The box width the packing fraction's core region is cut from, m.
    pub width: Real,
    /// The step of the checkpoint the run resumed from.
    pub resumed_from_step: Option<u64>,
    /// Particle steps this process took (a run with flow changes its number of spheres).
    pub particle_steps: usize,
    /// Threads of the run's pool.
    pub threads: usize,
}

/// The summary of a run: `sim` as `ran` left it, and what `about` says. The same statistics
/// for every run, so `gbpm sandfill` and `gbpm run` report a fill alike.
pub fn summarize(sim: &Simulation, ran: &Ran, about: About) -> Summary {
    let p = &sim.particles;
    let final_ke = p.kinetic_energy();
    let (case, source) = about.case.unzip();
    Summary {
        gbpm_version: env!("CARGO_PKG_VERSION").into(),
        status: about.status,
        scenario: about.scenario,
        case,
        source: source.flatten(),
        case_identity_crc32: about.case_identity,
        point: about.point,
        integrator: sim.integrator.describe(),
        search: sim.search.describe(),
        particles: p.len(),
        steps: sim.step,
        resumed_from_step: about.resumed_from_step,
        dt_s: about.dt,
        simulated_time_s: sim.time,
        wall_time_s: ran.wall_time_s,
        ns_per_particle_step: (about.particle_steps > 0)
            .then(|| ran.wall_time_s * 1e9 / about.particle_steps as Real),
        threads: about.threads,
        phase_times: sim.phase_times,
        flow: sim.flow,
        settled: final_ke <= SETTLED_FRACTION_OF_PEAK * ran.peak_kinetic_energy_j,
        bed_height_m: metrics::bed_height(p),
        packing_fraction: metrics::packing_fraction(p, about.width),
        mean_coordination: metrics::mean_coordination(sim.stats.contacts, p.len()),
        final_kinetic_energy_j: final_ke,
        peak_kinetic_energy_j: ran.peak_kinetic_energy_j,
        shortest_contact_time_s: about.contact_time.0,
        shortest_contact_time_estimate: about.contact_time.1,
        dt_bound_s: about.dt_fraction * about.contact_time.0,
        dt_bound_fraction_of_contact_time: about.dt_fraction,
        dt_bound_raised_by_the_case: about.dt_raised,
        closed_form: Vec::new(),
        search_bytes: sim.search.heap_bytes(),
        state_bytes: sim.heap_bytes(),
        peak_rss_bytes: metrics::rss_bytes().1,
    }
}

/// A bed is settled when its translational kinetic energy has fallen to this fraction of its
/// peak: below it, the bed's statistics (height, packing, coordination) are those of a bed at
/// rest; above it, the summary says `"settled": false`.
pub const SETTLED_FRACTION_OF_PEAK: Real = 1e-4;

/// The summary's status of a run that ended with `outcome`.
pub fn status(outcome: &Result<()>) -> String {
    match outcome {
        Ok(()) => "completed".into(),
        Err(Error::Interrupted { .. }) => "interrupted".into(),
        Err(e) => format!("stopped: {e}"),
    }
}

/// How far a run goes and what it writes how often.
#[derive(Debug, Clone, Default)]
pub struct Output {
    /// The step to reach.
    pub steps: u64,
    /// A trace.csv row every this many steps (and at the last).
    pub trace_every: u64,
    /// The snapshot files and their cadence.
    pub snapshots: io::snapshots::Snapshots,
    /// Show a progress bar (it hides itself anyway when stderr is not a terminal).
    pub progress: bool,
    /// A checkpoint every this many steps and at the end; 0 is only when interrupted.
    pub checkpoint_every: u64,
    /// Holds a signal's number once the run is to stop after the current step.
    pub stop: Option<Arc<AtomicUsize>>,
}

/// What a run that ended (or stopped) measured.
#[derive(Debug)]
pub struct Ran {
    /// `Ok` when every step was taken; the error that stopped it otherwise (the state written
    /// is then the last good one, except after an [`Error::Replay`]: none is written),
    /// [`Error::Interrupted`] for a signal.
    pub outcome: Result<()>,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
    /// Peak translational kinetic energy over the traced rows, J.
    pub peak_kinetic_energy_j: Real,
}

/// Writes a checkpoint of a simulation, given the run's peak kinetic energy so far.
pub type WriteCheckpoint<'a> = dyn FnMut(&Simulation, &mut OutDir, Real) -> Result<()> + 'a;

/// Builds a run's simulation again, to replay it: as it stood when [`step_and_write`] was
/// given it (`None`), or from the checkpoint at the path given: [`io::checkpoint::FILE`] in
/// the run's directory, where the run's `checkpoint` closure wrote it.
pub type Rebuild<'a> = dyn FnMut(Option<&Path>) -> Result<Simulation> + 'a;

/// Steps `sim` to step `o.steps` and writes `trace.csv`, the snapshots (see
/// [`io::snapshots`]) and the final `state.csv` into `out`: the outputs of `gbpm sandfill`,
/// for any simulation. A simulation past step 0 (restored from a checkpoint) continues the
/// trace `out` holds, cut to its step, and the snapshot series, without the stopped run's
/// files past its step; `peak` is then the peak kinetic energy before it. `observe` sees the state at the start
/// and after every step (the harness records its frames there, in the same run).
/// `checkpoint`, when given, is called every `o.checkpoint_every` steps, at the end when that
/// is not 0, and when a signal stops the run. An I/O error stops the run as a failed step
/// does: the last good state is still written, if it can be.
///
/// A failed step keeps nothing of the state before it ([`Simulation::step`]): `rebuild`
/// gives the run again, from its last periodic checkpoint or its start, and it is stepped to
/// the last good step, which gives that step's bits (a run's bits depend on nothing but its
/// set-up). So a run pays for its last good state only when a step fails.
pub fn step_and_write(
    sim: &mut Simulation,
    out: &mut OutDir,
    o: &Output,
    peak: Option<Real>,
    observe: &mut dyn FnMut(&Simulation),
    mut checkpoint: Option<&mut WriteCheckpoint>,
    rebuild: &mut Rebuild,
) -> Result<Ran> {
    const TRACE: &str = "trace.csv";
    const WALLS: &str = "walls.csv";
    let steps = o.steps;
    let mut snapshots = io::snapshots::Writer::open(out, o.snapshots, sim.step, sim.dt())?;
    // A row at step k when the cadence has one there; an interrupt adds one at its step.
    let scheduled = |k: u64| k == 0 || k.is_multiple_of(o.trace_every) || k == steps;
    let at_step = scheduled(sim.step);
    let (mut trace, fresh) = continued(out, TRACE, sim.step, at_step)?;
    let mut walls = match sim.forces.walls.is_empty() {
        true => None,
        false => Some(continued(out, WALLS, sim.step, at_step)?.0),
    };
    let start = Instant::now();
    let mut peak_ke = peak.unwrap_or_else(|| sim.particles.kinetic_energy());
    if fresh {
        trace.write(&trace_row(sim, 0.0, 0.0))?;
        if let Some(w) = walls.as_mut() {
            w.write_rows(&wall_rows(sim))?;
        }
    }
    observe(sim);
    if fresh {
        snapshots.write(out, sim)?;
    }

    let bar = Progress::new(o.progress && steps >= 1000, steps, sim.step);
    let (mut last_step, mut last_wall) = (sim.step, 0.0);
    let mut outcome = Ok(());
    let (mut failed, mut checkpointed) = (false, false);
    while sim.step < steps {
        if let Err(e) = sim.step() {
            (outcome, failed) = (Err(e), true);
            break;
        }
        observe(sim);
        let k = sim.step;
        let signalled = stopped(o.stop.as_deref(), k);
        let mut written = Ok(());
        if scheduled(k) || signalled.is_err() {
            let wall = start.elapsed().as_secs_f64();
            let rate = (k - last_step) as Real / (wall - last_wall).max(1e-12);
            let row = trace_row(sim, wall, rate);
            // An interrupt's extra row is not a row of the run: its peak stays the one of
            // the rows a resumed run keeps.
            if scheduled(k) {
                peak_ke = peak_ke.max(row.kinetic_energy_j);
            }
            written = trace.write(&row);
            if let (Ok(()), Some(w)) = (&written, walls.as_mut()) {
                written = w.write_rows(&wall_rows(sim));
            }
            (last_step, last_wall) = (k, wall);
            bar.set(k, || {
                format!(
                    "KE {:.3e} J, {} contacts",
                    row.kinetic_energy_j, row.contacts
                )
            });
        }
        if written.is_ok() {
            written = snapshots.write(out, sim);
        }
        let periodic = o.checkpoint_every > 0 && k.is_multiple_of(o.checkpoint_every);
        if let (Ok(()), true, Some(c)) = (&written, periodic && k < steps, checkpoint.as_mut()) {
            written = c(sim, out, peak_ke);
            checkpointed = written.is_ok();
        }
        if written.is_err() {
            outcome = written;
            break;
        }
        if signalled.is_err() {
            outcome = signalled;
            break;
        }
    }
    bar.finish_and_clear();
    let wall_time_s = start.elapsed().as_secs_f64();
    if failed {
        let from = checkpointed.then(|| out.file(io::checkpoint::FILE));
        if o.progress {
            eprintln!(
                "step {} failed: replaying the run from {} to write its last good state",
                sim.step + 1,
                from.as_ref()
                    .map_or("its start".into(), |p| p.display().to_string())
            );
        }
        if let Err(e) = replay(sim, rebuild, from.as_deref(), o.stop.as_deref()) {
            outcome = outcome.map_err(|first| Error::Replay {
                first: Box::new(first),
                replay: Box::new(e),
            });
        }
    }
    // The last good state, whatever stopped the run. The first error is the one reported,
    // unless the run was interrupted: then a file it could not write is the news.
    let keep = |outcome: &mut Result<()>, r: Result<()>| {
        if r.is_err() && matches!(outcome, Ok(()) | Err(Error::Interrupted { .. })) {
            *outcome = r;
        }
    };
    keep(&mut outcome, trace.flush());
    if let Some(w) = walls.as_mut() {
        keep(&mut outcome, w.flush());
    }
    // After a failed replay no state is at hand: an earlier run's file would mislead.
    let state = match outcome {
        Err(Error::Replay { .. }) => out.remove("state.csv"),
        _ => out.write("state.csv", |w| io::state::write_to(w, &sim.particles)),
    };
    keep(&mut outcome, state);
    let interrupted = matches!(outcome, Err(Error::Interrupted { .. }));
    let at_end = o.checkpoint_every > 0 && outcome.is_ok();
    if let (true, Some(c)) = (interrupted || at_end, checkpoint) {
        keep(&mut outcome, c(sim, out, peak_ke));
    }
    Ok(Ran {
        outcome,
        wall_time_s,
        peak_kinetic_energy_j: peak_ke,
    })
}

/// Puts into `sim`, whose step failed, its last good state: the run rebuilt from the
/// checkpoint `from` (or its start) and stepped to `sim.step`, the failed state freed first.
/// The phase times stay the failed run's. A signal (`stop`) stops the replay.
fn replay(
    sim: &mut Simulation,
    rebuild: &mut Rebuild,
    from: Option<&Path>,
    stop: Option<&AtomicUsize>,
) -> Result<()> {
    // A signal that came with the failed step: no replay at all.
    stopped(stop, sim.step)?;
    sim.free_state();
    let mut good = rebuild(from)?;
    while good.step < sim.step {
        stopped(stop, good.step)?;
        good.step()?;
    }
    good.phase_times = sim.phase_times;
    *sim = good;
    Ok(())
}

/// [`Error::Interrupted`] at `step` once a signal has set `stop`.
fn stopped(stop: Option<&AtomicUsize>, step: u64) -> Result<()> {
    match stop.map_or(0, |s| s.load(Ordering::SeqCst)) {
        0 => Ok(()),
        signal => Err(Error::Interrupted {
            signal: signal as i32,
            step,
        }),
    }
}

/// A run's progress bar on stderr (with the feature `cli`; without it, nothing is shown).
struct Progress {
    #[cfg(feature = "cli")]
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar over `steps` steps at `at`, hidden unless `show` (and a terminal).
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    fn new(show: bool, steps: u64, at: u64) -> Progress {
        #[cfg(feature = "cli")]
        {
            use indicatif::{ProgressBar, ProgressStyle};
            let bar = if show {
                ProgressBar::new(steps)
            } else {
                ProgressBar::hidden()
            };
            bar.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} steps ({per_sec}, eta {eta}) {msg}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            bar.set_position(at);
            Progress { bar }
        }
        #[cfg(not(feature = "cli"))]
        Progress {}
    }

    /// Moves the bar to step `k` with the message `message()`.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    fn set(&self, k: u64, message: impl FnOnce() -> String) {
        #[cfg(feature = "cli")]
        {
            self.bar.set_position(k);
            self.bar.set_message(message());
        }
    }

    /// Removes the bar.
    fn finish_and_clear(&self) {
        #[cfg(feature = "cli")]
        self.bar.finish_and_clear();
    }
}

/// Default output directory of a sand fill of `n` particles.
pub fn default_out(n: usize) -> PathBuf {
    Path::new("out").join(format!("sandfill-{n}"))
}
