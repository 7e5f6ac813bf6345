//! Property tests (proptest): random mutations of the default scenario and of the shipped case
//! files never panic, and either load or fail with exit code 2 naming a field or a line; the
//! contact law conserves momentum (F_ij = -F_ji exactly, torques r_c x F with each sphere's
//! own lever arm) and an isolated collision with e <= 1 never ends with more kinetic energy
//! than it started with. Random edits of a run's manifest and checkpoint (flipped bytes,
//! truncation, garbage, listed names turned into paths) never make claim, `--replace` or a
//! resume remove or alter a file gbpm did not write.

use crate::common;

use common::*;
use gbpm::contact::law::Motion;
use gbpm::contact::{ContactLaw, ContactStore, LawTable, NormalModel, geometry};
use gbpm::forces::ForceField;
use gbpm::particles::Particles;
use gbpm::scenario::Scenario;
use gbpm::walls::Wall;
use gbpm::{Error, Real, Vec3};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------
// (a) Mutated input files.

/// Values a user might type where a number was: out of range, non-finite, of the wrong type,
/// past the integer types, or an expression that fails.
const TOKENS: &[&str] = &[
    "0",
    "-1",
    "-0.5",
    "1",
    "2",
    "7",
    "0.0",
    "1e-300",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "\"text\"",
    "true",
    "[]",
    "{}",
    "[1, 2]",
    "[0.0, 0.0]",
    "4294967296",
    "18446744073709551615",
    "99999999999999999999",
    "\"= 1/0\"",
    "\"= x\"",
    "\"= 2^1000\"",
    "\"\"",
    "=",
    "[",
    "\"verlet\"",
    "1000000000",
    "123456789012",
    "4294967295",
];

#[derive(Debug, Clone)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    /// Replace the value of the k-th line setting one (the whole line if none does) by a token.
    Token(usize, usize),
    /// ... or by a number.
    Number(usize, f64),
    /// Swap the keys of two lines.
    SwapKeys(usize, usize),
    /// Cut the text at this fraction of its length.
    Truncate(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let line = any::<prop::sample::Index>().prop_map(|i| i.index(1 << 20));
    // Values are where a user's mistakes go: a token replaces one three times as often.
    prop_oneof![
        1 => line.clone().prop_map(Mutation::Delete),
        1 => line.clone().prop_map(Mutation::Duplicate),
        3 => (line.clone(), 0..TOKENS.len()).prop_map(|(l, t)| Mutation::Token(l, t)),
        1 => (line.clone(), any::<f64>()).prop_map(|(l, x)| Mutation::Number(l, x)),
        1 => (line.clone(), -20i32..20).prop_map(|(l, k)| Mutation::Number(l, k as f64)),
        1 => (line.clone(), line).prop_map(|(a, b)| Mutation::SwapKeys(a, b)),
        1 => (0.0..1.0f64).prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let n = lines.len();
    let set_value = |line: &str, value: &str| match line.split_once('=') {
        Some((key, _)) => format!("{key}= {value}"),
        None => value.to_string(),
    };
    match *m {
        Mutation::Delete(k) => {
            lines.remove(k % n);
        }
        Mutation::Duplicate(k) => {
            let l = lines[k % n].clone();
            lines.insert(k % n, l);
        }
        Mutation::Token(k, t) => {
            let k = value_line(&lines, k);
            lines[k] = set_value(&lines[k], TOKENS[t]);
        }
        Mutation::Number(k, x) => {
            let k = value_line(&lines, k);
            lines[k] = set_value(&lines[k], &format!("{x:?}"));
        }
        Mutation::SwapKeys(a, b) => {
            let (a, b) = (a % n, b % n);
            if let (Some((ka, va)), Some((kb, vb))) =
                (lines[a].split_once('='), lines[b].split_once('='))
            {
                let (la, lb) = (format!("{kb}={va}"), format!("{ka}={vb}"));
                lines[a] = la;
                lines[b] = lb;
            }
        }
        Mutation::Truncate(f) => {
            let joined = lines.join("\n");
            let mut cut = (joined.len() as f64 * f) as usize;
            while !joined.is_char_boundary(cut) {
                cut -= 1;
            }
            return joined[..cut].to_string();
        }
    }
    lines.join("\n") + "\n"
}

/// The k-th line (cyclically) that sets a value (`key = value`, not a comment), or line k
/// if none does.
fn value_line(lines: &[String], k: usize) -> usize {
    let values: Vec<usize> = (0..lines.len())
        .filter(|&i| !lines[i].trim_start().starts_with('#') && lines[i].contains('='))
        .collect();
    if values.is_empty() {
        k % lines.len()
    } else {
        values[k % values.len()]
    }
}

/// A refused file's error: exit code 2, and it names a field or a line.
fn assert_named(e: &Error, text: &str) {
    assert_eq!(e.exit_code(), 2, "{e}\n---\n{text}");
    let named = match e {
        Error::Field { field, .. } => !field.is_empty(),
        Error::CaseFile { line, field, .. } => line.is_some() || !field.is_empty(),
        _ => false,
    };
    assert!(named, "names neither a field nor a line: {e}\n---\n{text}");
}

fn shipped_cases() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["cases", "cases/chung-ooi"] {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                files.push(path);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 25, "{files:?}");
    files
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// The sand fill's case file, mutated, as `gbpm sandfill --config` reads it: loading and
    /// validating never panics; it is accepted or refused with exit code 2, naming a field or
    /// a line.
    #[test]
    fn a_mutated_sandfill_config_loads_or_names_its_error(
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let mut text = gbpm::case::SANDFILL.to_string();
        for m in &mutations {
            text = apply(&text, m);
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, &text).unwrap();
        if let Err(e) = gbpm::case::sandfill_scenario(Some(&path)) {
            assert_named(&e, &text);
        }
    }

    /// Every shipped case file, mutated: loading (sweep, expressions, every check) never
    /// panics; it gives checked cases or an error with exit code 2 naming a field or a line.
    #[test]
    fn a_mutated_case_file_loads_or_names_its_error(
        file in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let files = shipped_cases();
        let path = &files[file.index(files.len())];
        let mut text = std::fs::read_to_string(path).unwrap();
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Err(e) = gbpm::case::load_str(&text, path, &[]) {
            assert_named(&e, &text);
        }
    }
}

