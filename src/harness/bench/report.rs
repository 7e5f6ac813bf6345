//! The bench's numbers as files: one CSV per series (speed, false neighbours, memory), the
//! resolved parameters of every run, and the summary table as CSV and Markdown.

use super::Bench;
use crate::harness::compare::Code;
use crate::{Error, Real, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// The resolved parameters of one run (`runs.csv`).
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    /// gbpm, liggghts or yade.
    pub code: String,
    /// Particle count.
    pub particles: usize,
    /// Search structure (gbpm) or the code's own.
    pub search: String,
    /// Integrator.
    pub integrator: String,
    /// Steps run.
    pub steps: u64,
    /// Time step, s.
    pub dt_s: Real,
    /// Lattice jitter seed.
    pub seed: u64,
    /// Threads.
    pub threads: usize,
    /// The run's directory (deck, logs, summary.json with the whole scenario).
    pub dir: String,
}

/// One row of the summary table (`summary.csv`, `summary.md`).
#[derive(Debug, Clone, Serialize)]
pub struct SummaryRow {
    /// gbpm, liggghts or yade.
    pub code: String,
    /// Particle count.
    pub particles: usize,
    /// Search structure.
    pub search: String,
    /// Integrator (gbpm: the name given to `--integrator`).
    pub integrator: String,
    /// Threads (gbpm) or MPI ranks (LIGGGHTS, LAMMPS) or threads (YADE).
    pub threads: usize,
    /// Steps run.
    pub steps: u64,
    /// Wall nanoseconds per particle and step.
    pub ns_per_particle_step: Real,
    /// Search share of the step (gbpm: search phase; LIGGGHTS: Neigh over Loop time).
    pub search_share: Option<Real>,
    /// Mean false neighbours per traced step.
    pub false_neighbours: Option<Real>,
    /// Heap bytes of the search structure per particle, at the end.
    pub search_bytes_per_particle: Option<Real>,
    /// Particles per GB of peak resident set.
    pub particles_per_gb: Option<Real>,
    /// This run's ns per particle-step over LIGGGHTS's at the same N.
    pub time_over_liggghts: Option<Real>,
    /// This run's ns per particle-step over YADE's at the same N.
    pub time_over_yade: Option<Real>,
    /// This run's ns per particle-step over LAMMPS's at the same N.
    pub time_over_lammps: Option<Real>,
    /// The same configuration's time on one thread (one rank) over this run's: how much the
    /// threads gained.
    pub speedup: Option<Real>,
    /// Rounds the configuration ran (this row is its median one).
    pub rounds: usize,
    /// The spread of its rounds' ns per particle-step, slowest less fastest, over this row's;
    /// none for a single round.
    pub round_spread: Option<Real>,
}

/// The slowest less the fastest of `rounds`, over `ns`; none for fewer than two.
fn spread(rounds: &[Real], ns: Real) -> Option<Real> {
    let (lo, hi) = (rounds.iter()).fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), &t| {
        (lo.min(t), hi.max(t))
    });
    (rounds.len() > 1).then(|| (hi - lo) / ns)
}

/// `ns` over `code`'s ns per particle-step at `n` particles on `ranks` ranks.
fn ratio(b: &Bench, code: Code, n: usize, ranks: usize, ns: Real) -> Option<Real> {
    b.reference(code, n, ranks)
        .map(|r| ns / r.ns_per_particle_step())
}

