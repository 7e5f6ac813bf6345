//! Per-contact state: the tangential spring of every touching pair and sphere-wall contact,
//! and the pair responses of the current force pass.
//!
//! Pair contacts are kept sorted by (i, j), the canonical order. Each force pass joins the new
//! touching pairs with the old ones to find their springs, so that the history found for a
//! pair, and the order in which forces are summed into each particle, do not depend on which
//! neighbour-search structure produced the candidates: the physics is bitwise independent of
//! the search, and of the number of threads (every parallel loop writes disjoint slots, and
//! every sum runs in the canonical order).

use crate::Vec3;
use rayon::prelude::*;

/// Pairs per parallel task of the spring join (a few microseconds: see [`crate::parallel`]).
const JOIN_CHUNK: usize = 2048;

/// Particles per parallel task of the by-particle index (its prefix pass).
const INDEX_CHUNK: usize = 4096;

/// Pairs per parallel task of a copy.
const COPY_CHUNK: usize = 8192;

/// The contact histories, pairs and walls.
#[derive(Debug, Clone, Default)]
pub struct ContactStore {
    /// Particle pairs: springs, responses of the pass under way, index by particle.
    pub pairs: PairContacts,
    /// Sphere-wall springs.
    pub walls: WallSprings,
}

impl ContactStore {
    /// The touching pairs of the last pass, sorted by (i, j).
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs.keys
    }

    /// Number of sphere-wall contacts of the last pass.
    pub fn wall_contacts(&self) -> usize {
        self.walls.blocks.iter().map(|b| b.last.len()).sum()
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.pairs.heap_bytes() + self.walls.heap_bytes()
    }
}

/// The particle pairs in contact and what the force pass computes for them.
#[derive(Debug, Clone, Default)]
pub struct PairContacts {
    /// Touching pairs of the last pass, sorted.
    keys: Vec<(u32, u32)>,
    /// Their springs (accumulated tangential displacement), m.
    shear: Vec<Vec3>,
    /// The springs of the pass under way, aligned with its touching pairs.
    pub(crate) next_shear: Vec<Vec3>,
    /// Force on i of each pair of the pass under way (j receives its negative), N.
    pub(crate) force: Vec<Vec3>,
    /// Torque on i of each pair, N m.
    pub(crate) torque_i: Vec<Vec3>,
    /// Torque on j of each pair, N m.
    pub(crate) torque_j: Vec<Vec3>,
    /// Pairs where a particle is the lower id: `first_as_i[k]..first_as_i[k + 1]`.
    first_as_i: Vec<u32>,
    /// Pairs where a particle is the higher id, grouped by particle (CSR), each group in
    /// increasing lower id: the canonical order.
    first_as_j: Vec<u32>,
    as_j: Vec<u32>,
    /// Scratch of the by-j sort: per block of pairs, per particle, a count, then a start.
    counts: Vec<Vec<u32>>,
}

impl PairContacts {
    /// Starts a pass over `touching` (sorted, i < j) whose responses are summed by particle
    /// ([`Self::pairs_as_i`], [`Self::pairs_as_j`]): each pair gets its spring, and slots for
    /// its response, and the by-particle index is rebuilt.
    pub fn begin_pass(&mut self, touching: &[(u32, u32)], particles: usize) {
        for v in [&mut self.force, &mut self.torque_i, &mut self.torque_j] {
            v.resize(touching.len(), Vec3::zeros());
        }
        self.find_springs(touching);
        self.index(touching, particles);
    }

    /// Starts a pass over `touching` (sorted, i < j) whose responses go straight into the
    /// particles, in pair order: each pair gets its spring, and nothing else is needed.
    pub fn begin_serial_pass(&mut self, touching: &[(u32, u32)]) {
        self.find_springs(touching);
    }

    /// Each pair's spring from the last pass, or zero for a new contact, into `next_shear`.
    fn find_springs(&mut self, touching: &[(u32, u32)]) {
        self.next_shear.resize(touching.len(), Vec3::zeros());
        let (old_keys, old_shear) = (&self.keys, &self.shear);
        touching
            .par_chunks(JOIN_CHUNK)
            .zip(self.next_shear.par_chunks_mut(JOIN_CHUNK))
            .with_max_len(1)
            .for_each(|(keys, springs)| {
                // A merge walk from where this chunk's first key sits among the old keys,
                // comparing each pair as one integer (i, then j: the same order).
                let mut cursor = old_keys.partition_point(|k| *k < keys[0]);
                for (key, spring) in keys.iter().zip(springs) {
                    let key = as_u64(*key);
                    while cursor < old_keys.len() && as_u64(old_keys[cursor]) < key {
                        cursor += 1;
                    }
                    let found = cursor < old_keys.len() && as_u64(old_keys[cursor]) == key;
                    *spring = if found {
                        old_shear[cursor]
                    } else {
                        Vec3::zeros()
                    };
                }
            });
    }

