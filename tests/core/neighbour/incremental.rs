//! Invariant: a structure brought up to date incrementally — after many rounds of small random
//! moves, and after jumps of several cells (into, out of and across the grid) — answers
//! exactly as a freshly built one: the same true neighbours as brute force for every
//! structure, and, for the two grid methods on the same grid, the very same candidates. The
//! neighbourhood grid's lists are checked against their definition: L_C holds exactly the
//! particles whose cell is C or adjacent to C, so a particle appears in 27 lists when its cell
//! is off the grid's edges (fewer at the edges) — and the structure is never rebuilt.
//!
//! Tolerance: none; sets are compared exactly.

use crate::common;

use common::{all_structures, assert_exact, candidate_pairs, point_candidates, rng, uniform};
use gbpm::Vec3;
use gbpm::neighbour::{Grid, LinkedCells, NeighbourSearch, NeighbourhoodGrid, VerletList};
use gbpm::particles::PerParticle;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

const EPS: f64 = 0.3;

fn small_moves(r: &mut ChaCha8Rng, p: &mut [Vec3], step: f64) {
    for x in p.iter_mut() {
        *x += Vec3::new(
            r.gen_range(-step..step),
            r.gen_range(-step..step),
            r.gen_range(-step..step),
        );
    }
}

/// A tenth of the particles jump 2 to 6 cells in a random direction.
fn jumps(r: &mut ChaCha8Rng, p: &mut [Vec3]) {
    for x in p.iter_mut() {
        if r.gen_bool(0.1) {
            let u = Vec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            )
            .normalize();
            *x += u * (r.gen_range(2.0..6.0) * EPS);
        }
    }
}

fn queries(r: &mut ChaCha8Rng) -> Vec<Vec3> {
    (0..100)
        .map(|_| {
            Vec3::new(
                r.gen_range(-2.0..5.0),
                r.gen_range(-2.0..5.0),
                r.gen_range(-2.0..5.0),
            )
        })
        .collect()
}

/// Checks the neighbourhood grid's lists against their definition, order included (increasing
/// particle ids).
fn assert_lists_by_definition(g: &NeighbourhoodGrid, n: usize) {
    let grid = *g.grid().unwrap();
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); grid.cells()];
    let mut expected_total = 0;
    for i in 0..n as u32 {
        let c = grid.coords_of(g.cell_of_particle(i));
        let mut k = 0;
        grid.for_each_neighbour(c, |cell| {
            members[cell as usize].push(i);
            k += 1;
        });
        let interior = (0..3).all(|a| c[a] > 0 && c[a] + 1 < grid.dims()[a]);
        if interior {
            assert_eq!(k, 27);
        }
        expected_total += k;
    }
    assert_eq!(g.total_entries(), expected_total);
    let mut interior_count = vec![0usize; n];
    for (cell, want) in members.iter().enumerate() {
        let have = g.list(cell as u32).to_vec();
        assert_eq!(&have, want, "list of cell {cell}");
        for &i in &have {
            interior_count[i as usize] += 1;
        }
    }
    for i in 0..n as u32 {
        let c = grid.coords_of(g.cell_of_particle(i));
        if (0..3).all(|a| c[a] > 0 && c[a] + 1 < grid.dims()[a]) {
            assert_eq!(interior_count[i as usize], 27, "particle {i} in {c:?}");
        }
    }
}

fn assert_same_candidates(a: &dyn NeighbourSearch, b: &dyn NeighbourSearch, p: &[Vec3]) {
    assert_eq!(candidate_pairs(a, p), candidate_pairs(b, p), "{}", a.name());
    for x in queries(&mut rng(7)) {
        assert_eq!(
            point_candidates(a, p, &x),
            point_candidates(b, p, &x),
            "{} at {x:?}",
            a.name()
        );
    }
}

#[test]
fn every_structure_stays_exact_under_moves_and_jumps() {
    let mut r = rng(1);
    let mut p = uniform(&mut r, 800, 3.0);
    let mut structures = all_structures(EPS);
    for s in structures.iter_mut() {
        s.update(&p);
    }
    let q = queries(&mut r);
    for round in 0..40 {
        if round % 10 == 9 {
            jumps(&mut r, &mut p);
        } else {
            small_moves(&mut r, &mut p, 0.02);
        }
        for s in structures.iter_mut() {
            s.update(&p);
            if round % 4 == 3 || round % 10 == 9 {
                assert_exact(s.as_ref(), &p, &q, EPS, &format!("round {round}"));
            }
        }
    }
}

#[test]
fn grid_methods_match_a_fresh_build_on_the_same_grid() {
    let mut r = rng(2);
    let mut p = uniform(&mut r, 700, 3.0);
    let mut lc = LinkedCells::new(EPS);
    let mut ng = NeighbourhoodGrid::new(EPS);
    lc.update(&p);
    ng.update(&p);
    let grid: Grid = *ng.grid().unwrap();
    assert_eq!(Some(&grid), lc.grid());
    for round in 0..30 {
        if round % 5 == 4 {
            jumps(&mut r, &mut p);
        } else {
            small_moves(&mut r, &mut p, 0.05);
        }
        lc.update(&p);
        ng.update(&p);
        if round % 3 != 2 {
            continue;
        }
        let mut fresh_lc = LinkedCells::with_grid(EPS, grid);
        let mut fresh_ng = NeighbourhoodGrid::with_grid(EPS, grid);
        fresh_lc.update(&p);
        fresh_ng.update(&p);
        assert_same_candidates(&lc, &fresh_lc, &p);
        assert_same_candidates(&ng, &fresh_ng, &p);
        assert_same_candidates(&lc, &ng, &p);
        assert_lists_by_definition(&ng, p.len());
        for c in 0..grid.cells() as u32 {
            assert_eq!(ng.list(c), fresh_ng.list(c), "cell {c}, round {round}");
        }
    }
    assert_eq!(ng.builds(), 1, "the neighbourhood grid was rebuilt");
    assert!(ng.moves() > 0 && lc.cell_changes() > 0);
}

