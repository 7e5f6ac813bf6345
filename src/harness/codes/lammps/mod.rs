//! LAMMPS (29Sep2021, Debian's `lammps`, binary `lmp`): the input deck and `read_data` file
//! written from a [`Case`] with `pair_style granular`, and the parsers of what it writes (the
//! dump and log formats it shares with LIGGGHTS, its descendant).
//!
//! How the deck expresses gbpm's laws (every pair of types set explicitly: LAMMPS's own mixing
//! of Hertz moduli between two types drops the 4/3 of its `hertz/material`); each sub-model
//! writes its own part ([`crate::contact::model::Normal::lammps`]):
//! - Hooke: `hooke kn gamma_n damping velocity` (absolute damping, LIGGGHTS's
//!   `absolute_damping on`), `tangential linear_history kt xgammat mu` with
//!   xgammat = gamma_t / gamma_n, the ratio LAMMPS multiplies the normal damping by;
//! - Hertz: `hertz (4/3) Y* e' damping tsuji`, `tangential mindlin 8 G* xgammat mu`. LAMMPS's
//!   Tsuji damping is alpha sqrt(m* k_n), alpha a polynomial of the restitution it is given;
//!   LIGGGHTS's is sqrt(5) |beta(e)| in the same form, so the deck gives the e' whose alpha is
//!   that (`tsuji_restitution` of [`crate::contact::model::Hertz`]): the same law up to rounding.
//!   Tangential damping is 2 sqrt(G* / Y*) times the normal one in LIGGGHTS, so xgammat is that;
//! - `limit_damping` is LIGGGHTS's `limitForce on` (a normal force clamped at zero);
//! - walls: the spheres of each material meet each wall through their own fix (a group per
//!   material), `fix wall/gran` for still axis-aligned planes and `fix wall/gran/region` for
//!   cylinders, other planes and moving walls (a region moved by `move` or `rotate`).
//!
//! Conventions that differ from gbpm and LIGGGHTS, which the deck cannot change (measured in
//! docs/lammps.md): the surface velocity of a pair uses the radius R as lever arm, its torque
//! R - delta/2, and against a wall R for both (gbpm and LIGGGHTS: R - delta/2); the stored
//! tangential displacement is projected onto the tangent plane and rescaled to its old length
//! before v_t dt is added (LIGGGHTS adds, then projects without rescaling). Not expressible:
//! mesh walls (this version reads no STL), insertions and outlets.

mod code;
pub(super) mod files;

use super::outputs::Thermo;
use crate::case::Case;
use crate::contact::model::normal::LammpsClassic;
use crate::walls::Shape;
use crate::{Error, Real, Result, Vec3};
pub use code::Lammps;
pub(crate) use files::read_time_split;
pub use files::{read_dump, read_pairs};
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
pub const LOG: &str = "log.lammps";

/// The thermo table and loop time of a LAMMPS log (the reader it shares with LIGGGHTS).
pub fn read_log(path: &Path) -> Result<(Vec<Thermo>, Real)> {
    files::read_log(path, "LAMMPS")
}

fn refuse(reason: String) -> Error {
    Error::NotExpressible {
        code: "lammps",
        reason,
    }
}

/// Writes `deck.in` and `data.lmp` for `case` into `dir`, or says why LAMMPS cannot run it.
pub fn write_deck(case: &Case, dir: &Path) -> Result<()> {
    let deck = deck(case)?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let data = files::data_file(case, "LAMMPS");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| Error::io(path, e))
    };
    write(DATA, &data)?;
    write(DECK, &deck)
}

/// The contact model between materials `a` and `b` as `pair_style granular` arguments
/// (the same for `fix wall/gran granular`).
fn model(case: &Case, a: usize, b: usize) -> Result<String> {
    let c = &case.materials;
    let law = c.law(a, b);
    let normal = (law.normal)
        .lammps(c, a, b, c.tangential_damping)
        .map_err(refuse)?;
    c.tangential
        .lammps(&normal, law.friction, c.limit_force)
        .ok_or_else(|| {
            refuse(format!(
                "LAMMPS has no tangential model `{}`",
                c.tangential.name()
            ))
        })
}

/// The contact model between materials `a` and `b` in LAMMPS's classic `hooke/history`
/// arguments (`pair_style gran/hooke/history`, `fix wall/gran hooke/history`), for an
/// effective mass `m_eff`: kn, kt, the dampings per unit effective mass (LIGGGHTS's absolute
/// gamma over m_eff), friction, dampflag. The bench's yardstick, LAMMPS's fastest granular
/// style (see [`crate::case::Case::classic_lammps`]).
fn classic_model(case: &Case, a: usize, b: usize, m_eff: Real) -> Result<String> {
    let c = &case.materials;
    let law = c.law(a, b);
    let Some(LammpsClassic {
        kn,
        kt,
        gamma_n,
        gamma_t,
    }) = law.normal.lammps_classic()
    else {
        return Err(refuse(format!(
            "materials {a} and {b}: the classic style gran/hooke/history is Hooke's law; this \
             pair is {}'s",
            law.normal.kind().title()
        )));
    };
    let gamma_t = if c.tangential_damping { gamma_t } else { 0.0 };
    let dampflag = u8::from(c.tangential_damping);
    let limit = if c.limit_force { " limit_damping" } else { "" };
    Ok(format!(
        "{kn:.17e} {kt:.17e} {:.17e} {:.17e} {:.17e} {dampflag}{limit}",
        gamma_n / m_eff,
        gamma_t / m_eff,
        law.friction
    ))
}

