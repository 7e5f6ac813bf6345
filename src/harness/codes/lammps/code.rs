//! LAMMPS as a [`ReferenceCode`]: its program, deck and outputs.

use super::{DECK, DUMP, LOG, PAIRS};
use crate::case::Case;
use crate::harness::codes::{Code, OutputFiles, Outputs, ReferenceCode};
use crate::{Real, Result};
use std::path::Path;

/// LAMMPS 29Sep2021 (Debian's `lammps`, binary `lmp`), its `pair_style granular`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lammps;

const FILES: OutputFiles = OutputFiles {
    frames: DUMP,
    pairs: PAIRS,
    thermo: LOG,
};

impl ReferenceCode for Lammps {
    fn code(&self) -> Code {
        Code::Lammps
    }

    fn version(&self) -> &'static str {
        "29Sep2021"
    }

    fn version_banner(&self) -> (&'static str, &'static str) {
        (LOG, "LAMMPS (29 Sep 2021")
    }

    fn executable(&self) -> &'static str {
        "lmp"
    }

    fn deck(&self) -> &'static str {
        DECK
    }

    fn write_deck(&self, case: &Case, dir: &Path) -> Result<()> {
        super::write_deck(case, dir)
    }

    fn arguments(&self, _ranks: usize) -> Vec<String> {
        ["-in", DECK, "-log", LOG, "-screen", "none"]
            .map(String::from)
            .to_vec()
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
        super::files::read_outputs(case, dir, FILES, "LAMMPS")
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

    /// `gran/hooke/history`, LAMMPS's fastest style for the fill's law.
    fn for_speed(&self, case: &mut Case) {
        case.classic_lammps = true;
    }

    fn integrator(&self) -> &'static str {
        "fix nve/sphere (velocity Verlet)"
    }

    fn search(&self) -> &'static str {
        "bin + half Verlet list (gran/hooke/history)"
    }
}
