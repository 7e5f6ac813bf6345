//! The `gbpm` command line: arguments and output only; the physics lives in the library.

use clap::{Parser, Subcommand};
use gbpm::harness::compare::{self, Code};
use gbpm::integrate::{CorrectorSet, IntegratorKind};
use gbpm::neighbour::SearchKind;
use gbpm::run::{self, RunOptions};
use gbpm::{Error, Real};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "gbpm",
    version,
    about = "DEM core and validation harness for granular materials"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Threads of a gbpm run; the results are bitwise the same for any count [default:
    /// RAYON_NUM_THREADS or every core; bench: 1 per run; integrators: 1]
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// No progress bars or progress lines (results, warnings and errors are still printed).
    #[arg(long, short, global = true)]
    quiet: bool,
}

/// A case file and where its outputs go.
#[derive(clap::Args)]
struct CaseArgs {
    /// A case file, or a shipped case's name (`gbpm case --list`).
    case: String,
    /// Output directory [default: out/CASE; gbpm compare: out/CASE-compare].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Set a field of the case file before its sweep, e.g. `--set time.dt=1e-7`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    set: Vec<String>,
}

impl CaseArgs {
    /// The case file's sweep, every point checked, the points' names, and the out root
    /// (`--out`, or `out/NAME` and `suffix`: `gbpm compare` writes beside `gbpm run`, not
    /// over it).
    fn load(
        &self,
        extra: &[(String, String)],
        suffix: &str,
    ) -> gbpm::Result<(gbpm::case::load::Sweep, Vec<String>, PathBuf)> {
        let path = gbpm::harness::compare::suite::find(&self.case)?;
        let mut sets = Vec::new();
        for s in &self.set {
            let (k, v) = s
                .split_once('=')
                .ok_or_else(|| Error::field("--set", format!("`{s}` is not FIELD=VALUE")))?;
            sets.push((k.trim().to_string(), v.trim().to_string()));
        }
        sets.extend_from_slice(extra);
        let sweep = gbpm::case::load::sweep(&path, &sets)?;
        let names = sweep.check()?;
        let stem = names
            .first()
            .map_or("case", |n| n.split('/').next().unwrap_or("case"));
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}{suffix}")));
        Ok((sweep, names, out))
    }
}

