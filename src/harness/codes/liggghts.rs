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
//!   rebuild; gbpm forgets it at once (see docs/physics.md);
//! - `dump local` prints with `%g` (6 significant digits): good for ids, not for values.

use super::outputs::{
    DumpAtom, Frame, PairFrame, Thermo, at, ends_with_newline, finite, integer, read_output,
};
use crate::case::Case;
use crate::case::file::NormalKind;
use crate::mesh::TriMesh;
use crate::walls::Shape;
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

/// Writes `deck.in`, `data.lmp` and each mesh wall's `meshK.stl` for `case` into `dir`.
pub fn write_deck(case: &Case, dir: &Path) -> Result<()> {
    let walls = deck_walls(case)?;
    let inserts = deck_insertions(case)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    write_file(&dir.join(DATA), &data_file(case))?;
    for (k, w) in walls.iter().enumerate() {
        if let DeckWall::Mesh(mesh, _) = w {
            write_file(
                &dir.join(format!("mesh{k}.stl")),
                &ascii_stl(mesh, &format!("mesh{k}")),
            )?;
        }
    }
    write_file(&dir.join(DECK), &deck(case, &walls, &inserts))
}

/// The smallest prime >= `n`: LIGGGHTS wants its seeds prime and > 10000.
fn prime_at_least(n: u64) -> u64 {
    let prime = |k: u64| {
        k >= 2
            && (2..)
                .take_while(|d| d * d <= k)
                .all(|d| !k.is_multiple_of(d))
    };
    (n..).find(|&k| prime(k)).expect("primes are unbounded")
}

/// The insertions as `fix particletemplate/sphere`, `fix particledistribution/discrete/
/// numberbased`, a `region block` and `fix insert/rate/region` (the same rate, batch interval,
/// count, velocity and attempts; LIGGGHTS draws its own positions: statistics only). Each
/// insertion `K` is the fix `insK`, whose second output is the mass it inserted.
fn deck_insertions(case: &Case) -> Result<String> {
    use crate::flow::Draw;
    let mut s = String::new();
    for (k, ins) in case.insertions.iter().enumerate() {
        if let Draw::Uniform(_) = ins.radius.kind {
            return Err(Error::NotExpressible {
                code: "liggghts",
                reason: format!(
                    "insert {k}: LIGGGHTS's templates take constant radii (a uniform draw \
                         would be a discrete list of them)"
                ),
            });
        }
        let templates = ins.radius.fractions().len();
        if k >= 10 || templates > 98 {
            return Err(Error::NotExpressible {
                code: "liggghts",
                reason: format!(
                    "insert {k}: the deck writes at most 10 insertions of at most 98 radii \
                     (their seeds must stay distinct primes below 2^31)"
                ),
            });
        }
        // Distinct primes for the distribution (j = 0), the templates and the insertion
        // (j = 99): 200 apart before rounding up, more than any gap between primes there.
        let seed = |j: u64| {
            prime_at_least(10_007 + 200 * (j + 100 * (k as u64 + 10 * (ins.seed % 10_000))))
        };
        let mut templates = Vec::new();
        for (j, (r, f)) in ins.radius.fractions().iter().enumerate() {
            let _ = writeln!(
                s,
                "fix ins{k}t{j} all particletemplate/sphere {} atom_type {} density constant \
                 {:.17e} radius constant {:.17e}",
                seed(j as u64 + 1),
                ins.material + 1,
                ins.density,
                r
            );
            templates.push(format!("ins{k}t{j} {f:.17e}"));
        }
        let _ = writeln!(
            s,
            "fix ins{k}d all particledistribution/discrete/numberbased {} {} {}",
            seed(0),
            templates.len(),
            templates.join(" ")
        );
        let (lo, hi) = (ins.min, ins.max);
        let _ = writeln!(
            s,
            "region ins{k}r block {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} units box",
            lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
        );
        let v = ins.velocity;
        let _ = writeln!(
            s,
            "fix ins{k} all insert/rate/region seed {} distributiontemplate ins{k}d nparticles {} \
             particlerate {:.17e} insert_every {} overlapcheck yes maxattempt {} vel constant \
             {:.17e} {:.17e} {:.17e} region ins{k}r ntry_mc 100000",
            seed(99),
            ins.count,
            ins.rate,
            ins.every,
            ins.attempts,
            v.x,
            v.y,
            v.z
        );
    }
    Ok(s)
}

