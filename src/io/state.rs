//! `state.csv`: the state of every particle, `id,x,y,z,vx,vy,vz,wx,wy,wz,radius`, with 17
//! significant digits so that a file read back gives the same bits.

use crate::particles::Particles;
use crate::{Error, Real, Result, Vec3};
use std::io::Write;
use std::path::Path;

/// The header of state.csv.
pub const HEADER: &str = "id,x,y,z,vx,vy,vz,wx,wy,wz,radius";

/// Writes the state of `p` to `path`.
pub fn write(path: &Path, p: &Particles) -> Result<()> {
    // Streamed, not built as one string: a million spheres are 260 MB of text, which would
    // raise the run's peak memory by a third.
    super::write_with(path, |w| write_to(w, p))
}

/// Writes the state of `p` to `w`.
pub fn write_to(w: &mut dyn Write, p: &Particles) -> std::io::Result<()> {
    writeln!(w, "{HEADER}")?;
    for i in 0..p.len() {
        write!(w, "{i}")?;
        for v in [&p.position[i], &p.velocity[i], &p.omega[i]] {
            for c in v.iter() {
                write!(w, ",{c:.16e}")?;
            }
        }
        writeln!(w, ",{:.16e}", p.radius[i])?;
    }
    Ok(())
}

/// One row of a state file.
#[derive(Debug, Clone, PartialEq)]
pub struct StateRow {
    /// Particle id.
    pub id: usize,
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s.
    pub omega: Vec3,
    /// Radius, m.
    pub radius: Real,
}

/// Reads a state file written by [`write()`].
pub fn read(path: &Path) -> Result<Vec<StateRow>> {
    let bad = |reason: String| Error::Format {
        path: path.into(),
        reason,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let header = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .collect::<Vec<_>>()
        .join(",");
    if header != HEADER {
        return Err(bad(format!("header is `{header}`, expected `{HEADER}`")));
    }
    let mut rows = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(e.to_string()))?;
        let num = |k: usize| -> Result<Real> {
            record
                .get(k)
                .and_then(|s| s.parse().ok())
                .ok_or_else(|| bad(format!("row {}: column {k} is not a number", line + 2)))
        };
        let v = |k: usize| -> Result<Vec3> { Ok(Vec3::new(num(k)?, num(k + 1)?, num(k + 2)?)) };
        rows.push(StateRow {
            id: num(0)? as usize,
            position: v(1)?,
            velocity: v(4)?,
            omega: v(7)?,
            radius: num(10)?,
        });
    }
    Ok(rows)
}