#[derive(Subcommand)]
enum Command {
    /// Spheres fall from a lattice into an open box and settle (the chapter's sand fill).
    Sandfill(SandfillArgs),
    /// Run a case file in gbpm alone: every point of its sweep, with its closed-form checks;
    /// trace.csv, state.csv, summary.json (and VTK) per point, as `sandfill` writes them.
    Run {
        #[command(flatten)]
        case: CaseArgs,
        /// A VTK snapshot every M steps (0: the case file's `[output]` `vtk_every`).
        #[arg(long, default_value_t = 0)]
        vtk_every: u64,
        /// Replace an earlier run's outputs (exactly the files its manifests list).
        #[arg(long)]
        replace: bool,
        /// Write a checkpoint of each point every K steps and at its end (one is written
        /// anyway when SIGINT or SIGTERM stops the run) [default: 0; with --resume, the
        /// stopped run's].
        #[arg(long, value_name = "K")]
        checkpoint_every: Option<u64>,
        /// Continue an earlier run of the same case into the same --out: completed points
        /// are kept, a point with a checkpoint goes on from it, the others run.
        #[arg(long, conflicts_with = "replace")]
        resume: bool,
    },
    /// Continue a stopped or finished sand fill from the checkpoint in its directory, into the
    /// same directory, with the same bits as a run that had not stopped.
    Resume {
        /// The run's output directory (holding checkpoint.gbpm).
        dir: PathBuf,
        /// The step to reach [default: the stopped run's].
        #[arg(long)]
        steps: Option<u64>,
        /// Write a checkpoint every K steps and at the end (0: only when interrupted)
        /// [default: the stopped run's cadence].
        #[arg(long, value_name = "K")]
        checkpoint_every: Option<u64>,
    },
    /// Write the LIGGGHTS or LAMMPS deck, or the YADE script, of every point of a case file.
    Deck {
        #[command(flatten)]
        case: CaseArgs,
        /// The reference code.
        #[arg(long, value_enum)]
        code: Code,
    },
    /// Run a case file in gbpm and in LIGGGHTS and/or YADE, and compare every observable.
    Compare {
        #[command(flatten)]
        case: CaseArgs,
        /// Replace an earlier comparison's compare.csv and figures in --out (exactly the
        /// files its manifest.json lists).
        #[arg(long)]
        replace: bool,
        /// Reference codes, comma-separated.
        #[arg(
            long,
            value_enum,
            value_delimiter = ',',
            default_value = "liggghts,yade"
        )]
        code: Vec<Code>,
        /// gbpm's integrator [default: the case's].
        #[arg(long, value_enum)]
        integrator: Option<IntegratorKind>,
        /// gbpm's neighbour search [default: the case's; any structure gives the same bits].
        #[arg(long, value_enum)]
        search: Option<SearchKind>,
        /// Shorthand for `--set lattice.0.seed=N`: the jitter seed of a fill.
        #[arg(long)]
        seed: Option<u64>,
        /// Run the case with a K times larger time step (K times fewer steps).
        #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
        dt_scale: u64,
        /// Read each code's outputs recorded under DIR/CODE/RUN (as in `reference/`) instead
        /// of running the program; every check but the freshness of a live run applies.
        #[arg(long, value_name = "DIR")]
        reference: Option<std::path::PathBuf>,
        /// Kill a reference program still running after this many seconds [default: scaled
        /// from the case's spheres and steps, at least 300 s].
        #[arg(long, value_name = "SECONDS", value_parser = clap::value_parser!(u64).range(1..))]
        timeout: Option<u64>,
    },
    /// Case files: the commented example, the shipped cases, or a check of one.
    Case {
        /// Print a commented example case file (every field, its unit) that runs.
        #[arg(long)]
        example: bool,
        /// List the shipped cases.
        #[arg(long)]
        list: bool,
        /// Check a case file and print its points.
        #[arg(long)]
        check: Option<String>,
    },
    /// The chapter's figures 7.6-7.8: every structure x size, each run in its own process,
    /// optionally against LIGGGHTS, YADE and LAMMPS on the same deck.
    Bench(BenchArgs),
    /// Gone: a sand fill is a case file (`cases/sandfill-4060.toml`); says so.
    #[command(hide = true)]
    Scenario {
        /// Whatever was passed.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// The integrator study: accuracy, order, stability, drift and cost per variant.
    Integrators {
        /// The short version (the size the regression tests run).
        #[arg(long)]
        quick: bool,
        /// Output directory [default: out/integrators].
        #[arg(long, default_value = "out/integrators")]
        out: PathBuf,
    },
}

#[derive(clap::Args)]
struct SandfillArgs {
    /// Number of particles [default: 4060, or the config file's].
    #[arg(long)]
    particles: Option<usize>,
    /// Integrator [default: gear5, or the config file's].
    #[arg(long, value_enum)]
    integrator: Option<IntegratorKind>,
    /// Gear corrector coefficients [default: velocity-dependent, or the config file's].
    #[arg(long, value_enum)]
    corrector: Option<CorrectorSet>,
    /// Neighbour search structure [default: verlet-list-cells, the fastest measured; every
    /// structure gives the same bits].
    #[arg(long, value_enum)]
    search: Option<SearchKind>,
    /// Number of steps (instead of the scenario's duration).
    #[arg(long, conflicts_with = "time")]
    steps: Option<u64>,
    /// Simulated time, s [default: 0.4, the full fill].
    #[arg(long)]
    time: Option<Real>,
    /// A case file describing the fill, as cases/sandfill-4060.toml (the default) does: one
    /// material, one [[lattice]] in its open box, one point.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output directory [default: out/sandfill-N].
    #[arg(long)]
    out: Option<PathBuf>,
    /// A trace.csv row every K steps.
    #[arg(long)]
    trace_every: Option<u64>,
    /// A VTK snapshot every M steps (off by default).
    #[arg(long)]
    vtk_every: Option<u64>,
    /// Check at every step, against brute force, that the search misses no neighbour.
    #[arg(long)]
    check_search: bool,
    /// Write a checkpoint (checkpoint.gbpm) every K steps and at the end; one is written
    /// anyway when SIGINT or SIGTERM stops the run.
    #[arg(long, value_name = "K", default_value_t = 0)]
    checkpoint_every: u64,
    /// Continue from this checkpoint (the same scenario; --steps is the step to reach).
    #[arg(long, value_name = "FILE")]
    restart: Option<PathBuf>,
    /// Replace an earlier run's outputs in the output directory (exactly the files its
    /// manifest.json lists).
    #[arg(long)]
    replace: bool,
}