/// How a wall goes into the deck.
enum DeckWall {
    /// `fix wallK all wall/gran ... primitive type T <this>`.
    Primitive(String),
    /// `fix mK all mesh/surface file meshK.stl` (this mesh), in the one mesh wall fix, moved by
    /// this `fix move/mesh` style if any.
    Mesh(std::sync::Arc<TriMesh>, Option<String>),
}

/// A plane as a square of two triangles in it, centred where the domain's centre projects on
/// it, as large as stays inside LIGGGHTS's box for the whole run (LIGGGHTS drops mesh
/// elements that leave it): half side half the box's smallest extent, less the distance the
/// run moves it, less 1 %. Its front is the plane's normal side; LIGGGHTS's meshes are double-
/// sided where gbpm's planes push a sphere behind them to the front, the same while the spheres
/// stay in front, and over the square, not near its rim (the case must keep them there).
fn plane_as_mesh(case: &Case, k: usize) -> Result<TriMesh> {
    let w = &case.walls[k];
    let (min, max) = (case.domain.min, case.domain.max);
    let centre = 0.5 * (min + max);
    let normal = w.shape.normal_at(&centre);
    let point = centre - w.shape.distance(&centre) * normal;
    let t = case.steps as Real * case.dt;
    let travel = w.motion.velocity * t;
    let half = 0.5 * 0.99 * (max - min).min() - travel.norm();
    // Two tangents completing the normal to a right-handed frame.
    let helper = if normal.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = normal.cross(&helper).normalize();
    let v = normal.cross(&u);
    let corners: Vec<Vec3> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(a, b)| point + half * (a * u + b * v))
        .collect();
    let inside = |x: &Vec3| (0..3).all(|i| x[i] > min[i] && x[i] < max[i]);
    let stays = corners.iter().all(|c| inside(c) && inside(&(c + travel)));
    if !(half > 0.0 && stays) || w.motion.angular_velocity != Vec3::zeros() {
        return Err(Error::NotExpressible {
            code: "liggghts",
            reason: format!(
                "wall {k} ({}): as a LIGGGHTS mesh it must stay inside the box all run: a larger [domain], or a plane that does not turn",
                w.describe()
            ),
        });
    }
    // (u, v, normal) is right-handed, so counter-clockwise in (u, v) faces the normal.
    TriMesh::from_triangles(corners, vec![[0, 1, 2], [0, 2, 3]])
}

/// Each wall as a LIGGGHTS primitive (`zplane 0.0`, `zcylinder R cx cy`: still axis-aligned
/// planes and cylinders) or a mesh (`fix mesh/surface`, moved by `fix move/mesh linear` or
/// `rotate`): meshes, and planes of any other orientation or moving, as a square of two
/// triangles. Refused: moving cylinders, a wall both translating and turning (LIGGGHTS's
/// `rotate` keeps its origin still).
fn deck_walls(case: &Case) -> Result<Vec<DeckWall>> {
    let refuse = |k: usize, why: &str| Error::NotExpressible {
        code: "liggghts",
        reason: format!("wall {k} ({}): {why}", case.walls[k].describe()),
    };
    (case.walls.iter().enumerate())
        .map(|(k, w)| {
            let m = &w.motion;
            if m.is_still()
                && let Some(primitive) = w.shape.liggghts_primitive()
            {
                return Ok(DeckWall::Primitive(primitive));
            }
            let mesh = match &w.shape {
                Shape::Mesh(mesh) => mesh.clone(),
                Shape::Cylinder { .. } => {
                    return Err(refuse(k, "a moving cylinder: LIGGGHTS moves meshes only, and gbpm does not write a cylinder as one yet"));
                }
                Shape::AxisPlane { .. } | Shape::Plane { .. } => {
                    std::sync::Arc::new(plane_as_mesh(case, k)?)
                }
            };
            let (v, omega) = (m.velocity, m.angular_velocity);
            match (v == Vec3::zeros(), omega == Vec3::zeros()) {
                (true, true) => Ok(DeckWall::Mesh(mesh, None)),
                (false, true) => Ok(DeckWall::Mesh(
                    mesh,
                    Some(format!("linear {:.17e} {:.17e} {:.17e}", v.x, v.y, v.z)),
                )),
                (true, false) => {
                    let (p, axis) = (m.pivot, omega / omega.norm());
                    Ok(DeckWall::Mesh(
                        mesh,
                        Some(format!(
                            "rotate origin {:.17e} {:.17e} {:.17e} axis {:.17e} {:.17e} {:.17e} period {:.17e}",
                            p.x,
                            p.y,
                            p.z,
                            axis.x,
                            axis.y,
                            axis.z,
                            2.0 * std::f64::consts::PI / omega.norm()
                        )),
                    ))
                }
                (false, false) => Err(refuse(k, "LIGGGHTS's `move/mesh rotate` keeps its origin still: a wall both translating and turning is not written")),
            }
        })
        .collect()
}

