//! gbpm's own files: the trace, the final state, the summary, the snapshots (VTK XML or
//! legacy, LIGGGHTS dumps), checkpoints and the output directory that holds them. The
//! reference codes' decks, scripts and outputs are the harness's ([`crate::harness::codes`]).

pub mod checkpoint;
pub mod contacts;
pub mod dump;
pub mod out_dir;
pub mod series;
pub mod snapshots;
pub mod state;
pub mod summary;
pub mod trace;
pub mod vtk;
pub mod vtp;

use crate::{Error, Result};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// Writes `path` whole through `write`, into a temporary file beside it that is synced and
/// renamed into place: a reader never sees half a file, and an interrupted or failed write
/// (a full disk, a kill) leaves the old file (or none), not a truncated one. The temporary
/// file is created anew (a name planted there, symlink or not, is removed, never followed),
/// and the rename replaces a symlink at `path` rather than writing through it.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<()> {
    use std::io::Write as _;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.partial"));
    let attempt = || -> std::io::Result<()> {
        match std::fs::remove_file(&tmp) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
        let file = File::options().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        std::fs::rename(&tmp, path)
    };
    attempt().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Writes `bytes` to `path` as [`write_with`] does.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, |w| w.write_all(bytes))
}