#[derive(clap::Args)]
struct BenchArgs {
    /// Particle counts, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "706,4060,11350")]
    sizes: Vec<usize>,
    /// Structures, comma separated, or `all`.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "all")]
    search: Vec<BenchSearch>,
    /// Integrators of the gbpm runs, comma separated (each structure runs with each).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "gear5")]
    integrator: Vec<IntegratorKind>,
    /// Steps of every run [default: the full fill, 0.4 s].
    #[arg(long)]
    steps: Option<u64>,
    /// Cap the steps of the brute-force runs (O(N^2) per step) at this many.
    #[arg(long)]
    brute_force_steps: Option<u64>,
    /// Reference codes run on the same deck, comma separated (on as many MPI ranks as the
    /// gbpm runs beside them have threads; YADE: threads).
    #[arg(long, value_enum, value_delimiter = ',')]
    against: Vec<Code>,
    /// Thread counts, comma separated: every configuration runs with each, and every
    /// reference code on as many ranks [default: --threads, or 1].
    #[arg(long, value_delimiter = ',', value_name = "T,...", value_parser = clap::value_parser!(u16).range(1..))]
    thread_counts: Vec<u16>,
    /// A speed sample every this many steps.
    #[arg(long, default_value_t = 200)]
    trace_every: u64,
    /// Run everything this many times, one round after another, and report each
    /// configuration's median round (its spread beside it): on a noisy machine one run can
    /// catch a slow spell that the run it is compared with did not.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..))]
    rounds: u16,
    /// Output directory.
    #[arg(long, default_value = "out/bench")]
    out: PathBuf,
    /// Time these case files (shipped names or paths, comma separated: a drum, a hopper)
    /// instead of the sand fills, with their own integrator and search, beside --against;
    /// writes OUT/cases.md with each code's split of its step.
    #[arg(long, value_delimiter = ',')]
    cases: Vec<String>,
}

/// `--search` of `gbpm bench`: one structure, or all of them.
#[derive(Clone, Copy, PartialEq)]
enum BenchSearch {
    All,
    One(SearchKind),
}

impl clap::ValueEnum for BenchSearch {
    fn value_variants<'a>() -> &'a [Self] {
        use SearchKind::*;
        &[
            BenchSearch::All,
            BenchSearch::One(BruteForce),
            BenchSearch::One(VerletList),
            BenchSearch::One(VerletListCells),
            BenchSearch::One(LinkedCells),
            BenchSearch::One(NeighbourhoodGrid),
            BenchSearch::One(Auto),
        ]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        match self {
            BenchSearch::All => {
                Some(clap::builder::PossibleValue::new("all").help("every structure"))
            }
            BenchSearch::One(k) => k.to_possible_value(),
        }
    }
}

