//! The file formats LIGGGHTS inherited from LAMMPS and both still write: the `read_data`
//! file of spheres (`atom_style granular` in LIGGGHTS, `sphere` in LAMMPS: the same columns),
//! `dump custom` and `dump local` files, and the thermo table and timings of the log. One
//! reader for both codes; errors name the file and line.

use crate::case::Case;
use crate::harness::codes::outputs::{
    DumpAtom, Frame, Outputs, PairFrame, Thermo, at, ends_with_newline, finite, integer,
    read_output,
};
use crate::{Error, Real, Result, Vec3};
use std::fmt::Write as _;
use std::path::Path;

/// The `read_data` file of `case`'s spheres (ids from 1, type = material + 1, diameter,
/// density, position; velocities and spins), headed `title`.
pub(in crate::harness::codes) fn data_file(case: &Case, title: &str) -> String {
    let p = &case.particles;
    let (lo, hi) = (case.domain.min, case.domain.max);
    let mut s = String::new();
    let _ = writeln!(s, "{title} data file written by gbpm, case {}\n", case.name);
    let _ = writeln!(
        s,
        "{} atoms\n{} atom types\n",
        p.len(),
        case.materials.len()
    );
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "{:.17e} {:.17e} {axis}lo {axis}hi", lo[k], hi[k]);
    }
    if p.is_empty() {
        // A run filled by insertion: no Atoms section (LIGGGHTS wants none for 0 atoms).
        return s;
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

/// One block of a LAMMPS-style dump: its step, where it starts, its column names and its data
/// rows, each with its 1-based line.
struct DumpBlock<'a> {
    step: u64,
    /// Line of the count (`ITEM: NUMBER OF ...`'s value).
    count_line: usize,
    columns: Vec<&'a str>,
    rows: Vec<(usize, &'a str)>,
}

/// Splits a LAMMPS-style dump into its blocks; the steps must increase strictly (a frame
/// written twice is an error, not a second chance to match).
fn dump_blocks<'a>(
    path: &Path,
    text: &'a str,
    count_item: &str,
    data_item: &str,
) -> Result<Vec<DumpBlock<'a>>> {
    let bad = |line: usize, reason: String| at(path, line, reason);
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks: Vec<DumpBlock> = Vec::new();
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
        if let Some(prev) = blocks.last().map(|b| b.step)
            && step <= prev
        {
            return Err(bad(
                k + 2,
                format!(
                    "step {step} after step {prev}: steps must increase (a frame written twice or out of order)"
                ),
            ));
        }
        expect(k + 2, count_item)?;
        let count = number(k + 3)? as usize;
        expect(k + 4, "ITEM: BOX BOUNDS")?;
        for axis in 0..3 {
            box_bounds(
                path,
                k + 6 + axis,
                lines.get(k + 5 + axis).copied(),
                step,
                axis,
            )?;
        }
        let header = k + 8;
        expect(header, data_item)?;
        let columns: Vec<&str> = lines[header][data_item.len()..]
            .split_whitespace()
            .collect();
        let start = header + 1;
        let rows: Vec<(usize, &str)> = lines[start..]
            .iter()
            .take(count)
            .enumerate()
            .map(|(j, r)| (start + j + 1, *r))
            .collect();
        if rows.len() < count || rows.iter().any(|(_, r)| r.starts_with("ITEM:")) {
            return Err(bad(
                start + 1,
                format!(
                    "step {step}: {count} rows announced, fewer present (truncated or wrong count)"
                ),
            ));
        }
        blocks.push(DumpBlock {
            step,
            count_line: k + 4,
            columns,
            rows,
        });
        k = start + count;
    }
    Ok(blocks)
}

