//! The main job, `gbpm sandfill`: build the scenario, step it, and write trace, state, summary
//! and VTK files. A run that fails mid-way still writes its last good state and a summary
//! saying why it stopped.

use crate::forces::ForceField;
use crate::io::summary::Summary;
use crate::io::trace::{TraceRow, TraceWriter};
use crate::scenario::Scenario;
use crate::simulation::Simulation;
use crate::{Error, Real, Result, Vec3, integrate, io, metrics, neighbour, sandfill};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run a sand fill.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The resolved scenario.
    pub scenario: Scenario,
    /// Steps to run (the scenario's duration when `None`).
    pub steps: Option<u64>,
    /// Output directory.
    pub out: PathBuf,
    /// Check every step that the search misses no neighbour.
    pub check_search: bool,
    /// Show a progress bar (it hides itself anyway when stderr is not a terminal).
    pub progress: bool,
}

/// Builds the simulation of a sand-fill scenario.
pub fn build_simulation(s: &Scenario) -> Result<(Simulation, Real)> {
    s.validate()?;
    let fill = sandfill::build(s);
    let forces = ForceField {
        laws: s.contact_law().into(),
        walls: fill.walls,
        gravity: Vec3::new(0.0, 0.0, -s.time.gravity),
    };
    let integrator = integrate::by_name(&s.run.integrator, s.run.corrector)?;
    let search = neighbour::for_contacts(
        &s.run.search,
        &fill.particles,
        fill.domain.min,
        fill.domain.max,
    )?;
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
    }
}

/// Runs a sand fill and writes its outputs into `opts.out`. Returns the summary; a run stopped
/// by an error returns that error after writing the last good state.
pub fn sandfill(opts: &RunOptions) -> Result<Summary> {
    let threads = crate::parallel::threads();
    crate::parallel::run_in_pool(threads, || sandfill_in_pool(opts, threads))
}

fn sandfill_in_pool(opts: &RunOptions, threads: usize) -> Result<Summary> {
    let s = &opts.scenario;
    let (mut sim, width) = build_simulation(s)?;
    sim.check_search = opts.check_search;
    let ran = step_and_write(
        &mut sim,
        &Output {
            dir: opts.out.clone(),
            steps: opts.steps.unwrap_or_else(|| s.steps()),
            trace_every: s.output.trace_every,
            vtk_every: s.output.vtk_every,
            progress: opts.progress,
        },
        &mut |_| {},
    )?;
    let p = &sim.particles;
    let summary = Summary {
        gbpm_version: env!("CARGO_PKG_VERSION").into(),
        status: match &ran.outcome {
            Ok(()) => "completed".into(),
            Err(e) => format!("stopped: {e}"),
        },
        scenario: s.clone(),
        integrator: sim.integrator.describe(),
        search: sim.search.describe(),
        particles: p.len(),
        steps: sim.step,
        simulated_time_s: sim.time,
        wall_time_s: ran.wall_time_s,
        ns_per_particle_step: ran.wall_time_s * 1e9 / (p.len() as Real * sim.step.max(1) as Real),
        phase_times: sim.phase_times,
        threads,
        bed_height_m: metrics::bed_height(p),
        packing_fraction: metrics::packing_fraction(p, width),
        mean_coordination: metrics::mean_coordination(sim.stats.contacts, p.len()),
        final_kinetic_energy_j: p.kinetic_energy(),
        peak_kinetic_energy_j: ran.peak_kinetic_energy_j,
        search_bytes: sim.search.heap_bytes(),
        state_bytes: sim.heap_bytes(),
        peak_rss_bytes: metrics::rss_bytes().1,
    };
    summary.write(&opts.out.join("summary.json"))?;
    ran.outcome.map(|_| summary)
}

/// Where a run writes and how often.
#[derive(Debug, Clone)]
pub struct Output {
    /// Output directory.
    pub dir: PathBuf,
    /// Steps to run.
    pub steps: u64,
    /// A trace.csv row every this many steps (and at the last).
    pub trace_every: u64,
    /// A VTK snapshot every this many steps; 0 is none.
    pub vtk_every: u64,
    /// Show a progress bar (it hides itself anyway when stderr is not a terminal).
    pub progress: bool,
}

/// What a run that ended (or stopped) measured.
#[derive(Debug)]
pub struct Ran {
    /// `Ok` when every step was taken; the error that stopped it otherwise (the state written
    /// is then the last good one).
    pub outcome: Result<()>,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
    /// Peak translational kinetic energy over the traced rows, J.
    pub peak_kinetic_energy_j: Real,
}

/// Steps `sim` and writes `trace.csv`, VTK snapshots and the final `state.csv` into `o.dir`:
/// the outputs of `gbpm sandfill`, for any simulation. `observe` sees the state at step 0 and
/// after every step (the harness records its frames there, in the same run).
pub fn step_and_write(
    sim: &mut Simulation,
    o: &Output,
    observe: &mut dyn FnMut(&Simulation),
) -> Result<Ran> {
    let out = &o.dir;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let steps = o.steps;
    let mut trace = TraceWriter::create(&out.join("trace.csv"))?;
    let start = Instant::now();
    let mut peak_ke = sim.particles.kinetic_energy();
    trace.write(&trace_row(sim, 0.0, 0.0))?;
    observe(sim);
    let write_vtk = |sim: &Simulation| -> Result<()> {
        io::vtk::write(
            &out.join(format!("state-{:08}.vtk", sim.step)),
            &sim.particles,
            sim.step,
            sim.time,
        )
    };
    if o.vtk_every > 0 {
        write_vtk(sim)?;
    }

    let bar = if o.progress && steps >= 1000 {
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
    let (mut last_step, mut last_wall) = (0u64, 0.0);
    let mut outcome = Ok(());
    for _ in 0..steps {
        if let Err(e) = sim.step() {
            outcome = Err(e);
            break;
        }
        observe(sim);
        let k = sim.step;
        if k.is_multiple_of(o.trace_every) || k == steps {
            let wall = start.elapsed().as_secs_f64();
            let rate = (k - last_step) as Real / (wall - last_wall).max(1e-12);
            let row = trace_row(sim, wall, rate);
            peak_ke = peak_ke.max(row.kinetic_energy_j);
            trace.write(&row)?;
            (last_step, last_wall) = (k, wall);
            bar.set_position(k);
            bar.set_message(format!(
                "KE {:.3e} J, {} contacts",
                row.kinetic_energy_j, row.contacts
            ));
        }
        if o.vtk_every > 0 && k.is_multiple_of(o.vtk_every) {
            write_vtk(sim)?;
        }
    }
    bar.finish_and_clear();
    let wall_time_s = start.elapsed().as_secs_f64();
    trace.flush()?;
    io::state::write(&out.join("state.csv"), &sim.particles)?;
    Ok(Ran {
        outcome,
        wall_time_s,
        peak_kinetic_energy_j: peak_ke,
    })
}

/// Default output directory of a sand fill of `n` particles.
pub fn default_out(n: usize) -> PathBuf {
    Path::new("out").join(format!("sandfill-{n}"))
}
