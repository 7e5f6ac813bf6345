//! The force pass: contact forces of every touching pair and sphere-wall contact, and gravity,
//! summed into each particle in one fixed order.

use crate::contact::lanes::{BATCH, PairBatch, PairSums};
use crate::contact::law::Motion;
use crate::contact::store::{PairContacts, WallSprings};
use crate::contact::{ContactStore, LawTable};
use crate::domain::Periodic;
use crate::particles::Particles;
use crate::walls::{Placed, SLOTS_PER_WALL, Shape, Wall, WallLoad};
use crate::{Real, Vec3};
use rayon::prelude::*;
use std::ops::Range;

/// Everything that exerts force: the contact laws, the walls, gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceField {
    /// The law of every contact, pair or wall, by the materials of its two bodies.
    pub laws: LawTable,
    /// The walls.
    pub walls: Vec<Wall>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec3,
}

/// What a force pass gives besides the forces.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcePass {
    /// The load on each wall, in wall order.
    pub wall_loads: Vec<WallLoad>,
    /// Wall time of the per-particle pass (walls and gravity), s.
    pub walls_s: Real,
}

/// When and where a force pass is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassAt {
    /// Time step, s (the tangential springs' increment).
    pub dt: Real,
    /// Time of the positions, s: where the walls are placed.
    pub time: Real,
    /// Whether the tangential springs advance (not at the set-up's evaluation).
    pub shear_update: bool,
    /// The box's periodic axes: pair separations are taken to their nearest image.
    pub periodic: Periodic,
}

/// Particles per parallel task of the per-particle sums: the blocks the wall springs are
/// kept in.
pub(crate) const PARTICLE_CHUNK: usize = crate::contact::store::PARTICLE_BLOCK;

impl ForceField {
    /// Overwrites `p.force` and `p.torque` with the forces at the current state. `touching`
    /// holds the overlapping pairs (i, j), i < j, sorted (the canonical order that makes sums
    /// independent of the search); their geometry is computed here, where it is used.
    ///
    /// Each particle's sum is the sequence of additions a serial loop over the sorted pairs
    /// makes, starting from zero: its pairs (i, k) as the higher id k, in increasing i, then
    /// its pairs (k, j), in increasing j (sorted pairs meet them in that order), then walls
    /// in wall order, then gravity. The pairs are summed in parts, one a thread, each
    /// that loop over its own particles, so the bits do not depend on the number of threads.
    ///
    /// `at` says when and where (see [`PassAt`]). Returns the load on each wall, summed by
    /// blocks of particles in block order (so also independent of the threads), and the wall
    /// time the walls' part took.
    pub fn evaluate(
        &self,
        p: &mut Particles,
        touching: &[(u32, u32)],
        store: &mut ContactStore,
        at: &PassAt,
    ) -> ForcePass {
        let PassAt {
            dt,
            time,
            shear_update,
            ref periodic,
        } = *at;
        let pairs = &mut store.pairs;
        pairs.begin_pass(touching);
        self.pair_sums(p, touching, pairs, dt, shear_update, periodic);
        let start = std::time::Instant::now();
        let placed: Vec<Placed> = self.walls.iter().map(|w| w.at(time)).collect();
        let wall_loads = self.sum_per_particle(p, &placed, &mut store.walls, dt, shear_update);
        let walls_s = start.elapsed().as_secs_f64();
        pairs.end_pass(touching);
        ForcePass {
            wall_loads,
            walls_s,
        }
    }

