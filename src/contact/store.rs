//! Per-contact state: the tangential spring of every touching pair and sphere-wall contact.
//!
//! Pair contacts are kept sorted by (i, j), the canonical order. Each force pass joins the new
//! touching pairs with the old ones to find their springs, so that the history found for a
//! pair, and the order in which forces are summed into each particle, do not depend on which
//! neighbour-search structure produced the candidates: the physics is bitwise independent of
//! the search, and of the number of threads (every parallel loop writes disjoint slots, and
//! every sum runs in the canonical order).

use crate::Vec3;
use crate::particles::{Carried, Keyed, Particles, PerParticle, Renumbering};
use rayon::prelude::*;

/// Pairs per parallel task of the spring join (a few microseconds: see [`crate::parallel`]).
const JOIN_CHUNK: usize = 2048;

/// Pairs per parallel task of a copy.
const COPY_CHUNK: usize = 8192;

/// Particles per block of the wall springs: the blocks of the force pass's per-particle loop
/// ([`crate::forces`]), which walks one block's springs per task.
pub(crate) const PARTICLE_BLOCK: usize = 256;

/// The contact histories, pairs and walls.
#[derive(Debug, Clone, Default)]
pub struct ContactStore {
    /// Particle pairs and their springs.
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
}

/// The springs of the last pass: pairs, then walls, as a checkpoint carries them.
impl PerParticle for ContactStore {
    /// The springs of removed particles are dropped, the others renumbered (the survivors
    /// keep their order, so the pairs stay sorted); wall springs are laid out again in
    /// blocks of `PARTICLE_BLOCK` particles.
    fn renumber(&mut self, _p: &Particles, change: &Renumbering) {
        let new = change.new_index();
        let map = |((i, j), s): Keyed| -> Option<Keyed> {
            Some(((new[i as usize]?, new[j as usize]?), s))
        };
        let pairs: Vec<_> = self.pairs.springs().into_iter().filter_map(map).collect();
        self.pairs.restore(&pairs);
        let walls: Vec<_> = (self.walls.springs().into_iter())
            .filter_map(|((i, w), s)| Some(((new[i as usize]?, w), s)))
            .collect();
        self.walls.restore(&walls, change.after, PARTICLE_BLOCK);
    }

    fn heap_bytes(&self) -> usize {
        self.pairs.heap_bytes() + self.walls.heap_bytes()
    }

    fn carried(&self) -> Carried<'_> {
        Carried {
            columns: Vec::new(),
            keyed: vec![self.pairs.springs().into(), self.walls.springs().into()],
        }
    }

    /// The springs are taken as given (sorted, naming particles and walls of the set-up):
    /// the caller checks them against what it knows of the walls.
    fn restore_carried(&mut self, p: &Particles, carried: &Carried<'_>) -> Result<(), String> {
        match &carried.keyed[..] {
            [pairs, walls] if carried.columns.is_empty() => {
                self.pairs.restore(pairs);
                self.walls.restore(walls, p.len(), PARTICLE_BLOCK);
                Ok(())
            }
            _ => Err("its contact springs are not pairs and walls".into()),
        }
    }
}

/// The particle pairs in contact and their springs.
#[derive(Debug, Clone, Default)]
pub struct PairContacts {
    /// Touching pairs of the last pass, sorted.
    keys: Vec<(u32, u32)>,
    /// Their springs (accumulated tangential displacement), m; during a pass, the springs the
    /// pass writes, aligned with its touching pairs.
    pub(crate) shear: Vec<Vec3>,
    /// The springs the pass under way starts from (the last pass's, or zero for a new
    /// contact), aligned with its touching pairs; read only during the pass, so that a pair
    /// may be evaluated twice (see [`crate::forces`]) from the same spring.
    pub(crate) found: Vec<Vec3>,
    /// Per part of the last pass's pair sums, how many pairs of earlier parts it evaluated
    /// again: what [`crate::forces`] balances the next cut by (it moves no result).
    pub(crate) borrowed: Vec<usize>,
}

impl PairContacts {
    /// Starts a pass over `touching` (sorted, i < j): each pair's spring from the last pass,
    /// or zero for a new contact, into `found`; `shear` gets a slot per pair.
    pub fn begin_pass(&mut self, touching: &[(u32, u32)]) {
        self.found.resize(touching.len(), Vec3::zeros());
        let (old_keys, old_shear) = (&self.keys, &self.shear);
        touching
            .par_chunks(JOIN_CHUNK)
            .zip(self.found.par_chunks_mut(JOIN_CHUNK))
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
        self.shear.resize(touching.len(), Vec3::zeros());
    }

    /// Ends the pass: the touching pairs and the springs written in `shear` become the
    /// history; pairs not touching any more lose theirs.
    pub fn end_pass(&mut self, touching: &[(u32, u32)]) {
        self.keys.clear();
        self.keys
            .par_extend(touching.par_iter().copied().with_max_len(COPY_CHUNK));
    }

    /// The touching pairs of the last pass and their springs, for a snapshot.
    pub(crate) fn springs(&self) -> Vec<Keyed> {
        let shear = &self.shear[..self.keys.len()];
        self.keys
            .iter()
            .zip(shear)
            .map(|(k, s)| (*k, (*s).into()))
            .collect()
    }

    /// Sets the history to `springs` (sorted pairs and their springs), as after a pass.
    pub(crate) fn restore(&mut self, springs: &[Keyed]) {
        self.keys = springs.iter().map(|(k, _)| *k).collect();
        self.shear = springs.iter().map(|(_, s)| Vec3::from(*s)).collect();
    }

    fn heap_bytes(&self) -> usize {
        let v3 = std::mem::size_of::<Vec3>();
        self.keys.capacity() * 8 + (self.shear.capacity() + self.found.capacity()) * v3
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

    /// The (particle, wall) contacts of the last pass and their springs, sorted, for a
    /// snapshot.
    pub(crate) fn springs(&self) -> Vec<Keyed> {
        let all = self.blocks.iter().flat_map(|b| &b.last);
        all.map(|s| ((s.particle, s.wall), s.shear.into()))
            .collect()
    }

    /// Sets the history to `springs` (sorted by particle, then wall) for `particles`
    /// particles in blocks of `block`, as after a pass.
    pub(crate) fn restore(&mut self, springs: &[Keyed], particles: usize, block: usize) {
        self.blocks = vec![WallBlock::default(); particles.div_ceil(block)];
        for &((particle, wall), shear) in springs {
            self.blocks[particle as usize / block]
                .last
                .push(WallSpring {
                    particle,
                    wall,
                    shear: shear.into(),
                });
        }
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
