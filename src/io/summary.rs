//! `summary.json`: what a run was and the run's headline numbers, one type for every run (a
//! `gbpm sandfill` fill, a `gbpm run` case point), written by [`crate::run::summarize`] and
//! read back typed (the bench, a resumed case, `gbpm resume`).

use crate::flow::FlowCounts;
use crate::scenario::Scenario;
use crate::simulation::PhaseTimes;
use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a run did and what came out of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// gbpm version.
    pub gbpm_version: String,
    /// `completed`, `interrupted` (by SIGINT or SIGTERM after step `steps`; a checkpoint was
    /// written), or `stopped: ` and the error that stopped the run (a case point: also
    /// `completed, but its closed forms failed: ` and why).
    pub status: String,
    /// A sand fill's scenario, as resolved (case file and command line); none for a case point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<Scenario>,
    /// A case point's name (`NAME/p=v`); none for a sand fill.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<String>,
    /// The case file it came from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<PathBuf>,
    /// CRC-32 of what the case was loaded from (file text, `--set`): a resumed point must
    /// come from the same.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case_identity_crc32: Option<u32>,
    /// The swept parameters' values at this point.
    #[serde(default)]
    pub point: Vec<(String, Real)>,
    /// The integrator, described.
    pub integrator: String,
    /// The neighbour search.
    pub search: String,
    /// Number of particles at the end.
    pub particles: usize,
    /// Steps done (the step reached).
    pub steps: u64,
    /// The step of the checkpoint the run was resumed from, if it was.
    #[serde(default)]
    pub resumed_from_step: Option<u64>,
    /// Time step, s.
    #[serde(default)]
    pub dt_s: Real,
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
    #[serde(default)]
    pub phase_times: PhaseTimes,
    /// Spheres inserted, missed and discharged, and the discharged mass.
    #[serde(default)]
    pub flow: FlowCounts,
    /// True when the final kinetic energy is at most [`crate::run::SETTLED_FRACTION_OF_PEAK`]
    /// of the peak: only then are the bed statistics below those of a bed at rest.
    #[serde(default)]
    pub settled: bool,
    /// Bed height (twice the mean centre height), m.
    #[serde(default)]
    pub bed_height_m: Real,
    /// Packing fraction in the core region of the box (its width the domain's x extent, as
    /// the comparisons read it); 0 when the bed has no core.
    #[serde(default)]
    pub packing_fraction: Real,
    /// Mean coordination number 2 C / N.
    #[serde(default)]
    pub mean_coordination: Real,
    /// Final translational kinetic energy, J.
    pub final_kinetic_energy_j: Real,
    /// Peak translational kinetic energy over the traced rows, J.
    pub peak_kinetic_energy_j: Real,
    /// The shortest contact time among the pairs that meet, s.
    #[serde(default)]
    pub shortest_contact_time_s: Real,
    /// How it was estimated.
    #[serde(default)]
    pub shortest_contact_time_estimate: String,
    /// The largest admissible dt, s: `dt_bound_fraction_of_contact_time` of the contact time.
    #[serde(default)]
    pub dt_bound_s: Real,
    /// The dt bound as a fraction of the contact time.
    #[serde(default)]
    pub dt_bound_fraction_of_contact_time: Real,
    /// True when the case raised the bound above its default.
    #[serde(default)]
    pub dt_bound_raised_by_the_case: bool,
    /// The closed-form comparisons of a case point.
    #[serde(default)]
    pub closed_form: Vec<ClosedForm>,
    /// Heap bytes of the search structure at the end.
    #[serde(default)]
    pub search_bytes: usize,
    /// Heap bytes of the whole simulation state at the end.
    #[serde(default)]
    pub state_bytes: usize,
    /// Peak resident set size of the process, bytes.
    #[serde(default)]
    pub peak_rss_bytes: u64,
}

/// One closed-form comparison of a case point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedForm {
    /// What is compared.
    pub metric: String,
    /// gbpm's value.
    pub gbpm: Real,
    /// The closed form's value.
    pub closed_form: Real,
    /// The relative error.
    pub rel_error: Real,
    /// The largest admissible relative error; none for a row that is reported only.
    pub tolerance: Option<Real>,
    /// True when it passes.
    pub pass: bool,
}

impl Summary {
    /// Writes the summary as pretty JSON.
    pub fn write(&self, path: &Path) -> Result<()> {
        super::write_atomic(path, self.to_json().as_bytes())
    }

    /// The summary as pretty JSON, with a final newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary always serialises") + "\n"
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
