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

/// Writes `bytes` to `path` through a temporary file beside it, renamed into place once
/// written and synced: a reader never sees half a file, and an interrupted write leaves the
/// old file (or none), not a truncated one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write as _;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial"));
    let write = || -> std::io::Result<()> {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}
