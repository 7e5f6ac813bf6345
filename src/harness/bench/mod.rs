//! `gbpm bench`: the chapter's figures 7.6-7.8 measured here. Every size x structure x
//! integrator x thread count runs the same sand fill (same bits, from the neighbour-search
//! contract) in a process of its own, so that its peak memory is its own; with `against`,
//! LIGGGHTS, YADE or LAMMPS run the deck written for the same scenario and N, on as many MPI
//! ranks (YADE: threads) as each thread count, in the same invocation, so that speeds compare
//! as ratios taken under the same load.

pub mod against;
pub mod cases;
#[cfg(feature = "cli")]
pub mod figures;
pub mod report;

use crate::harness::compare::Code;
use crate::integrate::IntegratorKind;
use crate::io::summary::Summary;
use crate::io::trace::{self, TraceRow};
use crate::neighbour::SearchKind;
use crate::scenario::Scenario;
use crate::{Error, Real, Result};
use std::path::PathBuf;
use std::process::Command;

pub use against::ReferenceRun;

/// What to benchmark.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Particle counts.
    pub sizes: Vec<usize>,
    /// Search structures.
    pub searches: Vec<SearchKind>,
    /// Integrators of the gbpm runs (each structure runs with each).
    pub integrators: Vec<IntegratorKind>,
    /// Steps of every run; the scenario's full fill (0.4 s) when `None`.
    pub steps: Option<u64>,
    /// Cap on the steps of the brute-force runs (O(N^2) a step), `None` for no cap.
    pub brute_force_steps: Option<u64>,
    /// Reference codes run on the same deck.
    pub against: Vec<Code>,
    /// Thread counts: each gbpm configuration runs with each as its rayon threads, and each
    /// reference code on as many MPI ranks (YADE: OpenMP threads).
    pub threads: Vec<usize>,
    /// A speed sample every this many steps.
    pub trace_every: u64,
    /// Rounds: every run of the bench, gbpm's and the reference codes', this many times, one
    /// round after another; each configuration reports its median round. On a noisy machine
    /// a single run can catch a slow spell that the run it is compared with did not.
    pub rounds: usize,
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
        if self.integrators.is_empty() {
            return Err(Error::field("--integrator", "at least one integrator"));
        }
        if self.threads.is_empty() {
            return Err(Error::field("--threads", "at least one thread count"));
        }
        let threads = self.threads.iter().map(|&t| Some(t as u64));
        let others = [
            ("--steps", self.steps),
            ("--brute-force-steps", self.brute_force_steps),
            ("--trace-every", Some(self.trace_every)),
            ("--rounds", Some(self.rounds as u64)),
        ];
        for (field, value) in others.into_iter().chain(threads.map(|t| ("--threads", t))) {
            if value == Some(0) {
                return Err(Error::field(field, "must be at least 1"));
            }
        }
        Ok(())
    }

    /// Steps of the runs of `n` particles with `search`.
    pub fn steps_for(&self, n: usize, search: SearchKind) -> u64 {
        let steps = self.steps.unwrap_or_else(|| scenario(n).steps());
        match self.brute_force_steps {
            Some(cap) if search == SearchKind::BruteForce => steps.min(cap),
            _ => steps,
        }
    }

    /// Directory of one gbpm run: `runs/N-SEARCH`, with `-INTEGRATOR` when the bench runs
    /// several, `-Tt` when it runs several thread counts and `-roundK` from the second round.
    pub fn gbpm_dir(&self, c: Config, round: usize) -> PathBuf {
        let mut name = format!("{}-{}", c.particles, c.search);
        if self.integrators.len() > 1 {
            name = format!("{name}-{}", c.integrator);
        }
        if self.threads.len() > 1 {
            name = format!("{name}-{}t", c.threads);
        }
        self.out.join("runs").join(in_round(name, round))
    }

    /// Directory of one reference run: `runs/N-CODE`, with `-Rr` when the bench runs several
    /// thread counts (R ranks) and `-roundK` from the second round.
    pub fn reference_dir(&self, n: usize, code: Code, ranks: usize, round: usize) -> PathBuf {
        let name = match self.threads.len() > 1 {
            true => format!("{n}-{}-{ranks}r", code.name()),
            false => format!("{n}-{}", code.name()),
        };
        self.out.join("runs").join(in_round(name, round))
    }
}

