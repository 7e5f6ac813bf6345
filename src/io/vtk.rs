//! VTK legacy polydata snapshots, readable by ParaView: one vertex per sphere with its id,
//! radius (for a Glyph filter scaled by radius), velocity and angular velocity.

use crate::particles::Particles;
use crate::{Error, Real, Result};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// Writes a snapshot of `p` at `step` and `time` (s).
pub fn write(path: &Path, p: &Particles, step: u64, time: Real) -> Result<()> {
    let n = p.len();
    let mut s = String::with_capacity(n * 200 + 512);
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\ngbpm step {step} time {time:.9e} s\nASCII\nDATASET POLYDATA"
    );
    let _ = writeln!(s, "POINTS {n} double");
    for x in &p.position {
        let _ = writeln!(s, "{:.16e} {:.16e} {:.16e}", x.x, x.y, x.z);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}\nSCALARS id int 1\nLOOKUP_TABLE default");
    for i in 0..n {
        let _ = writeln!(s, "{i}");
    }
    let _ = writeln!(s, "SCALARS radius double 1\nLOOKUP_TABLE default");
    for r in &p.radius {
        let _ = writeln!(s, "{r:.16e}");
    }
    for (name, field) in [("velocity", &p.velocity), ("omega", &p.omega)] {
        let _ = writeln!(s, "VECTORS {name} double");
        for v in field {
            let _ = writeln!(s, "{:.16e} {:.16e} {:.16e}", v.x, v.y, v.z);
        }
    }
    let mut w = super::create(path)?;
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(|e| Error::io(path, e))
}
