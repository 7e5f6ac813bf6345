//! LIGGGHTS 3.8: the input deck and `read_data` file written from a [`Case`], and parsers for
//! what the deck makes LIGGGHTS write (`dump custom`, `dump local` of `compute pair/gran/local`,
//! the thermo table and loop time of the log).
//!
//! Conventions that differ from gbpm, and how the deck handles them:
//! - LIGGGHTS atom ids start at 1; gbpm's at 0 (the deck writes id + 1, the parsers subtract 1);
//! - LIGGGHTS computes the mass from diameter and density itself (same formula, rounding may
//!   differ in the last bit);
//! - the normal force is clamped at zero only with `limitForce on`, which the deck sets from
//!   the case's `limit_force`;
//! - LIGGGHTS keeps a pair's shear history after separation until the next neighbour-list
//!   rebuild; gbpm forgets it at once (see the README);
//! - `dump local` prints with `%g` (6 significant digits): good for ids, not for values.

use crate::case::Case;
use crate::case::file::NormalKind;
use crate::{Error, Real, Result, Vec3};
use std::fmt::Write as _;
use std::path::Path;

/// The deck's file names, relative to its directory.
pub const DECK: &str = "deck.in";
/// The `read_data` file.
pub const DATA: &str = "data.lmp";
/// The per-atom dump.
pub const DUMP: &str = "dump.txt";
/// The contacting-pairs dump.
pub const PAIRS: &str = "pairs.txt";
/// The log.
pub const LOG: &str = "log.liggghts";

fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Writes `deck.in` and `data.lmp` for `case` into `dir`.
pub fn write_deck(case: &Case, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    write_file(&dir.join(DATA), &data_file(case))?;
    write_file(&dir.join(DECK), &deck(case))
}

