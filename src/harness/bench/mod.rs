//! `gbpm bench`: the chapter's figures 7.6-7.8 measured here. Every structure x size runs the
//! same sand fill (same bits, from the neighbour-search contract) in a process of its own, so
//! that its peak memory is its own; with `against`, LIGGGHTS, YADE or LAMMPS run the deck written for
//! the same scenario and N, in the same invocation, so that speeds compare as ratios taken
//! under the same load.

pub mod against;
pub mod cases;
#[cfg(feature = "cli")]
pub mod figures;
pub mod report;

use crate::harness::compare::Code;
use crate::io::summary::Summary;
use crate::io::trace::{self, TraceRow};
use crate::scenario::Scenario;
use crate::{Error, Real, Result, integrate, integrate::CorrectorSet, neighbour};
use std::path::PathBuf;
use std::process::Command;

pub use against::ReferenceRun;

/// What to benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Particle counts.
    pub sizes: Vec<usize>,
    /// Search structures (names of [`neighbour::NAMES`]).
    pub searches: Vec<String>,
    /// Integrator of every gbpm run.
    pub integrator: String,
    /// Steps of every run; the scenario's full fill (0.4 s) when `None`.
    pub steps: Option<u64>,
    /// Cap on the steps of the brute-force runs (O(N^2) a step), `None` for no cap.
    pub brute_force_steps: Option<u64>,
    /// Reference codes run on the same deck.
    pub against: Vec<Code>,
    /// Rayon threads of every gbpm run (the reference codes run one process, one thread).
    pub threads: usize,
    /// A speed sample every this many steps.
    pub trace_every: u64,
    /// Output directory.
    pub out: PathBuf,
    /// The `gbpm` executable that runs each sand fill.
    pub exe: PathBuf,
}

impl BenchOptions {
    /// Checks every option, naming the one that is wrong.
    pub fn validate(&self) -> Result<()> {
        if self.sizes.is_empty() {
            return Err(Error::field("--sizes", "at least one particle count"));
        }
        for &n in &self.sizes {
            scenario(n)
                .validate()
                .map_err(|e| Error::field("--sizes", format!("{n}: {e}")))?;
        }
        if self.searches.is_empty() {
            return Err(Error::field("--search", "at least one structure"));
        }
        for name in &self.searches {
            if !neighbour::NAMES.contains(&name.as_str()) {
                return Err(Error::UnknownName {
                    kind: "search",
                    name: name.clone(),
                    expected: format!("all, {}", neighbour::NAMES.join(", ")),
                });
            }
        }
        integrate::by_name(&self.integrator, CorrectorSet::default())?;
        for (field, value) in [
            ("--steps", self.steps),
            ("--brute-force-steps", self.brute_force_steps),
            ("--trace-every", Some(self.trace_every)),
            ("--threads", Some(self.threads as u64)),
        ] {
            if value == Some(0) {
                return Err(Error::field(field, "must be at least 1"));
            }
        }
        Ok(())
    }

    /// Steps of the runs of `n` particles with `search`.
    pub fn steps_for(&self, n: usize, search: &str) -> u64 {
        let steps = self.steps.unwrap_or_else(|| scenario(n).steps());
        match self.brute_force_steps {
            Some(cap) if search == "brute-force" => steps.min(cap),
            _ => steps,
        }
    }

    /// Directory of one run.
    pub fn run_dir(&self, code: &str, n: usize) -> PathBuf {
        self.out.join("runs").join(format!("{n}-{code}"))
    }
}

/// The default scenario with `n` particles: what every run of the bench simulates.
pub fn scenario(n: usize) -> Scenario {
    let mut s = Scenario::default();
    s.particles.count = n;
    s
}

/// One gbpm run: its summary (resolved scenario included) and its trace.
#[derive(Debug, Clone)]
pub struct GbpmRun {
    /// Particle count.
    pub particles: usize,
    /// Search structure.
    pub search: String,
    /// Where its files are.
    pub dir: PathBuf,
    /// Its `summary.json`.
    pub summary: Summary,
    /// Its `trace.csv`.
    pub trace: Vec<TraceRow>,
}

