//! Per-contact state: the tangential spring of every touching pair and sphere-wall contact.
//!
//! Pair contacts are kept sorted by (i, j). Each force evaluation walks the new contacts in that
//! canonical order and merges them with the old ones, so that the history found for a pair,
//! and the order in which forces are summed, do not depend on which neighbour-search structure
//! produced the candidates: the physics is bitwise independent of the search.

use crate::Vec3;

/// A touching pair and its tangential spring, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairContact {
    /// Lower particle id.
    pub i: u32,
    /// Higher particle id.
    pub j: u32,
    /// Tangential spring (accumulated tangential displacement), m.
    pub shear: Vec3,
}

/// The contact histories, pairs and walls.
#[derive(Debug, Clone, Default)]
pub struct ContactStore {
    pairs: Vec<PairContact>,
    next: Vec<PairContact>,
    cursor: usize,
    walls: usize,
    wall_shear: Vec<Vec3>,
    wall_touching: Vec<bool>,
}

impl ContactStore {
    /// A store for `particles` spheres and `walls` walls, with no contact yet.
    pub fn new(particles: usize, walls: usize) -> Self {
        ContactStore {
            walls,
            wall_shear: vec![Vec3::zeros(); particles * walls],
            wall_touching: vec![false; particles * walls],
            ..Default::default()
        }
    }

    /// Starts a pass over the pair contacts; they must then be visited in increasing (i, j).
    pub fn begin_pairs(&mut self) {
        self.next.clear();
        self.cursor = 0;
    }

    /// The spring of pair (i, j), i < j, from the last pass, or zero for a new contact.
    #[inline]
    pub fn pair_shear(&mut self, i: u32, j: u32) -> Vec3 {
        let key = (i, j);
        while let Some(old) = self.pairs.get(self.cursor) {
            match (old.i, old.j).cmp(&key) {
                std::cmp::Ordering::Less => self.cursor += 1,
                std::cmp::Ordering::Equal => return old.shear,
                std::cmp::Ordering::Greater => break,
            }
        }
        Vec3::zeros()
    }

    /// Records pair (i, j) as touching with its updated spring.
    #[inline]
    pub fn keep_pair(&mut self, i: u32, j: u32, shear: Vec3) {
        debug_assert!(
            self.next.last().is_none_or(|c| (c.i, c.j) < (i, j)),
            "pairs out of canonical order"
        );
        self.next.push(PairContact { i, j, shear });
    }

    /// Ends the pass: pairs not kept have separated and lose their history.
    pub fn end_pairs(&mut self) {
        std::mem::swap(&mut self.pairs, &mut self.next);
    }

    /// The touching pairs of the last pass, sorted by (i, j).
    pub fn pairs(&self) -> &[PairContact] {
        &self.pairs
    }

    /// The spring of the contact of `particle` with `wall`; `touching` false resets it.
    #[inline]
    pub fn wall_shear(&mut self, particle: usize, wall: usize, touching: bool) -> &mut Vec3 {
        let k = particle * self.walls + wall;
        // Written only on a change: most particles touch no wall, step after step.
        if touching != self.wall_touching[k] {
            if !touching {
                self.wall_shear[k] = Vec3::zeros();
            }
            self.wall_touching[k] = touching;
        }
        &mut self.wall_shear[k]
    }

    /// Number of sphere-wall contacts of the last pass.
    pub fn wall_contacts(&self) -> usize {
        self.wall_touching.iter().filter(|&&t| t).count()
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        (self.pairs.capacity() + self.next.capacity()) * std::mem::size_of::<PairContact>()
            + self.wall_shear.capacity() * std::mem::size_of::<Vec3>()
            + self.wall_touching.capacity()
    }
}