// ---------------------------------------------------------------------------------------
// (b) Momentum and torques of the contact law, through the force pass.

/// A random contact law (Hooke or Hertz) with restitution at most 1.
fn law() -> impl Strategy<Value = ContactLaw> {
    let hooke = (1e2..1e5f64, 0.0..1.0f64, 0.0..0.2f64, 0.0..0.2f64).prop_map(
        |(kn, kt_ratio, gamma_n, gamma_t)| {
            NormalModel::Hooke(gbpm::contact::model::Hooke {
                kn,
                kt: kt_ratio * kn,
                gamma_n,
                gamma_t,
            })
        },
    );
    let hertz = (1e6..1e9f64, 0.0..0.5f64, 0.051..1.0f64, any::<bool>()).prop_map(
        |(e, nu, restitution, elastic)| {
            NormalModel::from(gbpm::contact::model::Hertz::new(
                e,
                nu,
                if elastic { 1.0 } else { restitution },
            ))
        },
    );
    (
        prop_oneof![hooke, hertz],
        0.0..1.0f64,
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(
            |(normal, friction, limit_force, tangential_damping, lammps)| ContactLaw {
                normal,
                friction,
                limit_force,
                tangential_damping,
                conventions: match lammps {
                    true => gbpm::contact::Conventions::Lammps,
                    false => gbpm::contact::Conventions::Liggghts,
                },
            },
        )
}

fn vec3(range: std::ops::Range<f64>) -> impl Strategy<Value = Vec3> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = Vec3> {
    vec3(-1.0..1.0)
        .prop_filter("a direction", |v| v.norm() > 0.1)
        .prop_map(|v| v.normalize())
}

/// Round-off bound of a torque against r_c x F: |r_c| |F| times 16 ulp. The law computes
/// -lever (n x F_t); r_c x F = -lever n x (F_n n + F_t) differs by the rounding of F's
/// components (1 ulp of |F| each) carried through one cross product (2 products and a
/// difference a component) and the lever's product: under 8 ulp, doubled for margin.
fn torque_bound(lever: Real, f: &Vec3) -> Real {
    16.0 * Real::EPSILON * lever * f.norm()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// Two overlapping spheres of two materials (the pair's law alone, or a table of two
    /// laws, which takes the scalar path rather than the vector lanes), with random radii,
    /// densities, overlap, velocities and spins, the spring loaded over several steps: the
    /// force on j is exactly minus the force on i, each torque is r_c x F with the sphere's
    /// own lever arm to the contact point, and the angular momentum about the origin is
    /// conserved to round-off.
    #[test]
    fn the_contact_law_conserves_momentum(
        (ri, rj) in (2e-4..2e-3f64, 2e-4..2e-3f64),
        (di, dj) in (500.0..8000.0f64, 500.0..8000.0f64),
        overlap_fraction in 1e-4..0.05f64,
        normal in unit(),
        (vi, vj) in (vec3(-2.0..2.0), vec3(-2.0..2.0)),
        (wi, wj) in (vec3(-500.0..500.0), vec3(-500.0..500.0)),
        (law_ij, law_other, two_materials) in (law(), law(), any::<bool>()),
        steps in 1usize..30,
        dt in 1e-8..1e-6f64,
        origin in vec3(-0.01..0.01),
    ) {
        let overlap = overlap_fraction * ri.min(rj);
        let xj = origin;
        let xi = xj + (ri + rj - overlap) * normal;
        let mut p = Particles::new();
        p.push_material(0, ri, di, xi, vi, wi);
        p.push_material(if two_materials { 1 } else { 0 }, rj, dj, xj, vj, wj);
        // The pair's law between 0 and 1 and for 0 with itself; material 1 with itself apart.
        let laws = LawTable::new(2, |a, b| if a == 1 && b == 1 { law_other } else { law_ij });
        let forces = ForceField { laws, walls: vec![], gravity: Vec3::zeros() };
        let mut store = ContactStore::default();
        let g = geometry::sphere_sphere(&p.position[0], ri, &p.position[1], rj).unwrap();
        for _ in 0..steps {
            let at = gbpm::forces::PassAt {
                dt,
                time: 0.0,
                shear_update: true,
                periodic: gbpm::domain::Periodic::NONE,
            };
            forces.evaluate(&mut p, &[(0, 1)], &mut store, &at);
            let (fi, fj) = (p.force[0], p.force[1]);
            prop_assert_eq!(fi, -fj, "F_ij = -F_ji exactly");
            // The contact point from each centre: its own lever arm along the normal.
            let ti = (-g.lever_i * g.normal).cross(&fi);
            let tj = (g.lever_j * g.normal).cross(&fj);
            prop_assert!((p.torque[0] - ti).norm() <= torque_bound(g.lever_i, &fi),
                "torque on i {:?} vs r_c x F {:?}", p.torque[0], ti);
            prop_assert!((p.torque[1] - tj).norm() <= torque_bound(g.lever_j, &fj),
                "torque on j {:?} vs r_c x F {:?}", p.torque[1], tj);
            let l_dot = p.position[0].cross(&fi) + p.position[1].cross(&fj) + p.torque[0] + p.torque[1];
            let scale = (p.position[0].norm() + p.position[1].norm() + g.lever_i + g.lever_j) * fi.norm();
            prop_assert!(l_dot.norm() <= 32.0 * Real::EPSILON * scale, "dL/dt = {:?}", l_dot);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The tangential force (the total minus the normal force along the normal) lies in the
    /// tangent plane, for any law, sticking or sliding, dashpot on or off, whatever the normal
    /// velocity: the tangential spring and dashpot act on the tangential relative velocity only.
    #[test]
    fn the_tangential_force_lies_in_the_tangent_plane(
        (ri, rj) in (2e-4..2e-3f64, 2e-4..2e-3f64),
        overlap_fraction in 1e-4..0.05f64,
        normal in unit(),
        vr in vec3(-2.0..2.0),
        (wi, wj) in (vec3(-500.0..500.0), vec3(-500.0..500.0)),
        law in law(),
        steps in 1usize..10,
        dt in 1e-8..1e-6f64,
    ) {
        let overlap = overlap_fraction * ri.min(rj);
        let g = gbpm::contact::Geometry {
            normal,
            overlap,
            lever_i: ri - 0.5 * overlap,
            lever_j: rj - 0.5 * overlap,
        };
        let m = 1e-5;
        let motion = Motion {
            relative_velocity: vr,
            omega_i: wi,
            omega_j: wj,
            mass_eff: m,
            radius_eff: ri * rj / (ri + rj),
        };
        let mut shear = Vec3::zeros();
        for _ in 0..steps {
            let r = law.respond(&g, &motion, &mut shear, dt, true);
            let tangential = r.force_i - r.normal_force * normal;
            let scale = r.force_i.norm().max(r.normal_force.abs());
            prop_assert!(tangential.dot(&normal).abs() <= 64.0 * Real::EPSILON * scale.max(1e-300),
                "tangential force {:?} has a normal part {:e} (|F| {:e})",
                tangential, tangential.dot(&normal), scale);
        }
    }
}

// ---------------------------------------------------------------------------------------
// (c) No energy from an isolated collision with e <= 1.

/// The stiffest angular frequency of the contact, rad/s: Hooke's sqrt(kn / m_eff); Hertz's
/// tangent stiffness at the elastic peak overlap at speed `v`; the tangential spring's
/// sqrt(kt / m_t) with m_t = 2/7 m_eff (rolling solid spheres); and the rates of the two
/// dashpots, gamma_n / m_eff and gamma_t / m_t, whichever is largest. (A dashpot's rate sets
/// its explicit stability as a stiffness does: a sticking contact's tangential dashpot, which
/// no Coulomb cap bounds, as in LIGGGHTS, blew a collision up 6e5-fold at gamma_t dt / m_t =
/// 77, a dt chosen from the stiffnesses alone.)
fn stiffest_frequency(law: &ContactLaw, m_eff: Real, r_eff: Real, v: Real) -> Real {
    let dashpots = match law.normal {
        NormalModel::Hooke(gbpm::contact::model::Hooke {
            gamma_n, gamma_t, ..
        }) => Real::max(gamma_n / m_eff, gamma_t / (2.0 / 7.0 * m_eff)),
        NormalModel::Hertz(gbpm::contact::model::Hertz { .. }) => 0.0,
    };
    let (w_n, _) = gbpm::integrate::stability::linearised(&law.normal, m_eff, r_eff, v);
    let kt = match law.normal {
        NormalModel::Hooke(gbpm::contact::model::Hooke { kt, .. }) => kt,
        NormalModel::Hertz(gbpm::contact::model::Hertz { y_eff, g_eff, .. }) => {
            let (d, _) = gbpm::contact::closed_form::hertz_elastic_peak(m_eff, y_eff, r_eff, v);
            8.0 * g_eff * (r_eff * d).sqrt()
        }
    };
    w_n.max((kt / (2.0 / 7.0 * m_eff)).sqrt()).max(dashpots)
}

/// Kinetic energy, translational and rotational, J.
fn energy(p: &Particles) -> Real {
    p.kinetic_energy() + p.rotational_energy()
}

/// Runs the collision to separation, or for `max_steps` (an overdamped contact without the
/// clamp never separates); the kinetic energy before and after, and whether it separated.
fn collide(mut sim: gbpm::simulation::Simulation, max_steps: usize) -> (Real, Real, bool) {
    let before = energy(&sim.particles);
    let mut touched = false;
    for _ in 0..max_steps {
        sim.step().unwrap();
        let touching = sim.stats.contacts + sim.contacts.wall_contacts() > 0;
        touched |= touching;
        if touched && !touching {
            return (before, energy(&sim.particles), true);
        }
    }
    (before, energy(&sim.particles), false)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Two spheres (or a sphere and the floor) meet with random radii, densities, speeds,
    /// obliquity and spins, a random law with e <= 1 (Hooke with friction; Hertz without:
    /// its history spring can give energy back, dt-independent, up to 1.4e-3 of it,
    /// measured, as LIGGGHTS's does), under velocity Verlet at dt = t / N
    /// (N in 50..400 of the stiffest contact period t = 2 pi / w): at separation the kinetic
    /// energy is at most what it was. The margin is the scheme's, not the law's: Verlet
    /// conserves a shadow energy that differs from the true one by (w dt)^2 / 4 of the
    /// potential, and contact onset and end, between two steps, each leave at most
    /// (w dt)^2 of the kinetic energy unaccounted (the spring energy of one step's
    /// penetration, k (v dt)^2 / 2, over m v^2 / 2), so the bound is 2 (w dt)^2 of it
    /// (5e-3 at N = 50, 5e-4 at the cases' N of 160).
    #[test]
    fn an_isolated_collision_creates_no_energy(
        (ri, rj) in (2e-4..2e-3f64, 2e-4..2e-3f64),
        (di, dj) in (500.0..8000.0f64, 500.0..8000.0f64),
        speed in 0.05..2.0f64,
        direction in unit(),
        offset in 0.0..0.9f64,
        (wi, wj) in (vec3(-300.0..300.0), vec3(-300.0..300.0)),
        law in law().prop_map(|mut l| {
            // Hertz's tangential spring is left out: its stiffness 8 G* sqrt(R d) follows the
            // overlap, and F = -kt(d) s is not conservative (docs/limits.md).
            if matches!(l.normal, NormalModel::Hertz(gbpm::contact::model::Hertz { .. })) {
                l.friction = 0.0;
            }
            l
        }),
        per_period in 50.0..400.0f64,
        on_wall in any::<bool>(),
    ) {
        let mut p = Particles::new();
        let (mi, mj) = (4.0 / 3.0 * std::f64::consts::PI * ri.powi(3) * di,
                        4.0 / 3.0 * std::f64::consts::PI * rj.powi(3) * dj);
        let (m_eff, r_eff) = if on_wall { (mi, ri) } else { (mi * mj / (mi + mj), ri * rj / (ri + rj)) };
        let w = stiffest_frequency(&law, m_eff, r_eff, speed);
        let dt = 2.0 * std::f64::consts::PI / w / per_period;
        // Start a few steps apart along the approach.
        let gap = 3.0 * speed * dt;
        let walls = if on_wall {
            let floor = Wall::plane(2, 0.0, 1.0, 0);
            let v = Vec3::new(0.6 * direction.x, 0.6 * direction.y, -1.0).normalize() * speed;
            p.push(ri, di, Vec3::new(0.0, 0.0, ri + gap), v, wi);
            vec![floor]
        } else {
            // j at the origin, i approaching along -normal with an impact offset.
            let side = direction.cross(&Vec3::new(0.3, -0.5, 0.8)).normalize();
            let b = offset * (ri + rj);
            let along = ((ri + rj).powi(2) - b * b).sqrt() + gap;
            p.push(ri, di, along * direction + b * side, -speed * direction, wi);
            p.push(rj, dj, Vec3::zeros(), Vec3::zeros(), wj);
            vec![]
        };
        let sim = simulation(p, law, walls, Vec3::zeros(), integrator("verlet", Default::default()), dt);
        // 20 periods: an underdamped contact ends within one.
        let (before, after, _separated) = collide(sim, (20.0 * per_period) as usize);
        let bound = 2.0 * (w * dt).powi(2) * before;
        prop_assert!(after <= before + bound,
            "energy grew by {:e} of {before:e} J (bound {:e})", (after - before) / before, bound / before);
    }
}

#[test]
fn the_mutations_change_the_text() {
    let text = "a = 1\nb = 2\n";
    assert_eq!(apply(text, &Mutation::Delete(0)), "b = 2\n");
    assert_eq!(
        apply(text, &Mutation::Duplicate(1)),
        "a = 1\nb = 2\nb = 2\n"
    );
    assert_eq!(apply(text, &Mutation::Token(1, 10)), "a = 1\nb = nan\n");
    assert_eq!(apply(text, &Mutation::SwapKeys(0, 1)), "b = 1\na = 2\n");
    assert_eq!(apply(text, &Mutation::Truncate(0.5)), "a = 1");
    assert!(Path::new("cases/example.toml").exists());
}

/// The Coulomb cap holds to the rounding of the force just above it too: a spring loaded to
/// 1 + 2.5e-10 times the cap, inside the 1e-9 margin of the law's fast sticking test, still
/// slides to the cap (the fast test may only send doubtful contacts to the exact one).
#[test]
fn the_coulomb_cap_holds_just_above_it() {
    let law = ContactLaw {
        normal: NormalModel::Hooke(gbpm::contact::model::Hooke {
            kn: 2000.0,
            kt: 500.0,
            gamma_n: 0.0,
            gamma_t: 0.0,
        }),
        friction: 0.5,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let g = gbpm::contact::Geometry {
        normal: Vec3::z(),
        overlap: 1e-5,
        lever_i: 1e-3,
        lever_j: 1e-3,
    };
    let motion = Motion {
        relative_velocity: Vec3::zeros(),
        omega_i: Vec3::zeros(),
        omega_j: Vec3::zeros(),
        mass_eff: 1e-5,
        radius_eff: 5e-4,
    };
    let cap = 0.5 * 2000.0 * 1e-5;
    for excess in [2.5e-10, 1e-12, 1e-6, 0.5] {
        let mut shear = Vec3::new(cap * (1.0 + excess) / 500.0, 0.0, 0.0);
        let r = law.respond(&g, &motion, &mut shear, 1e-7, false);
        let ft = (r.force_i - r.normal_force * g.normal).norm();
        assert!(
            ft <= cap * (1.0 + 4.0 * Real::EPSILON),
            "excess {excess:e}: |Ft| = {ft:e} N above the cap {cap:e} N"
        );
    }
}

// ---------------------------------------------------------------------------------------
// (d) Edited manifests and checkpoints.

/// A run directory to edit, made once: 20 spheres, 20 steps, snapshots and a checkpoint
/// every 10 steps.
fn template() -> &'static (tempfile::TempDir, Scenario) {
    static DIR: std::sync::OnceLock<(tempfile::TempDir, Scenario)> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let mut s = Scenario::default();
        s.particles.count = 20;
        s.output.vtk_every = 10;
        let opts = gbpm::run::RunOptions {
            steps: Some(20),
            checkpoint_every: 10,
            threads: Some(1),
            ..gbpm::run::RunOptions::new(s.clone(), dir.path())
        };
        gbpm::run::sandfill(&opts).unwrap();
        (dir, s)
    })
}

/// One edit of a run directory.
#[derive(Debug, Clone)]
enum Edit {
    /// A byte of the manifest (at this fraction of its length) xor-ed with a mask.
    FlipManifest(f64, u8),
    /// The manifest cut at this fraction of its length.
    CutManifest(f64),
    /// The manifest replaced by these bytes.
    GarbageManifest(Vec<u8>),
    /// The k-th listed name replaced by this one.
    Rename(usize, &'static str),
    /// A byte of the checkpoint xor-ed with a mask.
    FlipCheckpoint(f64, u8),
    /// The checkpoint cut at this fraction of its length.
    CutCheckpoint(f64),
}

/// Names a tampered manifest may list instead of an output: paths out of the directory, a
/// user's file, an output-named file gbpm did not write.
const FOREIGN: &[&str] = &[
    "../outside.txt",
    "../x",
    "..",
    ".",
    "",
    "/tmp/outside.txt",
    "notes.txt",
    "state-00000100.vtk",
    "sub/trace.csv",
    "trace.csv/../../outside.txt",
    "manifest.json",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1..=255u8).prop_map(|(a, m)| Edit::FlipManifest(a, m)),
        (0.0..1.0f64).prop_map(Edit::CutManifest),
        prop::collection::vec(any::<u8>(), 0..64).prop_map(Edit::GarbageManifest),
        (0..64usize, prop::sample::select(FOREIGN)).prop_map(|(k, n)| Edit::Rename(k, n)),
        (0.0..1.0f64, 1..=255u8).prop_map(|(a, m)| Edit::FlipCheckpoint(a, m)),
        (0.0..1.0f64).prop_map(Edit::CutCheckpoint),
    ]
}

