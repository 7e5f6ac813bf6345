//! Spheres entering and leaving a run: insertion regions that add spheres at a rate
//! (LIGGGHTS's `fix insert/rate/region`), and outlets, open faces of the domain through which
//! spheres leave and are counted (a hopper's discharge).
//!
//! Both act between two steps, after a step that checked sound ([`crate::simulation`]):
//! spheres whose centre passed an open face are removed first, then the due insertion batches
//! add theirs at the end of the particle arrays. The survivors keep their order, so the
//! touching pairs stay sorted once renumbered, and what holds per-particle state (the
//! integrator's carried derivatives, the contact springs, the search) is told through a
//! [`Renumbering`](crate::particles::Renumbering)
//! ([`PerParticle`](crate::particles::PerParticle)). The search structures keep nothing to
//! renumber: their contract is on the positions they are given, whoever holds each index
//! (`tests/core/flow.rs` gives one a new set of as many spheres).
//!
//! A batch draws from its own ChaCha8 stream (the insertion's seed, stream = batch number), and
//! its overlap test is exact (every sphere near the region, every wall), so the spheres added
//! do not depend on the search structure, the thread count, or a restart from a checkpoint.

use crate::domain::Periodic;
use crate::particles::{Material, Particles};
use crate::walls::Wall;
use crate::{Real, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How radii are drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct RadiusDraw {
    /// The largest radius the draw gives, m.
    pub largest: Real,
    /// The distribution.
    pub kind: Draw,
}

/// A radius distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Draw {
    /// Always the largest radius.
    Single,
    /// The sand fill's draw: largest (1 - p u), u uniform in [0, 1].
    Uniform(Real),
    /// Radii and their cumulative number fractions.
    Discrete(Vec<Real>, Vec<Real>),
}

impl RadiusDraw {
    /// The mean of r^3 over the draw, m^3.
    pub fn mean_cube(&self) -> Real {
        let l3 = self.largest.powi(3);
        match &self.kind {
            Draw::Single => l3,
            // E[(1 - p u)^3] for u uniform in [0, 1].
            Draw::Uniform(p) if *p > 0.0 => l3 * (1.0 - (1.0 - p).powi(4)) / (4.0 * p),
            Draw::Uniform(_) => l3,
            Draw::Discrete(..) => self.fractions().iter().map(|(r, f)| r.powi(3) * f).sum(),
        }
    }

    /// The radii a discrete or single draw gives with their number fractions (empty for a
    /// uniform one).
    pub fn fractions(&self) -> Vec<(Real, Real)> {
        match &self.kind {
            Draw::Single => vec![(self.largest, 1.0)],
            Draw::Uniform(_) => Vec::new(),
            Draw::Discrete(radii, cumulative) => {
                let mut below = 0.0;
                (radii.iter().zip(cumulative))
                    .map(|(r, &c)| (*r, c - std::mem::replace(&mut below, c)))
                    .collect()
            }
        }
    }

    /// One radius, m.
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> Real {
        match &self.kind {
            Draw::Single => self.largest,
            Draw::Uniform(p) if *p > 0.0 => self.largest * (1.0 - p * rng.gen_range(0.0..=1.0)),
            Draw::Uniform(_) => self.largest,
            Draw::Discrete(radii, cumulative) => {
                let u: Real = rng.gen_range(0.0..1.0);
                let k = cumulative.partition_point(|&c| c <= u);
                radii[k.min(radii.len() - 1)]
            }
        }
    }
}

/// Spheres added at a rate inside a box, in batches.
#[derive(Debug, Clone, PartialEq)]
pub struct Insertion {
    /// Material of the spheres.
    pub material: Material,
    /// Their density, kg/m^3.
    pub density: Real,
    /// Their radii.
    pub radius: RadiusDraw,
    /// Lower corner of the box the centres are drawn in (uniformly), m.
    pub min: Vec3,
    /// Upper corner, m.
    pub max: Vec3,
    /// Spheres per second.
    pub rate: Real,
    /// Steps between batches; the first batch follows step 1.
    pub every: u64,
    /// Spheres to insert in all (batches stop once their targets reach it).
    pub count: u64,
    /// Initial velocity, m/s.
    pub velocity: Vec3,
    /// Seed of the batches' streams.
    pub seed: u64,
    /// Random centres tried per sphere before it is given up (counted as missed).
    pub attempts: u32,
}