/// A line of a dump's `ITEM: BOX BOUNDS` (`lo hi`, a triclinic box's tilt after them): two
/// finite numbers, `lo` below `hi`; `line` is 1-based, `axis` 0 to 2.
fn box_bounds(path: &Path, line: usize, text: Option<&str>, step: u64, axis: usize) -> Result<()> {
    let axis = ["x", "y", "z"][axis];
    let fields: Vec<&str> = text.unwrap_or("").split_whitespace().collect();
    let (Some(lo), Some(hi)) = (fields.first(), fields.get(1)) else {
        return Err(at(
            path,
            line,
            format!("step {step}: expected the box's {axis} bounds `lo hi` (truncated?)"),
        ));
    };
    let lo = finite(path, line, &format!("box {axis}lo"), lo)?;
    let hi = finite(path, line, &format!("box {axis}hi"), hi)?;
    if lo >= hi {
        return Err(at(
            path,
            line,
            format!("step {step}: box bounds {axis}lo = {lo:e} >= {axis}hi = {hi:e}: not ordered"),
        ));
    }
    Ok(())
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// Parses a `dump custom` file with columns id radius x y z vx vy vz omegax omegay omegaz;
/// `atoms` is the expected atom count of every frame. Every frame must hold ids 1..=atoms once
/// each, every value a finite number (a positive radius), every row as many fields as the
/// header names: anything else is an error naming the line, so that a corrupt dump never
/// reaches a comparison.
pub fn read_dump(path: &Path, atoms: usize) -> Result<Vec<Frame>> {
    let text = read_output(path, "frame")?;
    let want = [
        "id", "radius", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz",
    ];
    let mut frames = Vec::new();
    for b in dump_blocks(path, &text, "ITEM: NUMBER OF ATOMS", "ITEM: ATOMS")? {
        let step = b.step;
        if b.rows.len() != atoms {
            return Err(at(
                path,
                b.count_line,
                format!("step {step}: {} atoms, expected {atoms}", b.rows.len()),
            ));
        }
        let index: Vec<usize> = want
            .iter()
            .map(|w| {
                b.columns.iter().position(|c| c == w).ok_or_else(|| {
                    at(
                        path,
                        b.count_line + 5,
                        format!("step {step}: missing column `{w}`"),
                    )
                })
            })
            .collect::<Result<_>>()?;
        let mut seen: Vec<Option<usize>> = vec![None; atoms];
        let mut list = Vec::with_capacity(atoms);
        for (line, row) in b.rows {
            let fields: Vec<&str> = row.split_whitespace().collect();
            if fields.len() != b.columns.len() {
                return Err(at(
                    path,
                    line,
                    format!(
                        "step {step}: {} fields where the header names {} columns (a truncated or joined row)",
                        fields.len(),
                        b.columns.len()
                    ),
                ));
            }
            let value = |k: usize| finite(path, line, want[k], fields[index[k]]);
            let v3 = |k: usize| -> Result<Vec3> {
                Ok(Vec3::new(value(k)?, value(k + 1)?, value(k + 2)?))
            };
            let id = integer(path, line, "id", fields[index[0]])?;
            if id == 0 || id > atoms {
                return Err(at(
                    path,
                    line,
                    format!("step {step}: id {id} is not one of the case's atoms 1 to {atoms}"),
                ));
            }
            if let Some(first) = seen[id - 1].replace(line) {
                return Err(at(
                    path,
                    line,
                    format!("step {step}: id {id} appears twice (first at line {first})"),
                ));
            }
            let radius = value(1)?;
            if radius <= 0.0 {
                return Err(at(path, line, format!("radius `{radius}` is not positive")));
            }
            list.push(DumpAtom {
                id: id - 1,
                radius,
                position: v3(2)?,
                velocity: v3(5)?,
                omega: v3(8)?,
            });
        }
        list.sort_by_key(|a| a.id);
        frames.push(Frame { step, atoms: list });
    }
    ends_with_newline(path, &text)?;
    Ok(frames)
}

/// Parses a `dump local` of contacting pairs (first two columns: the ids; LIGGGHTS's
/// `compute pair/gran/local id`, LAMMPS's `compute property/local patom1 patom2`) of a run of `atoms` atoms: each row two integer ids of different atoms in 1..=atoms, each pair
/// once per frame, as many fields as the header names; anything else is an error naming the
/// line.
pub fn read_pairs(path: &Path, atoms: usize) -> Result<Vec<PairFrame>> {
    let text = read_output(path, "frame of contact pairs")?;
    let mut frames = Vec::new();
    for b in dump_blocks(path, &text, "ITEM: NUMBER OF ENTRIES", "ITEM: ENTRIES")? {
        let step = b.step;
        if b.columns.len() < 2 {
            return Err(at(
                path,
                b.count_line + 5,
                format!(
                    "step {step}: expected two id columns, found {:?}",
                    b.columns
                ),
            ));
        }
        let mut pairs = Vec::with_capacity(b.rows.len());
        let mut seen = std::collections::HashMap::new();
        for (line, row) in b.rows {
            let fields: Vec<&str> = row.split_whitespace().collect();
            if fields.len() != b.columns.len() {
                return Err(at(
                    path,
                    line,
                    format!(
                        "step {step}: {} fields where the header names {} columns (a truncated or joined row)",
                        fields.len(),
                        b.columns.len()
                    ),
                ));
            }
            let a = integer(path, line, "id", fields[0])?;
            let c = integer(path, line, "id", fields[1])?;
            for id in [a, c] {
                if id == 0 || id > atoms {
                    return Err(at(
                        path,
                        line,
                        format!("step {step}: id {id} is not one of the case's atoms 1 to {atoms}"),
                    ));
                }
            }
            if a == c {
                return Err(at(
                    path,
                    line,
                    format!("step {step}: atom {a} paired with itself"),
                ));
            }
            let pair = (a.min(c) - 1, a.max(c) - 1);
            if let Some(first) = seen.insert(pair, line) {
                return Err(at(
                    path,
                    line,
                    format!(
                        "step {step}: the pair ({a}, {c}) appears twice (first at line {first})"
                    ),
                ));
            }
            pairs.push(pair);
        }
        pairs.sort_unstable();
        frames.push(PairFrame { step, pairs });
    }
    ends_with_newline(path, &text)?;
    Ok(frames)
}

/// The thermo table (`step atoms c_ket c_rke`, headed `Step Atoms ket rke`) and the loop time
/// (s) from the log of `program` (LIGGGHTS or LAMMPS). Inside the table, a line that starts
/// with a step must be a whole row of finite values, the steps increasing; other lines (the
/// program's warnings) are skipped. An `ERROR` line, no `Loop time of` line, or a bad one is
/// an error naming the line.
pub fn read_log(path: &Path, program: &str) -> Result<(Vec<Thermo>, Real)> {
    let text = read_output(path, "log")?;
    if let Some((n, l)) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.starts_with("ERROR"))
    {
        return Err(at(path, n + 1, format!("{program} stopped with `{l}`")));
    }
    let mut rows: Vec<Thermo> = Vec::new();
    let mut in_table = false;
    let mut loop_time = None;
    // Where the optional columns sit, from the table's header: LIGGGHTS prints the names
    // without their `c_`, `v_`, `f_` prefix (LAMMPS with it), a variable's cut to 8 characters (`discharg`).
    let mut header: Vec<String> = Vec::new();
    let column = |header: &[String], name: &str| {
        header
            .iter()
            .position(|h| name.starts_with(h.as_str()) && h.len() >= 8.min(name.len()))
    };
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.first() == Some(&"Step") && (fields.contains(&"c_ket") || fields.contains(&"ket"))
        {
            in_table = true;
            let bare = |f: &str| {
                let f = ["c_", "v_", "f_"]
                    .iter()
                    .find_map(|p| f.strip_prefix(p))
                    .unwrap_or(f);
                f.to_string()
            };
            header = fields.iter().map(|f| bare(f)).collect();
        } else if let Some(rest) = line.strip_prefix("Loop time of ") {
            in_table = false;
            let t = rest.split_whitespace().next().unwrap_or("");
            let t = finite(path, n, "loop time", t)?;
            if t < 0.0 || loop_time.replace(t).is_some() {
                return Err(at(
                    path,
                    n,
                    "a negative or second loop time: one run per log expected",
                ));
            }
        } else if in_table && let Some(step) = fields.first().and_then(|f| f.parse::<u64>().ok()) {
            if fields.len() != header.len() || header.len() < 4 {
                return Err(at(
                    path,
                    n,
                    format!(
                        "thermo row of {} fields under a header of {} (step atoms ket rke \
                         [v_discharged] [f_mK[4..6]] [cpu]): truncated?",
                        fields.len(),
                        header.len()
                    ),
                ));
            }
            let (atoms, ke, rke) = (fields[1], fields[2], fields[3]);
            let atoms = integer(path, n, "atom count", atoms)?;
            let discharged = match column(&header, "discharged") {
                Some(k) => finite(path, n, "discharged", fields[k])?,
                None => 0.0,
            };
            // The torque columns of the first turning mesh, `f_mK[4]` to `f_mK[6]`.
            let torque_at = header
                .iter()
                .position(|h| h.starts_with('m') && h.ends_with("[4]"));
            let turning_wall_torque = match torque_at {
                Some(k) if k + 2 < fields.len() => Some([
                    finite(path, n, "torque x", fields[k])?,
                    finite(path, n, "torque y", fields[k + 1])?,
                    finite(path, n, "torque z", fields[k + 2])?,
                ]),
                _ => None,
            };
            if let Some(prev) = rows.last().map(|t| t.step)
                && step <= prev
            {
                return Err(at(
                    path,
                    n,
                    format!("step {step} after step {prev}: thermo steps must increase"),
                ));
            }
            rows.push(Thermo {
                step,
                kinetic_energy: finite(path, n, "ket", ke)?,
                rotational_energy: finite(path, n, "rke", rke)?,
                atoms,
                discharged_mass_kg: discharged,
                turning_wall_torque,
                wall_clock_s: match column(&header, "CPU") {
                    Some(k) => Some(finite(path, n, "cpu", fields[k])?),
                    None => None,
                },
            });
        }
    }
    let loop_time = loop_time.ok_or_else(|| Error::Format {
        path: path.into(),
        reason: "no `Loop time of` line: the run did not finish (truncated log?)".into(),
    })?;
    ends_with_newline(path, &text)?;
    Ok((rows, loop_time))
}

