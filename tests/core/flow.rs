//! Spheres entering and leaving a run (`gbpm::flow`): a sphere leaving through an outlet and
//! spheres inserted mid-run leave the others' bits alone, for every integrator and search; an
//! inserted sphere in free fall follows the parabola from its insertion on; a batch never
//! places a sphere on another or on a wall, and counts what it could not place; a stream
//! through a box gives the same bits for every structure and thread count, and the same bits
//! again when restored from a snapshot taken mid-way.

use crate::common;

use common::{VARIANTS, hooke_law, integrator};
use gbpm::domain::Domain;
use gbpm::flow::{Draw, Insertion, RadiusDraw};
use gbpm::forces::ForceField;
use gbpm::integrate::CorrectorSet;
use gbpm::neighbour::{self, NAMES};
use gbpm::particles::Particles;
use gbpm::simulation::Simulation;
use gbpm::walls::Wall;
use gbpm::{Real, Vec3};

const R: Real = 1e-3;
const DT: Real = 1e-5;
const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);

/// A box 20 mm wide with a floor at z = 0; `outlet_x` opens its +x face.
fn domain(outlet_x: bool) -> Domain {
    let mut d = Domain::new(Vec3::new(-0.01, -0.01, 0.0), Vec3::new(0.01, 0.01, 0.02));
    d.outlets[0][1] = outlet_x;
    d
}

/// Two spheres that stay in touch with each other and the floor for the whole run: one
/// sliding on the floor, one dropped on it off-centre and spinning (pair and wall springs
/// loaded when the others come and go).
fn cluster(p: &mut Particles) {
    p.push(
        R,
        2500.0,
        Vec3::new(-0.005, 0.0, R + 1e-7),
        Vec3::new(0.05, 0.01, 0.0),
        Vec3::zeros(),
    );
    p.push(
        R,
        2500.0,
        Vec3::new(-0.005 + 0.3 * R, 0.1 * R, 3.0 * R + 1e-6),
        Vec3::zeros(),
        Vec3::new(0.0, 30.0, 5.0),
    );
}

fn simulation(
    p: Particles,
    domain: Domain,
    search: &str,
    integ: (&str, CorrectorSet),
) -> Simulation {
    let forces = ForceField {
        laws: hooke_law(0.5).into(),
        walls: vec![Wall::plane(2, 0.0, 1.0, 0)],
        gravity: G,
    };
    let search = neighbour::for_spheres_up_to(
        gbpm::neighbour::SearchKind::by_name(search).unwrap(),
        R,
        64,
        &domain,
    )
    .unwrap();
    let integ = integrator(integ.0, integ.1);
    Simulation::new(p, forces, integ, search, domain, DT).unwrap()
}

/// The bits of particles `range` (position, velocity, spin, rotation, force).
fn bits(p: &Particles, range: std::ops::Range<usize>) -> Vec<u64> {
    let columns = [&p.position, &p.velocity, &p.omega, &p.rotation, &p.force];
    range
        .flat_map(|i| columns.map(|c| c[i]))
        .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
        .collect()
}

/// A sphere leaves through the +x outlet at step ~1500 from index 0, ahead of the cluster (at
/// rest on the floor by then, since step ~700): the
/// cluster then holds indices 0 and 1 and must go on with the bits of the run without it
/// (its Gear derivatives, pair spring and wall springs moved to the new indices).
#[test]
fn a_sphere_leaving_through_an_outlet_leaves_the_others_bits_alone() {
    for integ in VARIANTS {
        for search in ["brute-force", "verlet-list-cells", "neighbourhood-grid"] {
            let mut with = Particles::new();
            with.push(
                R,
                2500.0,
                Vec3::new(0.0085, 0.0, 0.01),
                Vec3::new(0.1, 0.0, 0.0),
                Vec3::new(1.0, 2.0, 3.0),
            );
            cluster(&mut with);
            let mut without = Particles::new();
            cluster(&mut without);
            let leaver_mass = with.mass[0];
            let mut a = simulation(with, domain(true), search, integ);
            let mut b = simulation(without, domain(false), search, integ);
            let what = format!("{} {:?}, {search}", integ.0, integ.1);
            let mut left_at = None;
            for _ in 0..3000 {
                a.step().unwrap();
                b.step().unwrap();
                if a.flow.discharged == 1 && left_at.is_none() {
                    left_at = Some(a.step);
                    // Every kind of carried state in use when the indices shift.
                    assert_eq!(a.contacts.pairs(), &[(0, 1)], "{what}: the cluster apart");
                    assert_eq!(a.contacts.wall_contacts(), 1, "{what}: off the floor");
                }
            }
            assert!(
                left_at.is_some_and(|s| s > 1000),
                "{what}: left at {left_at:?}"
            );
            assert_eq!(a.particles.len(), 2, "{what}: the sphere did not leave");
            assert_eq!(a.flow.discharged, 1, "{what}");
            assert_eq!(a.flow.discharged_mass_kg, leaver_mass, "{what}");
            assert!(
                bits(&a.particles, 0..2) == bits(&b.particles, 0..2),
                "{what}: the cluster's bits changed when the sphere left"
            );
        }
    }
}