/// The summary table: gbpm's structures then the reference codes, size by size.
pub fn summary_rows(b: &Bench) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    for &n in &b.options.sizes {
        for g in b.gbpm.iter().filter(|g| g.particles == n) {
            let ns = g.ns_per_particle_step();
            let t = g.threads;
            let one = b.one_thread(g);
            rows.push(SummaryRow {
                code: "gbpm".into(),
                particles: n,
                search: g.search.name().into(),
                integrator: g.integrator.name().into(),
                threads: t,
                steps: g.summary.steps,
                ns_per_particle_step: ns,
                search_share: Some(g.search_share()),
                false_neighbours: Some(g.mean_false_neighbours()),
                search_bytes_per_particle: Some(g.search_bytes_per_particle()),
                particles_per_gb: Some(g.particles_per_gb()),
                time_over_liggghts: ratio(b, Code::Liggghts, n, t, ns),
                time_over_yade: ratio(b, Code::Yade, n, t, ns),
                time_over_lammps: ratio(b, Code::Lammps, n, t, ns),
                speedup: one.and_then(|o| Some(o.summary.ns_per_particle_step? / ns)),
                rounds: g.rounds.len(),
                round_spread: spread(&g.rounds, ns),
            });
        }
        for r in b.references.iter().filter(|r| r.particles == n) {
            let ns = r.ns_per_particle_step();
            let t = r.ranks;
            let one = b.reference(r.code, n, 1);
            let neigh = r.time_split.iter().find(|(k, _)| k == "Neigh");
            rows.push(SummaryRow {
                code: r.code.name().into(),
                particles: n,
                search: r.code.reference().search().into(),
                integrator: r.code.reference().integrator().into(),
                threads: t,
                steps: r.steps,
                ns_per_particle_step: ns,
                search_share: neigh.map(|(_, s)| s / r.wall_time_s),
                false_neighbours: None,
                search_bytes_per_particle: None,
                particles_per_gb: None,
                time_over_liggghts: ratio(b, Code::Liggghts, n, t, ns),
                time_over_yade: ratio(b, Code::Yade, n, t, ns),
                time_over_lammps: ratio(b, Code::Lammps, n, t, ns),
                speedup: one.map(|o| o.ns_per_particle_step() / ns),
                rounds: r.rounds.len(),
                round_spread: spread(&r.rounds, ns),
            });
        }
    }
    rows
}

/// The resolved parameters of every reported run (of several rounds, the median one).
pub(crate) fn run_rows(b: &Bench) -> Vec<RunRow> {
    let mut rows: Vec<RunRow> = b
        .gbpm
        .iter()
        .map(|g| RunRow {
            code: "gbpm".into(),
            particles: g.particles,
            search: g.search.name().into(),
            integrator: g.summary.integrator.clone(),
            steps: g.summary.steps,
            dt_s: g.summary.dt_s,
            seed: g.summary.scenario.as_ref().map_or(0, |s| s.fill.seed),
            threads: g.threads,
            dir: g.dir.display().to_string(),
        })
        .collect();
    rows.extend(b.references.iter().map(|r| {
        let s = super::scenario(r.particles);
        RunRow {
            code: r.code.name().into(),
            particles: r.particles,
            search: String::new(),
            integrator: r.code.reference().integrator().into(),
            steps: r.steps,
            dt_s: s.time.dt,
            seed: s.fill.seed,
            threads: r.ranks,
            dir: r.dir.display().to_string(),
        }
    }));
    rows
}

#[derive(Serialize)]
struct SpeedRow<'a> {
    code: &'a str,
    particles: usize,
    search: &'a str,
    integrator: &'a str,
    threads: usize,
    step: u64,
    time_s: Real,
    steps_per_s: Real,
}

#[derive(Serialize)]
struct NeighbourRow<'a> {
    particles: usize,
    search: &'a str,
    integrator: &'a str,
    threads: usize,
    step: u64,
    time_s: Real,
    candidates: usize,
    false_neighbours: usize,
    contacts: usize,
}

#[derive(Serialize)]
struct MemoryRow<'a> {
    particles: usize,
    search: &'a str,
    integrator: &'a str,
    threads: usize,
    step: u64,
    time_s: Real,
    search_bytes: usize,
    rss_bytes: u64,
}