fn bench(a: BenchArgs, threads: Option<usize>, quiet: bool) -> gbpm::Result<()> {
    use gbpm::harness::bench::{self, BenchOptions};
    if threads.is_some() && !a.thread_counts.is_empty() {
        return Err(Error::field(
            "--thread-counts",
            "give either --threads or --thread-counts, not both",
        ));
    }
    let counts: Vec<usize> = match a.thread_counts.is_empty() {
        true => vec![threads.unwrap_or(1)],
        false => a.thread_counts.iter().map(|&t| usize::from(t)).collect(),
    };
    let threads = counts[0];
    if !a.cases.is_empty() && counts.len() > 1 {
        return Err(Error::field(
            "--thread-counts",
            "the case timings (--cases) run one thread count",
        ));
    }
    if !a.cases.is_empty() && a.rounds > 1 {
        return Err(Error::field(
            "--rounds",
            "the case timings (--cases) run once",
        ));
    }
    if !a.cases.is_empty() {
        let timings = bench::cases::run(&a.cases, &a.against, threads, &a.out)?;
        print!("{}", bench::cases::markdown(&timings));
        println!("wrote {}", a.out.join("cases.md").display());
        return Ok(());
    }
    let searches = if a.search.contains(&BenchSearch::All) {
        SearchKind::ALL.to_vec()
    } else {
        (a.search.iter())
            .filter_map(|s| match s {
                BenchSearch::One(k) => Some(*k),
                BenchSearch::All => None,
            })
            .collect()
    };
    let exe = std::env::current_exe().map_err(|e| Error::io("gbpm executable", e))?;
    let options = BenchOptions {
        sizes: a.sizes,
        searches,
        integrators: a.integrator,
        steps: a.steps,
        brute_force_steps: a.brute_force_steps,
        against: a.against,
        threads: counts,
        trace_every: a.trace_every,
        rounds: usize::from(a.rounds),
        out: a.out,
        exe,
    };
    options.validate()?;
    let command = std::iter::once("gbpm".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(0)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:30}] {pos}/{len} runs: {msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(500));
    let start = std::time::Instant::now();
    let result = bench::run(&options, &command, |done, total, what| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(what.to_string());
        if bar.is_hidden() && !quiet {
            eprintln!(
                "[{:7.1} s] {done}/{total} {what}",
                start.elapsed().as_secs_f64()
            );
        }
    });
    bar.finish_and_clear();
    let b = result?;
    print!(
        "{}",
        bench::report::markdown(&b, &bench::report::summary_rows(&b))
    );
    println!(
        "wrote {} in {:.0} s",
        options.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// A scenario's error in a field that a flag set is reported under the flag: `flags` pairs
/// each field with the flag that set it.
fn under_flag(e: Error, flags: &[(&str, &str)]) -> Error {
    match e {
        Error::Field { field, reason } => match flags.iter().find(|(f, _)| *f == field) {
            Some((f, flag)) => Error::Field {
                field: format!("{flag} ({f})"),
                reason,
            },
            None => Error::Field { field, reason },
        },
        e => e,
    }
}

fn sandfill(a: SandfillArgs, g: &Global) -> gbpm::Result<()> {
    let mut s = gbpm::case::sandfill_scenario(a.config.as_deref())?;
    let mut flags = Vec::new();
    if let Some(n) = a.particles {
        s.particles.count = n;
        flags.push(("particles.count", "--particles"));
    }
    if let Some(k) = a.integrator {
        s.run.integrator = k.name().to_string();
    }
    if let Some(c) = a.corrector {
        s.run.corrector = c;
    }
    if let Some(k) = a.search {
        s.run.search = k.name().to_string();
    }
    if let Some(t) = a.time {
        s.time.duration = t;
        flags.push(("time.duration", "--time"));
    }
    if let Some(k) = a.trace_every {
        s.output.trace_every = k;
        flags.push(("output.trace_every", "--trace-every"));
    }
    if let Some(m) = a.vtk_every {
        s.output.vtk_every = m;
    }
    s.validate().map_err(|e| under_flag(e, &flags))?;
    // A fresh run takes a step at least, as a case file's does; after --restart, --steps is
    // the step to reach (checked by run::restart).
    if let (Some(k), None) = (a.steps, &a.restart) {
        gbpm::limits::check_fresh_steps(k as Real).map_err(|r| Error::field("--steps", r))?;
    }
    let out = a.out.unwrap_or_else(|| run::default_out(s.particles.count));
    let opts = RunOptions {
        steps: a.steps,
        check_search: a.check_search,
        progress: !g.quiet,
        threads: g.threads,
        checkpoint_every: a.checkpoint_every,
        replace: a.replace,
        stop: Some(stop_on_signals()?),
        ..RunOptions::new(s, &out)
    };
    let summary = match &a.restart {
        Some(c) => run::restart(&opts, c),
        None => run::sandfill(&opts),
    };
    finish(summary, &out)
}

/// Resumes the sand fill in `dir` from its checkpoint.
fn resume(
    dir: PathBuf,
    steps: Option<u64>,
    checkpoint_every: Option<u64>,
    g: &Global,
) -> gbpm::Result<()> {
    let checkpoint = dir.join(gbpm::io::checkpoint::FILE);
    if gbpm::io::checkpoint::kind(&checkpoint)? == gbpm::io::checkpoint::CASE {
        return resume_case(&dir, &checkpoint, steps, checkpoint_every, g);
    }
    let c = run::read_checkpoint(&checkpoint)?;
    let to = steps.unwrap_or(c.steps);
    if let Some(done) = gbpm::io::out_dir::OutDir::reopen(&dir)
        .and_then(|out| {
            let origin = run::origin_hash(&c.origin);
            gbpm::io::checkpoint::check_run(&c, &checkpoint, &out, &origin, "")
        })
        .ok()
        .and_then(|()| run::already_complete(&dir, to))
    {
        println!(
            "{}: the run is already complete at step {} (summary.json); nothing to do, no file \
             changed (pass --steps N, N > {}, to go further)",
            dir.display(),
            done.steps,
            done.steps
        );
        return Ok(());
    }
    let opts = RunOptions {
        steps,
        progress: !g.quiet,
        threads: g.threads,
        checkpoint_every: checkpoint_every.unwrap_or(c.checkpoint_every),
        stop: Some(stop_on_signals()?),
        ..RunOptions::new(c.origin, &dir)
    };
    finish(run::restart(&opts, &checkpoint), &dir)
}

/// Resumes the case point in `dir` as `gbpm run CASE --out ROOT --resume` does (ROOT its
/// parent): the case file and `--set` are the checkpoint's, every point of ROOT is resumed
/// or kept. Closed forms that fail are an error here (exit 2), not exit 1.
fn resume_case(
    dir: &std::path::Path,
    checkpoint: &std::path::Path,
    steps: Option<u64>,
    checkpoint_every: Option<u64>,
    g: &Global,
) -> gbpm::Result<()> {
    use gbpm::harness::compare::suite::CaseOrigin;
    use gbpm::io::checkpoint;
    if steps.is_some() {
        return Err(Error::field(
            "--steps",
            "a case point runs to its case file's steps: resume it without --steps",
        ));
    }
    let c: checkpoint::Checkpoint<CaseOrigin> = checkpoint::read(checkpoint, checkpoint::CASE)?;
    let root = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let args = CaseArgs {
        case: c.origin.file.display().to_string(),
        out: Some(root),
        set: c.origin.set,
    };
    let alone = compare::suite::Alone {
        checkpoint_every,
        resume: true,
        quiet: g.quiet,
        ..Default::default()
    };
    match run_case(&args, alone)? {
        true => Ok(()),
        false => Err(Error::field(
            "resume",
            format!("{}: the resumed case's closed forms failed", dir.display()),
        )),
    }
}

/// SIGINT and SIGTERM set the returned flag to their number: the run stops after its step
/// and writes its state, a checkpoint and its summary. A second SIGINT or SIGTERM while it
/// does so ends the process at once (exit 130 or 143).
fn stop_on_signals() -> gbpm::Result<std::sync::Arc<std::sync::atomic::AtomicUsize>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    // Armed by the first signal (the handlers run in the order registered): the second one
    // finds it set and exits.
    let armed = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        let registered =
            signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, armed.clone())
                .and_then(|_| signal_hook::flag::register(signal, armed.clone()))
                .and_then(|_| {
                    signal_hook::flag::register_usize(signal, flag.clone(), signal as usize)
                });
        registered.map_err(|e| Error::io("signal handler", e))?;
    }
    Ok(flag)
}