    /// The pairs by particle: as the lower id, a range of the sorted pairs; as the higher id,
    /// a stable counting sort by j. Three parallel passes, none serial in the particles: per
    /// block of pairs, the counts by j and the starts of each run of i; per range of
    /// particles, the exclusive prefix of the counts (block order within a particle); per
    /// block, the scatter. The stable sort has one result, whatever the blocks, hence the same
    /// bits for any thread count.
    fn index(&mut self, touching: &[(u32, u32)], particles: usize) {
        // Pass 1's writes are disjoint only for pairs sorted by i.
        debug_assert!(touching.is_sorted());
        let n = particles;
        let len = touching.len();
        self.first_as_i.resize(n + 1, 0);
        self.first_as_j.resize(n + 1, 0);
        self.as_j.resize(len, 0);
        if len == 0 {
            self.first_as_i.fill(0);
            self.first_as_j.fill(0);
            return;
        }
        let block = len.div_ceil(rayon::current_num_threads().max(1));
        let blocks = len.div_ceil(block);
        self.counts.resize_with(blocks, Vec::new);

        // Pass 1. Block b's pairs are c0..c1; it writes first_as_i for the particles after
        // the i before c0 up to its own last i (the last block: up to n), disjoint ranges.
        let firsts = SharedSlots(self.first_as_i.as_mut_ptr());
        touching
            .par_chunks(block)
            .zip(self.counts.par_iter_mut())
            .enumerate()
            .for_each(|(b, (pairs, count))| {
                count.clear();
                count.resize(n, 0);
                let c0 = b * block;
                let mut next_k = if c0 == 0 {
                    0
                } else {
                    touching[c0 - 1].0 as usize + 1
                };
                for (c, &(i, j)) in (c0..).zip(pairs) {
                    count[j as usize] += 1;
                    for k in next_k..=i as usize {
                        // SAFETY: k is in this block's range of first_as_i (above).
                        unsafe { firsts.write(k, c as u32) };
                    }
                    next_k = next_k.max(i as usize + 1);
                }
                if c0 + pairs.len() == len {
                    for k in next_k..=n {
                        // SAFETY: the particles after the last pair's i: the last block's.
                        unsafe { firsts.write(k, len as u32) };
                    }
                }
            });

        // Pass 2: each range's total, their exclusive scan, then each range's prefix.
        let totals: Vec<u32> = (0..n.div_ceil(INDEX_CHUNK))
            .into_par_iter()
            .map(|r| {
                let range = r * INDEX_CHUNK..((r + 1) * INDEX_CHUNK).min(n);
                self.counts
                    .iter()
                    .map(|c| c[range.clone()].iter().sum::<u32>())
                    .sum()
            })
            .collect();
        let offsets: Vec<u32> = totals
            .iter()
            .scan(0, |next, &t| Some(std::mem::replace(next, *next + t)))
            .collect();
        // The counts by (range, block), so that each range owns its slices.
        let mut by_range: Vec<Vec<&mut [u32]>> = offsets.iter().map(|_| Vec::new()).collect();
        for count in &mut self.counts {
            for (r, part) in count.chunks_mut(INDEX_CHUNK).enumerate() {
                by_range[r].push(part);
            }
        }
        self.first_as_j[n] = len as u32;
        self.first_as_j[..n]
            .par_chunks_mut(INDEX_CHUNK)
            .zip(by_range)
            .zip(offsets)
            .with_max_len(1)
            .for_each(|((firsts, mut counts), mut next)| {
                for (k, first) in firsts.iter_mut().enumerate() {
                    *first = next;
                    for count in counts.iter_mut() {
                        let c = count[k];
                        count[k] = next;
                        next += c;
                    }
                }
            });

        // Pass 3: each block writes its pairs at its particles' slots.
        let slots = SharedSlots(self.as_j.as_mut_ptr());
        touching
            .par_chunks(block)
            .zip(self.counts.par_iter_mut())
            .enumerate()
            .for_each(|(b, (pairs, start))| {
                for (c, &(_, j)) in (b * block..).zip(pairs) {
                    let slot = &mut start[j as usize];
                    // SAFETY: the slots of block b for particle j are
                    // [start_b(j), start_b(j) + count_b(j)), disjoint from every other
                    // (block, particle) range and inside `as_j` (their union is 0..len).
                    unsafe { slots.write(*slot as usize, c as u32) };
                    *slot += 1;
                }
            });
    }

    /// The pairs where `k` is the higher id, in increasing lower id.
    #[inline]
    pub(crate) fn pairs_as_j(&self, k: usize) -> &[u32] {
        &self.as_j[self.first_as_j[k] as usize..self.first_as_j[k + 1] as usize]
    }

    /// The pairs where `k` is the lower id (a range of the sorted pairs).
    #[inline]
    pub(crate) fn pairs_as_i(&self, k: usize) -> std::ops::Range<usize> {
        self.first_as_i[k] as usize..self.first_as_i[k + 1] as usize
    }

    /// Ends the pass: the touching pairs and their springs become the history; pairs not
    /// touching any more lose theirs.
    pub fn end_pass(&mut self, touching: &[(u32, u32)]) {
        self.keys.clear();
        self.keys
            .par_extend(touching.par_iter().copied().with_max_len(COPY_CHUNK));
        std::mem::swap(&mut self.shear, &mut self.next_shear);
    }

