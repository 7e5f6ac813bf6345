//! Brute force: test every particle. The per-axis reject before the exact distance test is the
//! one the chapter names as the cause of brute force's saw-tooth speed trace.

use super::NeighbourSearch;
use crate::domain::Periodic;
use crate::particles::{Particles, PerParticle, Renumbering};
use crate::{Real, Vec3};

/// Rows of the pair scan per parallel task.
#[cfg(feature = "parallel")]
const PARALLEL_ROWS: usize = 64;

/// Tests all particles (all pairs); returns no false neighbour.
#[derive(Debug, Clone)]
pub struct BruteForce {
    radius: Real,
    /// Separations are measured to the nearest image along these axes.
    periodic: Periodic,
    /// Coordinates copied apart (structure of arrays) so the reject loop streams one axis.
    x: Vec<Real>,
    y: Vec<Real>,
    z: Vec<Real>,
}

impl BruteForce {
    /// Brute force for search radius `radius`, m.
    pub fn new(radius: Real) -> Self {
        BruteForce {
            radius,
            periodic: Periodic::NONE,
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
        }
    }

    /// The same search in a box periodic along the axes of `periodic`.
    pub fn in_box(self, periodic: Periodic) -> Self {
        BruteForce { periodic, ..self }
    }

    /// True when `(dx, dy, dz)` (its nearest image) is within the radius: cheap per-axis
    /// rejects first.
    #[inline]
    fn within(&self, dx: Real, dy: Real, dz: Real) -> bool {
        let (dx, dy, dz) = if self.periodic.any() {
            let d = self.periodic.image(Vec3::new(dx, dy, dz));
            (d.x, d.y, d.z)
        } else {
            (dx, dy, dz)
        };
        let eps = self.radius;
        dx.abs() < eps
            && dy.abs() < eps
            && dz.abs() < eps
            && dx * dx + dy * dy + dz * dz < eps * eps
    }
}

impl NeighbourSearch for BruteForce {
    fn name(&self) -> &'static str {
        "brute-force"
    }

    fn radius(&self) -> Real {
        self.radius
    }

    fn update(&mut self, positions: &[Vec3]) {
        self.x.clear();
        self.y.clear();
        self.z.clear();
        for p in positions {
            self.x.push(p.x);
            self.y.push(p.y);
            self.z.push(p.z);
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        for i in 0..self.x.len() {
            if self.within(self.x[i] - x.x, self.y[i] - x.y, self.z[i] - x.z) {
                out.push(i as u32);
            }
        }
    }

    fn candidate_pairs(&self, _positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        out.clear();
        let n = self.x.len();
        // The later particles as zipped slices: no bounds check left in the loop, however
        // the compiler inlines it (indexed, it once kept them: docs/kernels.md).
        let scan = |i: usize, found: &mut Vec<(u32, u32)>| {
            let (xi, yi, zi) = (self.x[i], self.y[i], self.z[i]);
            let later = (self.x[i + 1..].iter())
                .zip(&self.y[i + 1..])
                .zip(&self.z[i + 1..]);
            for (j, ((x, y), z)) in (i + 1..).zip(later) {
                if self.within(x - xi, y - yi, z - zi) {
                    found.push((i as u32, j as u32));
                }
            }
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            // Blocks of rows scanned in parallel, concatenated in row order: the same pairs
            // in the same order as the serial scan.
            let blocks: Vec<Vec<(u32, u32)>> = (0..n)
                .into_par_iter()
                .fold_chunks(PARALLEL_ROWS, Vec::new, |mut found, i| {
                    scan(i, &mut found);
                    found
                })
                .collect();
            blocks.iter().for_each(|b| out.extend_from_slice(b));
        }
        #[cfg(not(feature = "parallel"))]
        (0..n).for_each(|i| scan(i, out));
    }
}

/// Keeps no per-particle state that must follow a renumbering or cross a checkpoint:
/// the next [`update`](NeighbourSearch::update) builds from the positions it is given
/// (see [`crate::neighbour`]).
impl PerParticle for BruteForce {
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn heap_bytes(&self) -> usize {
        (self.x.capacity() + self.y.capacity() + self.z.capacity()) * std::mem::size_of::<Real>()
    }
}
