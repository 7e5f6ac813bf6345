//! `checkpoint.gbpm`: a run's state between two steps and what it needs to go on, so that a
//! stopped run resumes with the same bits as if it had not stopped.
//!
//! Layout: the magic line `gbpm checkpoint\n`, the format number (u32) and the writing gbpm's
//! version (u32 length + UTF-8), the payload ([`Checkpoint`] in postcard's encoding, every
//! double as its 8 bytes), then a trailer: the payload's length (u64), a CRC-32 of everything
//! before it (u32) and `gbpm end`. All integers little-endian. A checkpoint is read only by
//! the gbpm version that wrote it (the integrator's layout may change between versions); a
//! truncated or altered file is refused by the trailer and the checksum. The CRC guards
//! against accident (a bad disk, a cut copy), not against a deliberate edit: whoever edits
//! the payload can recompute it (docs/restart.md).
//!
//! A checkpoint carries the run id of the directory it was written in ([`OutDir::run_id`]):
//! a run that continues in a directory accepts only a checkpoint of that directory's run
//! ([`check_run`]), so one copied in from another run is refused.

use super::out_dir::OutDir;
use crate::Real;
use crate::simulation::Simulation;
use crate::snapshot::Snapshot;
use crate::{Error, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// The file name in a run's directory.
pub use super::out_dir::CHECKPOINT as FILE;

const MAGIC: &[u8] = b"gbpm checkpoint\n";
const END: &[u8] = b"gbpm end";
/// The layout described above; a change of it changes this number.
/// (4: the scenario's `[output]` gained `vtk_format` and `liggghts_every`; 5: the run id
/// and the checkpoint cadence; 6: a case point's origin records its case file and `--set`,
/// so that `gbpm resume DIR` continues it.)
const FORMAT: u32 = 6;
/// Most bytes of the version field shown in a refusal (a corrupt length would print the
/// rest of the file).
const SHOWN_VERSION: usize = 40;
/// Trailer: length, CRC-32, end mark.
const TRAILER: usize = 8 + 4 + 8;

/// The kind of a `gbpm sandfill` run, whose origin is its resolved
/// [`crate::scenario::Scenario`].
pub const SANDFILL: &str = "sandfill";
/// The kind of one point of a `gbpm run CASE`, whose origin is
/// [`crate::harness::compare::suite::CaseOrigin`].
pub const CASE: &str = "case";

/// A run as it stood after a step: what built it, how far it goes, and its state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint<'a, O> {
    /// What kind of run wrote it ([`SANDFILL`], [`CASE`]): the first field, read alone by
    /// [`kind`] to know the type of `origin`.
    pub kind: String,
    /// The run id of the directory the run wrote it in ([`OutDir::run_id`]).
    pub run_id: String,
    /// What the simulation was built from (a scenario, a case file's point).
    pub origin: O,
    /// The step the run was to reach.
    pub steps: u64,
    /// The run's checkpoint cadence (every this many steps; 0: only when interrupted), which
    /// a resumed run keeps unless told otherwise.
    pub checkpoint_every: u64,
    /// The integrator, described (as in the summary).
    pub integrator: String,
    /// The neighbour search's name (any other gives the same bits).
    pub search: String,
    /// Peak translational kinetic energy of the traced rows so far, J.
    pub peak_kinetic_energy_j: Real,
    /// The simulation's state.
    pub snapshot: Snapshot<'a>,
}