/// Prints the one-line report of a sand fill, or says how to resume an interrupted one.
fn finish(
    summary: gbpm::Result<gbpm::io::summary::Summary>,
    out: &std::path::Path,
) -> gbpm::Result<()> {
    if let Err(e @ Error::Interrupted { .. }) = &summary {
        eprintln!(
            "{e}: state.csv, {} and summary.json written; continue with `gbpm resume {}`",
            gbpm::io::checkpoint::FILE,
            out.display()
        );
    }
    let summary = summary?;
    let speed = summary
        .ns_per_particle_step
        .map_or("no step taken".to_string(), |ns| {
            format!("{ns:.1} ns/particle-step")
        });
    println!(
        "{} particles, {} steps, {}, {}: {speed}; bed {:.4} m, packing {:.3}, coordination {:.2}{}; wrote {}",
        summary.particles,
        summary.steps,
        summary.integrator,
        summary.search,
        summary.bed_height_m,
        summary.packing_fraction,
        summary.mean_coordination,
        if summary.settled {
            ""
        } else {
            " (not settled)"
        },
        out.display()
    );
    Ok(())
}

/// Prints and writes `rows` into `out`; true when they pass ([`compare::suite::verdict`]: a
/// `comparison` must have tested a row).
fn report(
    out: &mut gbpm::io::out_dir::OutDir,
    rows: &[compare::suite::Row],
    comparison: bool,
) -> gbpm::Result<bool> {
    print!("{}", compare::suite::table(rows));
    compare::suite::write(out, rows)?;
    let (pass, verdict) = compare::suite::verdict(rows, comparison);
    println!("{}: {verdict}", out.file(compare::suite::COMPARE).display());
    Ok(pass)
}