impl Insertion {
    /// The mean mass of a sphere it inserts, kg.
    pub fn mean_mass(&self) -> Real {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.mean_cube() * self.density
    }

    /// The batch that follows step `step`, if one does.
    pub fn batch_after(&self, step: u64) -> Option<u64> {
        (step >= 1 && (step - 1).is_multiple_of(self.every)).then_some((step - 1) / self.every)
    }

    /// Spheres batches 0..=b aim to have inserted: floor(rate dt every (b + 1)), at most
    /// `count`. A batch aims at the difference with the batch before, whatever the batches
    /// before missed (as LIGGGHTS does, which reports a shortfall and goes on).
    pub fn target(&self, batch: u64, dt: Real) -> u64 {
        let due = (self.rate * dt * self.every as Real * (batch + 1) as Real).floor();
        (due as u64).min(self.count)
    }

    /// Places batch `batch`'s spheres into `p` (appended), each clear of every sphere and wall
    /// (walls placed at time `time`); returns (placed, missed).
    pub fn place(
        &self,
        batch: u64,
        dt: Real,
        p: &mut Particles,
        walls: &[Wall],
        time: Real,
        periodic: &Periodic,
    ) -> (u64, u64) {
        let before = if batch == 0 {
            0
        } else {
            self.target(batch - 1, dt)
        };
        let wanted = self.target(batch, dt) - before;
        if wanted == 0 {
            return (0, 0);
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(batch);
        let placed_walls: Vec<_> = walls.iter().map(|w| w.at(time)).collect();
        // The spheres that may touch a new one: within the largest new radius plus their
        // own of the region (their image nearest to its centre is the nearest to it).
        let centre = 0.5 * (self.min + self.max);
        let mut neighbours: Vec<(Vec3, Real)> = (0..p.len())
            .filter_map(|i| {
                let x = centre + periodic.image(p.position[i] - centre);
                let gap = (clamp_to(&x, &self.min, &self.max) - x).norm();
                (gap < self.radius.largest + p.radius[i]).then_some((p.position[i], p.radius[i]))
            })
            .collect();
        let (mut placed, mut missed) = (0, 0);
        for _ in 0..wanted {
            let r = self.radius.draw(&mut rng);
            let spot = (0..self.attempts).find_map(|_| {
                let x = Vec3::from_fn(|k, _| {
                    let (lo, hi) = (self.min[k], self.max[k]);
                    if hi > lo { rng.gen_range(lo..hi) } else { lo }
                });
                let clear = neighbours
                    .iter()
                    .all(|(y, ry)| periodic.image(x - y).norm() >= r + ry)
                    && placed_walls.iter().all(|w| w.shape.touch(&x, r).is_none());
                clear.then_some(x)
            });
            match spot {
                Some(x) => {
                    let v = self.velocity;
                    p.push_material(self.material, r, self.density, x, v, Vec3::zeros());
                    neighbours.push((x, r));
                    placed += 1;
                }
                None => missed += 1,
            }
        }
        (placed, missed)
    }
}

/// The point of the box [min, max] nearest to `x`.
fn clamp_to(x: &Vec3, min: &Vec3, max: &Vec3) -> Vec3 {
    Vec3::from_fn(|k, _| x[k].clamp(min[k], max[k]))
}

/// What insertion and outlets did so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlowCounts {
    /// Spheres inserted.
    pub inserted: u64,
    /// Spheres a batch wanted but found no free place for.
    pub missed: u64,
    /// Spheres removed through an outlet.
    pub discharged: u64,
    /// Their mass, kg.
    pub discharged_mass_kg: Real,
}
