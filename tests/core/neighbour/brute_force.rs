//! Invariant: for every structure, the candidates (pairs and point queries) filtered to the
//! search radius eps are **exactly** brute force's neighbours — never a miss, never a
//! duplicate — on dilute, dense and clustered random configurations, on points lying exactly
//! on cell faces and corners, on pairs at eps and a hair below it across cell boundaries, and
//! on points far outside the grid extent (clamped to the edge cells).
//!
//! Tolerance: none. The filter uses brute force's own arithmetic (`common::within`), so the
//! sets are compared exactly; a structure that misses a neighbour by any amount fails.

use crate::common;

use common::{all_structures, assert_exact, clusters, rng, uniform};
use gbpm::Vec3;
use gbpm::neighbour::{LinkedCells, NeighbourSearch, NeighbourhoodGrid};
use rand::Rng;

fn queries(rng: &mut rand_chacha::ChaCha8Rng, positions: &[Vec3], lo: f64, hi: f64) -> Vec<Vec3> {
    let mut q: Vec<Vec3> = (0..150)
        .map(|_| {
            Vec3::new(
                rng.gen_range(lo..hi),
                rng.gen_range(lo..hi),
                rng.gen_range(lo..hi),
            )
        })
        .collect();
    q.extend(positions.iter().step_by(7).copied());
    q.extend([
        Vec3::new(1e6, -1e6, 0.0),
        Vec3::new(-1e9, 0.5, 0.5),
        Vec3::new(0.5, 0.5, 1e12),
        Vec3::repeat(-3.0),
    ]);
    q
}

fn check_all(positions: &[Vec3], eps: f64, seed: u64, what: &str) {
    let mut r = rng(seed);
    let q = queries(&mut r, positions, -1.0, 11.0);
    for mut s in all_structures(eps) {
        s.update(positions);
        assert_exact(s.as_ref(), positions, &q, eps, what);
    }
}

#[test]
fn dilute_random_points() {
    for seed in 0..3 {
        let p = uniform(&mut rng(seed), 400, 10.0);
        check_all(&p, 0.5, 100 + seed, "dilute");
    }
}

#[test]
fn dense_random_points() {
    for seed in 0..3 {
        let p = uniform(&mut rng(10 + seed), 1500, 3.0);
        check_all(&p, 0.5, 110 + seed, "dense");
    }
}

#[test]
fn clustered_points() {
    for seed in 0..3 {
        let p = clusters(&mut rng(20 + seed), 800, 8, 5.0, 0.2);
        check_all(&p, 0.3, 120 + seed, "clusters");
    }
}

/// Fits the fixed grid on a random cloud, then moves every particle onto a cell corner, a
/// face, or a hair off it, or to a partner at eps and just below eps across a boundary.
#[test]
fn points_on_cell_faces_and_corners() {
    let eps = 0.25;
    let n = 600;
    let mut r = rng(30);
    let start = uniform(&mut r, n, 4.0);
    let mut fit = LinkedCells::new(eps);
    fit.update(&start);
    let grid = *fit.grid().expect("fitted");
    let (o, h, d) = (grid.origin(), grid.side(), grid.dims());
    let corner = |r: &mut rand_chacha::ChaCha8Rng| {
        let mut c = Vec3::zeros();
        for k in 0..3 {
            c[k] = o[k] + r.gen_range(0..=d[k]) as f64 * h;
        }
        c
    };
    let mut p = Vec::with_capacity(n);
    while p.len() < n {
        let c = corner(&mut r);
        match p.len() % 6 {
            0 => p.push(c),
            1 => {
                // On a face: one coordinate on a boundary, the others anywhere.
                let mut x = corner(&mut r);
                x[1] += r.gen_range(0.0..h);
                x[2] += r.gen_range(0.0..h);
                p.push(x);
            }
            2 => p.push(c.map(|v| v.next_down())),
            3 => p.push(c.map(|v| v.next_up())),
            4 => {
                // A pair a hair below eps apart, straddling the corner.
                let u = Vec3::new(r.gen_range(-1.0..1.0), r.gen_range(-1.0..1.0), 1.0).normalize();
                let half = 0.5 * eps * (1.0 - 1e-14);
                p.push(c - u * half);
                p.push(c + u * half);
            }
            _ => {
                // A pair exactly eps apart along an axis (not neighbours: |d| < eps is strict).
                let k = r.gen_range(0..3);
                let mut x = c;
                x[k] += eps;
                p.push(c);
                p.push(x);
            }
        }
    }
    p.truncate(n);
    let mut q: Vec<Vec3> = (0..300).map(|_| corner(&mut r)).collect();
    q.extend(p.iter().copied());
    for mut s in all_structures(eps) {
        s.update(&start);
        s.update(&p);
        assert_exact(s.as_ref(), &p, &q, eps, "cell boundaries (after a fit)");
        let mut fresh = gbpm::neighbour::by_name(s.name(), eps).unwrap();
        fresh.update(&p);
        assert_exact(fresh.as_ref(), &p, &q, eps, "cell boundaries (fresh)");
    }
}

/// Fits the grid on [0, 1]^3, then sends particles far outside on every side (in groups
/// close enough to be neighbours), and queries far outside.
#[test]
fn points_outside_the_grid() {
    let eps = 0.1;
    let mut r = rng(40);
    let start = uniform(&mut r, 500, 1.0);
    let mut p = start.clone();
    let offsets = [
        Vec3::new(5.0, 0.0, 0.0),
        Vec3::new(-5.0, 0.3, 0.0),
        Vec3::new(0.0, 40.0, -40.0),
        Vec3::new(1e7, 1e7, 1e7),
        Vec3::new(-1e3, 0.0, 2.0),
    ];
    for (i, x) in p.iter_mut().enumerate().filter(|(i, _)| i % 2 == 0) {
        let g = offsets[i % offsets.len()];
        // Shrink the cloud so that outside groups are dense (many neighbours out there).
        *x = g + (*x - Vec3::repeat(0.5)) * 0.3;
    }
    let mut q = queries(&mut r, &p, -2.0, 3.0);
    q.extend(offsets.iter().map(|g| g + Vec3::new(0.01, -0.02, 0.03)));
    q.extend(offsets.iter().map(|g| g * 2.0));
    for mut s in all_structures(eps) {
        s.update(&start);
        s.update(&p);
        assert_exact(s.as_ref(), &p, &q, eps, "outside the grid");
    }
}

/// The two grid methods share their grid, so they return the same candidate pairs (not only
/// the same true neighbours): the same false neighbours (SPEC section 3).
#[test]
fn grid_methods_return_the_same_candidates() {
    let eps = 0.3;
    let mut r = rng(50);
    let p = clusters(&mut r, 900, 5, 4.0, 0.5);
    let mut a = LinkedCells::new(eps);
    let mut b = NeighbourhoodGrid::new(eps);
    a.update(&p);
    b.update(&p);
    assert_eq!(
        common::candidate_pairs(&a, &p),
        common::candidate_pairs(&b, &p)
    );
    for x in queries(&mut r, &p, -1.0, 5.0) {
        assert_eq!(
            common::point_candidates(&a, &p, &x),
            common::point_candidates(&b, &p, &x)
        );
    }
}
