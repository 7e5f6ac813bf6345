//! The force pass: contact forces of every touching pair and sphere-wall contact, and gravity,
//! summed into each particle in one fixed order.

use crate::contact::lanes::{BATCH, PairBatch};
use crate::contact::law::Motion;
use crate::contact::store::{PairContacts, WallSprings};
use crate::contact::{ContactLaw, ContactStore};
use crate::particles::Particles;
use crate::walls::Wall;
use crate::{Real, Vec3};
use rayon::prelude::*;

/// Everything that exerts force: the contact law, the walls, gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceField {
    /// The law of every contact, pair or wall.
    pub law: ContactLaw,
    /// The walls.
    pub walls: Vec<Wall>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec3,
}

/// Pairs per parallel task of the pair responses (a few microseconds: see
/// [`crate::parallel`]).
const PAIR_CHUNK: usize = 256;
/// Particles per parallel task of the per-particle sums.
const PARTICLE_CHUNK: usize = 256;

impl ForceField {
    /// Overwrites `p.force` and `p.torque` with the forces at the current state. `touching`
    /// holds the overlapping pairs (i, j), i < j, sorted (the canonical order that makes sums
    /// independent of the search); their geometry is computed here, where it is used.
    ///
    /// Each particle's sum is the sequence of additions a serial loop over the sorted pairs
    /// makes, starting from zero: its pairs (i, k) as the higher id k, in increasing i, then
    /// its pairs (k, j), in increasing j (sorted pairs meet them in that order), then walls
    /// in wall order, then gravity. On one thread it is that loop, the responses added into
    /// the particles as they come. On more, two parallel passes: every pair's response into
    /// its own slots, then every particle's sum of its pairs through a by-particle index, in
    /// the same order. So the bits do not depend on the number of threads.
    pub fn evaluate(
        &self,
        p: &mut Particles,
        touching: &[(u32, u32)],
        store: &mut ContactStore,
        dt: Real,
        shear_update: bool,
    ) {
        let pairs = &mut store.pairs;
        if rayon::current_num_threads() == 1 {
            pairs.begin_serial_pass(touching);
            self.pair_sums_in_order(p, touching, pairs, dt, shear_update);
            self.sum_per_particle(p, None, &mut store.walls, dt, shear_update);
        } else {
            pairs.begin_pass(touching, p.len());
            self.pair_responses(p, touching, pairs, dt, shear_update);
            self.sum_per_particle(p, Some(pairs), &mut store.walls, dt, shear_update);
        }
        pairs.end_pass(touching);
    }

    /// One thread: every pair's response, added into `p.force` and `p.torque` in pair order.
    /// The index and the per-pair response slots of the parallel pass are not needed, and
    /// the per-particle sums do not branch on each particle's number of pairs.
    fn pair_sums_in_order(
        &self,
        p: &mut Particles,
        touching: &[(u32, u32)],
        pairs: &mut PairContacts,
        dt: Real,
        shear_update: bool,
    ) {
        let (mut force, mut torque) = (std::mem::take(&mut p.force), std::mem::take(&mut p.torque));
        for sums in [&mut force, &mut torque] {
            sums.clear();
            sums.resize(p.len(), Vec3::zeros());
        }
        let mut batch = PairBatch::default();
        for (keys, shear) in touching
            .chunks(BATCH)
            .zip(pairs.next_shear.chunks_mut(BATCH))
        {
            batch.gather(&self.law, p, keys, shear);
            batch.respond(&self.law, dt, shear_update);
            batch.accumulate(keys, shear, &mut force, &mut torque);
        }
        (p.force, p.torque) = (force, torque);
    }

    fn pair_responses(
        &self,
        p: &Particles,
        touching: &[(u32, u32)],
        pairs: &mut PairContacts,
        dt: Real,
        shear_update: bool,
    ) {
        let chunks = touching
            .par_chunks(PAIR_CHUNK)
            .zip(pairs.next_shear.par_chunks_mut(PAIR_CHUNK))
            .zip(pairs.force.par_chunks_mut(PAIR_CHUNK))
            .zip(pairs.torque_i.par_chunks_mut(PAIR_CHUNK))
            .zip(pairs.torque_j.par_chunks_mut(PAIR_CHUNK))
            .with_max_len(1);
        chunks.for_each(|((((keys, shear), force), torque_i), torque_j)| {
            let mut batch = PairBatch::default();
            for start in (0..keys.len()).step_by(BATCH) {
                let end = (start + BATCH).min(keys.len());
                batch.gather(&self.law, p, &keys[start..end], &shear[start..end]);
                batch.respond(&self.law, dt, shear_update);
                batch.scatter(
                    &mut shear[start..end],
                    &mut force[start..end],
                    &mut torque_i[start..end],
                    &mut torque_j[start..end],
                );
            }
        });
    }