    /// Every pair's response, added into `p.force` and `p.torque` (from zero) part by part,
    /// the parts in parallel; every spring written once, by the part of its pair's i.
    fn pair_sums(
        &self,
        p: &mut Particles,
        touching: &[(u32, u32)],
        pairs: &mut PairContacts,
        dt: Real,
        shear_update: bool,
        periodic: &Periodic,
    ) {
        let (mut force, mut torque) = (std::mem::take(&mut p.force), std::mem::take(&mut p.torque));
        let parts = Part::cut(
            touching,
            p.len(),
            rayon::current_num_threads(),
            &pairs.borrowed,
        );
        let particles = || parts.iter().map(|part| part.particles.len());
        let forces = split(&mut force, particles());
        let torques = split(&mut torque, particles());
        let springs = split(&mut pairs.shear, parts.iter().map(|part| part.pairs.len()));
        let (state, found) = (&*p, &pairs.found[..]);
        let borrowed = (parts.par_iter().zip(forces).zip(torques).zip(springs))
            .with_max_len(1)
            .map(|(((part, force), torque), springs)| {
                force.fill(Vec3::zeros());
                torque.fill(Vec3::zeros());
                let mut sums = PairSums {
                    first: part.particles.start,
                    force,
                    torque,
                };
                let mut law = BatchLaw {
                    laws: &self.laws,
                    p: state,
                    dt,
                    shear_update,
                    batch: PairBatch::in_box(*periodic),
                };
                part.sum(&mut law, touching, found, springs, &mut sums)
            })
            .collect();
        pairs.borrowed = borrowed;
        (p.force, p.torque) = (force, torque);
    }

    /// Every particle's total: its pair sum (in `p.force` and `p.torque`), walls, gravity;
    /// and the walls' loads.
    fn sum_per_particle(
        &self,
        p: &mut Particles,
        walls: &[Placed],
        springs: &mut WallSprings,
        dt: Real,
        shear_update: bool,
    ) -> Vec<WallLoad> {
        let (x, v, omega) = (&p.position, &p.velocity, &p.omega);
        let (radius, mass, material) = (&p.radius, &p.mass, &p.material);
        let wall_blocks = springs.blocks(x.len(), PARTICLE_CHUNK);
        let chunks = p
            .force
            .par_chunks_mut(PARTICLE_CHUNK)
            .zip(p.torque.par_chunks_mut(PARTICLE_CHUNK))
            .zip(wall_blocks.par_iter_mut())
            .with_max_len(1)
            .enumerate();
        let block_loads: Vec<Vec<WallLoad>> = chunks
            .map(|(chunk, ((force, torque), springs))| {
                let first = chunk * PARTICLE_CHUNK;
                let block = first..first + force.len();
                let mut near = [NearWalls::NONE; PARTICLE_CHUNK];
                mark_near_walls(walls, &x[block.clone()], &radius[block], &mut near);
                let mut loads = vec![WallLoad::default(); walls.len()];
                let (mut scratch, mut touches) = (Vec::new(), Vec::new());
                springs.begin();
                for local in 0..force.len() {
                    let k = first + local;
                    let (mut f, mut t) = (force[local], torque[local]);
                    for w in near[local].walls(walls.len()) {
                        let wall = &walls[w];
                        touches.clear();
                        wall.touches(&x[k], radius[k], &mut scratch, &mut touches);
                        touches.truncate(SLOTS_PER_WALL as usize);
                        for (slot, touch) in touches.iter().enumerate() {
                            let key = w as u32 * SLOTS_PER_WALL + slot as u32;
                            let spring = springs.touching(k as u32, key);
                            let motion = Motion {
                                relative_velocity: v[k] - wall.velocity_at(&touch.point),
                                omega_i: omega[k],
                                omega_j: Vec3::zeros(),
                                mass_eff: mass[k],
                                radius_eff: radius[k],
                            };
                            let law = self.laws.get(material[k], self.walls[w].material);
                            let r = law.respond(&touch.geometry, &motion, spring, dt, shear_update);
                            f += r.force_i;
                            t += r.torque_i;
                            let load = &mut loads[w];
                            load.force -= r.force_i;
                            load.torque -= (touch.point - wall.pivot).cross(&r.force_i);
                        }
                    }
                    f += mass[k] * self.gravity;
                    force[local] = f;
                    torque[local] = t;
                }
                springs.end();
                loads
            })
            .collect();
        let mut total = vec![WallLoad::default(); walls.len()];
        for loads in block_loads {
            for (sum, load) in total.iter_mut().zip(loads) {
                sum.force += load.force;
                sum.torque += load.torque;
            }
        }
        total
    }
}

/// A part of the pair sums: a range of particles, and the pairs whose i is among them (a
/// range of the sorted pairs).
struct Part {
    particles: Range<usize>,
    pairs: Range<usize>,
}