/// One free-falling sphere inserted every 300 steps (three in all) far from the cluster:
/// each follows x0 + v0 t + g t^2 / 2 from its insertion on (Gear starts it with the
/// acceleration g, Verlet with the force m g), and the cluster keeps the bits of the run
/// without insertion.
#[test]
fn spheres_inserted_mid_run_fall_freely_and_leave_the_others_bits_alone() {
    let every = 300;
    let insertion = Insertion {
        material: 0,
        density: 2500.0,
        radius: RadiusDraw {
            largest: 0.5 * R,
            kind: Draw::Single,
        },
        min: Vec3::new(0.0, -0.008, 0.012),
        max: Vec3::new(0.008, 0.008, 0.016),
        rate: 1.0 / (every as Real * DT),
        every,
        count: 3,
        velocity: Vec3::new(0.1, 0.0, 0.2),
        seed: 11,
        attempts: 100,
    };
    for integ in VARIANTS {
        for search in ["brute-force", "verlet-list", "linked-cells"] {
            let mut p = Particles::new();
            cluster(&mut p);
            let mut a = simulation(p.clone(), domain(false), search, integ)
                .with_insertions(vec![insertion.clone()])
                .unwrap();
            let mut b = simulation(p, domain(false), search, integ);
            let mut born = Vec::new();
            for _ in 0..2000 {
                let before = a.particles.len();
                a.step().unwrap();
                b.step().unwrap();
                for i in before..a.particles.len() {
                    born.push((i, a.time, a.particles.position[i]));
                }
            }
            let what = format!("{} {:?}, {search}", integ.0, integ.1);
            assert_eq!(born.len(), 3, "{what}: inserted {born:?}");
            assert_eq!(a.flow.inserted, 3, "{what}");
            assert!(
                bits(&a.particles, 0..2) == bits(&b.particles, 0..2),
                "{what}: the cluster's bits changed when spheres were added"
            );
            for (i, t0, x0) in born {
                let t = a.time - t0;
                let expected = x0 + insertion.velocity * t + 0.5 * G * t * t;
                let off = (a.particles.position[i] - expected).norm();
                let v_off = (a.particles.velocity[i] - insertion.velocity - G * t).norm();
                assert!(
                    off < 1e-12 && v_off < 1e-11,
                    "{what}: inserted sphere {i} off the parabola by {off:e} m, {v_off:e} m/s"
                );
            }
        }
    }
}

/// A batch asking for more spheres than its box holds: every one placed is clear of every
/// other sphere and of the walls, and placed + missed is what the batch asked for.
#[test]
fn a_crowded_batch_places_no_sphere_on_another_and_counts_what_it_missed() {
    let mut p = Particles::new();
    cluster(&mut p);
    let insertion = Insertion {
        material: 0,
        density: 2500.0,
        radius: RadiusDraw {
            largest: R,
            kind: Draw::Discrete(vec![0.6 * R, R], vec![0.5, 1.0]),
        },
        // Down to the floor and over the cluster: both must be avoided.
        min: Vec3::new(-0.008, -0.004, 0.0),
        max: Vec3::new(-0.002, 0.004, 0.006),
        rate: 400.0 / DT,
        every: 1,
        count: 400,
        velocity: Vec3::zeros(),
        seed: 5,
        attempts: 30,
    };
    let mut sim = simulation(p, domain(false), "brute-force", VARIANTS[0])
        .with_insertions(vec![insertion])
        .unwrap();
    sim.step().unwrap();
    let (flow, p) = (sim.flow, &sim.particles);
    assert_eq!(flow.inserted + flow.missed, 400, "{flow:?}");
    assert!(
        flow.inserted > 30 && flow.missed > 30,
        "{flow:?}: not crowded"
    );
    assert_eq!(p.len() as u64, 2 + flow.inserted);
    let radii: Vec<Real> = p.radius[2..].to_vec();
    assert!(
        radii.contains(&R) && radii.contains(&(0.6 * R)),
        "one radius only"
    );
    for i in 2..p.len() {
        assert!(p.position[i].z >= p.radius[i], "sphere {i} in the floor");
        for j in 0..i {
            let gap = (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j];
            assert!(gap >= 0.0, "spheres {j} and {i} overlap by {:e} m", -gap);
        }
    }
}

