//! LIGGGHTS as a [`ReferenceCode`]: its program, deck and outputs.

use super::{DECK, DUMP, LOG, PAIRS};
use crate::case::Case;
use crate::harness::codes::{Code, OutputFiles, Outputs, ReferenceCode, lammps};
use crate::{Real, Result};
use std::path::Path;

/// LIGGGHTS 3.8 (Debian's `liggghts`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Liggghts;

const FILES: OutputFiles = OutputFiles {
    frames: DUMP,
    pairs: PAIRS,
    thermo: LOG,
};

impl ReferenceCode for Liggghts {
    fn code(&self) -> Code {
        Code::Liggghts
    }

    fn version(&self) -> &'static str {
        "3.8"
    }

    fn version_banner(&self) -> (&'static str, &'static str) {
        (LOG, "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8")
    }

    fn executable(&self) -> &'static str {
        "liggghts"
    }

    fn deck(&self) -> &'static str {
        DECK
    }

    fn write_deck(&self, case: &Case, dir: &Path) -> Result<()> {
        super::write_deck(case, dir)
    }

    fn arguments(&self, _ranks: usize) -> Vec<String> {
        ["-in", DECK, "-log", LOG].map(String::from).to_vec()
    }

    fn runs_under_mpi(&self) -> bool {
        true
    }

    fn outputs(&self) -> &'static [&'static str] {
        &[DUMP, PAIRS, LOG]
    }

    fn output_files(&self) -> OutputFiles {
        FILES
    }

    fn read_outputs(&self, case: &Case, dir: &Path) -> Result<Outputs> {
        lammps::files::read_outputs(case, dir, FILES, "LIGGGHTS")
    }

    fn first_id(&self) -> usize {
        1
    }

    fn thermo_at_last_step(&self) -> bool {
        true
    }

    fn time_split(&self, dir: &Path) -> Result<Vec<(String, Real)>> {
        super::read_time_split(&dir.join(LOG))
    }

    fn integrator(&self) -> &'static str {
        "fix nve/sphere (velocity Verlet)"
    }

    fn search(&self) -> &'static str {
        "bin + Verlet list"
    }
}