    fn heap_bytes(&self) -> usize {
        let v3 = std::mem::size_of::<Vec3>();
        self.keys.capacity() * 8
            + (self.shear.capacity()
                + self.next_shear.capacity()
                + self.force.capacity()
                + self.torque_i.capacity()
                + self.torque_j.capacity())
                * v3
            + (self.first_as_i.capacity() + self.first_as_j.capacity() + self.as_j.capacity()) * 4
            + self.counts.iter().map(|c| c.capacity() * 4).sum::<usize>()
    }
}

/// The tangential springs of the sphere-wall contacts, kept only for the contacts touching at
/// the last pass (a slot for every particle and wall cost 125 B a particle with five walls,
/// and most particles touch no wall). They are kept by block of particles, the blocks of the
/// per-particle loop, so that each task walks its own list: a block's contacts in (particle,
/// wall) order, as the loop meets them.
#[derive(Debug, Clone, Default)]
pub struct WallSprings {
    pub(crate) blocks: Vec<WallBlock>,
}

impl WallSprings {
    /// The blocks for `particles` particles in blocks of `block`; a change of either forgets
    /// every spring (it happens only at the first pass).
    pub(crate) fn blocks(&mut self, particles: usize, block: usize) -> &mut [WallBlock] {
        let count = particles.div_ceil(block);
        if self.blocks.len() != count {
            self.blocks = vec![WallBlock::default(); count];
        }
        &mut self.blocks
    }

    fn heap_bytes(&self) -> usize {
        let spring = std::mem::size_of::<WallSpring>();
        self.blocks.capacity() * std::mem::size_of::<WallBlock>()
            + self
                .blocks
                .iter()
                .map(|b| (b.last.capacity() + b.next.capacity()) * spring)
                .sum::<usize>()
    }
}

/// The wall springs of one block of particles, last pass's and this pass's.
#[derive(Debug, Clone, Default)]
pub(crate) struct WallBlock {
    last: Vec<WallSpring>,
    next: Vec<WallSpring>,
    /// Where the walk through `last` is.
    cursor: usize,
}

#[derive(Debug, Clone, Copy)]
struct WallSpring {
    particle: u32,
    wall: u32,
    /// Accumulated tangential displacement, m.
    shear: Vec3,
}

impl WallBlock {
    /// Starts a pass over the block.
    pub(crate) fn begin(&mut self) {
        self.next.clear();
        self.cursor = 0;
    }

    /// The spring of `particle` on `wall`, touching in this pass: the last pass's if it
    /// touched then, zero for a new contact. Calls come in (particle, wall) order.
    pub(crate) fn touching(&mut self, particle: u32, wall: u32) -> &mut Vec3 {
        let key = (particle, wall);
        let last = &self.last;
        while self.cursor < last.len() && (last[self.cursor].particle, last[self.cursor].wall) < key
        {
            self.cursor += 1;
        }
        let shear = match last.get(self.cursor) {
            Some(s) if (s.particle, s.wall) == key => s.shear,
            _ => Vec3::zeros(),
        };
        self.next.push(WallSpring {
            particle,
            wall,
            shear,
        });
        &mut self.next.last_mut().expect("just pushed").shear
    }

    /// Ends the pass: contacts not met in it are forgotten (their springs reset).
    pub(crate) fn end(&mut self) {
        std::mem::swap(&mut self.last, &mut self.next);
    }
}

/// A pair as one integer that sorts as the pair does.
#[inline(always)]
fn as_u64((i, j): (u32, u32)) -> u64 {
    (u64::from(i) << 32) | u64::from(j)
}

/// An index buffer written by several threads at disjoint slots.
struct SharedSlots(*mut u32);

// SAFETY: its uses, in `index`, write disjoint slots from each thread.
unsafe impl Sync for SharedSlots {}

impl SharedSlots {
    /// # Safety
    /// `k` is in bounds and no other thread writes slot `k`.
    unsafe fn write(&self, k: usize, value: u32) {
        unsafe { *self.0.add(k) = value };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_spring_lasts_while_touching_and_resets_at_separation() {
        let mut block = WallBlock::default();
        let pass = |block: &mut WallBlock, contacts: &[(u32, u32)]| -> Vec<Vec3> {
            block.begin();
            let seen = contacts
                .iter()
                .map(|&(k, w)| {
                    let spring = block.touching(k, w);
                    let before = *spring;
                    *spring += Vec3::new(1.0, 0.0, 0.0);
                    before
                })
                .collect();
            block.end();
            seen
        };
        let x = |v: f64| Vec3::new(v, 0.0, 0.0);
        assert_eq!(pass(&mut block, &[(3, 0), (3, 2), (7, 1)]), [x(0.0); 3]);
        // (3, 2) keeps touching, (3, 0) and (7, 1) separate, (5, 4) is new.
        assert_eq!(pass(&mut block, &[(3, 2), (5, 4)]), [x(1.0), x(0.0)]);
        assert_eq!(
            pass(&mut block, &[(3, 0), (3, 2), (5, 4), (7, 1)]),
            [x(0.0), x(2.0), x(1.0), x(0.0)]
        );
    }
}
