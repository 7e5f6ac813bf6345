//! YADE as a [`ReferenceCode`]: its program, script and exports.

use super::{CLOCK, FRAMES, SCRIPT, THERMO, TIMING};
use crate::Result;
use crate::case::Case;
use crate::harness::codes::{Code, OutputFiles, Outputs, ReferenceCode};
use std::path::Path;

/// YADE 2023.02a (Debian's `yade`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Yade;

impl ReferenceCode for Yade {
    fn code(&self) -> Code {
        Code::Yade
    }

    fn version(&self) -> &'static str {
        "2023.02a"
    }

    fn version_banner(&self) -> (&'static str, &'static str) {
        (crate::harness::codes::STDOUT, "Welcome to Yade 2023.02a")
    }

    fn executable(&self) -> &'static str {
        "yade"
    }

    fn deck(&self) -> &'static str {
        SCRIPT
    }

    fn write_deck(&self, case: &Case, dir: &Path) -> Result<()> {
        super::write_script(case, dir)
    }

    /// Its threads are its own (`-j`); `-n` without the GUI, `-x` exits at the end.
    fn arguments(&self, ranks: usize) -> Vec<String> {
        vec![
            "-n".into(),
            format!("-j{ranks}"),
            "-x".into(),
            SCRIPT.into(),
        ]
    }

    fn runs_under_mpi(&self) -> bool {
        false
    }

    fn outputs(&self) -> &'static [&'static str] {
        &[FRAMES, THERMO, TIMING]
    }

    /// The clock, written where the case asks for it ([`Case::clock`]).
    fn optional_outputs(&self) -> &'static [&'static str] {
        &[CLOCK]
    }

    /// One export holds both the frames and their pairs.
    fn output_files(&self) -> OutputFiles {
        OutputFiles {
            frames: FRAMES,
            pairs: FRAMES,
            thermo: THERMO,
        }
    }

    fn read_outputs(&self, case: &Case, dir: &Path) -> Result<Outputs> {
        super::read_outputs(case, dir)
    }

    /// The export gives gbpm's ids (YADE numbers its walls first).
    fn first_id(&self) -> usize {
        0
    }

    fn frames_at_dumps_only(&self) -> bool {
        true
    }

    /// Its PyRunner, like gbpm, writes at the dumps only.
    fn thermo_at_last_step(&self) -> bool {
        false
    }

    fn integrator(&self) -> &'static str {
        "NewtonIntegrator (leapfrog)"
    }

    fn search(&self) -> &'static str {
        "InsertionSortCollider"
    }
}