fn apply_edit(dir: &Path, e: &Edit) {
    let edit_file = |name: &str, f: &dyn Fn(&mut Vec<u8>)| {
        let path = dir.join(name);
        let mut bytes = std::fs::read(&path).unwrap_or_default();
        f(&mut bytes);
        std::fs::write(&path, bytes).unwrap();
    };
    let at = |bytes: &[u8], a: f64| ((bytes.len() as f64 * a) as usize).min(bytes.len());
    let manifest = gbpm::io::out_dir::MANIFEST;
    let checkpoint = gbpm::io::checkpoint::FILE;
    match e {
        Edit::FlipManifest(a, m) => edit_file(manifest, &|b| {
            if !b.is_empty() {
                let k = at(b, *a).min(b.len() - 1);
                b[k] ^= m;
            }
        }),
        Edit::CutManifest(a) => edit_file(manifest, &|b| b.truncate(at(b, *a))),
        Edit::GarbageManifest(g) => edit_file(manifest, &|b| *b = g.clone()),
        Edit::Rename(k, name) => edit_file(manifest, &|b| {
            if let Ok(mut v) = serde_json::from_slice::<serde_json::Value>(b)
                && let Some(files) = v.get_mut("files").and_then(|f| f.as_array_mut())
                && !files.is_empty()
            {
                let k = k % files.len();
                files[k] = serde_json::Value::String(name.to_string());
                *b = serde_json::to_vec_pretty(&v).unwrap();
            }
        }),
        Edit::FlipCheckpoint(a, m) => edit_file(checkpoint, &|b| {
            if !b.is_empty() {
                let k = at(b, *a).min(b.len() - 1);
                b[k] ^= m;
            }
        }),
        Edit::CutCheckpoint(a) => edit_file(checkpoint, &|b| b.truncate(at(b, *a))),
    }
}