    /// Every particle's total: its pair sum (from `pairs`' responses, or, when `pairs` is
    /// `None`, the one already in `p.force` and `p.torque`), walls, gravity.
    fn sum_per_particle(
        &self,
        p: &mut Particles,
        pairs: Option<&PairContacts>,
        walls: &mut WallSprings,
        dt: Real,
        shear_update: bool,
    ) {
        let (x, v, omega) = (&p.position, &p.velocity, &p.omega);
        let (radius, mass) = (&p.radius, &p.mass);
        let wall_blocks = walls.blocks(x.len(), PARTICLE_CHUNK);
        let chunks = p
            .force
            .par_chunks_mut(PARTICLE_CHUNK)
            .zip(p.torque.par_chunks_mut(PARTICLE_CHUNK))
            .zip(wall_blocks.par_iter_mut())
            .with_max_len(1)
            .enumerate();
        chunks.for_each(|(chunk, ((force, torque), springs))| {
            let first = chunk * PARTICLE_CHUNK;
            let block = first..first + force.len();
            let mut near_wall = [false; PARTICLE_CHUNK];
            mark_near_walls(
                &self.walls,
                &x[block.clone()],
                &radius[block],
                &mut near_wall,
            );
            springs.begin();
            for local in 0..force.len() {
                let k = first + local;
                let (mut f, mut t) = match pairs {
                    Some(pairs) => pair_sum(pairs, k),
                    None => (force[local], torque[local]),
                };
                let near = if near_wall[local] {
                    &self.walls[..]
                } else {
                    &[]
                };
                for (w, wall) in near.iter().enumerate() {
                    if let Some(g) = wall.contact(&x[k], radius[k]) {
                        let spring = springs.touching(k as u32, w as u32);
                        let motion = Motion {
                            relative_velocity: v[k],
                            omega_i: omega[k],
                            omega_j: Vec3::zeros(),
                            mass_eff: mass[k],
                            radius_eff: radius[k],
                        };
                        let r = self.law.respond(&g, &motion, spring, dt, shear_update);
                        f += r.force_i;
                        t += r.torque_i;
                    }
                }
                f += mass[k] * self.gravity;
                force[local] = f;
                torque[local] = t;
            }
            springs.end();
        });
    }
}

/// Particle `k`'s sum of its pair responses, in the canonical order.
#[inline]
fn pair_sum(pairs: &PairContacts, k: usize) -> (Vec3, Vec3) {
    let mut f = Vec3::zeros();
    let mut t = Vec3::zeros();
    for &c in pairs.pairs_as_j(k) {
        f -= pairs.force[c as usize];
        t += pairs.torque_j[c as usize];
    }
    for c in pairs.pairs_as_i(k) {
        f += pairs.force[c];
        t += pairs.torque_i[c];
    }
    (f, t)
}

/// Marks the spheres of a block that touch some wall, by [`Wall::contact`]'s test (a NaN
/// centre counts as touching), in one branch-free pass per wall: most spheres touch none,
/// and testing the five walls one by one, branch by branch, cost 1.4 ns a test.
fn mark_near_walls(walls: &[Wall], x: &[Vec3], radius: &[Real], near: &mut [bool]) {
    /// One wall, its axis a constant so that the loop reads one coordinate of every centre.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // !(d >= r): NaN counts as touching.
    fn mark<const AXIS: usize>(wall: &Wall, x: &[Vec3], radius: &[Real], near: &mut [bool]) {
        for ((near, x), r) in near.iter_mut().zip(x).zip(radius) {
            *near |= !(wall.inward * (x[AXIS] - wall.position) >= *r);
        }
    }
    for wall in walls {
        match wall.axis {
            0 => mark::<0>(wall, x, radius, near),
            1 => mark::<1>(wall, x, radius, near),
            2 => mark::<2>(wall, x, radius, near),
            axis => unreachable!("a wall's axis is 0, 1 or 2, not {axis}"),
        }
    }
}