fn data_file(case: &Case) -> String {
    let p = &case.particles;
    let (lo, hi) = (case.domain.min, case.domain.max);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "LIGGGHTS data file written by gbpm, case {}\n",
        case.name
    );
    let _ = writeln!(
        s,
        "{} atoms\n{} atom types\n",
        p.len(),
        case.materials.len()
    );
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "{:.17e} {:.17e} {axis}lo {axis}hi", lo[k], hi[k]);
    }
    let _ = writeln!(s, "\nAtoms\n");
    for i in 0..p.len() {
        let x = p.position[i];
        let m = p.material[i] as usize;
        let _ = writeln!(
            s,
            "{} {} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            i + 1,
            m + 1,
            2.0 * p.radius[i],
            case.materials.list[m].density,
            x.x,
            x.y,
            x.z
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for i in 0..p.len() {
        let (v, w) = (p.velocity[i], p.omega[i]);
        let _ = writeln!(
            s,
            "{} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
            i + 1,
            v.x,
            v.y,
            v.z,
            w.x,
            w.y,
            w.z
        );
    }
    s
}

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

/// `fix property/global NAME peratomtypepair N v11 v12 ... vNN` of a pair value.
fn per_pair(
    case: &Case,
    fix: &str,
    name: &str,
    value: impl Fn(&crate::case::materials::PairValues) -> Real,
) -> String {
    let m = &case.materials;
    let mut s = format!(
        "fix {fix} all property/global {name} peratomtypepair {}",
        m.len()
    );
    for a in 0..m.len() {
        for b in 0..m.len() {
            let _ = write!(s, " {:.17e}", value(m.pair(a, b)));
        }
    }
    s + "\n"
}

/// `fix property/global NAME peratomtype v1 ... vN` of a material value.
fn per_type(
    case: &Case,
    fix: &str,
    name: &str,
    value: impl Fn(&crate::case::materials::Material) -> Real,
) -> String {
    let mut s = format!("fix {fix} all property/global {name} peratomtype");
    for m in &case.materials.list {
        let _ = write!(s, " {:.17e}", value(m));
    }
    s + "\n"
}

/// The model part of `pair_style gran` and `fix wall/gran`, and its `fix property/global` lines.
fn model(case: &Case) -> (String, String, String) {
    let c = &case.materials;
    match c.normal {
        NormalKind::Hooke => (
            "model hooke/stiffness tangential history".into(),
            format!(
                "absolute_damping on tangential_damping {} limitForce {}",
                on_off(c.tangential_damping),
                on_off(c.limit_force)
            ),
            [
                per_pair(case, "m1", "kn", |v| v.kn),
                per_pair(case, "m2", "kt", |v| v.kt),
                per_pair(case, "m3", "gamman_abs", |v| v.gamma_n),
                per_pair(case, "m4", "gammat_abs", |v| v.gamma_t),
                per_pair(case, "m5", "coefficientFriction", |v| v.friction),
            ]
            .concat(),
        ),
        NormalKind::Hertz => (
            "model hertz tangential history".into(),
            format!(
                "tangential_damping {} limitForce {}",
                on_off(c.tangential_damping),
                on_off(c.limit_force)
            ),
            [
                per_type(case, "m1", "youngsModulus", |m| m.youngs_modulus),
                per_type(case, "m2", "poissonsRatio", |m| m.poisson_ratio),
                per_pair(case, "m3", "coefficientRestitution", |v| v.restitution),
                per_pair(case, "m5", "coefficientFriction", |v| v.friction),
            ]
            .concat(),
        ),
    }
}

/// LIGGGHTS 3.8 refuses Young's moduli above this in SI units unless `hard_particles yes`.
const SOFT_PARTICLES_MAX_E: Real = 1e9;

fn deck(case: &Case) -> String {
    let (model, keywords, properties) = model(case);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LIGGGHTS 3.8 deck written by gbpm for case {}; run: liggghts -in {DECK}",
        case.name
    );
    s.push_str(
        "atom_style granular\natom_modify map array\ncommunicate single vel yes\nboundary f f f\nnewton off\nunits si\nprocessors 1 1 1\n",
    );
    if case
        .materials
        .list
        .iter()
        .any(|m| m.youngs_modulus > SOFT_PARTICLES_MAX_E)
    {
        s.push_str("hard_particles yes\n");
    }
    let _ = writeln!(s, "read_data {DATA}");
    let _ = writeln!(s, "neighbor {:.17e} bin\nneigh_modify delay 0", case.skin());
    let _ = writeln!(s, "pair_style gran {model} {keywords}\npair_coeff * *");
    s.push_str(&properties);
    let _ = writeln!(s, "timestep {:.17e}", case.dt);
    let g = case.gravity;
    if g.x == 0.0 && g.y == 0.0 && g.z < 0.0 {
        let _ = writeln!(s, "fix gravi all gravity {:.17e} vector 0.0 0.0 -1.0", -g.z);
    } else if g != Vec3::zeros() {
        let u = g / g.norm();
        let _ = writeln!(
            s,
            "fix gravi all gravity {:.17e} vector {:.17e} {:.17e} {:.17e}",
            g.norm(),
            u.x,
            u.y,
            u.z
        );
    }
    for (k, w) in case.walls.iter().enumerate() {
        let _ = writeln!(
            s,
            "fix wall{k} all wall/gran {model} primitive type {} {} {:.17e} {keywords}",
            w.material + 1,
            w.liggghts_primitive(),
            w.position
        );
    }
    s.push_str("fix integr all nve/sphere\n");
    s.push_str(
        "compute ket all ke\ncompute rke all erotate/sphere\ncompute pgl all pair/gran/local id\n",
    );
    let _ = writeln!(
        s,
        "thermo_style custom step atoms c_ket c_rke\nthermo_modify norm no format float %.16e\nthermo {}",
        case.dump_every
    );
    let every = case.frame_every();
    let _ = writeln!(
        s,
        "dump d1 all custom {every} {DUMP} id radius x y z vx vy vz omegax omegay omegaz"
    );
    let _ = writeln!(
        s,
        "dump_modify d1 sort id format \"%d{}\"",
        " %.16e".repeat(10)
    );
    let _ = writeln!(s, "dump d2 all local {every} {PAIRS} c_pgl[1] c_pgl[2]");
    let _ = writeln!(s, "run {}", case.steps);
    s
}

/// One atom of a dump frame (gbpm's 0-based id).
#[derive(Debug, Clone, PartialEq)]
pub struct DumpAtom {
    /// gbpm id (LIGGGHTS id - 1).
    pub id: usize,
    /// Radius, m.
    pub radius: Real,
    /// Position, m.
    pub position: Vec3,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s.
    pub omega: Vec3,
}

