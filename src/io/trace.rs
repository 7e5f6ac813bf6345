//! `trace.csv`: one row every K steps of speed, energy, contact and search counts, memory.

use crate::{Error, Real, Result};
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::BufWriter;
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
}

/// Writes trace rows as they come.
pub struct TraceWriter {
    path: PathBuf,
    writer: csv::Writer<BufWriter<File>>,
}

impl TraceWriter {
    /// Creates the file (the header comes with the first row).
    pub fn create(path: &Path) -> Result<Self> {
        Ok(TraceWriter {
            path: path.into(),
            writer: csv::Writer::from_writer(super::create(path)?),
        })
    }

    /// Appends a row.
    pub fn write(&mut self, row: &TraceRow) -> Result<()> {
        self.writer.serialize(row).map_err(|e| Error::Format {
            path: self.path.clone(),
            reason: e.to_string(),
        })
    }

    /// Flushes to disk.
    pub fn flush(&mut self) -> Result<()> {
        self.writer.flush().map_err(|e| Error::io(&self.path, e))
    }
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