impl Part {
    /// `count` parts of about as much work each, cut between particles (so between runs of
    /// pairs of the same i), covering all `particles` and all `touching` pairs. A part's work
    /// is its own pairs and the earlier parts' pairs it evaluates again; `borrowed` holds
    /// how many of those each part had at the last pass (ignored unless there are `count`),
    /// the pairs that meet across a cut moving slowly from pass to pass.
    fn cut(
        touching: &[(u32, u32)],
        particles: usize,
        count: usize,
        borrowed: &[usize],
    ) -> Vec<Part> {
        let count = count.max(1);
        let borrowed = match borrowed.len() == count {
            true => borrowed,
            false => &[][..],
        };
        let work = touching.len() + borrowed.iter().sum::<usize>();
        // Part t starts where the work before it, its own pairs and those borrowed by the
        // parts before it, is t / count of the whole.
        let start = |t: usize| {
            let before: usize = borrowed.iter().take(t).sum();
            (t * work / count)
                .saturating_sub(before)
                .min(touching.len() - 1)
        };
        let mut bounds: Vec<usize> = (0..=count)
            .map(|t| match t {
                0 => 0,
                t if t == count => particles,
                t if touching.is_empty() => t * particles / count,
                t => touching[start(t)].0 as usize,
            })
            .collect();
        // A part that borrowed more than its share would start before the one before it:
        // the bounds never go back (a part may then be empty).
        for t in 1..bounds.len() {
            bounds[t] = bounds[t].max(bounds[t - 1]);
        }
        let first_pair = |k: usize| touching.partition_point(|&(i, _)| (i as usize) < k);
        bounds
            .windows(2)
            .map(|b| Part {
                particles: b[0]..b[1],
                pairs: first_pair(b[0])..first_pair(b[1]),
            })
            .collect()
    }

    /// This part's pair sums: first the pairs of earlier parts whose j is among its particles
    /// (evaluated again here, from the same inputs, hence to the same bits as in the part
    /// that owns them; their i are lower than all of this part's, so they come first in its
    /// particles' sums), then its own pairs, in order, their springs written to `springs`.
    /// Returns how many earlier pairs it evaluated.
    fn sum(
        &self,
        law: &mut BatchLaw,
        touching: &[(u32, u32)],
        found: &[Vec3],
        springs: &mut [Vec3],
        sums: &mut PairSums,
    ) -> usize {
        let (mut keys, mut starts) = ([(0, 0); BATCH], [Vec3::zeros(); BATCH]);
        let (mut len, mut borrowed) = (0, 0);
        let earlier = touching[..self.pairs.start].iter().zip(found);
        for (&key, &start) in earlier.filter(|((_, j), _)| self.particles.contains(&(*j as usize)))
        {
            (keys[len], starts[len]) = (key, start);
            len += 1;
            borrowed += 1;
            if len == BATCH {
                law.respond(&keys, &starts).accumulate_on_j(&keys, sums);
                len = 0;
            }
        }
        if len > 0 {
            law.respond(&keys[..len], &starts[..len])
                .accumulate_on_j(&keys[..len], sums);
        }
        let own = (touching[self.pairs.clone()].chunks(BATCH))
            .zip(found[self.pairs.clone()].chunks(BATCH))
            .zip(springs.chunks_mut(BATCH));
        for ((keys, found), springs) in own {
            law.respond(keys, found).accumulate(keys, springs, sums);
        }
        borrowed
    }
}

/// The contact laws over batches of pairs, at one state.
struct BatchLaw<'a> {
    laws: &'a LawTable,
    p: &'a Particles,
    dt: Real,
    shear_update: bool,
    batch: PairBatch,
}

impl BatchLaw<'_> {
    /// The responses of the pairs `keys` from their springs `springs`.
    /// One law for all pairs runs in the vector lanes; pairs of several laws, each through
    /// its own law, scalar (the lanes' bits are the scalar law's, so both give the same).
    fn respond(&mut self, keys: &[(u32, u32)], springs: &[Vec3]) -> &PairBatch {
        if let Some(law) = self.laws.uniform() {
            self.batch.gather(law, self.p, keys, springs);
            self.batch.respond(law, self.dt, self.shear_update);
        } else {
            (self.batch).respond_each(self.laws, self.p, keys, springs, self.dt, self.shear_update);
        }
        &self.batch
    }
}