/// The one mass of every sphere, or why the classic style cannot express the case: its
/// dampings are per unit effective mass, one value for every pair.
fn one_mass(case: &Case) -> Result<Real> {
    let p = &case.particles;
    if p.is_empty() {
        return Err(refuse(
            "the classic style gran/hooke/history takes its dampings per unit mass of the \
             spheres, and the case has none"
                .into(),
        ));
    }
    let materials = p.material.iter().all(|&m| m == p.material[0]);
    match p.mass.first() {
        Some(&m) if materials && p.mass.iter().all(|&x| x == m) => Ok(m),
        _ => Err(refuse(
            "the classic style gran/hooke/history takes one material and one damping per unit \
             effective mass: the spheres differ in material or mass"
                .into(),
        )),
    }
}

/// A material pair that cannot touch still needs coefficients: those of a pair that can.
fn model_or_any(case: &Case, a: usize, b: usize) -> Result<String> {
    let m = &case.materials;
    if m.meets(a, b) {
        return model(case, a, b);
    }
    let n = m.len();
    match (0..n * n).find(|&k| m.meets(k / n, k % n)) {
        Some(k) => model(case, k / n, k % n),
        None => model(case, a, b),
    }
}

/// A wall's surface as the arguments after `fix ... wall/gran granular MODEL` (`zplane lo NULL`
/// for a still axis-aligned plane), or as a region (`region` lines written into `regions`).
fn wall_style(case: &Case, k: usize, regions: &mut String) -> Result<String> {
    let w = &case.walls[k];
    let why = |reason: &str| refuse(format!("wall {k} ({}): {reason}", w.describe()));
    let m = &w.motion;
    // A region moved by `move` (displacement variables of the time) or `rotate` (an angle
    // variable), its variables written before it.
    let region = |body: String, regions: &mut String| -> Result<String> {
        let mut line = format!("region wall{k} {body}");
        if m.velocity != Vec3::zeros() && m.angular_velocity != Vec3::zeros() {
            return Err(why(
                "a wall both translating and turning is not written (a LAMMPS region turns \
                 about a point that does not move)",
            ));
        }
        if m.velocity != Vec3::zeros() {
            for (axis, v) in ["x", "y", "z"].iter().zip(m.velocity.iter()) {
                let _ = writeln!(regions, "variable wall{k}{axis} equal {v:.17e}*time");
            }
            let _ = write!(line, " move v_wall{k}x v_wall{k}y v_wall{k}z");
        }
        if m.angular_velocity != Vec3::zeros() {
            let (omega, p) = (m.angular_velocity, m.pivot);
            let axis = omega / omega.norm();
            let _ = writeln!(
                regions,
                "variable wall{k}angle equal {:.17e}*time",
                omega.norm()
            );
            let _ = write!(
                line,
                " rotate v_wall{k}angle {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e}",
                p.x, p.y, p.z, axis.x, axis.y, axis.z
            );
        }
        let _ = writeln!(regions, "{line} units box");
        Ok(format!("region wall{k}"))
    };
    match w.shape {
        Shape::AxisPlane {
            axis,
            position,
            inward,
        } if m.is_still() => {
            let name = ["xplane", "yplane", "zplane"][axis];
            // `xplane lo hi` is two planes of which the nearer acts: one of them NULL.
            Ok(match inward > 0.0 {
                true => format!("{name} {position:.17e} NULL"),
                false => format!("{name} NULL {position:.17e}"),
            })
        }
        Shape::AxisPlane {
            axis,
            position,
            inward,
        } => {
            let mut n = Vec3::zeros();
            n[axis] = inward;
            let mut p = Vec3::zeros();
            p[axis] = position;
            region(
                format!(
                    "plane {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} side in",
                    p.x, p.y, p.z, n.x, n.y, n.z
                ),
                regions,
            )
        }
        Shape::Plane {
            point: p,
            normal: n,
        } => region(
            format!(
                "plane {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} {:.17e} side in",
                p.x, p.y, p.z, n.x, n.y, n.z
            ),
            regions,
        ),
        Shape::Cylinder {
            axis,
            centre,
            radius,
            inside,
        } => {
            let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
            // LAMMPS's c1 c2 are the other two axes in x, y, z order.
            let (c1, c2) = (centre[a.min(b)], centre[a.max(b)]);
            let side = if inside { "in" } else { "out" };
            region(
                format!(
                    "cylinder {} {c1:.17e} {c2:.17e} {radius:.17e} INF INF side {side}",
                    ["x", "y", "z"][axis]
                ),
                regions,
            )
        }
        Shape::Mesh(_) => Err(why(
            "LAMMPS 29Sep2021 has no mesh walls (no STL reader in `fix wall/gran`)",
        )),
    }
}