/// Every entry under `dir` by name, with its bytes (a directory as empty).
fn entries(dir: &Path) -> std::collections::BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let bytes = std::fs::read(e.path()).unwrap_or_default();
            (e.file_name().to_string_lossy().to_string(), bytes)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Whatever the edits, a claim (with or without `--replace`), a resume in the directory
    /// or a fresh run with `--replace` either works or refuses; it never panics, never
    /// removes or changes the user's files (`notes.txt`, `../outside.txt`, an unlisted
    /// `state-00000100.vtk`), never writes outside the directory, and a refused claim
    /// leaves the directory as it was.
    #[test]
    fn edited_manifests_and_checkpoints_never_cost_a_users_file(
        edits in prop::collection::vec(edit(), 1..4),
        unlisted in any::<bool>(),
        op in 0..4usize,
    ) {
        let (template, scenario) = template();
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("run");
        std::fs::create_dir(&dir).unwrap();
        for (name, bytes) in entries(template.path()) {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
        std::fs::write(root.path().join("outside.txt"), "outside").unwrap();
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        if unlisted {
            std::fs::write(dir.join("state-00000100.vtk"), "the user's").unwrap();
        }
        for e in &edits {
            apply_edit(&dir, e);
        }
        let before = entries(&dir);
        let checkpoint = dir.join(gbpm::io::checkpoint::FILE);
        let opts = |replace| gbpm::run::RunOptions {
            steps: Some(30),
            threads: Some(1),
            replace,
            ..gbpm::run::RunOptions::new(scenario.clone(), &dir)
        };
        let result = match op {
            0 => gbpm::io::out_dir::OutDir::claim(&dir, false).map(drop),
            1 => gbpm::io::out_dir::OutDir::claim(&dir, true).map(drop),
            2 => gbpm::run::restart(&opts(false), &checkpoint).map(drop),
            _ => gbpm::run::sandfill(&opts(true)).map(drop),
        };
        if let Err(e) = &result {
            prop_assert!(!matches!(e, Error::Run { .. }), "{e}");
            if op < 2 {
                prop_assert!(entries(&dir) == before, "a refused claim changed the directory: {e}");
            }
        }
        let after = entries(&dir);
        prop_assert_eq!(after.get("notes.txt").map(Vec::as_slice), Some(&b"mine"[..]));
        if unlisted {
            prop_assert_eq!(
                after.get("state-00000100.vtk").map(Vec::as_slice),
                Some(&b"the user's"[..]),
                "{:?}", result
            );
        }
        let outside = entries(root.path());
        prop_assert_eq!(outside.len(), 2, "{:?}", outside.keys().collect::<Vec<_>>());
        prop_assert_eq!(outside.get("outside.txt").map(Vec::as_slice), Some(&b"outside"[..]));
    }
}
