//! A run's snapshot files: which are written, their names, and the `.pvd` collections that
//! list the VTK XML series.
//!
//! Every `vtk_every` steps (step 0 included): with [`VtkFormat::Xml`], `particles-STEP.vtp`,
//! `contacts-STEP.vtp` and, when there are walls, `walls-STEP.vtp` ([`super::vtp`]), each
//! series listed with its times in `particles.pvd`, `contacts.pvd`, `walls.pvd`; with
//! [`VtkFormat::Legacy`], `state-STEP.vtk` ([`super::vtk`]). Every `liggghts_every` steps,
//! `dump-STEP.liggghts` and `pairs-STEP.liggghts` ([`super::dump`]). STEP has at least eight
//! digits.
//!
//! A `.pvd` is written whole after every file of its series (see [`super::write_with`]), so
//! an interrupted run leaves one that lists exactly the files that exist. A resumed run at
//! step K removes the stopped run's files past K (it writes them again) and continues each
//! collection from the files at or before K: no step is listed twice.

use super::out_dir::OutDir;
use crate::simulation::Simulation;
use crate::{Real, Result};
use std::io::Write;

/// The configuration is scene description: [`crate::case::output`].
pub use crate::case::output::{Snapshots, VtkFormat};

pub use super::series::{
    ALL, CONTACTS, DUMP, LEGACY, PAIRS, PARTICLES, Series, WALLS, is_snapshot,
};

/// Writes the snapshots a run is due, into its directory.
#[derive(Debug)]
pub struct Writer {
    every: Snapshots,
    dt: Real,
    /// The steps each collection lists: particles, walls, contacts.
    listed: [Vec<u64>; 3],
}

const COLLECTED: [Series; 3] = [PARTICLES, WALLS, CONTACTS];

impl Writer {
    /// A writer for a run at `step` with time step `dt` (s) into `out`: the files of every
    /// series past `step` are removed (a stopped run's, written again by this one) and each
    /// collection is written again, listing the files of its series at or before `step` that
    /// exist.
    pub fn open(out: &mut OutDir, every: Snapshots, step: u64, dt: Real) -> Result<Writer> {
        let stale: Vec<String> = out
            .listed()
            .filter(|name| {
                ALL.iter()
                    .any(|s| s.step_of(name).is_some_and(|k| k > step))
            })
            .map(String::from)
            .collect();
        for name in stale {
            out.remove(&name)?;
        }
        let mut w = Writer {
            every,
            dt,
            listed: Default::default(),
        };
        for (k, series) in COLLECTED.iter().enumerate() {
            let mut steps: Vec<u64> = out
                .listed()
                .filter_map(|name| series.step_of(name))
                .filter(|&s| out.file(&series.file(s)).is_file())
                .collect();
            steps.sort_unstable();
            w.listed[k] = steps;
            let held = out.owns(series.collection.expect("a collected series"));
            if held || !w.listed[k].is_empty() {
                w.write_collection(out, k)?;
            }
        }
        Ok(w)
    }

    /// Writes the snapshots due at `sim.step` (the first state of a fresh run included).
    pub fn write(&mut self, out: &mut OutDir, sim: &Simulation) -> Result<()> {
        let step = sim.step;
        let due = |every: u64| every > 0 && step.is_multiple_of(every);
        if due(self.every.vtk_every) {
            match self.every.vtk_format {
                VtkFormat::Legacy => out.write(&LEGACY.file(step), |w| {
                    super::vtk::write_to(w, &sim.particles, step, sim.time)
                })?,
                VtkFormat::Xml => {
                    type Writes = fn(&mut dyn Write, &Simulation) -> std::io::Result<()>;
                    let files: [(usize, Writes); 3] = [
                        (0, super::vtp::write_particles),
                        (1, super::vtp::write_walls),
                        (2, super::vtp::write_contacts),
                    ];
                    for (k, write) in files {
                        if k == 1 && sim.forces.walls.is_empty() {
                            continue;
                        }
                        out.write(&COLLECTED[k].file(step), |w| write(w, sim))?;
                        if self.listed[k].last() != Some(&step) {
                            self.listed[k].push(step);
                        }
                        self.write_collection(out, k)?;
                    }
                }
            }
        }
        if due(self.every.liggghts_every) {
            out.write(&DUMP.file(step), |w| super::dump::write_atoms(w, sim))?;
            out.write(&PAIRS.file(step), |w| super::dump::write_pairs(w, sim))?;
        }
        Ok(())
    }

    /// Writes the `k`-th collection, listing its steps.
    fn write_collection(&self, out: &mut OutDir, k: usize) -> Result<()> {
        let series = COLLECTED[k];
        let dt = self.dt;
        out.write(series.collection.expect("a collected series"), |w| {
            writeln!(w, "<?xml version=\"1.0\"?>")?;
            writeln!(
                w,
                "<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>"
            )?;
            for &step in &self.listed[k] {
                writeln!(
                    w,
                    "<DataSet timestep=\"{:e}\" part=\"0\" file=\"{}\"/>",
                    step as Real * dt,
                    series.file(step)
                )?;
            }
            writeln!(w, "</Collection>\n</VTKFile>")
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_series_knows_its_files_and_nothing_else() {
        assert_eq!(PARTICLES.file(42), "particles-00000042.vtp");
        assert_eq!(PARTICLES.step_of("particles-00000042.vtp"), Some(42));
        assert_eq!(DUMP.step_of("dump-123456789.liggghts"), Some(123456789));
        for name in [
            "particles-.vtp",
            "particles-1a.vtp",
            "particles-+1.vtp",
            "particles-1.vtk",
            "particles1.vtp",
            "walls-00000001.vtp.partial",
        ] {
            assert!(!is_snapshot(name), "{name}");
        }
        for name in ["walls.pvd", "pairs-00000000.liggghts", "state-00000100.vtk"] {
            assert!(is_snapshot(name), "{name}");
        }
    }
}
