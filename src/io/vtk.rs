//! VTK legacy polydata snapshots, readable by ParaView: one vertex per sphere with its id,
//! radius (for a Glyph filter scaled by radius), velocity and angular velocity.

use crate::particles::Particles;
use crate::{Real, Result};
use std::io::Write;
use std::path::Path;

/// Writes a snapshot of `p` at `step` and `time` (s).
pub fn write(path: &Path, p: &Particles, step: u64, time: Real) -> Result<()> {
    // Streamed, not built as one string (a large snapshot would raise the peak memory).
    super::write_with(path, |w| write_to(w, p, step, time))
}

/// Writes the snapshot to `s`.
pub fn write_to(s: &mut dyn Write, p: &Particles, step: u64, time: Real) -> std::io::Result<()> {
    let n = p.len();
    writeln!(
        s,
        "# vtk DataFile Version 3.0\ngbpm step {step} time {time:.9e} s\nASCII\nDATASET POLYDATA"
    )?;
    writeln!(s, "POINTS {n} double")?;
    for x in &p.position {
        writeln!(s, "{:.16e} {:.16e} {:.16e}", x.x, x.y, x.z)?;
    }
    writeln!(s, "VERTICES {n} {}", 2 * n)?;
    for i in 0..n {
        writeln!(s, "1 {i}")?;
    }
    writeln!(s, "POINT_DATA {n}\nSCALARS id int 1\nLOOKUP_TABLE default")?;
    for i in 0..n {
        writeln!(s, "{i}")?;
    }
    writeln!(s, "SCALARS radius double 1\nLOOKUP_TABLE default")?;
    for r in &p.radius {
        writeln!(s, "{r:.16e}")?;
    }
    for (name, field) in [("velocity", &p.velocity), ("omega", &p.omega)] {
        writeln!(s, "VECTORS {name} double")?;
        for v in field {
            writeln!(s, "{:.16e} {:.16e} {:.16e}", v.x, v.y, v.z)?;
        }
    }
    Ok(())
}
