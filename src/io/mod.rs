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

/// Most bytes of a mesh file (STL) gbpm reads: 1 GiB, 20 million binary triangles, far
/// beyond any wall a run can afford to test every sphere against.
pub const MAX_MESH_FILE_BYTES: u64 = 1 << 30;

/// Reads the regular file `path` whole, refusing anything else (a FIFO, which would block the
/// reader until a writer comes, a device such as `/dev/zero`, which never ends, a directory)
/// and a file of more than `max` bytes, before reading: input never hangs a run or fills its
/// memory. `what` names the file in the refusal (`checkpoint`, `mesh file`). The file is
/// opened non-blocking (a FIFO swapped in after the check opens at once) and its type is
/// taken from the open file, so the check and the read are of the same file.
pub fn read_regular(path: &Path, max: u64, what: &str) -> Result<Vec<u8>> {
    use std::io::Read as _;
    use std::os::unix::fs::OpenOptionsExt as _;
    let file = File::options()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| Error::io(path, e))?;
    let meta = file.metadata().map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        return Err(Error::Format {
            path: path.into(),
            reason: format!("not a regular file: a {what} is read only from a regular file"),
        });
    }
    if meta.len() > max {
        return Err(Error::Format {
            path: path.into(),
            reason: format!(
                "{} bytes, more than the {max} a {what} may have",
                meta.len()
            ),
        });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // `take`: a file that grows while it is read still stops at the bound.
    (file.take(max.saturating_add(1)))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > max {
        return Err(Error::Format {
            path: path.into(),
            reason: format!("grew past the {max} bytes a {what} may have while it was read"),
        });
    }
    Ok(bytes)
}

/// Writes `bytes` to `path` as [`write_with`] does.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, |w| w.write_all(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A FIFO (no writer: opening it for reading would block), `/dev/zero` (never ends), a
    /// directory and a file over the bound are refused at once, as a checkpoint and as a
    /// mesh wall's STL file; a regular file within it is read.
    #[test]
    fn only_a_regular_file_within_its_bound_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: mkfifo reads a NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let file = dir.path().join("file");
        std::fs::write(&file, b"12345").unwrap();
        for path in [fifo.as_path(), Path::new("/dev/zero"), dir.path()] {
            let e = read_regular(path, 1 << 20, "checkpoint").unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
            let e = crate::io::checkpoint::kind(path).unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
            let e = crate::mesh::TriMesh::from_stl(path, 1.0).unwrap_err();
            assert!(e.to_string().contains("not a regular file"), "{e}");
        }
        let e = read_regular(&file, 4, "checkpoint").unwrap_err();
        assert!(e.to_string().contains("more than the 4"), "{e}");
        assert_eq!(read_regular(&file, 5, "checkpoint").unwrap(), b"12345");
    }
}
