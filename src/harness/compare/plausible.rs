//! What a reference frame must satisfy whatever the code computed: the checks that refuse a
//! physically impossible recording before any comparison (a frame far outside the box, a
//! speed no energy of the case can give, a listed contact between spheres that do not touch),
//! which a comparison of a few observables can let pass. What they cannot catch (a plausible
//! but wrong trajectory) is in docs/validation.md, "What a reference frame is checked for".

use super::Code;
use crate::case::Case;
use crate::harness::codes::{DumpAtom, Frame, Outputs, PairFrame};
use crate::{Error, Real, Vec3};
use std::path::Path;

/// The factor on every bound: the codes' explicit schemes drift in energy by well under this
/// (measured on every recording under `reference/`: docs/validation.md).
pub const SAFETY: Real = 2.0;

/// A listed contact may be this much farther apart than the radii sum, relatively: the
/// codes print 16 digits, a contact that ends between the force and the dump is within it.
pub const CONTACT_SLACK: Real = 1e-6;

/// A frame's radius may differ from the case's by this much, relatively (YADE prints
/// shortest round-trip decimals, LIGGGHTS and LAMMPS 17 digits).
pub const RADIUS_SLACK: Real = 1e-9;

/// The energy the case can hold, J: its initial kinetic and rotational energy (the spheres'
/// and, for a flow, every sphere it inserts at its insertion velocity, at the largest radius)
/// plus the most gravity can give, the whole mass `M` falling the domain's extent `H` along
/// `g`: `E = sum(m v^2 / 2 + I w^2 / 2) + M |g| H`. Along a periodic axis `H` has no floor, so
/// it counts the free fall of the whole run, `|g| T^2 / 2` over `T = steps dt`. The contact
/// laws are passive (elastic or dissipative) and start unloaded (no initial overlap), so
/// without moving walls no sphere's energy exceeds `E`.
pub fn energy_bound(case: &Case) -> Real {
    let p = &case.particles;
    let mut e: Real = (0..p.len())
        .map(|i| {
            0.5 * p.mass[i] * p.velocity[i].norm_squared()
                + 0.5 * p.inertia[i] * p.omega[i].norm_squared()
        })
        .sum();
    let mut mass: Real = p.mass.iter().sum();
    for ins in &case.insertions {
        let r = ins.radius.largest;
        let m = ins.density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        e += ins.count as Real * 0.5 * m * ins.velocity.norm_squared();
        mass += ins.count as Real * m;
    }
    let g = case.gravity.norm();
    if g > 0.0 {
        let t = case.steps as Real * case.dt;
        let d = &case.domain;
        let height: Real = (0..3)
            .map(|k| {
                let extent = match d.periodic[k] {
                    true => d.max[k] - d.min[k] + 0.5 * g * t * t,
                    false => d.max[k] - d.min[k],
                };
                (case.gravity[k] / g).abs() * extent
            })
            .sum();
        e += mass * g * height;
    }
    e
}

/// The fastest a wall's point inside the domain moves, m/s: `|v| + |w| R` over the walls,
/// `R` the farthest corner of the domain from the wall's pivot. A sphere that meets it can
/// gain up to twice this (an elastic bounce off a wall coming at it).
pub fn wall_speed(case: &Case) -> Real {
    let d = &case.domain;
    let corners = (0..8).map(|c: usize| {
        Vec3::new(
            if c & 1 == 0 { d.min.x } else { d.max.x },
            if c & 2 == 0 { d.min.y } else { d.max.y },
            if c & 4 == 0 { d.min.z } else { d.max.z },
        )
    });
    let corners: Vec<Vec3> = corners.collect();
    (case.walls.iter())
        .map(|w| {
            let m = &w.motion;
            let reach = (corners.iter())
                .map(|c| (c - m.pivot).norm())
                .fold(0.0, Real::max);
            m.velocity.norm() + m.angular_velocity.norm() * reach
        })
        .fold(0.0, Real::max)
}

/// The bounds of a sphere of mass `m`, inertia `inertia`, of the case's energy `e` and wall
/// speed `u`: its speed `S (sqrt(2 E / m) + 2 U)`, the speed of its surface by spin
/// `|w| r <= S (sqrt(2 E / I) r + 2 U)` (all the energy in the one sphere, plus what a
/// moving wall adds), `S` = [`SAFETY`].
fn sphere_bounds(e: Real, u: Real, m: Real, inertia: Real, r: Real) -> (Real, Real) {
    (
        SAFETY * ((2.0 * e / m).sqrt() + 2.0 * u),
        SAFETY * ((2.0 * e / inertia).sqrt() * r + 2.0 * u),
    )
}

/// The range a centre may take along axis `k`: the domain (where gbpm holds every centre),
/// widened by the sphere's radius `r` on a closed face (a reference code's face or wall holds
/// the sphere's surface, not its centre), by a whole period on a periodic axis (the codes
/// wrap a centre on their own schedule, at most a neighbour skin late), unbounded past an
/// outlet (a sphere leaving the run).
fn axis_range(case: &Case, k: usize, r: Real) -> (Real, Real) {
    let d = &case.domain;
    let widen = match d.periodic[k] {
        true => d.max[k] - d.min[k],
        false => r,
    };
    let lo = match d.outlets[k][0] {
        true => Real::NEG_INFINITY,
        false => d.min[k] - widen,
    };
    let hi = match d.outlets[k][1] {
        true => Real::INFINITY,
        false => d.max[k] + widen,
    };
    (lo, hi)
}

