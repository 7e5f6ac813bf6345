//! The validation harness around the core: the same scene written for LIGGGHTS, YADE and LAMMPS,
//! their programs run, their outputs read and compared with gbpm's, and the studies and
//! benchmarks of the chapter. The harness depends on the core; the core never on the harness.
//!
//! - [`codes`]: the adapters of the three reference codes (LIGGGHTS and LAMMPS decks, YADE
//!   scripts, the parsers of what they write), apart from each other;
//! - [`compare`]: running a case in gbpm and in a reference code, and comparing the
//!   observables it names;
//! - [`mod@bench`]: `gbpm bench`, the chapter's figures 7.6-7.8 and the timing of case files;
//! - [`study`]: the integrator study, `gbpm integrators`;
//! - `plot` (feature `cli`): line charts in PNG and SVG.

pub mod bench;
pub mod codes;
pub mod compare;
#[cfg(feature = "cli")]
pub mod plot;
pub mod study;
