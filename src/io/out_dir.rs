//! A run's output directory, which the run owns: it writes there only files it names in its
//! `manifest.json` (named before they are written), each whole (see [`super::write_with`]),
//! and never follows a symlink. A directory holding an earlier run's outputs is refused
//! unless the run is told to replace them; then exactly the files that run's manifest lists
//! are removed, once everything there is checked: a manifest that does not parse, whose
//! checksum does not hold or that names anything but a plain output name, or a file of an
//! output's name that it does not list, is refused with nothing removed. The manifest
//! carries the run's id (made when the run claims the directory) and its origin's hash,
//! which tie a checkpoint to the directory ([`super::checkpoint::check_run`]).

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs::File;
use std::path::{Path, PathBuf};

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// The checkpoint's file name (`io::checkpoint::FILE`).
pub const CHECKPOINT: &str = "checkpoint.gbpm";

/// Most bytes of a manifest: a million listed snapshots.
const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// The names a run writes: the fixed ones and the snapshots of [`super::snapshots`].
const OUTPUTS: [&str; 6] = [
    MANIFEST,
    "trace.csv",
    "walls.csv",
    "state.csv",
    "summary.json",
    CHECKPOINT,
];

/// True when `name` is one of the files a run writes (or the temporary file of one).
fn is_output(name: &str) -> bool {
    let name = name
        .strip_prefix('.')
        .and_then(|n| n.strip_suffix(".partial"))
        .unwrap_or(name);
    OUTPUTS.contains(&name) || super::series::is_snapshot(name) || is_comparison(name)
}

/// A case's comparison at the root of its `--out`: `compare.csv` and its figures
/// (`plot-QUANTITY.png` / `.svg`, a quantity's name in lowercase letters, digits and `-_`).
fn is_comparison(name: &str) -> bool {
    let figure = |ext| {
        name.strip_prefix("plot-")
            .and_then(|n| n.strip_suffix(ext))
            .is_some_and(|q: &str| {
                !q.is_empty()
                    && q.chars()
                        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "-_".contains(c))
            })
    };
    name == "compare.csv" || figure(".png") || figure(".svg")
}

#[derive(Debug, Serialize, Deserialize)]
struct Manifest {
    gbpm_version: String,
    /// The run's id (absent from the manifests of gbpm before it).
    #[serde(default)]
    run_id: String,
    /// The hash of what the run was built from, once the run has said it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    origin: Option<String>,
    files: BTreeSet<String>,
    /// CRC-32 of the manifest's compact JSON without this field: a manifest changed after
    /// gbpm wrote it (a corrupt disk, an edit) is refused, and nothing it lists is removed.
    #[serde(default)]
    crc32: Option<u32>,
}

impl Manifest {
    /// The checksum of everything else in the manifest.
    fn checksum(&self) -> u32 {
        let bare = Manifest {
            gbpm_version: self.gbpm_version.clone(),
            run_id: self.run_id.clone(),
            origin: self.origin.clone(),
            files: self.files.clone(),
            crc32: None,
        };
        let text = serde_json::to_string(&bare).expect("a manifest serialises");
        crc32fast::hash(text.as_bytes())
    }
}

/// An output directory claimed by a run.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    files: BTreeSet<String>,
    run_id: String,
    origin: Option<String>,
}

/// A new run's id: 128 random bits, in hex.
fn new_run_id() -> String {
    format!("{:032x}", rand::random::<u128>())
}

/// The temporary file of the manifest's first write: all a run killed in its first
/// milliseconds leaves.
const MANIFEST_PARTIAL: &str = ".manifest.json.partial";

