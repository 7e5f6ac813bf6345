//! LIGGGHTS dumps of a simulation's state, one frame a file, so that LIGGGHTS's tools
//! (`read_dump`, `rerun`, LPP/Pizza.py's `dump` class) read gbpm's runs.
//!
//! - [`write_atoms`]: the file LIGGGHTS 3.8 writes for
//!   `dump d all custom N FILE id type x y z vx vy vz fx fy fz omegax omegay omegaz radius`
//!   with `dump_modify d sort id format "%d %d" + " %.16e" x 13` (17 significant digits: a
//!   value reads back to its bits).
//! - [`write_pairs`]: the file of `compute pgl all pair/gran/local pos id force force_normal`
//!   and `dump d all local N FILE` [`PAIR_COLUMNS`] (the ids first, as gbpm's reader and
//!   its decks' `pairs.txt` have them): per sphere-sphere contact, the two ids, the periodic
//!   flag (1 across a periodic face), both centres (j's nearest image), the total force on
//!   the first sphere and its normal part (see [`super::contacts`]). Sphere-wall contacts
//!   (`compute wall/gran/local`) are not written.
//!
//! Ids are LIGGGHTS's, gbpm's index + 1; the atom type is the material's index + 1. The box
//! is the domain, its axes `pp` where periodic and `ff` otherwise. Every line ends with a
//! space, as LIGGGHTS writes them.

use super::contacts;
use crate::simulation::Simulation;
use std::io::Write;

/// The columns of [`write_atoms`].
pub const ATOM_COLUMNS: &str = "id type x y z vx vy vz fx fy fz omegax omegay omegaz radius";

/// The columns of [`write_pairs`]: in `compute pair/gran/local pos id force force_normal`'s
/// numbering (pos 1-6, id 7-9, force 10-12, force_normal 13-15), the ids first.
pub const PAIR_COLUMNS: &str = "c_pgl[7] c_pgl[8] c_pgl[9] c_pgl[1] c_pgl[2] c_pgl[3] c_pgl[4] \
     c_pgl[5] c_pgl[6] c_pgl[10] c_pgl[11] c_pgl[12] c_pgl[13] c_pgl[14] c_pgl[15]";

fn header(
    w: &mut dyn Write,
    sim: &Simulation,
    count_item: &str,
    count: usize,
) -> std::io::Result<()> {
    let d = &sim.domain;
    let flags = d.periodic.map(|p| if p { "pp" } else { "ff" });
    writeln!(
        w,
        "ITEM: TIMESTEP\n{}\nITEM: {count_item}\n{count}\nITEM: BOX BOUNDS {}",
        sim.step,
        flags.join(" ")
    )?;
    for k in 0..3 {
        writeln!(w, "{:.16e} {:.16e}", d.min[k], d.max[k])?;
    }
    Ok(())
}

/// Writes the spheres of `sim` as a `dump custom` frame (see the module's doc).
pub fn write_atoms(w: &mut dyn Write, sim: &Simulation) -> std::io::Result<()> {
    let p = &sim.particles;
    header(w, sim, "NUMBER OF ATOMS", p.len())?;
    writeln!(w, "ITEM: ATOMS {ATOM_COLUMNS} ")?;
    for k in 0..p.len() {
        write!(w, "{} {}", k + 1, p.material[k] as usize + 1)?;
        for v in [&p.position[k], &p.velocity[k], &p.force[k], &p.omega[k]] {
            write!(w, " {:.16e} {:.16e} {:.16e}", v.x, v.y, v.z)?;
        }
        writeln!(w, " {:.16e} ", p.radius[k])?;
    }
    Ok(())
}

/// Writes the sphere-sphere contacts of `sim` as a `dump local` frame (see the module's doc).
pub fn write_pairs(w: &mut dyn Write, sim: &Simulation) -> std::io::Result<()> {
    header(w, sim, "NUMBER OF ENTRIES", contacts::count(sim))?;
    writeln!(w, "ITEM: ENTRIES {PAIR_COLUMNS} ")?;
    for c in contacts::pair_forces(sim) {
        write!(w, "{} {} {}", c.i + 1, c.j + 1, c.periodic as u8)?;
        let normal = c.normal_force * c.normal;
        for v in [&c.xi, &c.xj, &c.force_i, &normal] {
            write!(w, " {:.16e} {:.16e} {:.16e}", v.x, v.y, v.z)?;
        }
        writeln!(w, " ")?;
    }
    Ok(())
}
