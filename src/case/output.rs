//! What a scene asks to be written besides its state: which snapshots, in which format, how
//! often. Written by [`crate::io::snapshots`].

use serde::{Deserialize, Serialize};

/// The format of the VTK snapshots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VtkFormat {
    /// VTK XML PolyData (`.vtp`, binary) with `.pvd` collections; spheres, walls, contacts.
    #[default]
    Xml,
    /// VTK legacy ASCII polydata (`.vtk`), the spheres only.
    Legacy,
}

impl VtkFormat {
    /// The names accepted in a case or scenario file.
    pub const NAMES: [&'static str; 2] = ["xml", "legacy"];
}

/// Which snapshots a run writes and how often.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Snapshots {
    /// VTK snapshots every this many steps; 0 is none.
    pub vtk_every: u64,
    /// Their format.
    pub vtk_format: VtkFormat,
    /// LIGGGHTS dumps every this many steps; 0 is none.
    pub liggghts_every: u64,
}