/// A writer that hashes and counts what passes through it, and keeps the first I/O error
/// (postcard reports a failed write as its own "serialize buffer is full").
struct Hashing<W> {
    inner: W,
    hasher: crc32fast::Hasher,
    bytes: u64,
    error: Option<std::io::Error>,
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = match self.inner.write(buf) {
            Ok(n) => n,
            Err(e) => {
                // A copy for postcard's caller; the error itself goes back as it is.
                let copy = match e.raw_os_error() {
                    Some(code) => std::io::Error::from_raw_os_error(code),
                    None => std::io::Error::new(e.kind(), e.to_string()),
                };
                self.error.get_or_insert(copy);
                return Err(e);
            }
        };
        self.hasher.update(&buf[..n]);
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// Writes the checkpoint of `sim` (a `kind` run built from `origin`, going to step `steps`,
/// checkpointing every `every` steps (0: only when interrupted), the cadence a resumed run
/// keeps; its peak kinetic energy so far `peak`) into `out` whole, streamed: the state is not
/// copied in memory. The checkpoint carries `out`'s run id.
pub fn save<O: Serialize>(
    out: &mut OutDir,
    kind: &str,
    origin: O,
    steps: u64,
    every: u64,
    sim: &Simulation,
    peak: Real,
) -> Result<()> {
    let c = Checkpoint {
        kind: kind.into(),
        run_id: out.run_id().into(),
        origin,
        steps,
        checkpoint_every: every,
        integrator: sim.integrator.describe(),
        search: sim.search.name().into(),
        peak_kinetic_energy_j: peak,
        snapshot: sim.snapshot(),
    };
    out.write(FILE, |w| write_to(w, &c))
}

/// Writes `c` in the layout above.
pub fn write_to<O: Serialize>(w: &mut dyn Write, c: &Checkpoint<O>) -> std::io::Result<()> {
    let mut h = Hashing {
        inner: w,
        hasher: crc32fast::Hasher::new(),
        bytes: 0,
        error: None,
    };
    let version = env!("CARGO_PKG_VERSION").as_bytes();
    h.write_all(MAGIC)?;
    h.write_all(&FORMAT.to_le_bytes())?;
    h.write_all(&(version.len() as u32).to_le_bytes())?;
    h.write_all(version)?;
    let header = h.bytes;
    if let Err(e) = postcard::to_io(c, &mut h) {
        // The OS's error (a full disk), not postcard's word for it.
        return Err(h.error.take().unwrap_or_else(|| std::io::Error::other(e)));
    }
    let payload = h.bytes - header;
    h.write_all(&payload.to_le_bytes())?;
    let crc = h.hasher.clone().finalize();
    let w = h.inner;
    w.write_all(&crc.to_le_bytes())?;
    w.write_all(END)
}

/// Reads a checkpoint of a `kind` run written by this gbpm version; any other file is an
/// error saying why.
pub fn read<O: DeserializeOwned>(path: &Path, kind: &str) -> Result<Checkpoint<'static, O>> {
    let bytes = read_bytes(path)?;
    let bad = |reason| Error::Format {
        path: path.into(),
        reason,
    };
    let payload = payload(&bytes).map_err(bad)?;
    let found = kind_of(payload).map_err(bad)?;
    if found != kind {
        return Err(bad(format!(
            "the checkpoint of a {found} run, not of a {kind} run"
        )));
    }
    postcard::from_bytes(payload).map_err(|e| bad(format!("corrupt payload: {e}")))
}

/// The kind of run a checkpoint is of ([`SANDFILL`], [`CASE`]), after the checks of [`read`].
pub fn kind(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    payload(&bytes)
        .and_then(kind_of)
        .map_err(|reason| Error::Format {
            path: path.into(),
            reason,
        })
}

/// The bytes of the checkpoint file `path`: a regular file, no larger than the memory the
/// machine has available (it is read whole), see [`super::read_regular`].
fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let max = crate::limits::available_bytes().unwrap_or(u64::MAX);
    super::read_regular(path, max, "checkpoint")
}