/// A steady drift carries every particle across many cells: blocks overflow and move to the
/// end of the arena, the arena is compacted, and the lists stay exact.
#[test]
fn neighbourhood_grid_survives_relocations_and_compactions() {
    let mut r = rng(3);
    let mut p = uniform(&mut r, 1000, 2.0);
    let mut ng = NeighbourhoodGrid::new(EPS);
    ng.update(&p);
    let bytes0 = ng.heap_bytes();
    for round in 0..60 {
        // Half of the particles gather into one corner of the grid, the rest diffuse.
        for (i, x) in p.iter_mut().enumerate() {
            if i % 2 == 0 {
                *x += (Vec3::new(0.5, 0.5, 0.5) - *x) * 0.05;
            }
        }
        small_moves(&mut r, &mut p, 0.03);
        ng.update(&p);
        if round % 20 == 19 {
            assert_lists_by_definition(&ng, p.len());
        }
    }
    assert_exact(&ng, &p, &queries(&mut r), EPS, "after a drift");
    assert_eq!(ng.builds(), 1);
    assert!(ng.compactions() > 0, "the drift should force compactions");
    // Entries are 27 per particle at most, 4 bytes each; the arena's slack and garbage are
    // bounded (1/8 per block, garbage <= 1/4 of the arena, growth by 1/8).
    let entries = ng.total_entries();
    assert!(
        ng.heap_bytes() < 2 * bytes0.max(entries * 4) + 4096,
        "heap grew from {bytes0} to {} B",
        ng.heap_bytes()
    );
}

/// A cluster carried along a long grid: the cells it leaves give their bricks of records back
/// at the compactions, so the records held follow the particles instead of the path they
/// swept (the sand fill's column falls through half its domain). The lists stay exact.
#[test]
fn neighbourhood_grid_records_follow_the_particles() {
    let mut r = rng(4);
    let mut p = uniform(&mut r, 300, 1.0);
    let grid = gbpm::neighbour::domain_grid(Vec3::zeros(), Vec3::new(30.0, 1.0, 1.0), EPS, 300);
    let mut ng = NeighbourhoodGrid::with_grid(EPS, grid);
    ng.update(&p);
    let bricks0 = ng.bricks_in_use();
    for round in 0..140 {
        p.iter_mut().for_each(|x| x.x += 0.2);
        small_moves(&mut r, &mut p, 0.02);
        ng.update(&p);
        if round % 35 == 34 {
            assert_lists_by_definition(&ng, p.len());
        }
    }
    assert_exact(&ng, &p, &queries(&mut r), EPS, "after the carry");
    assert!(ng.compactions() > 0, "the carry should force compactions");
    let swept = grid.cells() / 64;
    assert!(
        ng.bricks_in_use() <= 2 * bricks0 && 4 * bricks0 < swept,
        "{} bricks in use, {bricks0} at the start; the grid has {swept} bricks' worth of cells",
        ng.bricks_in_use()
    );
}

/// The Verlet lists stand while the displacements since their build differ by at most the
/// skin (neighbour::verlet_list): through a common motion of any length, and while one
/// particle crosses almost a whole skin on its own; they are rebuilt once the relative motion
/// exceeds it, or a position is not finite. Exact against brute force at every step.
#[test]
fn verlet_lists_stand_through_common_motion_and_rebuild_on_relative_motion() {
    let skin = 0.1;
    let mut r = rng(3);
    let start = uniform(&mut r, 800, 3.0);
    let q = queries(&mut r);
    for mut lists in [
        VerletList::new(EPS, skin),
        VerletList::with_cells(EPS, skin),
    ] {
        let name = lists.name();
        let mut p = start.clone();
        lists.update(&p);
        // A fall together, 30 skins long, in steps of 0.3 skin: no rebuild.
        let step = Vec3::new(0.1, -0.2, -1.0).normalize() * (0.3 * skin);
        for k in 0..100 {
            p.iter_mut().for_each(|x| *x += step);
            lists.update(&p);
            assert_eq!(lists.builds(), 1, "{name}: common motion, step {k}");
            let moved_q: Vec<Vec3> = q.iter().map(|x| x + step * k as f64).collect();
            assert_exact(
                &lists,
                &p,
                &moved_q,
                EPS,
                &format!("{name}: common motion {k}"),
            );
        }
        // One particle alone moves 0.95 skin (the textbook rule stops at half): no rebuild.
        for _ in 0..19 {
            p[17] += Vec3::new(0.05 * skin, 0.0, 0.0);
            lists.update(&p);
            assert_exact(&lists, &p, &q, EPS, &format!("{name}: one particle"));
        }
        assert_eq!(lists.builds(), 1, "{name}: one particle within the skin");
        // Past the skin relative to the rest: rebuilt.
        p[17] += Vec3::new(0.1 * skin, 0.0, 0.0);
        lists.update(&p);
        assert_eq!(lists.builds(), 2, "{name}: one particle past the skin");
        assert_exact(&lists, &p, &q, EPS, &format!("{name}: after the rebuild"));
        // A non-finite position forces a rebuild too.
        p[3].x = f64::NAN;
        lists.update(&p);
        assert_eq!(lists.builds(), 3, "{name}: NaN");
    }
}