/// A run directory's name in round `round` (counted from 1): the first round's is the plain
/// name, so that a bench of one round writes what it always did.
fn in_round(name: String, round: usize) -> String {
    match round {
        0 | 1 => name,
        k => format!("{name}-round{k}"),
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
    pub search: SearchKind,
    /// Integrator (the one given to `--integrator`).
    pub integrator: IntegratorKind,
    /// Rayon threads.
    pub threads: usize,
    /// Where its files are.
    pub dir: PathBuf,
    /// Its `summary.json`.
    pub summary: Summary,
    /// Its `trace.csv`.
    pub trace: Vec<TraceRow>,
    /// Nanoseconds per particle-step of every round of its configuration, in round order
    /// (this run is the median one); set by [`run`].
    pub rounds: Vec<Real>,
}

impl GbpmRun {
    /// Wall nanoseconds per particle and step (NaN if the run did not report it).
    pub fn ns_per_particle_step(&self) -> Real {
        self.summary.ns_per_particle_step.unwrap_or(Real::NAN)
    }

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
    /// The reference run of `code` at `n` particles on `ranks` ranks.
    pub fn reference(&self, code: Code, n: usize, ranks: usize) -> Option<&ReferenceRun> {
        (self.references.iter()).find(|r| r.code == code && r.particles == n && r.ranks == ranks)
    }

    /// The name of `g`'s configuration in figures: its structure, then its integrator and
    /// threads when the bench ran several.
    pub fn label(&self, g: &GbpmRun) -> String {
        let mut label = g.search.name().to_string();
        if self.options.integrators.len() > 1 {
            label = format!("{label} {}", g.integrator);
        }
        if self.options.threads.len() > 1 {
            label = format!("{label} {}t", g.threads);
        }
        label
    }

    /// The name of a reference run in figures: the code's, with its ranks when the bench
    /// ran several thread counts.
    pub fn reference_label(&self, r: &ReferenceRun) -> String {
        match self.options.threads.len() > 1 {
            true => format!("{} {}r", r.code.name(), r.ranks),
            false => r.code.name().into(),
        }
    }

    /// The gbpm run of the configuration of `g` on one thread, when the bench ran it.
    pub fn one_thread(&self, g: &GbpmRun) -> Option<&GbpmRun> {
        self.gbpm.iter().find(|o| {
            (o.particles, o.search, o.integrator, o.threads)
                == (g.particles, g.search, g.integrator, 1)
        })
    }
}

/// The median round of each configuration, from `rounds` runs of every configuration in
/// the same order; `set` gives it the times of all its rounds.
fn medians<T>(
    rounds: Vec<Vec<T>>,
    ns: impl Fn(&T) -> Real,
    set: impl Fn(&mut T, Vec<Real>),
) -> Vec<T> {
    let configurations = rounds.first().map_or(0, Vec::len);
    let mut runs: Vec<Vec<T>> = (0..configurations).map(|_| Vec::new()).collect();
    for round in rounds {
        for (k, run) in round.into_iter().enumerate() {
            runs[k].push(run);
        }
    }
    runs.into_iter()
        .map(|of_one| {
            let (mut run, times) = median_round(of_one, &ns);
            set(&mut run, times);
            run
        })
        .collect()
}

/// One gbpm configuration of the bench.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Particle count.
    pub particles: usize,
    /// Search structure.
    pub search: SearchKind,
    /// Integrator.
    pub integrator: IntegratorKind,
    /// Rayon threads.
    pub threads: usize,
}

/// Runs one sand fill in its own process, in round `round` (from 1), and reads back what it
/// wrote.
pub fn run_gbpm(opts: &BenchOptions, c: Config, round: usize) -> Result<GbpmRun> {
    let Config {
        particles: n,
        search,
        integrator,
        threads,
    } = c;
    let dir = opts.gbpm_dir(c, round);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let log = dir.join("stdout.txt");
    let output = Command::new(&opts.exe)
        .arg("sandfill")
        .args(["--particles", &n.to_string()])
        .args(["--search", search.name()])
        .args(["--integrator", integrator.name()])
        .args(["--steps", &opts.steps_for(n, search).to_string()])
        .args(["--trace-every", &opts.trace_every.to_string()])
        // The bench owns its run directories: a second bench into them replaces its runs.
        .arg("--replace")
        .arg("--out")
        .arg(&dir)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .map_err(|e| Error::io(&opts.exe, e))?;
    std::fs::write(&log, [&output.stdout[..], &output.stderr[..]].concat())
        .map_err(|e| Error::io(&log, e))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(Error::Format {
            path: log,
            reason: format!(
                "the {search} {integrator} run of {n} particles on {threads} threads exited \
                 with {}: {}",
                output.status,
                stderr.lines().last().unwrap_or("")
            ),
        });
    }
    let summary = Summary::read(&dir.join("summary.json"))?;
    Ok(GbpmRun {
        particles: n,
        search,
        integrator,
        threads,
        rounds: Vec::new(),
        summary,
        trace: trace::read(&dir.join("trace.csv"))?,
        dir,
    })
}