fn write_csv<T: Serialize>(path: &Path, rows: impl IntoIterator<Item = T>) -> Result<()> {
    let bad = |e: csv::Error| Error::Format {
        path: path.into(),
        reason: e.to_string(),
    };
    let mut w = csv::Writer::from_path(path).map_err(bad)?;
    for r in rows {
        w.serialize(r).map_err(bad)?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

/// Writes `runs.csv`, `speed.csv`, `false_neighbours.csv`, `memory.csv`, `summary.csv` and
/// `summary.md` into the bench's output directory.
pub fn write_all(b: &Bench) -> Result<()> {
    let out = &b.options.out;
    write_csv(&out.join("runs.csv"), run_rows(b))?;
    let speed = b.gbpm.iter().flat_map(|g| {
        g.stepped_trace().iter().map(|t| SpeedRow {
            code: "gbpm",
            particles: g.particles,
            search: g.search.name(),
            integrator: g.integrator.name(),
            threads: g.threads,
            step: t.step,
            time_s: t.time_s,
            steps_per_s: t.steps_per_s,
        })
    });
    let means = b.references.iter().map(|r| SpeedRow {
        code: r.code.name(),
        particles: r.particles,
        search: "",
        integrator: r.code.reference().integrator(),
        threads: r.ranks,
        step: r.steps,
        time_s: r.steps as Real * super::scenario(r.particles).time.dt,
        steps_per_s: r.steps_per_s(),
    });
    write_csv(&out.join("speed.csv"), speed.chain(means))?;
    write_csv(
        &out.join("false_neighbours.csv"),
        b.gbpm.iter().flat_map(|g| {
            g.stepped_trace().iter().map(|t| NeighbourRow {
                particles: g.particles,
                search: g.search.name(),
                integrator: g.integrator.name(),
                threads: g.threads,
                step: t.step,
                time_s: t.time_s,
                candidates: t.candidates,
                false_neighbours: t.false_neighbours,
                contacts: t.contacts,
            })
        }),
    )?;
    write_csv(
        &out.join("memory.csv"),
        b.gbpm.iter().flat_map(|g| {
            g.trace.iter().map(|t| MemoryRow {
                particles: g.particles,
                search: g.search.name(),
                integrator: g.integrator.name(),
                threads: g.threads,
                step: t.step,
                time_s: t.time_s,
                search_bytes: t.search_bytes,
                rss_bytes: t.rss_bytes,
            })
        }),
    )?;
    let rows = summary_rows(b);
    write_csv(&out.join("summary.csv"), rows.iter())?;
    let md = out.join("summary.md");
    std::fs::write(&md, markdown(b, &rows)).map_err(|e| Error::io(&md, e))
}

/// The machine, in one line, from /proc.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("model name"))
                .map(|m| m.trim_start_matches([' ', '\t', ':']).to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let mem_gib = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|v| v.split_whitespace().next()?.parse::<f64>().ok())
        })
        .map_or(0.0, |kib| kib / 1024.0 / 1024.0);
    format!("{cores} cores ({cpu}), {mem_gib:.0} GiB")
}

fn cell(v: Option<Real>, f: impl Fn(Real) -> String) -> String {
    v.map_or_else(|| "-".into(), f)
}

/// The summary as a Markdown table, headed by the command and the machine.
pub fn markdown(b: &Bench, rows: &[SummaryRow]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Command: `{}`  ", b.command);
    let _ = writeln!(s, "Machine: {}  ", machine());
    s.push_str(
        "Threads: gbpm's rayon threads; LIGGGHTS and LAMMPS: MPI ranks (`processors T 1 1`); \
         YADE: OpenMP threads. Each time ratio is against the reference code at the same N and \
         T; speed-up: the same configuration's time at T = 1 over its time at T.",
    );
    if b.options.rounds > 1 {
        let _ = write!(
            s,
            " Every run ran {} times, one round after another; each row is its median round, \
             and its spread the slowest round less the fastest, over the median.",
            b.options.rounds
        );
    }
    s.push_str("\n\n");
    s.push_str(
        "| N | code | search | integrator | T | steps | ns / particle-step | search share | false neighbours / step | search B / particle | particles / GB peak RSS | time / LIGGGHTS | time / YADE | time / LAMMPS | speed-up | spread of rounds |\n",
    );
    s.push_str("|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {:.0} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.particles,
            r.code,
            r.search,
            r.integrator,
            r.threads,
            r.steps,
            r.ns_per_particle_step,
            cell(r.search_share, |v| format!("{:.0} %", 100.0 * v)),
            cell(r.false_neighbours, |v| format!("{v:.0}")),
            cell(r.search_bytes_per_particle, |v| format!("{v:.0}")),
            cell(r.particles_per_gb, |v| format!("{:.2e}", v)),
            cell(r.time_over_liggghts, |v| format!("{v:.2}")),
            cell(r.time_over_yade, |v| format!("{v:.3}")),
            cell(r.time_over_lammps, |v| format!("{v:.2}")),
            cell(r.speedup, |v| format!("{v:.2}")),
            cell(r.round_spread, |v| format!("{:.0} %", 100.0 * v)),
        );
    }
    s
}
