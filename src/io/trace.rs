//! `trace.csv`: one row every K steps of speed, energy, contact and search counts, memory.

use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One trace row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceRow {
    /// Step number.
    pub step: u64,
    /// Simulated time, s.
    pub time_s: Real,
    /// Wall-clock time since the start of the run, s.
    pub wall_s: Real,
    /// Steps per wall second over the interval since the previous row.
    pub steps_per_s: Real,
    /// Translational kinetic energy, J.
    pub kinetic_energy_j: Real,
    /// Rotational kinetic energy, J.
    pub rotational_energy_j: Real,
    /// Touching particle pairs.
    pub contacts: usize,
    /// Touching sphere-wall pairs.
    pub wall_contacts: usize,
    /// Candidate pairs returned by the search.
    pub candidates: usize,
    /// Candidates beyond the search radius.
    pub false_neighbours: usize,
    /// Heap bytes of the search structure.
    pub search_bytes: usize,
    /// Resident set size of the process, bytes.
    pub rss_bytes: u64,
    /// Spheres in the run (it changes with insertions and outlets).
    #[serde(default)]
    pub particles: usize,
    /// Spheres inserted so far.
    #[serde(default)]
    pub inserted: u64,
    /// Spheres an insertion batch found no room for so far.
    #[serde(default)]
    pub missed: u64,
    /// Spheres that left through an outlet so far.
    #[serde(default)]
    pub discharged: u64,
    /// Their mass, kg.
    #[serde(default)]
    pub discharged_mass_kg: Real,
}

/// One row of `walls.csv`: the load on one wall at one step (see [`crate::walls::WallLoad`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WallRow {
    /// Step number.
    pub step: u64,
    /// Simulated time, s.
    pub time_s: Real,
    /// The wall's index, in the case's or scenario's order.
    pub wall: usize,
    /// Force of the spheres on the wall, N.
    pub force_x_n: Real,
    /// N.
    pub force_y_n: Real,
    /// N.
    pub force_z_n: Real,
    /// Torque about the wall's pivot, N m.
    pub torque_x_nm: Real,
    /// N m.
    pub torque_y_nm: Real,
    /// N m.
    pub torque_z_nm: Real,
}

/// Reads a `walls.csv` file.
pub fn read_walls(path: &Path) -> Result<Vec<WallRow>> {
    let bad = |e: csv::Error| Error::Format {
        path: path.into(),
        reason: e.to_string(),
    };
    let mut reader = csv::Reader::from_path(path).map_err(bad)?;
    reader.deserialize().map(|r| r.map_err(bad)).collect()
}

/// Appends trace rows as they come, each row in one write of a file opened for appending:
/// a killed run leaves whole rows, and a failed write (a full disk) is cut back to the last
/// whole row before the error is returned.
pub struct TraceWriter {
    path: PathBuf,
    file: File,
    header: bool,
    len: u64,
}

impl TraceWriter {
    /// Appends to `file` (at `path`); the header comes with the first row when `header`.
    pub fn new(path: &Path, file: File, header: bool) -> Result<Self> {
        let len = file.metadata().map_err(|e| Error::io(path, e))?.len();
        Ok(TraceWriter {
            path: path.into(),
            file,
            header,
            len,
        })
    }

    /// Appends a row.
    pub fn write<R: Serialize>(&mut self, row: &R) -> Result<()> {
        self.write_rows(std::slice::from_ref(row))
    }

    /// Appends rows, in one write.
    pub fn write_rows<R: Serialize>(&mut self, rows: &[R]) -> Result<()> {
        let mut w = csv::WriterBuilder::new()
            .has_headers(self.header)
            .from_writer(Vec::new());
        for row in rows {
            w.serialize(row).map_err(|e| Error::Format {
                path: self.path.clone(),
                reason: e.to_string(),
            })?;
        }
        let bytes = w.into_inner().expect("writing to memory cannot fail");
        if let Err(e) = self.file.write_all(&bytes) {
            let _ = self.file.set_len(self.len);
            return Err(Error::io(&self.path, e));
        }
        self.len += bytes.len() as u64;
        self.header = false;
        Ok(())
    }

    /// Syncs the rows written to disk.
    pub fn flush(&mut self) -> Result<()> {
        self.file.sync_data().map_err(|e| Error::io(&self.path, e))
    }
}

/// The header and the whole rows of trace text `text` whose step is at most `step`: what a
/// run resumed at `step` keeps of the trace the stopped run wrote.
pub fn up_to_step(text: &str, step: u64) -> String {
    let mut kept = String::new();
    for (k, line) in text.split_inclusive('\n').enumerate() {
        if !line.ends_with('\n') {
            break;
        }
        let first = line.split(',').next().unwrap_or("");
        let keep = match first.trim().parse::<u64>() {
            Ok(s) => s <= step,
            Err(_) => k == 0,
        };
        if keep {
            kept.push_str(line);
        }
    }
    kept
}

/// Reads a trace file.
pub fn read(path: &Path) -> Result<Vec<TraceRow>> {
    let bad = |e: csv::Error| Error::Format {
        path: path.into(),
        reason: e.to_string(),
    };
    let mut reader = csv::Reader::from_path(path).map_err(bad)?;
    reader.deserialize().map(|r| r.map_err(bad)).collect()
}