/// `items` cut into consecutive slices of the lengths `lens` (which sum to its length).
fn split<T>(mut items: &mut [T], lens: impl Iterator<Item = usize>) -> Vec<&mut [T]> {
    let mut out = Vec::new();
    for len in lens {
        let (head, tail) = std::mem::take(&mut items).split_at_mut(len);
        out.push(head);
        items = tail;
    }
    debug_assert!(items.is_empty());
    out
}

/// The walls a sphere may touch, as bits: bit w for wall w < 63, bit 63 for every wall of
/// index 63 on (marked together, tried one by one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct NearWalls(u64);

impl NearWalls {
    const NONE: NearWalls = NearWalls(0);
    const LAST: usize = 63;

    /// The bit of wall `w`.
    #[inline(always)]
    fn bit(w: usize) -> u64 {
        1 << w.min(Self::LAST)
    }

    /// The marked walls, in increasing order, out of `count`.
    #[inline]
    fn walls(self, count: usize) -> impl Iterator<Item = usize> {
        let mut bits = self.0;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let w = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                w
            })
        })
        .flat_map(move |w| match w {
            Self::LAST => Self::LAST..count,
            w => w..w + 1,
        })
    }
}

/// Marks, for each sphere of a block, the walls it may touch: exactly those it touches by
/// [`Shape::touch`]'s test for a plane or a cylinder (as there, a NaN in a coordinate the
/// wall reads marks it), for a mesh the test of [`Placed::may_touch`], a superset of its
/// contacts (none for a NaN centre). One branch-free pass per wall: most spheres
/// touch none, so a branch per wall and sphere mispredicts (docs/kernels.md); and a sphere
/// is then tried against the walls it is near only.
fn mark_near_walls(walls: &[Placed], x: &[Vec3], radius: &[Real], near: &mut [NearWalls]) {
    /// One plane, its axis a constant so that the loop reads one coordinate of every centre.
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // !(d >= r): NaN counts as touching.
    fn plane<const AXIS: usize>(
        (position, inward): (Real, Real),
        bit: u64,
        x: &[Vec3],
        radius: &[Real],
        near: &mut [NearWalls],
    ) {
        for ((near, x), r) in near.iter_mut().zip(x).zip(radius) {
            near.0 |= bit * u64::from(!(inward * (x[AXIS] - position) >= *r));
        }
    }
    for (w, wall) in walls.iter().enumerate() {
        let bit = NearWalls::bit(w);
        match wall.shape {
            Shape::AxisPlane {
                axis: 0,
                position,
                inward,
            } => plane::<0>((position, inward), bit, x, radius, near),
            Shape::AxisPlane {
                axis: 1,
                position,
                inward,
            } => plane::<1>((position, inward), bit, x, radius, near),
            Shape::AxisPlane {
                axis: 2,
                position,
                inward,
            } => plane::<2>((position, inward), bit, x, radius, near),
            _ => {
                for ((near, x), r) in near.iter_mut().zip(x).zip(radius) {
                    near.0 |= bit * u64::from(wall.may_touch(x, *r));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall's bit set exactly when the sphere touches it by [`Shape::touch`] (planes, a
    /// cylinder), which a NaN coordinate the wall reads does; the marked walls named in
    /// order, once each, walls of index 63 on sharing the last bit.
    #[test]
    fn a_sphere_is_marked_near_the_walls_it_touches() {
        use crate::walls::open_box;
        let mut walls = open_box(1.0);
        walls.push(Wall {
            shape: Shape::Cylinder {
                axis: 2,
                centre: Vec3::new(0.5, 0.5, 0.0),
                radius: 0.45,
                inside: true,
            },
            ..walls[0].clone()
        });
        walls.push(Wall::plane(2, 0.3, -1.0, 0));
        let placed: Vec<Placed> = walls.iter().map(|w| w.at(0.0)).collect();
        let (mut x, mut radius) = (Vec::new(), Vec::new());
        for k in 0..PARTICLE_CHUNK - 2 {
            let t = k as Real / PARTICLE_CHUNK as Real;
            x.push(Vec3::new(t, (7.0 * t).fract(), (3.0 * t).fract() * 0.5));
            radius.push(0.02 + 0.1 * (5.0 * t).fract());
        }
        x.push(Vec3::new(Real::NAN, 0.5, 0.5));
        x.push(Vec3::repeat(Real::NAN));
        radius.extend([0.01, 0.01]);
        let mut near = vec![NearWalls::NONE; x.len()];
        mark_near_walls(&placed, &x, &radius, &mut near);
        let (mut marked, mut touching) = (0, 0);
        for k in 0..x.len() {
            let named: Vec<usize> = near[k].walls(placed.len()).collect();
            let touched: Vec<usize> = (0..placed.len())
                .filter(|&w| placed[w].shape.touch(&x[k], radius[k]).is_some())
                .collect();
            assert_eq!(named, touched, "sphere {k} at {:?}", x[k]);
            marked += usize::from(!named.is_empty());
            touching += named.len();
        }
        assert!(marked < x.len() && touching > marked, "{marked} {touching}");
        assert_eq!(near[x.len() - 1].walls(placed.len()).count(), placed.len());
        let bits = NearWalls(1 | 1 << 5 | 1 << 62 | 1 << 63);
        let named: Vec<usize> = bits.walls(70).collect();
        assert_eq!(named, [0, 5, 62, 63, 64, 65, 66, 67, 68, 69]);
        assert_eq!(NearWalls::bit(80), NearWalls::bit(63));
    }

    /// The parts tile the particles and the pairs, each pair in the part of its i, for any
    /// count, with no pairs, and with every pair on one particle.
    #[test]
    fn parts_tile_the_particles_and_the_pairs() {
        let spread: Vec<(u32, u32)> = (0..40).flat_map(|i| [(i, i + 1), (i, i + 7)]).collect();
        let one: Vec<(u32, u32)> = (1..30).map(|j| (0, j)).collect();
        for touching in [&spread[..], &one[..], &[]] {
            for count in 1..5 {
                let parts = Part::cut(touching, 50, count, &[]);
                assert_eq!(parts.len(), count);
                let (mut particle, mut pair) = (0, 0);
                for part in &parts {
                    assert_eq!((part.particles.start, part.pairs.start), (particle, pair));
                    for &(i, _) in &touching[part.pairs.clone()] {
                        assert!(part.particles.contains(&(i as usize)), "pair of {i}");
                    }
                    (particle, pair) = (part.particles.end, part.pairs.end);
                }
                assert_eq!((particle, pair), (50, touching.len()));
            }
        }
        // Balanced when the pairs spread: two parts of 40 pairs each.
        let halves = Part::cut(&spread, 50, 2, &[]);
        assert_eq!((halves[0].pairs.len(), halves[1].pairs.len()), (40, 40));
        // The second part evaluated 20 of the first's pairs again at the last pass: the cut
        // moves so that the first part's 50 pairs match its 30 own and 20 borrowed.
        let moved = Part::cut(&spread, 50, 2, &[0, 20]);
        assert_eq!((moved[0].pairs.len(), moved[1].pairs.len()), (50, 30));
        // Counts that would put a part's start before the one before it (the third part
        // borrowed half the pairs) leave the parts in order, tiling everything.
        for borrowed in [[0, 0, 40, 0], [0, 80, 0, 80], [0, 0, 0, 500]] {
            let parts = Part::cut(&spread, 50, 4, &borrowed);
            let (mut particle, mut pair) = (0, 0);
            for part in &parts {
                assert_eq!((part.particles.start, part.pairs.start), (particle, pair));
                assert!(part.particles.start <= part.particles.end, "{borrowed:?}");
                (particle, pair) = (part.particles.end, part.pairs.end);
            }
            assert_eq!((particle, pair), (50, spread.len()), "{borrowed:?}");
        }
        // Counts of another number of parts are ignored.
        let stale = Part::cut(&spread, 50, 2, &[0, 20, 5]);
        assert_eq!((stale[0].pairs.len(), stale[1].pairs.len()), (40, 40));
    }
}