/// A dump frame: the step and its atoms sorted by id.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Step.
    pub step: u64,
    /// Atoms, sorted by id.
    pub atoms: Vec<DumpAtom>,
}

/// A frame of contacting pairs (gbpm ids, lower first, sorted).
#[derive(Debug, Clone, PartialEq)]
pub struct PairFrame {
    /// Step.
    pub step: u64,
    /// Contacting pairs.
    pub pairs: Vec<(usize, usize)>,
}

/// One block of a LAMMPS-style dump: step, row count, column names, data lines.
type DumpBlock<'a> = (u64, usize, Vec<&'a str>, Vec<&'a str>);

/// Splits a LAMMPS-style dump into its blocks.
fn dump_blocks<'a>(
    path: &Path,
    text: &'a str,
    count_item: &str,
    data_item: &str,
) -> Result<Vec<DumpBlock<'a>>> {
    let bad = |line: usize, reason: String| Error::Format {
        path: path.into(),
        reason: format!("line {line}: {reason}"),
    };
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if lines[k].trim().is_empty() {
            k += 1;
            continue;
        }
        let expect = |k: usize, item: &str| -> Result<()> {
            match lines.get(k) {
                Some(l) if l.starts_with(item) => Ok(()),
                Some(l) => Err(bad(k + 1, format!("expected `{item}`, found `{l}`"))),
                None => Err(bad(
                    k + 1,
                    format!("file ends where `{item}` was expected (truncated?)"),
                )),
            }
        };
        let number = |k: usize| -> Result<u64> {
            lines
                .get(k)
                .and_then(|l| l.trim().parse().ok())
                .ok_or_else(|| bad(k + 1, "expected a whole number (truncated?)".into()))
        };
        expect(k, "ITEM: TIMESTEP")?;
        let step = number(k + 1)?;
        expect(k + 2, count_item)?;
        let count = number(k + 3)? as usize;
        expect(k + 4, "ITEM: BOX BOUNDS")?;
        let header = k + 8;
        expect(header, data_item)?;
        let columns: Vec<&str> = lines[header][data_item.len()..]
            .split_whitespace()
            .collect();
        let start = header + 1;
        let rows: Vec<&str> = lines[start..].iter().take(count).copied().collect();
        if rows.len() < count || rows.iter().any(|r| r.starts_with("ITEM:")) {
            return Err(bad(
                start + 1,
                format!(
                    "step {step}: {count} rows announced, fewer present (truncated or wrong count)"
                ),
            ));
        }
        blocks.push((step, count, columns, rows));
        k = start + count;
    }
    Ok(blocks)
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Parses a `dump custom` file with columns id radius x y z vx vy vz omegax omegay omegaz;
/// `atoms` is the expected atom count of every frame.
pub fn read_dump(path: &Path, atoms: usize) -> Result<Vec<Frame>> {
    let text = read_text(path)?;
    let bad = |reason: String| Error::Format {
        path: path.into(),
        reason,
    };
    let mut frames = Vec::new();
    for (step, count, columns, rows) in
        dump_blocks(path, &text, "ITEM: NUMBER OF ATOMS", "ITEM: ATOMS")?
    {
        if count != atoms {
            return Err(bad(format!("step {step}: {count} atoms, expected {atoms}")));
        }
        let want = [
            "id", "radius", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz",
        ];
        let index: Vec<usize> = want
            .iter()
            .map(|w| {
                columns
                    .iter()
                    .position(|c| c == w)
                    .ok_or_else(|| bad(format!("step {step}: missing column `{w}`")))
            })
            .collect::<Result<_>>()?;
        let mut list = Vec::with_capacity(count);
        for row in rows {
            let fields: Vec<&str> = row.split_whitespace().collect();
            let value = |k: usize| -> Result<Real> {
                fields
                    .get(index[k])
                    .and_then(|f| f.parse().ok())
                    .ok_or_else(|| {
                        bad(format!(
                            "step {step}: row `{row}`: column `{}` missing or not a number",
                            want[k]
                        ))
                    })
            };
            let v3 = |k: usize| -> Result<Vec3> {
                Ok(Vec3::new(value(k)?, value(k + 1)?, value(k + 2)?))
            };
            let id = value(0)? as usize;
            if id == 0 {
                return Err(bad(format!(
                    "step {step}: atom id 0 (LIGGGHTS ids start at 1)"
                )));
            }
            list.push(DumpAtom {
                id: id - 1,
                radius: value(1)?,
                position: v3(2)?,
                velocity: v3(5)?,
                omega: v3(8)?,
            });
        }
        list.sort_by_key(|a| a.id);
        frames.push(Frame { step, atoms: list });
    }
    Ok(frames)
}

