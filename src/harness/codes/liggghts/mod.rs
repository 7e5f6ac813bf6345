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

mod code;

pub(crate) use super::lammps::files::read_time_split;
pub use super::lammps::files::{read_dump, read_pairs};
use super::outputs::Thermo;
use crate::case::Case;
use crate::contact::model::normal::{LiggghtsProperty, Value};
use crate::mesh::TriMesh;
use crate::walls::Shape;
use crate::{Error, Real, Result, Vec3};
pub use code::Liggghts;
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
    if case.materials.conventions != crate::contact::Conventions::Liggghts {
        return Err(Error::NotExpressible {
            code: "liggghts",
            reason: "the case follows LAMMPS's lever arms and spring ([model] conventions)".into(),
        });
    }
    let walls = deck_walls(case)?;
    let inserts = deck_insertions(case)?;
    let model = model(case)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    write_file(
        &dir.join(DATA),
        &super::lammps::files::data_file(case, "LIGGGHTS"),
    )?;
    for (k, w) in walls.iter().enumerate() {
        if let DeckWall::Mesh(mesh, _) = w {
            write_file(
                &dir.join(format!("mesh{k}.stl")),
                &ascii_stl(mesh, &format!("mesh{k}")),
            )?;
        }
    }
    write_file(&dir.join(DECK), &deck(case, model, &walls, &inserts))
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

/// The model part of `pair_style gran` and `fix wall/gran`, and its `fix property/global` lines,
/// as the normal and tangential sub-models write them; or why LIGGGHTS cannot express them.
fn model(case: &Case) -> Result<(String, String, String)> {
    let c = &case.materials;
    let refuse = |what: &str, name: &str| Error::NotExpressible {
        code: "liggghts",
        reason: format!("LIGGGHTS has no {what} model `{name}`"),
    };
    let normal = (c.normal.liggghts()).ok_or_else(|| refuse("normal", c.normal.name()))?;
    let tangential =
        (c.tangential.liggghts()).ok_or_else(|| refuse("tangential", c.tangential.name()))?;
    let property = |p: &LiggghtsProperty| match p.value {
        Value::Material(key) => per_type(case, p.fix, p.name, |m| m.value(key)),
        Value::Pair(key) => per_pair(case, p.fix, p.name, |v| v.value(key)),
    };
    Ok((
        format!("model {} tangential {}", normal.model, tangential.model),
        format!(
            "{}tangential_damping {} limitForce {}",
            normal.keywords,
            on_off(c.tangential_damping),
            on_off(c.limit_force)
        ),
        (normal.properties.iter())
            .chain(tangential.properties)
            .map(property)
            .collect(),
    ))
}

/// LIGGGHTS 3.8 refuses Young's moduli above this in SI units unless `hard_particles yes`.
const SOFT_PARTICLES_MAX_E: Real = 1e9;

fn deck(
    case: &Case,
    (model, keywords, properties): (String, String, String),
    walls: &[DeckWall],
    inserts: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LIGGGHTS 3.8 deck written by gbpm for case {}; run: {}liggghts -in {DECK}",
        case.name,
        super::mpirun(case.ranks)
    );
    let boundary = case.domain.periodic.map(|p| if p { "p" } else { "f" });
    s.push_str("atom_style granular\natom_modify map array\ncommunicate single vel yes\n");
    let _ = writeln!(s, "boundary {}", boundary.join(" "));
    s.push_str("newton off\nunits si\n");
    let _ = writeln!(s, "processors {} 1 1", case.ranks);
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

/// The thermo table and loop time of a LIGGGHTS log (the reader it shares with LAMMPS).
pub fn read_log(path: &Path) -> Result<(Vec<Thermo>, Real)> {
    super::lammps::files::read_log(path, "LIGGGHTS")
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
