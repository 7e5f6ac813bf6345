//! Periodic boundaries: a collision across a periodic face is the collision inside the box,
//! every neighbour structure finds every neighbour across the faces (`check_search` against
//! the periodic brute force, every step), and all of them, at one and two threads, give the
//! same bits.

use crate::common;

use common::{VARIANTS, hooke_law, integrator, rng};
use gbpm::domain::Domain;
use gbpm::forces::ForceField;
use gbpm::neighbour::{self, NAMES};
use gbpm::particles::Particles;
use gbpm::simulation::Simulation;
use gbpm::{Real, Vec3};
use rand::Rng;

const R: Real = 1e-3;
const DT: Real = 1e-5;

fn box_of(side: Real, periodic: [bool; 3]) -> Domain {
    Domain {
        min: Vec3::zeros(),
        max: Vec3::repeat(side),
        periodic,
        outlets: [[false; 2]; 3],
    }
}

fn simulation(p: Particles, domain: Domain, search: &str, integ: &str) -> Simulation {
    let forces = ForceField {
        laws: hooke_law(0.5).into(),
        walls: Vec::new(),
        gravity: Vec3::zeros(),
    };
    let search = neighbour::for_contacts(search, &p, &domain).unwrap();
    let integ = integrator(integ, Default::default());
    Simulation::new(p, forces, integ, search, domain, DT).unwrap()
}

/// Two spheres meeting obliquely, spinning, with their contact point at `centre`.
fn pair_at(centre: Vec3) -> Particles {
    let mut p = Particles::new();
    let offset = Vec3::new(1.2 * R, 0.4 * R, -0.3 * R);
    let v = Vec3::new(-0.3, 0.05, 0.02);
    p.push(R, 2500.0, centre + offset, v, Vec3::new(0.0, 20.0, -5.0));
    p.push(R, 2500.0, centre - offset, -v, Vec3::new(3.0, 0.0, 10.0));
    p
}

/// The same collision, its contact point in the middle of the box and on the corner where
/// the x, y and z faces meet, for every integrator: the same velocities and spins to rounding
/// (the positions differ, so their last bits do), and positions equal modulo the box.
#[test]
fn a_collision_across_the_faces_is_the_collision_inside_the_box() {
    let side = 0.02;
    let domain = box_of(side, [true; 3]);
    for (name, set) in VARIANTS {
        let run = |centre: Vec3| {
            let forces = ForceField {
                laws: hooke_law(0.5).into(),
                walls: Vec::new(),
                gravity: Vec3::zeros(),
            };
            let mut p = pair_at(centre);
            domain.periodic().wrap_all(&mut p.position);
            let search = neighbour::for_contacts("verlet-list-cells", &p, &domain).unwrap();
            let mut sim =
                Simulation::new(p, forces, integrator(name, set), search, domain, DT).unwrap();
            let mut touched = 0;
            for _ in 0..1500 {
                sim.step().unwrap();
                touched += sim.stats.contacts;
            }
            (sim, touched)
        };
        let (inside, touched_inside) = run(Vec3::repeat(side / 2.0));
        let (across, touched_across) = run(Vec3::zeros());
        assert!(touched_inside > 5, "{name}: the spheres never touched");
        assert_eq!(touched_across, touched_inside, "{name}: steps in contact");
        let (a, b) = (&inside.particles, &across.particles);
        let v_scale = 0.3;
        for i in 0..2 {
            let dv = (a.velocity[i] - b.velocity[i]).norm() / v_scale;
            let dw = (a.omega[i] - b.omega[i]).norm() / (v_scale / R);
            assert!(
                dv < 1e-11 && dw < 1e-11,
                "{name}, sphere {i}: dv {dv:e}, dw {dw:e}"
            );
            let shift = a.position[i] - Vec3::repeat(side / 2.0);
            let dx = domain.periodic().image(b.position[i] - shift);
            assert!(
                dx.norm() < 1e-14,
                "{name}, sphere {i}: position off by {dx:?}"
            );
            assert!(
                domain.contains(&b.position[i]),
                "{name}: not wrapped back in"
            );
        }
        assert!(
            a.velocity[0].x > 0.0,
            "{name}: the spheres did not rebound: {:?}",
            a.velocity[0]
        );
    }
}

