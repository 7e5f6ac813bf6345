//! `summary.json`: the resolved scenario and the run's headline numbers.

use crate::scenario::Scenario;
use crate::simulation::PhaseTimes;
use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What a run did and what came out of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// gbpm version.
    pub gbpm_version: String,
    /// `completed`, `interrupted` (by SIGINT or SIGTERM after step `steps`; a checkpoint was
    /// written), or `stopped: ` and the error that stopped the run.
    pub status: String,
    /// The scenario, as resolved (file, defaults and command line).
    pub scenario: Scenario,
    /// The integrator, described.
    pub integrator: String,
    /// The neighbour search.
    pub search: String,
    /// Number of particles.
    pub particles: usize,
    /// Steps done (the step reached).
    pub steps: u64,
    /// The step of the checkpoint the run was resumed from, if it was.
    #[serde(default)]
    pub resumed_from_step: Option<u64>,
    /// Simulated time reached, s.
    pub simulated_time_s: Real,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: Real,
    /// Wall nanoseconds per particle and step of this process's steps (none when it took
    /// none).
    pub ns_per_particle_step: Option<Real>,
    /// Threads of the run's pool.
    pub threads: usize,
    /// Wall time per phase of the step, s (their sum is the loop's time less tracing and
    /// output).
    pub phase_times: PhaseTimes,
    /// True when the final kinetic energy is at most [`crate::run::SETTLED_FRACTION_OF_PEAK`]
    /// of the peak: only then are the bed statistics below those of a bed at rest.
    pub settled: bool,
    /// Bed height (twice the mean centre height), m.
    pub bed_height_m: Real,
    /// Packing fraction in the core region.
    pub packing_fraction: Real,
    /// Mean coordination number 2 C / N.
    pub mean_coordination: Real,
    /// Final translational kinetic energy, J.
    pub final_kinetic_energy_j: Real,
    /// Peak translational kinetic energy over the traced rows, J.
    pub peak_kinetic_energy_j: Real,
    /// Heap bytes of the search structure at the end.
    pub search_bytes: usize,
    /// Heap bytes of the whole simulation state at the end.
    pub state_bytes: usize,
    /// Peak resident set size of the process, bytes.
    pub peak_rss_bytes: u64,
}

impl Summary {
    /// Writes the summary as pretty JSON.
    pub fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).expect("a summary always serialises");
        super::write_atomic(path, (text + "\n").as_bytes())
    }

    /// Reads a summary.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::Format {
            path: path.into(),
            reason: e.to_string(),
        })
    }
}