fn deck(case: &Case) -> Result<String> {
    if !case.insertions.is_empty() || case.has_flow() {
        return Err(refuse(
            "insertions and outlets are not written for LAMMPS (its `fix pour` and `fix \
             deposit` insert otherwise than LIGGGHTS's `insert/rate/region`)"
                .into(),
        ));
    }
    let n = case.materials.len();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LAMMPS 29Sep2021 deck written by gbpm for case {}; run: {}lmp -in {DECK} -log {LOG}",
        case.name,
        super::mpirun(case.ranks)
    );
    let boundary = case.domain.periodic.map(|p| if p { "p" } else { "f" });
    s.push_str("atom_style sphere\natom_modify map array\ncomm_modify vel yes\n");
    let _ = writeln!(s, "boundary {}", boundary.join(" "));
    // Newton's third law across processors on: a pair across a periodic face is then one entry
    // of the half neighbour list, not one per side (the contact dump lists it once).
    s.push_str("newton on\nunits si\n");
    let _ = writeln!(s, "processors {} 1 1", case.ranks);
    let _ = writeln!(s, "read_data {DATA}");
    let _ = writeln!(s, "neighbor {:.17e} bin\nneigh_modify delay 0", case.skin());
    // The classic style: one mass, so one effective mass for every pair (m / 2) and wall (m).
    let classic = match case.classic_lammps {
        true => Some(one_mass(case)?),
        false => None,
    };
    if let Some(m) = classic {
        let sphere = case.particles.material[0] as usize;
        let pair = classic_model(case, sphere, sphere, m / 2.0)?;
        let _ = writeln!(s, "pair_style gran/hooke/history {pair}\npair_coeff * *");
    } else {
        s.push_str("pair_style granular\n");
        for a in 0..n {
            for b in a..n {
                let _ = writeln!(
                    s,
                    "pair_coeff {} {} {}",
                    a + 1,
                    b + 1,
                    model_or_any(case, a, b)?
                );
            }
        }
    }
    let _ = writeln!(s, "timestep {:.17e}", case.dt);
    let g = case.gravity;
    if g != Vec3::zeros() {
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
    // The sphere materials, each a group when there are several.
    let spheres: Vec<usize> = {
        let mut m: Vec<usize> = case
            .particles
            .material
            .iter()
            .map(|&m| m as usize)
            .collect();
        m.sort_unstable();
        m.dedup();
        m
    };
    let group = |m: usize| match spheres.len() {
        1 => "all".to_string(),
        _ => format!("type{}", m + 1),
    };
    if spheres.len() > 1 {
        for &m in &spheres {
            let _ = writeln!(s, "group type{} type {}", m + 1, m + 1);
        }
    }
    let mut regions = String::new();
    let mut fixes = String::new();
    for (k, w) in case.walls.iter().enumerate() {
        let style = wall_style(case, k, &mut regions)?;
        let fix = if style.starts_with("region") {
            "wall/gran/region"
        } else {
            "wall/gran"
        };
        for &m in &spheres {
            let wm = w.material as usize;
            if !case.materials.meets(m, wm) {
                continue;
            }
            let law = match classic {
                Some(mass) => format!("hooke/history {}", classic_model(case, m, wm, mass)?),
                None => format!("granular {}", model(case, m, wm)?),
            };
            let _ = writeln!(
                fixes,
                "fix wall{k}m{} {} {fix} {law} {style}",
                m + 1,
                group(m)
            );
        }
    }
    s.push_str(&regions);
    s.push_str(&fixes);
    s.push_str("fix integr all nve/sphere\n");
    s.push_str(
        "compute ket all ke\ncompute rke all erotate/sphere\n\
         compute pairs all property/local patom1 patom2 cutoff radius\n",
    );
    let cpu = if case.clock { " cpu" } else { "" };
    let _ = writeln!(
        s,
        "thermo_style custom step atoms c_ket c_rke{cpu}\nthermo_modify norm no format float \
         %.16e\nthermo {}",
        case.dump_every
    );
    let every = case.frame_every();
    let _ = writeln!(
        s,
        "dump d1 all custom {every} {DUMP} id radius x y z vx vy vz omegax omegay omegaz"
    );
    let _ = writeln!(
        s,
        "dump_modify d1 sort id format line \"%d{}\"",
        " %.16e".repeat(10)
    );
    let _ = writeln!(s, "dump d2 all local {every} {PAIRS} c_pairs[1] c_pairs[2]");
    let _ = writeln!(s, "run {}", case.steps);
    Ok(s)
}