/// A dense, hot gas in a box periodic along `periodic` (the other faces far, no walls):
/// spheres crossing every face, contacts across them.
fn gas(seed: u64, periodic: [bool; 3]) -> (Particles, Domain) {
    let side = 0.012;
    let mut rng = rng(seed);
    let mut p = Particles::new();
    // A jittered lattice tiling the box, spacing 2.4 R across the faces too: no initial
    // overlap.
    let cells = 5;
    let spacing = side / cells as Real;
    for ix in 0..cells {
        for iy in 0..cells {
            for iz in 0..cells {
                let x = Vec3::new(ix as Real, iy as Real, iz as Real) * spacing
                    + Vec3::repeat(0.5 * spacing);
                let jitter = Vec3::from_fn(|_, _| rng.gen_range(-0.04..0.04) * R);
                let v = Vec3::from_fn(|_, _| rng.gen_range(-1.0..1.0));
                let w = Vec3::from_fn(|_, _| rng.gen_range(-200.0..200.0));
                p.push(rng.gen_range(0.9..1.0) * R, 2500.0, x + jitter, v, w);
            }
        }
    }
    let mut domain = box_of(side, periodic);
    // Room along the closed axes: the gas spreads into it.
    for k in (0..3).filter(|&k| !periodic[k]) {
        domain.min[k] = -side;
        domain.max[k] = 2.0 * side;
    }
    (p, domain)
}

/// Runs the gas with `search` at `threads` threads, checking the candidates against the
/// periodic brute force every step; returns the final state's bits and the number of
/// contact-steps whose pair touched only through a periodic face.
fn run_gas(
    seed: u64,
    periodic: [bool; 3],
    search: &str,
    integ: &str,
    threads: usize,
) -> (Vec<u64>, usize, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let (p, domain) = gas(seed, periodic);
        let mut sim = simulation(p, domain, search, integ);
        sim.check_search = true;
        let (mut across, mut wrapped) = (0, 0);
        let start = sim.particles.position.clone();
        for _ in 0..400 {
            sim.step().unwrap_or_else(|e| panic!("{search}: {e}"));
            let x = &sim.particles.position;
            // Pairs touching through a face: nearer as images than directly.
            for i in 0..x.len() {
                for j in i + 1..x.len() {
                    let reach = sim.particles.radius[i] + sim.particles.radius[j];
                    let direct = (x[i] - x[j]).norm();
                    let image = domain.periodic().image(x[i] - x[j]).norm();
                    across += usize::from(image < reach && direct >= reach);
                }
            }
        }
        for (a, b) in start.iter().zip(&sim.particles.position) {
            wrapped += usize::from((a - b).norm() > 0.5 * (domain.max.x - domain.min.x));
        }
        let p = &sim.particles;
        let bits = [&p.position, &p.velocity, &p.omega]
            .iter()
            .flat_map(|v| v.iter().flat_map(|x| x.iter().map(|c| c.to_bits())))
            .collect();
        (bits, across, wrapped)
    })
}

fn every_structure_agrees(periodic: [bool; 3], integ: &str) {
    let (truth, across, wrapped) = run_gas(3, periodic, "brute-force", integ, 1);
    // Coverage, not physics: a few dozen contacts (of ~15 steps each) through the faces.
    assert!(across > 200, "only {across} contact-steps across the faces");
    assert!(wrapped > 10, "only {wrapped} spheres crossed a face");
    for search in NAMES {
        for threads in [1, 2] {
            let (bits, ..) = run_gas(3, periodic, search, integ, threads);
            assert!(
                bits == truth,
                "{search} at {threads} threads: not the brute force's bits"
            );
        }
    }
}

#[test]
fn every_structure_finds_every_neighbour_across_all_faces_with_the_same_bits() {
    every_structure_agrees([true; 3], "gear5");
}

#[test]
fn a_box_periodic_along_x_and_y_only_too() {
    every_structure_agrees([true, true, false], "verlet");
}

/// A periodic axis shorter than three list radii is refused, naming the field.
#[test]
fn a_box_too_short_for_its_spheres_is_an_error() {
    let mut p = Particles::new();
    p.push(
        R,
        2500.0,
        Vec3::repeat(0.0035),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    let domain = box_of(0.007, [true, false, false]);
    for search in NAMES {
        let e = match neighbour::for_contacts(search, &p, &domain) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{search}: a 7 mm periodic box with 2 mm spheres accepted"),
        };
        assert!(
            e.contains("domain.periodic") && e.contains("along x"),
            "{e}"
        );
    }
    let long_enough = box_of(0.0076, [true, false, false]);
    for search in NAMES {
        assert!(
            neighbour::for_contacts(search, &p, &long_enough).is_ok(),
            "{search}"
        );
    }
}
