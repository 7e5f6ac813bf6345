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

/// The run layer's files are written and read through the core's [`crate::fs`].
pub use crate::fs::{read_regular, write_atomic, write_with};

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
