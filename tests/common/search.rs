//! Shared helpers of the neighbour-search tests: seeded configurations and the exact
//! (brute-force) answers they are compared with.

use gbpm::Vec3;
use gbpm::neighbour::{NAMES, NeighbourSearch, by_name};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// `n` points uniform in the cube [0, side]^3.
pub fn uniform(rng: &mut ChaCha8Rng, n: usize, side: f64) -> Vec<Vec3> {
    (0..n)
        .map(|_| {
            Vec3::new(
                rng.gen_range(0.0..side),
                rng.gen_range(0.0..side),
                rng.gen_range(0.0..side),
            )
        })
        .collect()
}

/// `n` points in `k` tight clusters of radius `spread` inside [0, side]^3.
pub fn clusters(rng: &mut ChaCha8Rng, n: usize, k: usize, side: f64, spread: f64) -> Vec<Vec3> {
    let centres = uniform(rng, k, side);
    (0..n)
        .map(|i| {
            let c = centres[i % k];
            c + Vec3::new(
                rng.gen_range(-spread..spread),
                rng.gen_range(-spread..spread),
                rng.gen_range(-spread..spread),
            )
        })
        .collect()
}

/// True when `a` and `b` are within `eps`, with the arithmetic of brute force (component
/// differences, then the sum of squares), so that knife-edge cases agree bit for bit.
pub fn within(a: &Vec3, b: &Vec3, eps: f64) -> bool {
    let (dx, dy, dz) = (b.x - a.x, b.y - a.y, b.z - a.z);
    dx * dx + dy * dy + dz * dz < eps * eps
}

/// The exact pairs i < j within eps, sorted.
pub fn exact_pairs(positions: &[Vec3], eps: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            if within(&positions[i], &positions[j], eps) {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

/// The exact particles within eps of `x`, sorted.
pub fn exact_point(positions: &[Vec3], x: &Vec3, eps: f64) -> Vec<u32> {
    (0..positions.len() as u32)
        .filter(|&j| within(&positions[j as usize], x, eps))
        .collect()
}

/// The candidate pairs of `s` as (min, max), sorted; panics on a duplicate or a self pair.
pub fn candidate_pairs(s: &dyn NeighbourSearch, positions: &[Vec3]) -> Vec<(u32, u32)> {
    let mut raw = Vec::new();
    s.candidate_pairs(positions, &mut raw);
    let mut pairs: Vec<(u32, u32)> = raw.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    pairs.sort_unstable();
    for w in pairs.windows(2) {
        assert_ne!(w[0], w[1], "{}: pair {:?} returned twice", s.name(), w[0]);
    }
    for &(i, j) in &pairs {
        assert_ne!(i, j, "{}: self pair {i}", s.name());
    }
    pairs
}

/// The point candidates of `s` at `x`, sorted; panics on a duplicate.
pub fn point_candidates(s: &dyn NeighbourSearch, positions: &[Vec3], x: &Vec3) -> Vec<u32> {
    let mut out = Vec::new();
    s.query_point(positions, x, &mut out);
    out.sort_unstable();
    for w in out.windows(2) {
        assert_ne!(
            w[0],
            w[1],
            "{}: particle {} returned twice at {x:?}",
            s.name(),
            w[0]
        );
    }
    out
}

/// Asserts that `s` (already updated with `positions`) finds exactly the true neighbours,
/// once each, for the pairs and for a point query at every point of `queries`.
pub fn assert_exact(
    s: &dyn NeighbourSearch,
    positions: &[Vec3],
    queries: &[Vec3],
    eps: f64,
    what: &str,
) {
    let truth = exact_pairs(positions, eps);
    let found: Vec<(u32, u32)> = candidate_pairs(s, positions)
        .into_iter()
        .filter(|&(i, j)| within(&positions[i as usize], &positions[j as usize], eps))
        .collect();
    assert_eq!(
        found.len(),
        truth.len(),
        "{} on {what}: {} true pairs found, {} exist",
        s.name(),
        found.len(),
        truth.len()
    );
    assert_eq!(found, truth, "{} on {what}: pair sets differ", s.name());
    for x in queries {
        let truth = exact_point(positions, x, eps);
        let found: Vec<u32> = point_candidates(s, positions, x)
            .into_iter()
            .filter(|&j| within(&positions[j as usize], x, eps))
            .collect();
        assert_eq!(found, truth, "{} on {what}: point query at {x:?}", s.name());
    }
}

/// Every structure, freshly constructed.
pub fn all_structures(eps: f64) -> Vec<Box<dyn NeighbourSearch>> {
    NAMES
        .iter()
        .map(|n| by_name(n, eps).expect("registered name"))
        .collect()
}