impl GbpmRun {
    /// Search time over the time of the whole step.
    pub fn search_share(&self) -> Real {
        let t = &self.summary.phase_times;
        t.search_s / t.total_s().max(1e-300)
    }

    /// The traced rows after the first (written before any step).
    pub fn stepped_trace(&self) -> &[TraceRow] {
        &self.trace[1.min(self.trace.len())..]
    }

    /// Mean false neighbours per traced step.
    pub fn mean_false_neighbours(&self) -> Real {
        let rows = self.stepped_trace();
        rows.iter()
            .map(|r| r.false_neighbours as Real)
            .sum::<Real>()
            / rows.len().max(1) as Real
    }

    /// Heap bytes of the search structure per particle, at the end of the run.
    pub fn search_bytes_per_particle(&self) -> Real {
        self.summary.search_bytes as Real / self.particles as Real
    }

    /// Particles per GB (1e9 bytes) of the process's peak resident set.
    pub fn particles_per_gb(&self) -> Real {
        self.particles as Real / (self.summary.peak_rss_bytes as Real / 1e9)
    }
}

/// Everything a bench produced.
#[derive(Debug, Clone)]
pub struct Bench {
    /// The options it ran with.
    pub options: BenchOptions,
    /// The command line that made it, for the report.
    pub command: String,
    /// gbpm runs, size-major in the order of the options.
    pub gbpm: Vec<GbpmRun>,
    /// Reference-code runs.
    pub references: Vec<ReferenceRun>,
}

impl Bench {
    /// The reference run of `code` at `n` particles.
    pub fn reference(&self, code: Code, n: usize) -> Option<&ReferenceRun> {
        self.references
            .iter()
            .find(|r| r.code == code && r.particles == n)
    }
}

/// Runs one sand fill in its own process and reads back what it wrote.
pub fn run_gbpm(opts: &BenchOptions, n: usize, search: &str) -> Result<GbpmRun> {
    let dir = opts.run_dir(search, n);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let log = dir.join("stdout.txt");
    let output = Command::new(&opts.exe)
        .arg("sandfill")
        .args(["--particles", &n.to_string()])
        .args(["--search", search])
        .args(["--integrator", &opts.integrator])
        .args(["--steps", &opts.steps_for(n, search).to_string()])
        .args(["--trace-every", &opts.trace_every.to_string()])
        // The bench owns its run directories: a second bench into them replaces its runs.
        .arg("--replace")
        .arg("--out")
        .arg(&dir)
        .env("RAYON_NUM_THREADS", opts.threads.to_string())
        .output()
        .map_err(|e| Error::io(&opts.exe, e))?;
    std::fs::write(&log, [&output.stdout[..], &output.stderr[..]].concat())
        .map_err(|e| Error::io(&log, e))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(Error::Format {
            path: log,
            reason: format!(
                "the {search} run of {n} particles exited with {}: {}",
                output.status,
                stderr.lines().last().unwrap_or("")
            ),
        });
    }
    Ok(GbpmRun {
        particles: n,
        search: search.into(),
        summary: Summary::read(&dir.join("summary.json"))?,
        trace: trace::read(&dir.join("trace.csv"))?,
        dir,
    })
}

/// Runs the whole bench: for every size, every structure, then every reference code.
/// `progress(done, total, what)` is told of each run before it starts.
pub fn run(
    options: &BenchOptions,
    command: &str,
    mut progress: impl FnMut(usize, usize, &str),
) -> Result<Bench> {
    options.validate()?;
    let mut bench = Bench {
        options: options.clone(),
        command: command.into(),
        gbpm: Vec::new(),
        references: Vec::new(),
    };
    let total = options.sizes.len() * (options.searches.len() + options.against.len());
    let mut done = 0;
    for &n in &options.sizes {
        for search in &options.searches {
            progress(done, total, &format!("gbpm {search}, {n} particles"));
            bench.gbpm.push(run_gbpm(options, n, search)?);
            done += 1;
        }
        for &code in &options.against {
            progress(done, total, &format!("{}, {n} particles", code.name()));
            bench.references.push(against::run(options, code, n)?);
            done += 1;
        }
    }
    progress(done, total, "report");
    report::write_all(&bench)?;
    #[cfg(feature = "cli")]
    figures::write_all(&bench)?;
    Ok(bench)
}
