//! Invariant: the number of threads changes the wall time, never the bits. A sand fill under
//! 20 g (so that it piles up within the run: thousands of contacts with tangential history,
//! wall contacts, list rebuilds) runs on pools of 1, 2 and 3 threads; positions, velocities,
//! angular velocities, forces and torques end bitwise identical, for a Gear and the Verlet
//! integrator, and for a search that delivers sorted pairs (Verlet list) and one that does not
//! (neighbourhood grid). Three threads split every loop differently from two.
//!
//! Tolerance: none (bits are compared with `f64::to_bits`).

use gbpm::parallel::run_in_pool;
use gbpm::run::build_simulation;
use gbpm::scenario::Scenario;

const STEPS: usize = 2500;

fn run(threads: usize, integrator: &str, search: &str) -> (Vec<u64>, usize) {
    run_in_pool(threads, || {
        let mut s = Scenario::default();
        s.particles.count = 1500;
        s.time.gravity *= 20.0;
        s.run.integrator = integrator.into();
        s.run.search = search.into();
        let (mut sim, _) = build_simulation(&s).unwrap();
        let mut max_contacts = 0;
        for _ in 0..STEPS {
            sim.step().unwrap();
            max_contacts = max_contacts.max(sim.stats.contacts);
        }
        let p = &sim.particles;
        let bits = [&p.position, &p.velocity, &p.omega, &p.force, &p.torque]
            .into_iter()
            .flatten()
            .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect();
        (bits, max_contacts)
    })
}

#[test]
fn one_two_and_three_threads_end_bitwise_identical() {
    for (integrator, search) in [
        ("gear5", "verlet-list-cells"),
        ("verlet", "neighbourhood-grid"),
    ] {
        let (one, contacts) = run(1, integrator, search);
        assert!(
            contacts > 1000,
            "{integrator}: only {contacts} contacts: the fill did not pile up"
        );
        for threads in [2, 3] {
            let (many, _) = run(threads, integrator, search);
            let differ = one.iter().zip(&many).filter(|(a, b)| a != b).count();
            assert_eq!(
                differ, 0,
                "{integrator}/{search}: {threads} threads differ in {differ} values"
            );
        }
    }
}
