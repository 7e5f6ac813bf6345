//! The reference codes: each is one type implementing [`ReferenceCode`], in its own folder
//! (its deck writer, its readers, its conventions), registered once in [`Code::reference`].
//! What all give back, and the checked readers all use, are in [`outputs`]; the file formats
//! LIGGGHTS shares with LAMMPS, its parent, are read by `lammps::files` for both.
//!
//! - [`liggghts`]: LIGGGHTS 3.8 decks, `read_data` files, dumps and logs;
//! - [`yade`]: YADE 2023.02a scripts and their exports;
//! - [`lammps`]: LAMMPS 29Sep2021 decks (`pair_style granular`), dumps and logs;
//! - [`outputs`]: state frames, pair frames and the thermo table, in gbpm's terms.
//!
//! Adding a code: docs/design.md, "Adding a reference code".

pub mod lammps;
pub mod liggghts;
pub mod outputs;
pub mod yade;

pub use crate::case::observables::Code;
pub use outputs::{DumpAtom, Frame, Outputs, PairFrame, Thermo};

use crate::case::Case;
use crate::{Real, Result};
use std::path::Path;

impl Code {
    /// The adapter of this code: the one place a code's name meets its type.
    pub fn reference(self) -> &'static dyn ReferenceCode {
        match self {
            Code::Liggghts => &liggghts::Liggghts,
            Code::Yade => &yade::Yade,
            Code::Lammps => &lammps::Lammps,
        }
    }
}

/// The names of the three files a code's outputs are read from, as its checks name them:
/// the state frames, the contact pairs (the same file where one holds both) and the thermo
/// table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OutputFiles {
    /// State frames.
    pub frames: &'static str,
    /// Contact-pair frames.
    pub pairs: &'static str,
    /// The thermo table.
    pub thermo: &'static str,
}

/// A reference DEM code: its program, the deck gbpm writes for a case, the files a run
/// leaves and how they are read, and the conventions of those files that the checks of
/// `gbpm compare` must know. Every method is a fact of the code; none runs it (running,
/// timeouts and the freshness of outputs are `harness::compare`'s, the same for every code).
pub trait ReferenceCode: Sync {
    /// Its [`Code`].
    fn code(&self) -> Code;

    /// The version the adapter is written for and its references were recorded with.
    fn version(&self) -> &'static str;

    /// The first words of the line of its console output or log that names its version
    /// (`LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8`), and the file it is in; see
    /// [`check_version`](Self::check_version).
    fn version_banner(&self) -> (&'static str, &'static str);

    /// Its executable, looked for on PATH.
    fn executable(&self) -> &'static str;

    /// The deck gbpm writes for it, relative to the run's folder.
    fn deck(&self) -> &'static str;

    /// Writes the deck of `case` (and the files it reads) into `dir`. A case the code cannot
    /// express (a law, wall or insertion it has not, a convention it does not follow) is
    /// [`Error::NotExpressible`](crate::Error::NotExpressible) with the reason, naming the
    /// pair or feature: `gbpm compare` prints it as the row `skipped: CODE (REASON)`.
    fn write_deck(&self, case: &Case, dir: &Path) -> Result<()>;

    /// The program's arguments to run its deck in the run's folder on `ranks` ranks (or
    /// threads, where the code does not run under MPI).
    fn arguments(&self, ranks: usize) -> Vec<String>;

    /// True when several ranks run through `mpirun`; false when the code takes `ranks` as
    /// threads of its own ([`arguments`](Self::arguments)).
    fn runs_under_mpi(&self) -> bool;

