//! The reference codes in the bench: LIGGGHTS, YADE or LAMMPS run the deck gbpm writes for the
//! same sand fill (same initial state to the last bit, same steps), on as many MPI ranks
//! (YADE: OpenMP threads) as the gbpm runs beside it have threads.

use super::BenchOptions;
use crate::case::Case;
use crate::harness::compare::{self, Code};
use crate::{Real, Result};
use std::path::PathBuf;

/// One reference-code run and its timing.
#[derive(Debug, Clone)]
pub struct ReferenceRun {
    /// Which code.
    pub code: Code,
    /// Particle count.
    pub particles: usize,
    /// MPI ranks (LIGGGHTS, LAMMPS: `processors R 1 1`) or threads (YADE: `-jR`).
    pub ranks: usize,
    /// Steps run.
    pub steps: u64,
    /// Wall time of the stepping loop (LIGGGHTS's and LAMMPS's `Loop time`, YADE's `O.run`), s.
    pub wall_time_s: Real,
    /// The code's own split of the loop time (LIGGGHTS's and LAMMPS's Pair, Neigh, Comm, ...), s.
    pub time_split: Vec<(String, Real)>,
    /// (step, wall seconds since the run's start) of every thermo row.
    pub clock: Vec<(u64, Real)>,
    /// Where its deck and logs are.
    pub dir: PathBuf,
    /// Nanoseconds per particle-step of every round of its configuration, in round order
    /// (this run is the median one); set by [`super::run`].
    pub rounds: Vec<Real>,
}

impl ReferenceRun {
    /// Wall nanoseconds per particle and step.
    pub fn ns_per_particle_step(&self) -> Real {
        self.wall_time_s * 1e9 / (self.particles as Real * self.steps as Real)
    }

    /// Mean steps per wall second.
    pub fn steps_per_s(&self) -> Real {
        self.steps as Real / self.wall_time_s
    }

    /// Steps per wall second between successive thermo rows, at the later row's step.
    pub fn steps_per_s_over_steps(&self) -> Vec<(u64, Real)> {
        (self.clock.windows(2))
            .filter(|w| w[1].1 > w[0].1)
            .map(|w| (w[1].0, (w[1].0 - w[0].0) as Real / (w[1].1 - w[0].1)))
            .collect()
    }
}

/// Writes the deck of the bench's sand fill of `n` particles and runs `code` on it, on
/// `ranks` ranks, in round `round` (from 1).
pub fn run(
    opts: &BenchOptions,
    code: Code,
    n: usize,
    ranks: usize,
    round: usize,
) -> Result<ReferenceRun> {
    let s = super::scenario(n);
    let mut case = Case::from_scenario(&s)?;
    case.steps = opts.steps.unwrap_or(case.steps);
    case.dump_every = opts.trace_every;
    case.clock = true;
    case.ranks = ranks;
    // LAMMPS's fastest style for the fill's law, the yardstick of gbpm's speed.
    code.reference().for_speed(&mut case);
    let dir = opts.reference_dir(n, code, ranks, round);
    let outputs = compare::run_reference(code, &case, &dir)?;
    let time_split = code.reference().time_split(&dir)?;
    Ok(ReferenceRun {
        code,
        particles: n,
        ranks,
        steps: case.steps,
        wall_time_s: outputs.wall_time_s,
        time_split,
        clock: (outputs.thermo.iter())
            .filter_map(|t| Some((t.step, t.wall_clock_s?)))
            .collect(),
        dir,
        rounds: Vec::new(),
    })
}
