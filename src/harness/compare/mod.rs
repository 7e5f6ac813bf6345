//! Cross-code comparison: run a case in gbpm and in a reference code (LIGGGHTS, YADE or
//! LAMMPS), and
//! compare the observables the case names ([`observe`]), each with its bound per code and
//! against its closed form where one exists.

pub mod observe;
pub mod plausible;
pub mod suite;

use crate::case::Case;
use crate::harness::codes::{DumpAtom, Frame, Outputs, PairFrame, Thermo};
use crate::integrate::IntegratorKind;
use crate::neighbour::SearchKind;
use crate::particles::Particles;
use crate::{Error, Real, Result};
use observe::{Quantity, Target};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Instant, SystemTime};

pub use crate::harness::codes::Code;

impl Code {
    /// Its executable.
    pub fn executable(&self) -> &'static str {
        self.reference().executable()
    }

    /// The deck gbpm writes for it, relative to the run's folder.
    pub fn deck(&self) -> &'static str {
        self.reference().deck()
    }

    /// True when the program is on PATH.
    pub fn installed(&self) -> bool {
        on_path(self.executable())
    }
}

/// Whether `program` is a file in a directory of PATH.
fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).any(|d| d.join(program).is_file()))
        .unwrap_or(false)
}

/// Writes the deck of `case` for `code` into `dir`.
pub fn write_deck(code: Code, case: &Case, dir: &Path) -> Result<()> {
    code.reference().write_deck(case, dir)
}

/// The files a run of `code` writes in its folder (besides the deck gbpm writes): what
/// [`run_reference`] removes before it runs the program and checks afterwards.
pub fn outputs(code: Code) -> &'static [&'static str] {
    code.reference().outputs()
}

pub use crate::harness::codes::STDOUT;

/// Removes from `dir` what an earlier run of `code` left there ([`outputs`] and
/// [`STDOUT`]), and nothing else: a file the program does not write this time must not stand
/// in for one it did.
pub fn remove_outputs(code: Code, dir: &Path) -> Result<()> {
    let optional = code.reference().optional_outputs();
    for name in outputs(code).iter().chain([&STDOUT]).chain(optional) {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(Error::io(path, e)),
            _ => {}
        }
    }
    Ok(())
}

/// Checks that `code` wrote each of its [`outputs`] in `dir` during the run that started at
/// `since` (in the file system's clock: the deck's modification time): a missing file, or
/// one last modified before, is an error saying the program did not write it.
pub fn check_written(code: Code, dir: &Path, since: SystemTime) -> Result<()> {
    for name in outputs(code) {
        let path = dir.join(name);
        let modified = match std::fs::metadata(&path).and_then(|m| m.modified()) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(Error::Format {
                    path,
                    reason: format!(
                        "{} did not write it (its console output is in {STDOUT})",
                        code.name()
                    ),
                });
            }
            Err(e) => return Err(Error::io(path, e)),
        };
        if modified < since {
            let age = since.duration_since(modified).unwrap_or_default();
            return Err(Error::Format {
                path,
                reason: format!(
                    "last modified {:.3} s before this run started: {} did not write it (a stale output)",
                    age.as_secs_f64(),
                    code.name()
                ),
            });
        }
    }
    Ok(())
}

/// Writes the deck, runs the real program in `dir`, and parses its outputs, which the program
/// must have written itself ([`run_reference_with`]).
pub fn run_reference(code: Code, case: &Case, dir: &Path) -> Result<Outputs> {
    run_reference_with(code, std::ffi::OsStr::new(code.executable()), case, dir)
}

/// [`run_reference_watched`] with the case's [`timeout`] and no signal to stop on.
pub fn run_reference_with(
    code: Code,
    program: &std::ffi::OsStr,
    case: &Case,
    dir: &Path,
) -> Result<Outputs> {
    run_reference_watched(code, program, case, dir, &Watch::default())
}

/// What a live reference run is stopped by: a time limit, and a signal's flag.
#[derive(Debug, Clone, Default)]
pub struct Watch {
    /// The longest the program may run; `None`: the case's [`timeout`].
    pub timeout: Option<std::time::Duration>,
    /// Holds a signal's number (SIGINT, SIGTERM) once the run is to stop.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicUsize>>,
}