    /// The files a run writes in its folder (besides the deck): removed before a live run
    /// and checked to be written by it.
    fn outputs(&self) -> &'static [&'static str];

    /// Files a run may write besides [`outputs`](Self::outputs) (only for some cases):
    /// removed before a live run, not required after it.
    fn optional_outputs(&self) -> &'static [&'static str] {
        &[]
    }

    /// Where the frames, pairs and thermo rows of [`read_outputs`](Self::read_outputs) come
    /// from, as the checks of its outputs name them.
    fn output_files(&self) -> OutputFiles;

    /// Parses the outputs of a run of `case` in `dir` (a live run or a recorded reference),
    /// each file checked line by line (errors name the file and line). A case whose spheres
    /// come and go has no frames or pairs read.
    fn read_outputs(&self, case: &Case, dir: &Path) -> Result<Outputs>;

    /// The number its files give gbpm's sphere 0 (its ids count from there).
    fn first_id(&self) -> usize;

    /// True when it writes frames only at steps that are also dumps (YADE's export runs every
    /// `dump_every` steps), not at every multiple of [`Case::frame_every`].
    fn frames_at_dumps_only(&self) -> bool {
        false
    }

    /// True when it prints a thermo row at the last step of a run besides the dumps.
    fn thermo_at_last_step(&self) -> bool;

    /// Its own split of the stepping loop's time (phase, s) from a run in `dir`; none where
    /// it prints none.
    fn time_split(&self, _dir: &Path) -> Result<Vec<(String, Real)>> {
        Ok(Vec::new())
    }

    /// Sets what the bench's run of `case` takes for this code's fastest style of the same
    /// law (the yardstick of gbpm's speed); nothing by default.
    fn for_speed(&self, _case: &mut Case) {}

    /// The integrator it steps with, as the bench's reports name it.
    fn integrator(&self) -> &'static str;

    /// Its neighbour search, as the bench's reports name it.
    fn search(&self) -> &'static str;

    /// Its name: `--code`, the folder of its references, the Debian package.
    fn name(&self) -> &'static str {
        self.code().name()
    }

    /// Checks that the run in `dir` was made by [`version`](Self::version): the line of
    /// [`version_banner`](Self::version_banner)'s file that starts with its words (leading
    /// blanks aside) must be there; the error names the file and what it found instead.
    fn check_version(&self, dir: &Path) -> Result<()> {
        let (file, banner) = self.version_banner();
        let path = dir.join(file);
        let text = outputs::read_utf8(&path)?;
        match text.lines().find(|l| l.trim_start().starts_with(banner)) {
            Some(_) => Ok(()),
            None => Err(crate::Error::Format {
                path,
                reason: format!(
                    "no line starts with `{banner}`: not a run of {} {} (its first line: `{}`)",
                    self.name(),
                    self.version(),
                    text.lines().next().unwrap_or("").trim()
                ),
            }),
        }
    }
}

/// The program's console output, which `harness::compare::run_reference` saves beside its
/// outputs.
pub const STDOUT: &str = "stdout.txt";

/// The launcher a deck's header names for `ranks` MPI ranks: none for one.
fn mpirun(ranks: usize) -> String {
    match ranks > 1 {
        true => format!("mpirun -np {ranks} "),
        false => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each code's adapter is its own (the registration maps every code to the type that
    /// names it), and its recorded two-sphere run carries the version it was written for.
    #[test]
    fn every_code_has_its_adapter_and_its_recordings_their_version() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reference");
        for code in Code::ALL {
            let r = code.reference();
            assert_eq!(r.code(), code);
            assert_eq!(r.name(), code.name());
            let dir = root.join(code.name()).join("two-sphere");
            r.check_version(&dir).unwrap();
        }
        // LAMMPS's log where LIGGGHTS's is looked for: the banner is not LIGGGHTS's.
        let dir = tempfile::tempdir().unwrap();
        let lammps = root.join("lammps/two-sphere").join(lammps::LOG);
        std::fs::copy(lammps, dir.path().join(liggghts::LOG)).unwrap();
        let e = (Code::Liggghts.reference().check_version(dir.path())).unwrap_err();
        assert!(e.to_string().contains("not a run of liggghts 3.8"), "{e}");
    }
}