impl OutDir {
    /// Claims `path` for a new run, creating it if needed, with a new run id. Refused (naming
    /// the files, with what to do) when it holds outputs, unless `replace`: then, once the
    /// earlier run's manifest is read and every output-named file there is one it lists (or
    /// a temporary `.NAME.partial`), exactly those files are removed; anything else is
    /// refused before a file is touched. A filesystem root or the home directory is refused
    /// unless it is empty and `replace` is given. The lone temporary of a manifest (a run
    /// killed before its first file) is removed.
    pub fn claim(path: &Path, replace: bool) -> Result<OutDir> {
        std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))?;
        let mut dir = OutDir {
            path: path.into(),
            files: BTreeSet::new(),
            run_id: new_run_id(),
            origin: None,
        };
        dir.refuse_a_root(replace)?;
        let present = dir.outputs_present()?;
        if present.iter().all(|n| n == MANIFEST_PARTIAL) {
            for name in present {
                dir.remove(&name)?;
            }
            return Ok(dir);
        }
        let listed = dir.read_manifest();
        let shown = |names: &[String]| {
            let more = if names.len() > 4 { ", ..." } else { "" };
            format!("{}{more}", names[..names.len().min(4)].join(", "))
        };
        let has_manifest = present.iter().any(|n| n == MANIFEST);
        let listed = match listed {
            Ok(m) => m.files,
            Err(e) if has_manifest => {
                return Err(Error::field(
                    "--out",
                    format!(
                        "{} holds a {MANIFEST} that is not a gbpm manifest ({e}): gbpm cannot \
                         tell its files from yours and removes nothing, even with --replace; \
                         remove the files yourself or choose another directory",
                        path.display()
                    ),
                ));
            }
            Err(_) => {
                return Err(Error::field(
                    "--out",
                    format!(
                        "{} holds files of gbpm's output names that no {MANIFEST} lists ({}): \
                         gbpm will not overwrite them; remove them or choose another directory",
                        path.display(),
                        shown(&present)
                    ),
                ));
            }
        };
        if !replace {
            return Err(Error::field(
                "--out",
                format!(
                    "{} holds an earlier run's outputs ({}): pass --replace to remove them \
                     (exactly the files its {MANIFEST} lists), or choose another directory",
                    path.display(),
                    shown(&present)
                ),
            ));
        }
        // Checked before anything is removed: every output-named entry is listed (or a
        // temporary), and every listed entry present is a file or a symlink.
        let unlisted: Vec<String> = (present.iter())
            .filter(|n| *n != MANIFEST && !n.ends_with(".partial") && !listed.contains(*n))
            .cloned()
            .collect();
        if !unlisted.is_empty() {
            return Err(Error::field(
                "--out",
                format!(
                    "{}: {} not listed in the earlier run's {MANIFEST}: gbpm removed nothing \
                     and will not remove these; remove them yourself (then --replace removes \
                     the rest), or choose another directory",
                    path.display(),
                    shown(&unlisted)
                ),
            ));
        }
        for name in &listed {
            let file = dir.file(name);
            if std::fs::symlink_metadata(&file).is_ok_and(|m| m.is_dir()) {
                return Err(Error::field(
                    "--out",
                    format!(
                        "{}: a directory where the earlier run's {MANIFEST} lists a file: gbpm \
                         removed nothing; remove it yourself",
                        file.display()
                    ),
                ));
            }
        }
        // The earlier run's files, the temporary files of any write it did not finish, and
        // its manifest last: a kill on the way leaves a manifest of what is left.
        let temporary = present.iter().filter(|n| n.ends_with(".partial")).cloned();
        for name in listed.into_iter().chain(temporary) {
            dir.remove(&name)?;
        }
        dir.remove(MANIFEST)?;
        Ok(dir)
    }

    /// Refuses a filesystem root (`/` or a mount point) or the home directory as the
    /// directory of a run, unless it is empty and `replace` is given: a run's outputs and
    /// their removal by `--replace` belong in a directory of their own.
    fn refuse_a_root(&self, replace: bool) -> Result<()> {
        use std::os::unix::fs::MetadataExt as _;
        let canon = std::fs::canonicalize(&self.path).map_err(|e| Error::io(&self.path, e))?;
        let home = std::env::var_os("HOME")
            .filter(|h| !h.is_empty())
            .and_then(|h| std::fs::canonicalize(h).ok());
        let root = match canon.parent() {
            None => true,
            Some(parent) => {
                let dev = |p: &Path| std::fs::metadata(p).map(|m| m.dev()).ok();
                dev(&canon) != dev(parent)
            }
        };
        let what = match (root, home.as_deref() == Some(canon.as_path())) {
            (true, _) => "a filesystem root",
            (_, true) => "the home directory",
            _ => return Ok(()),
        };
        let empty = std::fs::read_dir(&canon)
            .map_err(|e| Error::io(&canon, e))?
            .next()
            .is_none();
        if empty && replace {
            return Ok(());
        }
        Err(Error::field(
            "--out",
            format!(
                "{} is {what}: give a run a directory of its own (--out {}/NAME), or, if {} is \
                 empty and meant for it, pass --replace",
                self.path.display(),
                self.path.display().to_string().trim_end_matches('/'),
                self.path.display()
            ),
        ))
    }

    /// Re-opens the directory of an earlier run to continue it: its manifest must be there.
    pub fn reopen(path: &Path) -> Result<OutDir> {
        let mut dir = OutDir {
            path: path.into(),
            files: BTreeSet::new(),
            run_id: String::new(),
            origin: None,
        };
        let m = dir.read_manifest()?;
        (dir.files, dir.run_id, dir.origin) = (m.files, m.run_id, m.origin);
        Ok(dir)
    }

    /// The id of the run that claimed the directory (a new one at each claim, kept by a
    /// reopening): a checkpoint carries it.
    pub fn run_id(&self) -> &str {
        &self.run_id
    }

    /// The hash of what the run was built from, as recorded by [`OutDir::set_origin`].
    pub fn origin(&self) -> Option<&str> {
        self.origin.as_deref()
    }

    /// Records in the manifest (at its next write) the hash of what the run is built from:
    /// a checkpoint of another origin is then refused here.
    pub fn set_origin(&mut self, origin: &str) {
        self.origin = Some(origin.into());
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of the output `name` in the directory.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// True when the manifest lists `name`.
    pub fn owns(&self, name: &str) -> bool {
        self.files.contains(name)
    }

    /// Writes the output `name` whole through `write` (see [`super::write_with`]).
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> Result<()> {
        self.record(name)?;
        super::write_with(&self.file(name), write)
    }

    /// Opens the output `name` for appending (created if missing); refuses a symlink.
    pub fn append(&mut self, name: &str) -> Result<File> {
        self.record(name)?;
        let path = self.file(name);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) {
            return Err(Error::field(
                "--out",
                format!(
                    "{}: not a regular file; gbpm does not write through it",
                    path.display()
                ),
            ));
        }
        File::options()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| Error::io(&path, e))
    }

    /// Removes the output `name` (the entry itself, a symlink included; nothing if absent).
    pub fn remove(&mut self, name: &str) -> Result<()> {
        check_name(name).map_err(|reason| Error::field("--out", reason))?;
        let path = self.file(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&path, e)),
            _ => {
                if self.files.remove(name) {
                    self.write_manifest()?;
                }
                Ok(())
            }
        }
    }

    /// The outputs the directory holds, by name.
    pub fn listed(&self) -> impl Iterator<Item = &str> {
        self.files.iter().map(String::as_str)
    }

    /// Names `name` in the manifest before it is written.
    fn record(&mut self, name: &str) -> Result<()> {
        check_name(name).map_err(|reason| Error::field("--out", reason))?;
        if name != MANIFEST && self.files.insert(name.to_string()) {
            self.write_manifest()?;
        }
        Ok(())
    }

    fn write_manifest(&self) -> Result<()> {
        let manifest = Manifest {
            gbpm_version: env!("CARGO_PKG_VERSION").into(),
            run_id: self.run_id.clone(),
            origin: self.origin.clone(),
            files: self.files.clone(),
            crc32: None,
        };
        let manifest = Manifest {
            crc32: Some(manifest.checksum()),
            ..manifest
        };
        let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
        super::write_atomic(&self.file(MANIFEST), (text + "\n").as_bytes())
    }

    fn read_manifest(&self) -> Result<Manifest> {
        let path = self.file(MANIFEST);
        if std::fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) {
            return Err(Error::Format {
                path,
                reason: "not a regular file".into(),
            });
        }
        let text = super::read_regular(&path, MAX_MANIFEST_BYTES, "manifest").and_then(|b| {
            String::from_utf8(b).map_err(|_| Error::Format {
                path: path.clone(),
                reason: "not UTF-8".into(),
            })
        })?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| Error::Format {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        for name in &m.files {
            check_name(name).map_err(|reason| Error::Format {
                path: path.clone(),
                reason,
            })?;
        }
        if m.crc32 != Some(m.checksum()) {
            return Err(Error::Format {
                path,
                reason: match m.crc32 {
                    None => "no checksum (`crc32`): not written by this gbpm".into(),
                    Some(_) => "the checksum (`crc32`) does not match: the manifest changed \
                                after gbpm wrote it"
                        .into(),
                },
            });
        }
        Ok(m)
    }

    /// The entries of the directory that bear an output's name, sorted.
    fn outputs_present(&self) -> Result<Vec<String>> {
        let entries = std::fs::read_dir(&self.path).map_err(|e| Error::io(&self.path, e))?;
        let mut names = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|e| Error::io(&self.path, e))?;
            let name = entry.file_name().to_string_lossy().to_string();
            if is_output(&name) {
                names.push(name);
            }
        }
        names.sort();
        Ok(names)
    }
}

/// A manifest names plain outputs of this directory, never a path elsewhere.
fn check_name(name: &str) -> std::result::Result<(), String> {
    if is_output(name) && !name.contains('/') {
        Ok(())
    } else {
        let shown: String = name
            .chars()
            .take(60)
            .collect::<String>()
            .escape_debug()
            .to_string();
        let more = if name.chars().count() > 60 { "..." } else { "" };
        Err(format!("`{shown}{more}` is not one of gbpm's output files"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_names_are_recognised_and_nothing_else() {
        for name in [
            "trace.csv",
            "state-00000100.vtk",
            "particles-00000100.vtp",
            "contacts.pvd",
            "pairs-00000000.liggghts",
            ".state.csv.partial",
            MANIFEST,
            "compare.csv",
            "plot-rebound_speed.png",
            "plot-peak-overlap.svg",
        ] {
            assert!(is_output(name), "{name}");
        }
        for name in [
            "notes.txt",
            "state-.vtk",
            "state-1a.vtk",
            "particles.vtp",
            "dump.liggghts",
            "../trace.csv",
            "x/state.csv",
            "plot-.png",
            "plot-a/b.svg",
            "compare.csv.bak",
        ] {
            assert!(check_name(name).is_err(), "{name}");
        }
    }
}
