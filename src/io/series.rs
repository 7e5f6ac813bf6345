//! The names of a run's snapshot series, `PREFIX-STEP.EXT`, and of their `.pvd` collections
//! (what [`super::snapshots`] writes and [`super::out_dir`] recognises as a run's own).

/// One series of files `PREFIX-STEP.EXT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Series {
    /// The name before the step.
    pub prefix: &'static str,
    /// The extension.
    pub ext: &'static str,
    /// The `.pvd` collection that lists it, if any.
    pub collection: Option<&'static str>,
}

/// The spheres, VTK XML.
pub const PARTICLES: Series = Series {
    prefix: "particles",
    ext: "vtp",
    collection: Some("particles.pvd"),
};
/// The walls, VTK XML.
pub const WALLS: Series = Series {
    prefix: "walls",
    ext: "vtp",
    collection: Some("walls.pvd"),
};
/// The contacts, VTK XML.
pub const CONTACTS: Series = Series {
    prefix: "contacts",
    ext: "vtp",
    collection: Some("contacts.pvd"),
};
/// The spheres, VTK legacy.
pub const LEGACY: Series = Series {
    prefix: "state",
    ext: "vtk",
    collection: None,
};
/// The spheres, LIGGGHTS `dump custom`.
pub const DUMP: Series = Series {
    prefix: "dump",
    ext: "liggghts",
    collection: None,
};
/// The contacts, LIGGGHTS `dump local`.
pub const PAIRS: Series = Series {
    prefix: "pairs",
    ext: "liggghts",
    collection: None,
};
/// Every series.
pub const ALL: [Series; 6] = [PARTICLES, WALLS, CONTACTS, LEGACY, DUMP, PAIRS];

impl Series {
    /// The file of `step`.
    pub fn file(&self, step: u64) -> String {
        format!("{}-{step:08}.{}", self.prefix, self.ext)
    }

    /// The step of `name` when it is a file of this series.
    pub fn step_of(&self, name: &str) -> Option<u64> {
        let digits = name
            .strip_prefix(self.prefix)?
            .strip_prefix('-')?
            .strip_suffix(self.ext)?
            .strip_suffix('.')?;
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        digits.parse().ok()
    }
}

/// True when `name` is a snapshot file or a collection of one of the series.
pub fn is_snapshot(name: &str) -> bool {
    ALL.iter()
        .any(|s| s.step_of(name).is_some() || s.collection == Some(name))
}