/// `mesh` as an ASCII STL with 17 significant digits (its normals from the vertex order).
fn ascii_stl(mesh: &crate::mesh::TriMesh, name: &str) -> String {
    let mut s = format!("solid {name}\n");
    let v = mesh.vertices();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let n = mesh.normal(t as u32);
        let _ = writeln!(
            s,
            "facet normal {:.17e} {:.17e} {:.17e}\nouter loop",
            n.x, n.y, n.z
        );
        for &i in tri {
            let p = v[i as usize];
            let _ = writeln!(s, "vertex {:.17e} {:.17e} {:.17e}", p.x, p.y, p.z);
        }
        s.push_str("endloop\nendfacet\n");
    }
    let _ = writeln!(s, "endsolid {name}");
    s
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

fn deck(case: &Case, walls: &[DeckWall], inserts: &str) -> String {
    let (model, keywords, properties) = model(case);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LIGGGHTS 3.8 deck written by gbpm for case {}; run: liggghts -in {DECK}",
        case.name
    );
    let boundary = case.domain.periodic.map(|p| if p { "p" } else { "f" });
    s.push_str("atom_style granular\natom_modify map array\ncommunicate single vel yes\n");
    let _ = writeln!(s, "boundary {}", boundary.join(" "));
    s.push_str("newton off\nunits si\nprocessors 1 1 1\n");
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
    let mut meshes = Vec::new();
    // The first turning wall, when it is a mesh: its load about the pivot through the mesh
    // module `stress` (a global vector: force, torque, reference point).
    let turning = crate::walls::first_turning(&case.walls);
    let mut torque_columns = String::new();
    for (k, (w, deck_wall)) in case.walls.iter().zip(walls).enumerate() {
        match deck_wall {
            DeckWall::Primitive(primitive) => {
                let _ = writeln!(
                    s,
                    "fix wall{k} all wall/gran {model} primitive type {} {primitive} {keywords}",
                    w.material + 1,
                );
            }
            DeckWall::Mesh(_, moved) if turning == Some(k) => {
                let c = w.motion.pivot;
                let _ = writeln!(
                    s,
                    "fix m{k} all mesh/surface/stress file mesh{k}.stl type {} reference_point \
                     {:.17e} {:.17e} {:.17e}",
                    w.material + 1,
                    c.x,
                    c.y,
                    c.z
                );
                torque_columns = format!(" f_m{k}[4] f_m{k}[5] f_m{k}[6]");
                if let Some(style) = moved {
                    let _ = writeln!(s, "fix move{k} all move/mesh mesh m{k} {style}");
                }
                meshes.push(format!("m{k}"));
            }
            DeckWall::Mesh(_, moved) => {
                let _ = writeln!(
                    s,
                    "fix m{k} all mesh/surface file mesh{k}.stl type {}",
                    w.material + 1
                );
                if let Some(style) = moved {
                    let _ = writeln!(s, "fix move{k} all move/mesh mesh m{k} {style}");
                }
                meshes.push(format!("m{k}"));
            }
        }
    }
    if !meshes.is_empty() {
        // LIGGGHTS takes one mesh wall fix, holding every mesh.
        let _ = writeln!(
            s,
            "fix meshes all wall/gran {model} mesh n_meshes {} meshes {} {keywords}",
            meshes.len(),
            meshes.join(" ")
        );
    }
    s.push_str(inserts);
    s.push_str("fix integr all nve/sphere\n");
    s.push_str(
        "compute ket all ke\ncompute rke all erotate/sphere\ncompute pgl all pair/gran/local id\n",
    );
    // LIGGGHTS's `cpu`: wall seconds since the run's start.
    let columns = match case.clock {
        true => format!("{torque_columns} cpu"),
        false => torque_columns,
    };
    if case.has_flow() {
        // The mass that left: what was in the run and inserted, less what is in it now
        // (atoms past a face are lost and not an error: only the outlets let them out).
        let initial: Real = case.particles.mass.iter().sum();
        let inserted: String = (0..case.insertions.len())
            .map(|k| format!("+f_ins{k}[2]"))
            .collect();
        let _ = writeln!(
            s,
            "variable discharged equal {initial:.17e}{inserted}-mass(all)\n\
             thermo_style custom step atoms c_ket c_rke v_discharged{columns}\n\
             thermo_modify norm no lost ignore format float %.16e\nthermo {}",
            case.dump_every
        );
    } else {
        let _ = writeln!(
            s,
            "thermo_style custom step atoms c_ket c_rke{columns}\nthermo_modify norm no \
             format float %.16e\nthermo {}",
            case.dump_every
        );
    }
    // A case whose spheres come and go writes its first and last frames, which are not read
    // (the comparisons read the thermo table).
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

