//! The reference codes' adapters: for each code, the input written from a case and the
//! parsers of what the program writes. The adapters do not import each other; what all give
//! back, and the readers all use, are in [`outputs`]; the file formats LIGGGHTS shares with
//! LAMMPS, its parent, in `lammps_files`.
//!
//! - [`liggghts`]: LIGGGHTS 3.8 decks, `read_data` files, dumps and logs;
//! - [`yade`]: YADE 2023.02a scripts and their exports;
//! - [`lammps`]: LAMMPS 29Sep2021 decks (`pair_style granular`), dumps and logs;
//! - [`outputs`]: state frames, pair frames and the thermo table, in gbpm's terms.

pub mod lammps;
mod lammps_files;
pub mod liggghts;
pub mod outputs;
pub mod yade;

pub use outputs::{DumpAtom, Frame, Outputs, PairFrame, Thermo};

/// The launcher a deck's header names for `ranks` MPI ranks: none for one.
fn mpirun(ranks: usize) -> String {
    match ranks > 1 {
        true => format!("mpirun -np {ranks} "),
        false => String::new(),
    }
}