fn run_case(a: &CaseArgs, mut alone: compare::suite::Alone) -> gbpm::Result<bool> {
    let (cases, names, out) = a.load(&[], "")?;
    let mut root = compare::suite::claim_root(&out, &names, alone.replace, alone.resume)?;
    let path = compare::suite::find(&a.case)?;
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    alone.identity = format!("{text}\n{:?}", a.set);
    alone.file = std::fs::canonicalize(&path).unwrap_or(path);
    alone.set = a.set.clone();
    alone.stop = Some(stop_on_signals()?);
    let mut rows = Vec::new();
    for case in cases.cases() {
        let case = &case?;
        let dir = out.join(case.folder_name());
        match compare::suite::run_alone(case, &dir, &alone) {
            Err(e @ Error::Interrupted { .. }) => {
                eprintln!(
                    "{e}: {} holds its state and checkpoint; continue with `gbpm run {} --out {} --resume`",
                    dir.display(),
                    a.case,
                    out.display()
                );
                return Err(e);
            }
            r => rows.extend(r?),
        }
        if let Some(f) = case.dt_fraction_raised {
            println!(
                "{}: dt bound raised to {f} of the contact time by time.max_dt_fraction",
                case.name
            );
        }
    }
    report(&mut root, &rows, false)
}

#[allow(clippy::too_many_arguments)]
fn compare(
    a: &CaseArgs,
    replace: bool,
    codes: &[Code],
    integrator: Option<IntegratorKind>,
    search: Option<SearchKind>,
    seed: Option<u64>,
    dt_scale: u64,
    reference: Option<&std::path::Path>,
    timeout: Option<u64>,
) -> gbpm::Result<bool> {
    let extra: Vec<(String, String)> = seed
        .map(|s| ("lattice.0.seed".to_string(), s.to_string()))
        .into_iter()
        .collect();
    let (cases, names, out) = a.load(&extra, "-compare")?;
    let mut root = compare::suite::claim_root(&out, &names, replace, false)?;
    // A signal ends the reference program running (its process group) and the comparison
    // (exit 130 or 143); one during gbpm's own run, or while recorded outputs are read, takes
    // effect when that ends.
    let watch = compare::Watch {
        timeout: timeout.map(std::time::Duration::from_secs),
        stop: Some(stop_on_signals()?),
    };
    let program = |code: Code| std::ffi::OsString::from(code.executable());
    let mut rows = Vec::new();
    // One point at a time: a sweep holds one case in memory.
    for case in cases.cases() {
        let point = compare::suite::run(
            &[case?.with_dt_scale(dt_scale)],
            codes,
            &out,
            integrator,
            search,
            &|code, case, dir| match reference {
                Some(root) => watch
                    .check()
                    .and_then(|_| compare::recorded_reference(code, case, root, dir)),
                None => compare::run_reference_watched(code, &program(code), case, dir, &watch),
            },
        )
        .and_then(|rows| watch.check().map(|_| rows));
        if let Err(Error::Interrupted { signal, .. }) = &point {
            eprintln!(
                "interrupted by {}: the reference run was ended, nothing compared",
                gbpm::error::signal_name(*signal)
            );
        }
        rows.extend(point?);
    }
    report(&mut root, &rows, true)
}

