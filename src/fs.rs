//! Whole-file reads and writes, for the core and every layer above it: a file written is
//! never seen half-written, a file read is a regular file of bounded size. Mesh files,
//! checkpoints, manifests and every output go through these.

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
