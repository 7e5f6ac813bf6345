//! gbpm's own output files: the trace, the final state, the summary and VTK snapshots.

pub mod liggghts;
pub mod state;
pub mod summary;
pub mod trace;
pub mod vtk;
pub mod yade;

use crate::{Error, Result};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Creates `path` for buffered writing, with the path in the error.
pub fn create(path: &Path) -> Result<BufWriter<File>> {
    File::create(path)
        .map(BufWriter::new)
        .map_err(|e| Error::io(path, e))
}
