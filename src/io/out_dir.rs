//! A run's output directory, which the run owns: it writes there only files it names in its
//! `manifest.json` (named before they are written), each whole (see [`super::write_with`]),
//! and never follows a symlink. A directory holding an earlier run's outputs is refused
//! unless the run is told to replace them; then exactly the files that run's manifest lists
//! are removed, and a file of an output's name that it does not list is still refused.

use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs::File;
use std::path::{Path, PathBuf};

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// The checkpoint's file name (`io::checkpoint::FILE`).
pub const CHECKPOINT: &str = "checkpoint.gbpm";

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
    files: BTreeSet<String>,
}

/// An output directory claimed by a run.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    files: BTreeSet<String>,
}

impl OutDir {
    /// Claims `path` for a new run, creating it if needed. Refused (naming the files, with
    /// what to do) when it holds outputs, unless `replace`: then the files the earlier run's
    /// manifest lists are removed first.
    pub fn claim(path: &Path, replace: bool) -> Result<OutDir> {
        std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))?;
        let mut dir = OutDir {
            path: path.into(),
            files: BTreeSet::new(),
        };
        let present = dir.outputs_present()?;
        if present.is_empty() {
            return Ok(dir);
        }
        let listed = dir.read_manifest().ok();
        let shown = present
            .iter()
            .take(4)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ");
        let more = if present.len() > 4 { ", ..." } else { "" };
        if !replace {
            let reason = match listed {
                Some(_) => format!(
                    "{} holds an earlier run's outputs ({shown}{more}): pass --replace to remove \
                     them (exactly the files its {MANIFEST} lists), or choose another directory",
                    path.display()
                ),
                None => format!(
                    "{} holds files of gbpm's output names that no {MANIFEST} lists ({shown}{more}): \
                     gbpm will not overwrite them; remove them or choose another directory",
                    path.display()
                ),
            };
            return Err(Error::field("--out", reason));
        }
        // The earlier run's files, and the temporary files of any write it did not finish.
        let temporary = present.iter().filter(|n| n.ends_with(".partial")).cloned();
        for name in listed.unwrap_or_default().into_iter().chain(temporary) {
            dir.remove(&name)?;
        }
        dir.remove(MANIFEST)?;
        let left = dir.outputs_present()?;
        if !left.is_empty() {
            return Err(Error::field(
                "--out",
                format!(
                    "{}: {} not listed in the earlier run's {MANIFEST}: gbpm removed the files it \
                     lists and will not remove these; remove them yourself",
                    path.display(),
                    left.join(", ")
                ),
            ));
        }
        Ok(dir)
    }

    /// Re-opens the directory of an earlier run to continue it: its manifest must be there.
    pub fn reopen(path: &Path) -> Result<OutDir> {
        let mut dir = OutDir {
            path: path.into(),
            files: BTreeSet::new(),
        };
        dir.files = dir.read_manifest()?;
        Ok(dir)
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
            files: self.files.clone(),
        };
        let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
        super::write_atomic(&self.file(MANIFEST), (text + "\n").as_bytes())
    }

    fn read_manifest(&self) -> Result<BTreeSet<String>> {
        let path = self.file(MANIFEST);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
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
        Ok(m.files)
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
        Err(format!("`{name}` is not one of gbpm's output files"))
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