/// Of the runs of one configuration, one a round, the median one (of an even count, the
/// faster of the middle two) by `ns`, and every round's `ns` in round order.
fn median_round<T>(runs: Vec<T>, ns: impl Fn(&T) -> Real) -> (T, Vec<Real>) {
    let times: Vec<Real> = runs.iter().map(ns).collect();
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
    let median = order[(runs.len() - 1) / 2];
    let run = runs.into_iter().nth(median).expect("a run a round");
    (run, times)
}

/// Runs the whole bench: for every size and thread count, every structure with every
/// integrator, then every reference code on as many ranks; all of it once a round, and each
/// configuration reported by its median round.
/// `progress(done, total, what)` is told of each run before it starts.
pub fn run(
    options: &BenchOptions,
    command: &str,
    mut progress: impl FnMut(usize, usize, &str),
) -> Result<Bench> {
    options.validate()?;
    let o = options;
    let per_size = o.searches.len() * o.integrators.len() + o.against.len();
    let total = o.rounds * o.sizes.len() * o.threads.len() * per_size;
    let mut done = 0;
    // Every round runs the configurations in the same order: run k of each is the same one.
    let (mut gbpm, mut references) = (Vec::new(), Vec::new());
    for round in 1..=o.rounds {
        let of = match o.rounds {
            1 => String::new(),
            k => format!(", round {round} of {k}"),
        };
        let (mut g, mut r) = (Vec::new(), Vec::new());
        for &n in &o.sizes {
            for &threads in &o.threads {
                for &search in &o.searches {
                    for &integrator in &o.integrators {
                        let what =
                            format!("gbpm {search} {integrator}, {n} particles, {threads}t{of}");
                        progress(done, total, &what);
                        let config = Config {
                            particles: n,
                            search,
                            integrator,
                            threads,
                        };
                        g.push(run_gbpm(o, config, round)?);
                        done += 1;
                    }
                }
                for &code in &o.against {
                    let what = format!("{}, {n} particles, {threads} ranks{of}", code.name());
                    progress(done, total, &what);
                    r.push(against::run(o, code, n, threads, round)?);
                    done += 1;
                }
            }
        }
        gbpm.push(g);
        references.push(r);
    }
    let bench = Bench {
        options: options.clone(),
        command: command.into(),
        gbpm: medians(gbpm, GbpmRun::ns_per_particle_step, |g, rounds| {
            g.rounds = rounds
        }),
        references: medians(
            references,
            ReferenceRun::ns_per_particle_step,
            |r, rounds| r.rounds = rounds,
        ),
    };
    progress(done, total, "report");
    report::write_all(&bench)?;
    #[cfg(feature = "cli")]
    figures::write_all(&bench)?;
    Ok(bench)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The median round of an odd count, the faster middle one of an even count, and every
    /// round's time in round order; configurations matched by their place in each round.
    #[test]
    fn each_configuration_reports_its_median_round() {
        let ns = |r: &(char, Real)| r.1;
        assert_eq!(
            median_round(vec![('a', 3.0), ('b', 1.0), ('c', 2.0)], ns),
            (('c', 2.0), vec![3.0, 1.0, 2.0])
        );
        assert_eq!(
            median_round(vec![('a', 2.0), ('b', 3.0), ('c', 1.0)], ns).0,
            ('a', 2.0)
        );
        assert_eq!(
            median_round(vec![('a', 3.0), ('b', 2.0), ('c', 1.0)], ns).0,
            ('b', 2.0)
        );
        assert_eq!(
            median_round(vec![('a', 4.0), ('b', 2.0), ('c', 3.0), ('d', 1.0)], ns).0,
            ('b', 2.0)
        );
        assert_eq!(median_round(vec![('a', 5.0)], ns).0, ('a', 5.0));
        // Two configurations, x and y, over three rounds, their medians in different rounds.
        let rounds = vec![
            vec![(('x', 9.0), vec![]), (('y', 2.0), vec![])],
            vec![(('x', 7.0), vec![]), (('y', 3.0), vec![])],
            vec![(('x', 8.0), vec![]), (('y', 1.0), vec![])],
        ];
        let got = medians(
            rounds,
            |r: &((char, Real), Vec<Real>)| r.0.1,
            |r, t| r.1 = t,
        );
        assert_eq!(
            got,
            vec![
                (('x', 8.0), vec![9.0, 7.0, 8.0]),
                (('y', 2.0), vec![2.0, 3.0, 1.0])
            ]
        );
    }
}