/// Refuses the checkpoint `c` (read from `path`) for a run that continues in `out` unless
/// `out`'s run wrote it: its run id is the one of `out`'s manifest and, when the manifest
/// records the run's origin hash, `origin` (the hash of the checkpoint's origin, as the run
/// computes it) is that one. A checkpoint copied in from another directory is refused here;
/// restarting it into a new directory is the way to continue it.
pub fn check_run<O>(
    c: &Checkpoint<O>,
    path: &Path,
    out: &OutDir,
    origin: &str,
    instead: &str,
) -> Result<()> {
    let manifest = out.file(super::out_dir::MANIFEST);
    let refuse = |what: String| {
        Err(Error::Format {
            path: path.into(),
            reason: format!("{what}: it is not this directory's run; {instead}"),
        })
    };
    if c.run_id != out.run_id() {
        return refuse(format!(
            "the checkpoint of run {}, and {} is of run {}",
            shown(c.run_id.as_bytes()),
            manifest.display(),
            shown(out.run_id().as_bytes())
        ));
    }
    match out.origin() {
        Some(o) if o != origin => refuse(format!(
            "the checkpoint of another scenario or case point (origin {origin}), and {} \
             records origin {}",
            manifest.display(),
            shown(o.as_bytes())
        )),
        _ => Ok(()),
    }
}

/// `bytes` as text for a message: at most [`SHOWN_VERSION`] bytes, anything but printable
/// ASCII escaped.
fn shown(bytes: &[u8]) -> String {
    let cut = bytes.len().min(SHOWN_VERSION);
    let mut text: String = bytes[..cut].escape_ascii().to_string();
    if bytes.len() > cut {
        text += &format!("... ({} bytes)", bytes.len());
    }
    text
}

fn kind_of(payload: &[u8]) -> std::result::Result<String, String> {
    postcard::take_from_bytes::<String>(payload)
        .map(|(kind, _)| kind)
        .map_err(|e| format!("corrupt payload: {e}"))
}

/// The payload of a checkpoint's bytes, once its header, version, length and checksum hold.
fn payload(bytes: &[u8]) -> std::result::Result<&[u8], String> {
    let rest = bytes
        .strip_prefix(MAGIC)
        .ok_or("not a gbpm checkpoint (it does not start with `gbpm checkpoint`)")?;
    let u32_at = |b: &[u8], at: usize| -> Option<u32> {
        Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
    };
    let truncated = || {
        format!(
            "truncated: {} bytes, less than a whole checkpoint",
            bytes.len()
        )
    };
    let format = u32_at(rest, 0).ok_or_else(truncated)?;
    // Every format so far has the writer's version after the format number.
    let written_by = |len: u32| rest.get(8..8 + len as usize);
    if format != FORMAT {
        let version = u32_at(rest, 4)
            .and_then(written_by)
            .map_or("(unknown)".into(), shown);
        return Err(format!(
            "checkpoint format {format}, written by gbpm {version}; this gbpm ({}) reads format \
             {FORMAT} only: resume it with the gbpm that wrote it, or run it afresh \
             (--replace) with this one",
            env!("CARGO_PKG_VERSION")
        ));
    }
    let len = u32_at(rest, 4).ok_or_else(truncated)?;
    let version = written_by(len).ok_or_else(truncated)?;
    if version != env!("CARGO_PKG_VERSION").as_bytes() {
        let version = shown(version);
        return Err(format!(
            "written by gbpm {version}; this is gbpm {}: resume it with gbpm {version}",
            env!("CARGO_PKG_VERSION")
        ));
    }
    let header = MAGIC.len() + 8 + len as usize;
    if bytes.len() < header + TRAILER || !bytes.ends_with(END) {
        return Err(truncated());
    }
    let trailer = bytes.len() - TRAILER;
    let payload = u64::from_le_bytes(bytes[trailer..trailer + 8].try_into().expect("8 bytes"));
    if payload != (trailer - header) as u64 {
        return Err(format!(
            "truncated or padded: the payload is {} bytes, its trailer says {payload}",
            trailer - header
        ));
    }
    let crc = u32::from_le_bytes(
        bytes[trailer + 8..trailer + 12]
            .try_into()
            .expect("4 bytes"),
    );
    if crc32fast::hash(&bytes[..trailer + 8]) != crc {
        return Err(
            "corrupt: the checksum does not match (the file changed after it was written)".into(),
        );
    }
    Ok(&bytes[header..trailer])
}