/// The time split LIGGGHTS prints after a run (`Pair  time (%) = 3.6 (76.1)`) or LAMMPS's
/// task timing table (`Pair    | 0.0002 | 0.0002 | 0.0002 |   0.0 |  8.85`, its average
/// column): (section, s).
pub(crate) fn read_time_split(path: &Path) -> Result<Vec<(String, Real)>> {
    let text = read_text(path)?;
    Ok(text
        .lines()
        .filter_map(|line| {
            if let Some((name, rest)) = line.split_once(" time (%) = ") {
                let seconds = rest.split_whitespace().next()?.parse().ok()?;
                return Some((name.trim().to_string(), seconds));
            }
            // LAMMPS: `Section | min | avg | max | %varavg | %total`; `Other` has only avg.
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            if cells.len() != 6 || cells[0] == "Section" {
                return None;
            }
            let seconds = cells[2].parse().ok()?;
            Some((cells[0].to_string(), seconds))
        })
        .collect())
}

/// What a LIGGGHTS or LAMMPS run of `case` wrote in `dir` (`program` names it in the log's
/// errors): the dump and pairs files of `files` where the case keeps its spheres (none are
/// read where they come and go), and the log's thermo table and loop time.
pub(in crate::harness::codes) fn read_outputs(
    case: &Case,
    dir: &Path,
    files: crate::harness::codes::OutputFiles,
    program: &str,
) -> Result<Outputs> {
    let n = case.particles.len();
    let (frames, pairs) = match case.has_flow() {
        false => (
            read_dump(&dir.join(files.frames), n)?,
            read_pairs(&dir.join(files.pairs), n)?,
        ),
        true => (Vec::new(), Vec::new()),
    };
    let (thermo, wall_time_s) = read_log(&dir.join(files.thermo), program)?;
    Ok(Outputs {
        frames,
        pairs,
        thermo,
        wall_time_s,
    })
}