/// Parses the `dump local` of `compute pair/gran/local id` (first two columns: the ids).
pub fn read_pairs(path: &Path) -> Result<Vec<PairFrame>> {
    let text = read_text(path)?;
    let bad = |reason: String| Error::Format {
        path: path.into(),
        reason,
    };
    let mut frames = Vec::new();
    for (step, _, columns, rows) in
        dump_blocks(path, &text, "ITEM: NUMBER OF ENTRIES", "ITEM: ENTRIES")?
    {
        if columns.len() < 2 {
            return Err(bad(format!(
                "step {step}: expected two id columns, found {columns:?}"
            )));
        }
        let mut pairs = Vec::with_capacity(rows.len());
        for row in rows {
            let ids: Vec<Real> = row
                .split_whitespace()
                .take(2)
                .filter_map(|f| f.parse().ok())
                .collect();
            let [a, b] = ids[..] else {
                return Err(bad(format!("step {step}: row `{row}` lacks two ids")));
            };
            let (a, b) = (a as usize - 1, b as usize - 1);
            pairs.push((a.min(b), a.max(b)));
        }
        pairs.sort_unstable();
        frames.push(PairFrame { step, pairs });
    }
    Ok(frames)
}

/// One row of the thermo table: step, translational and rotational kinetic energy (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thermo {
    /// Step.
    pub step: u64,
    /// Translational kinetic energy, J.
    pub kinetic_energy: Real,
    /// Rotational kinetic energy, J.
    pub rotational_energy: Real,
}

/// The thermo table (`step atoms c_ket c_rke`, headed `Step Atoms ket rke`) and the loop time
/// (s) from a LIGGGHTS log.
pub fn read_log(path: &Path) -> Result<(Vec<Thermo>, Real)> {
    let text = read_text(path)?;
    let bad = |reason: String| Error::Format {
        path: path.into(),
        reason,
    };
    let mut rows = Vec::new();
    let mut in_table = false;
    let mut loop_time = None;
    for line in text.lines() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.first() == Some(&"Step") && (fields.contains(&"c_ket") || fields.contains(&"ket"))
        {
            in_table = true;
        } else if let Some(rest) = line.strip_prefix("Loop time of ") {
            in_table = false;
            loop_time = rest.split_whitespace().next().and_then(|t| t.parse().ok());
        } else if in_table && fields.len() == 4 {
            let (Ok(step), Ok(ke), Ok(rke)) =
                (fields[0].parse(), fields[2].parse(), fields[3].parse())
            else {
                continue;
            };
            rows.push(Thermo {
                step,
                kinetic_energy: ke,
                rotational_energy: rke,
            });
        }
    }
    if let Some(l) = text.lines().find(|l| l.starts_with("ERROR")) {
        return Err(bad(format!("LIGGGHTS stopped with `{l}`")));
    }
    let loop_time = loop_time.ok_or_else(|| {
        bad("no `Loop time of` line: the run did not finish (truncated log?)".into())
    })?;
    Ok((rows, loop_time))
}

/// The time split LIGGGHTS prints after a run (`Pair  time (%) = 3.6 (76.1)`): (section, s).
pub fn read_time_split(path: &Path) -> Result<Vec<(String, Real)>> {
    let text = read_text(path)?;
    Ok(text
        .lines()
        .filter_map(|line| {
            let (name, rest) = line.split_once(" time (%) = ")?;
            let seconds = rest.split_whitespace().next()?.parse().ok()?;
            Some((name.trim().to_string(), seconds))
        })
        .collect())
}