/// Parses the `dump local` of `compute pair/gran/local id` (first two columns: the ids) of a
/// run of `atoms` atoms: each row two integer ids of different atoms in 1..=atoms, each pair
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
/// (s) from a LIGGGHTS log. Inside the table, a line that starts with a step must be a whole
/// row of finite values, the steps increasing; other lines (LIGGGHTS's warnings) are skipped.
/// An `ERROR` line, no `Loop time of` line, or a bad one is an error naming the line.
pub fn read_log(path: &Path) -> Result<(Vec<Thermo>, Real)> {
    let text = read_output(path, "log")?;
    if let Some((n, l)) = text
        .lines()
        .enumerate()
        .find(|(_, l)| l.starts_with("ERROR"))
    {
        return Err(at(path, n + 1, format!("LIGGGHTS stopped with `{l}`")));
    }
    let mut rows: Vec<Thermo> = Vec::new();
    let mut in_table = false;
    let mut loop_time = None;
    // Where the optional columns sit, from the table's header: LIGGGHTS prints the names
    // without their `c_`, `v_`, `f_` prefix, a variable's cut to 8 characters (`discharg`).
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

/// The time split LIGGGHTS prints after a run (`Pair  time (%) = 3.6 (76.1)`): (section, s).
pub(crate) fn read_time_split(path: &Path) -> Result<Vec<(String, Real)>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The seeds of a hopper's insertion: prime, above 10000, below 2^31, distinct within the
    /// deck, and other ones for another insertion seed (LIGGGHTS would draw the same spheres).
    #[test]
    fn insertion_seeds_are_distinct_primes_that_follow_the_case_seed() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/hopper.toml");
        let mut case = crate::case::load(&path).unwrap().remove(0);
        let seeds = |case: &Case| -> Vec<u64> {
            let deck = deck_insertions(case).unwrap();
            let words: Vec<&str> = deck.split_whitespace().collect();
            let mut seeds = Vec::new();
            // The word after each style that takes a seed first, and after `seed`.
            for (k, w) in words.iter().enumerate() {
                let style = [
                    "particletemplate/sphere",
                    "particledistribution/discrete/numberbased",
                ];
                if style.contains(w) || *w == "seed" {
                    seeds.push(words[k + 1].parse().unwrap());
                }
            }
            seeds
        };
        let first = seeds(&case);
        assert_eq!(first.len(), 3, "{first:?}");
        for &s in &first {
            assert!(s > 10_000 && s < 1 << 31 && prime_at_least(s) == s, "{s}");
        }
        let mut unique = first.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), first.len(), "{first:?}");
        for other in [2, 3, 9999] {
            case.insertions[0].seed = other;
            let next = seeds(&case);
            assert!(
                first.iter().all(|s| !next.contains(s)),
                "seed {other}: {next:?} {first:?}"
            );
        }
    }
}
