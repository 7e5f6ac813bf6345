//! Invariant: the force pass through a table of several laws (the scalar law, pair by pair)
//! gives the bits of the vector lanes of one law when every pair that meets has that law. A
//! sand fill under 20 g (thousands of sticking and sliding contacts, walls) runs once with one
//! law and once with a table of two materials whose second, never present, has another law;
//! positions, velocities, spins, forces and torques end bitwise identical, for Hooke and Hertz
//! (whose law reads the effective mass and radius the scalar path computes itself), on 1 and 2
//! threads.
//!
//! Tolerance: none (bits are compared with `f64::to_bits`).

use gbpm::contact::{ContactLaw, LawTable, NormalModel};
use gbpm::parallel::run_in_pool;
use gbpm::run::build_simulation;
use gbpm::scenario::{ModelKind, Scenario};

const STEPS: usize = 2000;

fn run(hertz: bool, table: bool, threads: usize) -> (Vec<u64>, usize) {
    run_in_pool(threads, || {
        let mut s = Scenario::default();
        s.particles.count = 800;
        s.time.gravity *= 20.0;
        if hertz {
            s.contact.model = ModelKind::Hertz;
        }
        let (mut sim, _) = build_simulation(&s).unwrap();
        if table {
            let law = s.contact_law();
            let other = ContactLaw {
                normal: NormalModel::from(gbpm::contact::model::Hertz::new(1e7, 0.2, 0.9)),
                friction: 0.1,
                ..law
            };
            sim.forces.laws = LawTable::new(2, |a, b| if a == 1 || b == 1 { other } else { law });
            assert!(sim.forces.laws.uniform().is_none());
        }
        let mut contacts = 0;
        for _ in 0..STEPS {
            sim.step().unwrap();
            contacts = contacts.max(sim.stats.contacts);
        }
        let p = &sim.particles;
        let bits = [&p.position, &p.velocity, &p.omega, &p.force, &p.torque]
            .into_iter()
            .flatten()
            .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect();
        (bits, contacts)
    })
}

#[test]
fn a_table_of_laws_gives_the_one_laws_bits() {
    for hertz in [false, true] {
        let (lanes, contacts) = run(hertz, false, 1);
        assert!(contacts > 500, "hertz {hertz}: only {contacts} contacts");
        for threads in [1, 2] {
            let (table, _) = run(hertz, true, threads);
            assert!(
                table == lanes,
                "hertz {hertz}, {threads} threads: the bits differ"
            );
        }
    }
}
