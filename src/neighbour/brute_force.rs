//! Brute force: test every particle. The per-axis reject before the exact distance test is the
//! one the chapter names as the cause of brute force's saw-tooth speed trace.

use super::NeighbourSearch;
use crate::{Real, Vec3};

/// Tests all particles (all pairs); returns no false neighbour.
#[derive(Debug, Clone)]
pub struct BruteForce {
    radius: Real,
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
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
        }
    }

    /// True when `(dx, dy, dz)` is within the radius: cheap per-axis rejects first.
    #[inline]
    fn within(&self, dx: Real, dy: Real, dz: Real) -> bool {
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
        for i in 0..n {
            let (xi, yi, zi) = (self.x[i], self.y[i], self.z[i]);
            for j in i + 1..n {
                if self.within(self.x[j] - xi, self.y[j] - yi, self.z[j] - zi) {
                    out.push((i as u32, j as u32));
                }
            }
        }
    }

    fn heap_bytes(&self) -> usize {
        (self.x.capacity() + self.y.capacity() + self.z.capacity()) * std::mem::size_of::<Real>()
    }
}