/// The slowest a reference code is taken to run, s per particle-step: 10 times the slowest
/// measured at scale (YADE, 2.1 us on sandfill-4060 on 2 cores; LIGGGHTS and LAMMPS under
/// 0.3 us).
pub const SLOW_S_PER_PARTICLE_STEP: Real = 20e-6;

/// The time every reference run is given besides its steps, s: a program's start (YADE's
/// Python takes seconds) on a loaded machine.
pub const TIMEOUT_FLOOR_S: Real = 300.0;

/// How long a reference run of `case` may take before it is killed: `TIMEOUT_FLOOR_S +
/// SLOW_S_PER_PARTICLE_STEP * spheres * steps` (the most spheres the run holds, inserted ones
/// counted): an hour for the 4060-sphere fill, five minutes for two spheres. A program that
/// never ends (a hung MPI job, a deck waiting on input) fails there instead of hanging
/// `gbpm compare`; `--timeout` sets another.
pub fn timeout(case: &Case) -> std::time::Duration {
    let work = case.most_spheres().max(1) as Real * case.steps as Real;
    std::time::Duration::from_secs_f64(TIMEOUT_FLOOR_S + SLOW_S_PER_PARTICLE_STEP * work)
}

/// [`run_reference`] with `program` run in place of the code's own executable (same
/// arguments; tests give a stand-in), stopped by `watch`. The outputs an earlier run left in
/// `dir` are removed first, and each output must have been written by this run
/// ([`check_written`]). The program runs in a process group of its own (mpirun's ranks with
/// it) and is ended as a group (`wait_watched`): past its timeout (an error naming the code
/// and the limit), or on a signal ([`Error::Interrupted`]); its temporary folder is removed
/// either way.
pub fn run_reference_watched(
    code: Code,
    program: &std::ffi::OsStr,
    case: &Case,
    dir: &Path,
    watch: &Watch,
) -> Result<Outputs> {
    watch.check()?;
    write_deck(code, case, dir)?;
    remove_outputs(code, dir)?;
    let deck = dir.join(code.deck());
    let since = std::fs::metadata(&deck)
        .and_then(|m| m.modified())
        .map_err(|e| Error::io(&deck, e))?;
    if program == code.executable() && !code.installed() {
        return Err(Error::Format {
            path: PathBuf::from(code.executable()),
            reason: format!(
                "`{}` is not on PATH; install it with `apt-get install -y {}` (as root)",
                code.executable(),
                code.name()
            ),
        });
    }
    let ranks = case.ranks.max(1);
    // LIGGGHTS and LAMMPS on several ranks through Open MPI (the Debian packages' MPI), which
    // runs as root only when told to; YADE's threads are its own `-j`.
    let mpi = ranks > 1 && code.reference().runs_under_mpi();
    if mpi && !on_path("mpirun") {
        return Err(Error::Format {
            path: PathBuf::from("mpirun"),
            reason: format!(
                "{} on {ranks} ranks needs `mpirun` on PATH; install it with `apt-get install -y \
                 openmpi-bin` (as root)",
                code.name()
            ),
        });
    }
    let mut cmd = match mpi {
        true => {
            let mut c = Command::new("mpirun");
            c.args(["-np", &ranks.to_string(), "--allow-run-as-root"]);
            c.arg(program);
            c
        }
        false => Command::new(program),
    };
    cmd.args(code.reference().arguments(ranks));
    // Open MPI keeps its session directory under TMPDIR and removes the shared top level when
    // a job ends, racing the mkdir of a job that starts beside it (open-mpi/ompi#3818): each
    // run gets a fresh temporary folder of its own, removed after it.
    let session = tempfile::Builder::new()
        .prefix("gbpm-session")
        .tempdir()
        .map_err(|e| Error::io(std::env::temp_dir(), e))?;
    // The console output straight into its file (stderr after stdout, in the order written):
    // no pipe for a program to fill while nobody reads it.
    let log = dir.join(STDOUT);
    let console = std::fs::File::create(&log).map_err(|e| Error::io(&log, e))?;
    let errors = console.try_clone().map_err(|e| Error::io(&log, e))?;
    use std::os::unix::process::CommandExt as _;
    cmd.current_dir(dir)
        .env("TMPDIR", session.path())
        .env("OMPI_MCA_orte_tmpdir_base", session.path())
        .stdin(std::process::Stdio::null())
        .stdout(console)
        .stderr(errors)
        .process_group(0);
    let child = cmd
        .spawn()
        .map_err(|e| Error::io(if mpi { "mpirun" } else { code.name() }, e))?;
    let limit = watch.timeout.unwrap_or_else(|| timeout(case));
    let status = wait_watched(code, child, limit, watch, &log)?;
    drop(session);
    if !status.success() {
        let text = std::fs::read(&log).map_err(|e| Error::io(&log, e))?;
        return Err(Error::Format {
            path: log,
            reason: format!(
                "{} exited with {status}; its console output ends:\n{}",
                code.name(),
                last_lines(&text, &[], 12)
            ),
        });
    }
    check_written(code, dir, since)?;
    load_reference(code, case, dir)
}