fn integrators(quick: bool, out: &std::path::Path, g: &Global) -> gbpm::Result<()> {
    use gbpm::harness::study::{driver, plots, report};
    let command = format!(
        "gbpm integrators{} --out {}",
        if quick { " --quick" } else { "" },
        out.display()
    );
    let start = std::time::Instant::now();
    let study = driver::run_on(g.threads.unwrap_or(1), quick, |what| {
        if !g.quiet {
            eprintln!("[{:6.1} s] {what}", start.elapsed().as_secs_f64())
        }
    })?;
    report::write_all(&study, out, &command)?;
    plots::write_all(&study, out)?;
    print!("{}", report::summary_markdown(&study, &command));
    eprintln!(
        "wrote {} in {:.1} s",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The options every command takes.
struct Global {
    /// `--threads`.
    threads: Option<usize>,
    /// `--quiet`.
    quiet: bool,
}

/// Blocks of 4 MB and more are mapped from the OS and given back when freed. glibc's default
/// raises that threshold to the largest block freed so far (up to 32 MB); after the set-up
/// frees a large temporary, the state's growing arrays then come from its heap, and the copies
/// they leave behind stay resident (29 MB of a 1e6 fill's peak: docs/results.md).
fn give_large_blocks_back() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets an allocator parameter; it is called before any thread starts.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 4 << 20);
    }
}

fn main() -> ExitCode {
    let missing = gbpm::vector::missing_features();
    if !missing.is_empty() {
        eprintln!(
            "error: this gbpm was built for CPUs with {} and this one has not; build it for \
             any x86-64 CPU with RUSTFLAGS=\"-C target-cpu=x86-64\" cargo build --release",
            missing.join(", ")
        );
        return ExitCode::from(2);
    }
    give_large_blocks_back();
    let cli = Cli::parse();
    let g = Global {
        threads: cli.threads.map(usize::from),
        quiet: cli.quiet,
    };
    // The pools of `run` and `compare` (and of every command that asks) get `--threads`.
    if let Some(n) = g.threads {
        gbpm::parallel::set_threads(n);
    }
    let result = match cli.command {
        Command::Sandfill(a) => sandfill(a, &g),
        Command::Resume {
            dir,
            steps,
            checkpoint_every,
        } => resume(dir, steps, checkpoint_every, &g),
        Command::Run {
            case,
            vtk_every,
            replace,
            checkpoint_every,
            resume,
        } => match run_case(
            &case,
            compare::suite::Alone {
                vtk_every,
                replace,
                checkpoint_every,
                resume,
                quiet: g.quiet,
                ..Default::default()
            },
        ) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(1),
            Err(e) => Err(e),
        },
        Command::Deck { case, code } => (|| {
            let (cases, _, out) = case.load(&[], "")?;
            for c in cases.cases() {
                let c = &c?;
                let dir = if cases.len() == 1 {
                    out.clone()
                } else {
                    out.join(c.folder_name())
                };
                compare::write_deck(code, c, &dir)?;
                println!(
                    "wrote the {} deck of {} into {}",
                    code.name(),
                    c.name,
                    dir.display()
                );
            }
            Ok(())
        })(),
        Command::Compare {
            case,
            replace,
            code,
            integrator,
            search,
            seed,
            dt_scale,
            reference,
            timeout,
        } => match compare(
            &case,
            replace,
            &code,
            integrator,
            search,
            seed,
            dt_scale,
            reference.as_deref(),
            timeout,
        ) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::from(1),
            Err(e) => Err(e),
        },
        Command::Case {
            example,
            list,
            check,
        } => (|| {
            if example {
                print!("{}", gbpm::case::EXAMPLE);
            } else if list {
                for name in compare::suite::list() {
                    println!("{name}");
                }
            } else if let Some(name) = check {
                let path = compare::suite::find(&name)?;
                // One point at a time: a sweep of many points holds one case.
                for c in gbpm::case::load::sweep(&path, &[])?.cases() {
                    let c = c?;
                    println!(
                        "{}: {} spheres, {} walls, {} steps of {:e} s",
                        c.name,
                        c.particles.len(),
                        c.walls.len(),
                        c.steps,
                        c.dt
                    );
                }
            } else {
                return Err(Error::field(
                    "case",
                    "nothing to do: pass --example, --list or --check CASE",
                ));
            }
            Ok(())
        })(),
        Command::Integrators { quick, out } => integrators(quick, &out, &g),
        Command::Bench(a) => bench(a, g.threads, g.quiet),
        Command::Scenario { .. } => Err(Error::Removed {
            what: "`gbpm scenario`".into(),
            instead: format!(
                "a sand fill is a case file; the default is {} (`gbpm case --check \
                 sandfill-4060` checks it), and `gbpm sandfill --config CASE.toml` runs another",
                gbpm::case::shipped_dir()
                    .join("sandfill-4060.toml")
                    .display()
            ),
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if !matches!(e, Error::Interrupted { .. }) {
                eprintln!("error: {e}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}
