//! Invariant: the physics does not depend on the neighbour search. A 706-particle sand fill
//! over 3000 steps ends with bitwise-identical positions, velocities and angular velocities
//! whichever structure found the neighbours (the step sorts the touching pairs canonically,
//! so a structure may change only the candidates, never the forces), while `check_search`
//! verifies at every step that no neighbour was missed. Along the way brute force reports no
//! false neighbour and the two grid methods, which share their grid, report the same number at
//! every step.
//!
//! In the default scenario the column is still in free fall at step 3000 (it starts W/2 above
//! the floor), so grains barely touch; a second run of the same fill under 20 g hits the
//! floor after ~1000 steps and piles up, so that the comparison also covers thousands of
//! contacts and their tangential histories.
//!
//! Tolerance: none (bits are compared with `f64::to_bits`).

use gbpm::neighbour::NAMES;
use gbpm::run::build_simulation;
use gbpm::scenario::Scenario;

const STEPS: usize = 3000;

struct Outcome {
    bits: Vec<u64>,
    false_neighbours: Vec<usize>,
    max_contacts: usize,
}

fn run(search: &str, gravity_factor: f64) -> Outcome {
    let mut s = Scenario::default();
    s.particles.count = 706;
    s.time.gravity *= gravity_factor;
    s.run.search = search.into();
    let (mut sim, _width) = build_simulation(&s).expect("valid scenario");
    sim.check_search = true;
    let mut false_neighbours = Vec::with_capacity(STEPS);
    let mut max_contacts = 0;
    for _ in 0..STEPS {
        sim.step()
            .unwrap_or_else(|e| panic!("{search} at step {}: {e}", sim.step));
        false_neighbours.push(sim.stats.false_neighbours);
        max_contacts = max_contacts.max(sim.stats.contacts);
    }
    let p = &sim.particles;
    let bits = p
        .position
        .iter()
        .chain(&p.velocity)
        .chain(&p.omega)
        .flat_map(|v| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
        .collect();
    Outcome {
        bits,
        false_neighbours,
        max_contacts,
    }
}

fn check(gravity_factor: f64, min_contacts: usize) {
    let outcomes: Vec<(&str, Outcome)> = std::thread::scope(|scope| {
        let handles: Vec<_> = NAMES
            .iter()
            .map(|&name| scope.spawn(move || (name, run(name, gravity_factor))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let (reference_name, reference) = &outcomes[0];
    assert_eq!(*reference_name, "brute-force");
    assert!(
        reference.max_contacts >= min_contacts,
        "expected at least {min_contacts} contacts at some step, got {}",
        reference.max_contacts
    );
    assert!(
        reference.false_neighbours.iter().all(|&f| f == 0),
        "brute force returned false neighbours"
    );
    for (name, o) in &outcomes[1..] {
        let differing = reference
            .bits
            .iter()
            .zip(&o.bits)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differing, 0, "{name}: {differing} state components differ");
        // Grid cells (side eps) always pair some lattice neighbours farther than eps; Verlet
        // lists (eps + eps/4 < the 1.5 eps lattice spacing) may not before the pile forms.
        if matches!(*name, "linked-cells" | "neighbourhood-grid") {
            assert!(
                o.false_neighbours.iter().any(|&f| f > 0),
                "{name} should return some false neighbours"
            );
        }
    }
    let find = |n: &str| &outcomes.iter().find(|(m, _)| *m == n).unwrap().1;
    let (lc, ng) = (find("linked-cells"), find("neighbourhood-grid"));
    for (step, (a, b)) in lc
        .false_neighbours
        .iter()
        .zip(&ng.false_neighbours)
        .enumerate()
    {
        assert_eq!(a, b, "false neighbours differ at step {}", step + 1);
    }
}

#[test]
fn sandfill_706_over_3000_steps_is_bitwise_identical_for_every_search() {
    check(1.0, 0);
}

#[test]
fn sandfill_706_under_20_g_piles_up_bitwise_identically_for_every_search() {
    check(20.0, 500);
}
