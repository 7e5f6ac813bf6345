//! Micro-benchmarks of the parts of a step, on a settled pile of 4060 spheres (a sand fill
//! under 20 g, 2500 steps: ~9000 contacts): the force pass, the search update (a rebuild
//! from scratch, and the incremental update after a step's motion) and the pair query, per
//! structure. `cargo bench`; numbers are for comparing changes on one machine, one run. One
//! thread; `GBPM_BENCH_THREADS=2 cargo bench` runs the same parts in a two-thread pool.

use gbpm::Vec3;
use gbpm::contact::ContactStore;
use gbpm::forces::ForceField;
use gbpm::neighbour::narrow::{Candidates, NarrowPhase};
use gbpm::neighbour::{self, NAMES};
use gbpm::particles::Particles;
use gbpm::run::build_simulation;
use gbpm::scenario::Scenario;
use gbpm::simulation::Domain;
use std::sync::OnceLock;

fn main() {
    // Inside a one-thread pool by default: the parallel loops run inline, as in a one-thread
    // run.
    let threads = std::env::var("GBPM_BENCH_THREADS")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(1);
    gbpm::parallel::run_in_pool(threads, divan::main);
}

/// What the benchmarks read of the settled pile.
struct Pile {
    particles: Particles,
    contacts: ContactStore,
    forces: ForceField,
    domain: Domain,
    dt: f64,
}

/// The settled pile, built once.
fn pile() -> &'static Pile {
    static PILE: OnceLock<Pile> = OnceLock::new();
    PILE.get_or_init(|| {
        let mut s = Scenario::default();
        s.particles.count = 4060;
        s.time.gravity *= 20.0;
        let (mut sim, _) = build_simulation(&s).unwrap();
        for _ in 0..2500 {
            sim.step().unwrap();
        }
        Pile {
            particles: sim.particles.clone(),
            contacts: sim.contacts.clone(),
            forces: sim.forces.clone(),
            domain: sim.domain,
            dt: sim.dt(),
        }
    })
}

/// The pile's positions moved by one step at the speeds they have.
fn moved() -> Vec<Vec3> {
    let p = &pile().particles;
    let dt = pile().dt;
    p.position
        .iter()
        .zip(&p.velocity)
        .map(|(x, v)| x + dt * v)
        .collect()
}

fn search_for(name: &str) -> Box<dyn neighbour::NeighbourSearch> {
    let sim = pile();
    neighbour::for_contacts(name, &sim.particles, &sim.domain).unwrap()
}

/// The force pass over the pile's touching pairs, one thread.
#[divan::bench]
fn force_pass(bencher: divan::Bencher) {
    let sim = pile();
    let touching = sim.contacts.pairs().to_vec();
    let mut particles = sim.particles.clone();
    let mut store = sim.contacts.clone();
    bencher.bench_local(|| {
        sim.forces.evaluate(
            &mut particles,
            &touching,
            &mut store,
            &gbpm::forces::PassAt {
                dt: sim.dt,
                time: 0.0,
                shear_update: true,
                periodic: sim.domain.periodic(),
            },
        )
    });
}

/// The start of a force pass: every pair's spring found among the last pass's.
#[divan::bench]
fn contact_springs(bencher: divan::Bencher) {
    let sim = pile();
    let touching = sim.contacts.pairs().to_vec();
    let mut store = sim.contacts.clone();
    bencher.bench_local(|| store.pairs.begin_pass(&touching));
}

/// A structure built from nothing on the pile (what a Verlet list rebuild costs).
#[divan::bench(args = NAMES)]
fn search_build(bencher: divan::Bencher, name: &str) {
    let x = &pile().particles.position;
    bencher.bench_local(|| {
        let mut s = search_for(name);
        s.update(x);
        s
    });
}

/// The update after one step of motion (a grid moves the particles that changed cell).
#[divan::bench(args = NAMES)]
fn search_update(bencher: divan::Bencher, name: &str) {
    let (x0, x1) = (&pile().particles.position, moved());
    let mut s = search_for(name);
    s.update(x0);
    let mut flip = false;
    bencher.bench_local(|| {
        flip = !flip;
        s.update(if flip { &x1 } else { x0 });
    });
}

/// The narrow phase over the pile's candidates, read as each structure hands them over.
#[divan::bench(args = NAMES)]
fn narrow_phase(bencher: divan::Bencher, name: &str) {
    let p = &pile().particles;
    let mut s = search_for(name);
    s.update(&p.position);
    let mut list = Vec::new();
    let candidates = Candidates::gather(s.as_ref(), &p.position, &mut list);
    let (mut narrow, mut touching) = (NarrowPhase::default(), Vec::new());
    bencher.bench_local(|| {
        narrow.run(
            candidates,
            &p.position,
            &p.radius,
            s.radius(),
            &gbpm::domain::Periodic::NONE,
            &mut touching,
        )
    });
}

/// All candidate pairs of the pile.
#[divan::bench(args = NAMES)]
fn candidate_pairs(bencher: divan::Bencher, name: &str) {
    let x = &pile().particles.position;
    let mut s = search_for(name);
    s.update(x);
    let mut out = Vec::new();
    bencher.bench_local(|| {
        s.candidate_pairs(x, &mut out);
        out.len()
    });
}