impl Watch {
    /// An error once the signal came: [`Error::Interrupted`] with its number (step 0: no step
    /// of gbpm's is in question).
    pub fn check(&self) -> Result<()> {
        let signal =
            (self.stop.as_ref()).map_or(0, |s| s.load(std::sync::atomic::Ordering::SeqCst));
        match signal {
            0 => Ok(()),
            s => Err(Error::Interrupted {
                signal: s as i32,
                step: 0,
            }),
        }
    }
}

/// How long a program ended by SIGTERM is given before SIGKILL.
const GRACE: std::time::Duration = std::time::Duration::from_secs(2);

/// Waits for `child` (the leader of its own process group) to exit, checking `watch`'s
/// signal and the time `limit` every 20 ms; on either, ends the whole group (SIGTERM, then
/// SIGKILL after [`GRACE`]) and returns the error: the signal's [`Error::Interrupted`], or
/// the timeout naming the code, the limit and `log`, its console output so far.
fn wait_watched(
    code: Code,
    mut child: std::process::Child,
    limit: std::time::Duration,
    watch: &Watch,
    log: &Path,
) -> Result<std::process::ExitStatus> {
    let wait =
        |child: &mut std::process::Child| child.try_wait().map_err(|e| Error::io(code.name(), e));
    let start = Instant::now();
    loop {
        if let Some(status) = wait(&mut child)? {
            return Ok(status);
        }
        let late = start.elapsed() > limit;
        if let Err(e) = watch.check() {
            end_group(&mut child);
            return Err(e);
        }
        if late {
            end_group(&mut child);
            return Err(Error::Format {
                path: log.into(),
                reason: format!(
                    "{} did not finish within its timeout of {:.0} s and was killed (the \
                     timeout scales with the case's spheres and steps; give another with \
                     `gbpm compare --timeout SECONDS`); its console output so far is here",
                    code.name(),
                    limit.as_secs_f64()
                ),
            });
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Ends `child`'s process group: SIGTERM, up to [`GRACE`] for the leader to exit, then
/// SIGKILL to whatever of the group is left; the leader is reaped.
fn end_group(child: &mut std::process::Child) {
    let group = -(child.id() as libc::pid_t);
    // SAFETY: kill(2) with a negative pid signals the group the child leads; no memory is
    // touched.
    unsafe { libc::kill(group, libc::SIGTERM) };
    let start = Instant::now();
    while start.elapsed() < GRACE && matches!(child.try_wait(), Ok(None)) {
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    // SAFETY: as above; a group already gone is ESRCH, ignored.
    unsafe { libc::kill(group, libc::SIGKILL) };
    let _ = child.wait();
}

/// The last `n` lines of a program's console output (stdout, then stderr) that are not blank
/// or rules, indented: enough to read why it failed without opening its log.
fn last_lines(stdout: &[u8], stderr: &[u8], n: usize) -> String {
    let text = String::from_utf8_lossy(&[stdout, stderr].concat()).into_owned();
    let lines: Vec<&str> = (text.lines())
        .filter(|l| !l.trim().is_empty() && !l.trim().chars().all(|c| c == '-'))
        .collect();
    let tail = &lines[lines.len().saturating_sub(n)..];
    tail.iter()
        .map(|l| format!("  {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The folder of `code`'s recorded outputs for `case` under `root`, laid out as the
/// repository's `reference/`: `root/CODE/RUN`.
pub fn recorded_dir(root: &Path, code: Code, case: &Case) -> PathBuf {
    root.join(code.name()).join(case.folder_name())
}

/// The outputs `code` recorded for `case` under `root` ([`recorded_dir`]), nothing run: the
/// deck is written into `dir` as for a live run (so that a case the code cannot express is
/// skipped alike), and every check of [`load_reference`] applies; the freshness check of a
/// live run does not.
pub fn recorded_reference(code: Code, case: &Case, root: &Path, dir: &Path) -> Result<Outputs> {
    write_deck(code, case, dir)?;
    let recorded = recorded_dir(root, code, case);
    if !recorded.is_dir() {
        return Err(Error::Format {
            path: recorded,
            reason: format!(
                "no recorded {} outputs of {}: not a folder",
                code.name(),
                case.name
            ),
        });
    }
    load_reference(code, case, &recorded)
}

/// Parses the outputs a reference code left in `dir` (a live run or a recorded reference),
/// and checks them against `case`: frames and contact pairs exactly at the case's dumps,
/// energies at its thermo steps, each frame physically possible ([`plausible::check`]). A
/// missing, extra or duplicated frame, a run of another length, a bad value or id, a sphere
/// out of the box, too fast, or a listed contact that does not touch is an error naming the
/// file (and the line or step), never a comparison that may pass.
pub fn load_reference(code: Code, case: &Case, dir: &Path) -> Result<Outputs> {
    let reference = code.reference();
    // A case whose spheres come and go has no frames of the same spheres to read.
    let framed = !case.has_flow();
    let out = reference.read_outputs(case, dir)?;
    let files = reference.output_files();
    let every = case.frame_every();
    // What each program writes for its deck: YADE's export runs every dump_every steps and
    // writes a frame where the step is a multiple of frame_every too (the same steps for a
    // case file, whose steps are a multiple of dump_every; not for a bench's `--steps`).
    let dumps: Vec<u64> = (0..=case.steps)
        .step_by(every as usize)
        .filter(|s| !reference.frames_at_dumps_only() || s.is_multiple_of(case.dump_every))
        .filter(|_| framed)
        .collect();
    let mut thermo: Vec<u64> = (0..=case.steps).step_by(case.dump_every as usize).collect();
    // LIGGGHTS and LAMMPS print thermo at the last step of a run too; YADE's PyRunner and
    // gbpm do not.
    if reference.thermo_at_last_step() && thermo.last() != Some(&case.steps) {
        thermo.push(case.steps);
    }
    let check = |file: &str, what: &str, got: Vec<u64>, want: &[u64], every: u64| {
        steps_are(case, &dir.join(file), what, &got, want, every)
    };
    check(
        files.frames,
        "frame",
        out.frames.iter().map(|f| f.step).collect(),
        &dumps,
        every,
    )?;
    check(
        files.pairs,
        "frame of contact pairs",
        out.pairs.iter().map(|f| f.step).collect(),
        &dumps,
        every,
    )?;
    check(
        files.thermo,
        "thermo row",
        out.thermo.iter().map(|t| t.step).collect(),
        &thermo,
        case.dump_every,
    )?;
    let path = |file: &str| dir.join(file);
    plausible::check(
        code,
        case,
        &out,
        &path(files.frames),
        &path(files.pairs),
        &path(files.thermo),
    )?;
    Ok(out)
}

/// The error of a file whose steps (increasing, as the parsers ensure) are not `want`, the
/// case's: the first step missing or extra, and what that means.
fn steps_are(
    case: &Case,
    path: &Path,
    what: &str,
    got: &[u64],
    want: &[u64],
    every: u64,
) -> Result<()> {
    if got == want {
        return Ok(());
    }
    let span = match (got.first(), got.last()) {
        (Some(a), Some(b)) => format!("{} from step {a} to {b}", got.len()),
        _ => "none".to_string(),
    };
    let problem = match (
        want.iter().find(|s| !got.contains(s)),
        got.iter().find(|s| !want.contains(s)),
    ) {
        (_, Some(s)) if *s > case.steps => format!(
            "a {what} at step {s}, past the case's {} steps: the reference ran longer",
            case.steps
        ),
        (Some(s), _) if got.last().is_some_and(|l| l < s) => {
            format!("no {what} at step {s}: the reference stopped early or ran fewer steps")
        }
        (Some(s), _) => format!("no {what} at step {s} (a {what} is missing)"),
        (None, Some(s)) => format!("a {what} at step {s}, which the case does not write"),
        (None, None) => format!("{what}s out of order"),
    };
    Err(Error::Format {
        path: path.into(),
        reason: format!(
            "{problem}; the case writes one every {every} steps from 0 to {} ({}), the file holds {span}",
            case.steps,
            want.len()
        ),
    })
}

fn frame(step: u64, p: &Particles) -> Frame {
    let atoms = (0..p.len())
        .map(|i| DumpAtom {
            id: i,
            radius: p.radius[i],
            position: p.position[i],
            velocity: p.velocity[i],
            omega: p.omega[i],
        })
        .collect();
    Frame { step, atoms }
}

/// Runs `case` in gbpm, recording the same frames the decks make the reference codes write.
pub fn run_gbpm(case: &Case, integrator: IntegratorKind, search: SearchKind) -> Result<Outputs> {
    let threads = crate::parallel::threads();
    crate::parallel::run_in_pool(threads, || run_gbpm_in_pool(case, integrator, search))
}

fn run_gbpm_in_pool(
    case: &Case,
    integrator: IntegratorKind,
    search: SearchKind,
) -> Result<Outputs> {
    let mut sim = case.simulation(integrator, search)?;
    let mut out = Outputs::default();
    record(case, &sim, &mut out);
    let start = Instant::now();
    for _ in 0..case.steps {
        sim.step()?;
        record(case, &sim, &mut out);
    }
    out.wall_time_s = start.elapsed().as_secs_f64();
    Ok(out)
}

/// Adds to `out` what the decks make the reference codes write at `sim`'s step: the state and
/// touching pairs every [`Case::frame_every`] steps, the energies every dump.
pub fn record(case: &Case, sim: &crate::simulation::Simulation, out: &mut Outputs) {
    let k = sim.step;
    if k.is_multiple_of(case.frame_every()) && !case.has_flow() {
        out.frames.push(frame(k, &sim.particles));
        let pairs = sim
            .contacts
            .pairs()
            .iter()
            .map(|&(i, j)| (i as usize, j as usize))
            .collect();
        out.pairs.push(PairFrame { step: k, pairs });
    }
    if k.is_multiple_of(case.dump_every) {
        out.thermo.push(Thermo {
            step: k,
            kinetic_energy: sim.particles.kinetic_energy(),
            rotational_energy: sim.particles.rotational_energy(),
            atoms: sim.particles.len(),
            discharged_mass_kg: sim.flow.discharged_mass_kg,
            turning_wall_torque: crate::walls::first_turning(&sim.forces.walls)
                .and_then(|k| sim.wall_loads.get(k))
                .map(|l| l.torque.into()),
            wall_clock_s: None,
        });
    }
}

/// One row of compare.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// What is compared.
    pub metric: String,
    /// gbpm's value.
    pub gbpm: Real,
    /// The reference's value (the other code, or a closed form, as the name says).
    pub reference: Real,
    /// |gbpm - reference|.
    pub abs_error: Real,
    /// abs_error over the metric's scale (stated in its name or docs/validation.md).
    pub rel_error: Real,
    /// Largest admissible rel_error; `None` for rows that are reported, not tested.
    pub tolerance: Option<Real>,
}

impl Metric {
    /// A metric whose relative error is |a - b| / scale.
    pub fn new(
        metric: impl Into<String>,
        gbpm: Real,
        reference: Real,
        scale: Real,
        tolerance: Option<Real>,
    ) -> Self {
        let abs_error = (gbpm - reference).abs();
        Metric {
            metric: metric.into(),
            gbpm,
            reference,
            abs_error,
            rel_error: abs_error / scale,
            tolerance,
        }
    }

    /// True when reported only, or within tolerance.
    pub fn pass(&self) -> bool {
        self.tolerance.is_none_or(|t| self.rel_error <= t)
    }
}

/// Time at which the kinetic energy first falls below `fraction` of its peak (after it), s.
pub fn decay_time(thermo: &[Thermo], dt: Real, fraction: Real) -> Real {
    let Some((k_peak, peak)) = thermo
        .iter()
        .enumerate()
        .map(|(k, t)| (k, t.kinetic_energy))
        .max_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return Real::NAN;
    };
    thermo[k_peak..]
        .iter()
        .find(|t| t.kinetic_energy < fraction * peak)
        .map_or(Real::NAN, |t| t.step as Real * dt)
}

/// The rows of `case`'s observables for gbpm against `reference` from `code`: one per
/// observable, tested where the case bounds it for that code, reported otherwise. A value
/// that cannot be computed from either side's outputs is an error, never a pass.
pub fn compare(
    case: &Case,
    code: Code,
    gbpm: &Outputs,
    reference: &Outputs,
) -> Result<Vec<Metric>> {
    let target = Target::Code(code);
    let fail = |q: Quantity, reason: String| Error::Format {
        path: PathBuf::from(code.name()),
        reason: format!("{}: `{}`: {reason}", case.name, q.name()),
    };
    let mut rows = Vec::new();
    for o in &case.observables {
        let q = o.quantity;
        let tolerance = o.bound(target, case);
        let metric = format!("{} vs {}", q.name(), code.name());
        let row = if q.is_trajectory() {
            let d = observe::trajectory(q, case, gbpm, reference).map_err(|r| fail(q, r))?;
            Metric {
                metric,
                gbpm: d,
                reference: 0.0,
                abs_error: d,
                rel_error: d,
                tolerance,
            }
        } else {
            let g = observe::value(q, case, gbpm).map_err(|r| fail(q, format!("gbpm: {r}")))?;
            let x = observe::value(q, case, reference).map_err(|r| fail(q, r))?;
            let rel = if q == Quantity::Speed {
                g / x
            } else {
                observe::relative(q, case, g, x)
            };
            Metric {
                metric,
                gbpm: g,
                reference: x,
                abs_error: (g - x).abs(),
                rel_error: rel,
                tolerance,
            }
        };
        rows.push(row);
    }
    Ok(rows)
}

/// The closed-form rows of `case`: gbpm against each observable's closed form (tested where
/// the case bounds it, reported where it says `report` and the form applies), and each of
/// `others` (a reference code's outputs) against it, reported.
pub fn closed_forms(
    case: &Case,
    gbpm: &Outputs,
    others: &[(Code, &Outputs)],
) -> Result<Vec<Metric>> {
    let mut rows = Vec::new();
    for o in &case.observables {
        let q = o.quantity;
        if !o.names(Target::ClosedForm) {
            continue;
        }
        let tolerance = o.bound(Target::ClosedForm, case);
        let fail = |reason: String| Error::Format {
            path: case.source.clone().unwrap_or_default(),
            reason: format!("{}: `{}` vs closed form: {reason}", case.name, q.name()),
        };
        // A reported closed form is shown where it applies (the sliding limit at the points
        // of a sweep that slide); a tested one must apply.
        let exact = match observe::closed_form(q, case, gbpm) {
            Ok(v) => v,
            Err(_) if tolerance.is_none() => continue,
            Err(r) => return Err(fail(r)),
        };
        let row = |who: &str, v: Real, tolerance: Option<Real>| Metric {
            metric: format!("{} vs closed form ({who})", q.name()),
            gbpm: v,
            reference: exact,
            abs_error: (v - exact).abs(),
            rel_error: observe::relative(q, case, v, exact),
            tolerance,
        };
        rows.push(row(
            "gbpm",
            observe::value(q, case, gbpm).map_err(fail)?,
            tolerance,
        ));
        for (code, out) in others {
            rows.push(row(
                code.name(),
                observe::value(q, case, out).map_err(fail)?,
                None,
            ));
        }
    }
    Ok(rows)
}