/// A stream: spheres of two sizes inserted at the top of a box with walls on four sides and
/// an open floor, colliding as they fall and leaving through it. Returns the bits of the
/// state after `steps` steps, and the flow counts; with `restart_at`, the run is stopped
/// there, snapshotted and continued in a fresh simulation built from the same set-up.
fn stream(
    search: &str,
    threads: usize,
    steps: u64,
    restart_at: Option<u64>,
) -> (Vec<u64>, gbpm::flow::FlowCounts) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let build = || {
            let mut d = Domain::new(
                Vec3::new(-0.006, -0.006, 0.0),
                Vec3::new(0.006, 0.006, 0.03),
            );
            d.outlets[2][0] = true;
            let forces = ForceField {
                laws: hooke_law(0.5).into(),
                walls: vec![
                    Wall::plane(0, -0.006, 1.0, 0),
                    Wall::plane(0, 0.006, -1.0, 0),
                    Wall::plane(1, -0.006, 1.0, 0),
                    Wall::plane(1, 0.006, -1.0, 0),
                ],
                gravity: G,
            };
            let insertion = Insertion {
                material: 0,
                density: 2500.0,
                radius: RadiusDraw {
                    largest: R,
                    kind: Draw::Discrete(vec![0.7 * R, R], vec![0.4, 1.0]),
                },
                min: Vec3::new(-0.005, -0.005, 0.022),
                max: Vec3::new(0.005, 0.005, 0.029),
                rate: 20000.0,
                every: 100,
                count: 600,
                velocity: Vec3::new(0.0, 0.0, -0.8),
                seed: 2,
                attempts: 50,
            };
            let search = neighbour::for_spheres_up_to(
                gbpm::neighbour::SearchKind::by_name(search).unwrap(),
                R,
                600,
                &d,
            )
            .unwrap();
            let integ = integrator("gear5", CorrectorSet::VelocityDependent);
            let mut sim = Simulation::new(Particles::new(), forces, integ, search, d, DT)
                .unwrap()
                .with_insertions(vec![insertion])
                .unwrap();
            sim.check_search = true;
            sim
        };
        let mut sim = build();
        if let Some(k) = restart_at {
            for _ in 0..k {
                sim.step().unwrap_or_else(|e| panic!("{search}: {e}"));
            }
            let snapshot = sim.snapshot().clone();
            let mut fresh = build();
            fresh.restore(&snapshot).unwrap();
            sim = fresh;
        }
        let mut contact_steps = 0;
        while sim.step < steps {
            sim.step().unwrap_or_else(|e| panic!("{search}: {e}"));
            contact_steps += sim.stats.contacts;
        }
        let n = sim.particles.len();
        let mut state = bits(&sim.particles, 0..n);
        state.push(contact_steps as u64);
        (state, sim.flow)
    })
}

#[test]
fn a_stream_through_a_box_gives_the_same_bits_for_every_structure_and_thread_count() {
    let steps = 6000;
    let (truth, flow) = stream("brute-force", 1, steps, None);
    // Coverage: spheres inserted, colliding, leaving.
    let contact_steps = *truth.last().unwrap();
    assert!(flow.inserted > 400 && flow.discharged > 50, "{flow:?}");
    assert!(contact_steps > 500, "{contact_steps} contact-steps");
    for search in NAMES {
        for threads in [1, 2] {
            let (bits, counts) = stream(search, threads, steps, None);
            assert_eq!(counts, flow, "{search} at {threads} threads");
            assert!(
                bits == truth,
                "{search} at {threads} threads: not the brute force's bits"
            );
        }
    }
    // The contact-steps count only those after the restart.
    let (bits, counts) = stream("neighbourhood-grid", 2, steps, Some(2345));
    assert_eq!(counts, flow, "restored");
    let n = truth.len() - 1;
    assert!(bits[..n] == truth[..n], "restored mid-way: other bits");
}

/// A structure given another set of as many spheres (one left and one came in the same step:
/// the count alone does not tell) finds every pair of the new set: what lets the simulation
/// renumber the spheres without telling the search.
#[test]
fn a_structure_given_a_new_set_of_the_same_size_finds_its_pairs() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let d = Domain::new(Vec3::zeros(), Vec3::repeat(0.02));
    let mut cloud = || -> Vec<Vec3> {
        (0..300)
            .map(|_| Vec3::from_fn(|_, _| rng.gen_range(0.0..0.02)))
            .collect()
    };
    let (first, second) = (cloud(), cloud());
    let eps = 2.0 * R;
    let exact = |x: &[Vec3]| -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                if (x[i] - x[j]).norm() < eps {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        pairs
    };
    let truth = exact(&second);
    assert!(truth.len() > 20, "{} pairs", truth.len());
    for name in NAMES {
        let mut s = neighbour::for_spheres_up_to(
            gbpm::neighbour::SearchKind::by_name(name).unwrap(),
            R,
            300,
            &d,
        )
        .unwrap();
        s.update(&first);
        s.update(&second);
        let mut found = Vec::new();
        s.candidate_pairs(&second, &mut found);
        let mut found: Vec<_> = found
            .into_iter()
            .map(|(i, j)| (i.min(j), i.max(j)))
            .collect();
        found.sort_unstable();
        let missed = truth
            .iter()
            .filter(|p| found.binary_search(p).is_err())
            .count();
        assert_eq!(missed, 0, "{name} missed {missed} of {} pairs", truth.len());
    }
}
