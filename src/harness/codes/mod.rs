//! The reference codes' adapters: for each code, the input written from a case and the
//! parsers of what the program writes. The two adapters do not import each other; what both
//! give back, and the readers both use, are in [`outputs`].
//!
//! - [`liggghts`]: LIGGGHTS 3.8 decks, `read_data` files, dumps and logs;
//! - [`yade`]: YADE 2023.02a scripts and their exports;
//! - [`outputs`]: state frames, pair frames and the thermo table, in gbpm's terms.

pub mod liggghts;
pub mod outputs;
pub mod yade;

pub use outputs::{DumpAtom, Frame, Outputs, PairFrame, Thermo};