/// How the file names sphere `id` (gbpm's 0-based id): LIGGGHTS and LAMMPS count from 1.
fn file_id(code: Code, id: usize) -> usize {
    id + code.reference().first_id()
}

/// Checks (its values finite, as the parsers ensure) every frame and contact-pair frame of
/// `out` (read from `frames` and `pairs`) and every thermo row (from `thermo`) against what `case` allows: radii the case's, centres
/// inside the domain (`axis_range`), speeds and spins within `sphere_bounds` of the
/// case's energy ([`energy_bound`]) and walls ([`wall_speed`]), every listed contact two
/// spheres that touch (centre distance at most the radii sum, [`CONTACT_SLACK`]), the kinetic
/// energy of each thermo row within `S^2 (sqrt(E) + U sqrt(2 M))^2`. The error names the
/// code, the file, the step, the sphere (as the file numbers it) and the reason.
pub fn check(
    code: Code,
    case: &Case,
    out: &Outputs,
    frames: &Path,
    pairs: &Path,
    thermo: &Path,
) -> crate::Result<()> {
    let e = energy_bound(case);
    let u = wall_speed(case);
    let fail = |path: &Path, step: u64, reason: String| Error::Format {
        path: path.into(),
        reason: format!("{}: step {step}: {reason}", code.name()),
    };
    for f in &out.frames {
        check_frame(code, case, f, e, u).map_err(|r| fail(frames, f.step, r))?;
    }
    for (p, f) in out.pairs.iter().zip(&out.frames) {
        check_pairs(code, case, p, f).map_err(|r| fail(pairs, p.step, r))?;
    }
    let mut mass: Real = case.particles.mass.iter().sum();
    for ins in &case.insertions {
        let r = ins.radius.largest;
        mass += ins.count as Real * ins.density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    }
    let most = SAFETY * SAFETY * (e.sqrt() + u * (2.0 * mass).sqrt()).powi(2);
    for t in &out.thermo {
        let k = t.kinetic_energy + t.rotational_energy;
        if t.kinetic_energy < 0.0 || t.rotational_energy < 0.0 || k > most {
            return Err(fail(
                thermo,
                t.step,
                format!(
                    "kinetic energy {:e} J + rotational {:e} J: outside [0, {most:.4e}] J, the \
                     most the case's energy {e:.4e} J and walls of speed {u:.4e} m/s can give \
                     (safety {SAFETY})",
                    t.kinetic_energy, t.rotational_energy
                ),
            ));
        }
    }
    Ok(())
}

fn check_frame(code: Code, case: &Case, f: &Frame, e: Real, u: Real) -> Result<(), String> {
    let p = &case.particles;
    for a in &f.atoms {
        let DumpAtom {
            id,
            radius,
            position,
            velocity,
            omega,
        } = a;
        let i = *id;
        let name = format!("sphere {}", file_id(code, i));
        let r = p.radius[i];
        if (radius - r).abs() > RADIUS_SLACK * r {
            return Err(format!(
                "{name}: radius {radius:e} m where the case's is {r:e} m: a sphere does not \
                 change size"
            ));
        }
        for k in 0..3 {
            let (lo, hi) = axis_range(case, k, r);
            let x = position[k];
            if x < lo || x > hi {
                let axis = ["x", "y", "z"][k];
                return Err(format!(
                    "{name}: centre {axis} = {x:e} m is outside the domain's {axis} range \
                     [{:e}, {:e}] m widened to [{lo:e}, {hi:e}] m (a radius past a closed \
                     face, a period along a periodic axis)",
                    case.domain.min[k], case.domain.max[k]
                ));
            }
        }
        let (v_max, spin_max) = sphere_bounds(e, u, p.mass[i], p.inertia[i], r);
        let v = velocity.norm();
        if v > v_max {
            return Err(format!(
                "{name}: speed {v:e} m/s is above {v_max:.4e} m/s, the most the case allows \
                 (S (sqrt(2 E / m) + 2 U): energy E = {e:.4e} J, mass m = {:.4e} kg, wall speed \
                 U = {u:.4e} m/s, safety S = {SAFETY})",
                p.mass[i]
            ));
        }
        let spin = omega.norm() * r;
        if spin > spin_max {
            return Err(format!(
                "{name}: spin {:e} rad/s (surface speed {spin:.4e} m/s) is above the {spin_max:.4e} \
                 m/s the case allows (S (r sqrt(2 E / I) + 2 U): energy E = {e:.4e} J, wall speed \
                 U = {u:.4e} m/s, safety S = {SAFETY})",
                omega.norm()
            ));
        }
    }
    Ok(())
}

fn check_pairs(code: Code, case: &Case, p: &PairFrame, f: &Frame) -> Result<(), String> {
    let periodic = case.domain.periodic();
    for &(i, j) in &p.pairs {
        let (a, b) = (&f.atoms[i], &f.atoms[j]);
        let d = periodic.image(b.position - a.position).norm();
        let sum = a.radius + b.radius;
        if d > sum * (1.0 + CONTACT_SLACK) {
            return Err(format!(
                "the contact of spheres {} and {}: their centres are {d:.4e} m apart, more than \
                 their radii sum {sum:.4e} m: they do not touch",
                file_id(code, i),
                file_id(code, j)
            ));
        }
    }
    Ok(())
}
