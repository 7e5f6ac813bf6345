//! The chapter's proposed structure, the neighbourhood-list grid (section 7.4, SPEC section 3
//! item 4): a regular grid of cubic cells of side >= eps whose cell C keeps the list L_C of
//! every particle lying in C or in one of its 26 neighbours. A query at X in C reads L_C
//! alone. A particle moving from cell A to cell B is removed from the lists of
//! viz(A) \ viz(B) and inserted into those of viz(B) \ viz(A) (9 and 9 for a face move, 27 and
//! 27 for a jump of two cells or more), so the structure is updated incrementally and never
//! rebuilt in normal operation.
//!
//! # Memory layout
//!
//! All lists live in **one arena** `entries: Vec<u32>` of particle ids, one contiguous block
//! per cell, described by a [`Record`] of three `u32` (`start`, `len`, `cap`) kept only for
//! the cells that hold a list, in bricks of 64 cells ([`cell_table`](super::cell_table)).
//! Each particle occupies 27 entries (fewer at the grid's edges) plus the key of its cell,
//! `cell: Vec<u32>`. There is no heap block per cell.
//!
//! - A block is sized at build time to its count plus [`slack`] (1/8 of it, rounded down), so
//!   that most insertions into a long list land in place; an insertion into a full block moves
//!   the block to the end of the arena with 1/4 + 4 more room, leaving its old place as
//!   garbage. (A short list gets no slack: in the sand fill's sparse lattice the lists average
//!   7.6 entries, and 2 more entries of slack each were 28 bytes a particle; docs/kernels.md
//!   has what that costs in time.)
//! - When the garbage exceeds 1/4 of the arena, the blocks are compacted in place, in the
//!   order of their starts (every block moves left, so no scratch arena is needed), each
//!   trimmed back to its length plus slack. That reorganises memory only; no list changes.
//! - The arena grows by `reserve_exact` of 1/8 of its length, not by doubling, so its
//!   capacity stays close to its length.
//!
//! Each list is kept in increasing order of particle id (the build writes them so; a move
//! inserts and removes in place, shifting at most the list's length), so that the later
//! neighbours of particle i, the pairs (i, j > i) of the narrow phase, are the tail of the list
//! of its cell, read in place ([`ParticleLists`]).
//!
//! So the heap is about 27 x 4 x (1 + 1/8 + garbage <= 1/4) bytes per particle, plus 4 bytes
//! per particle, and 12 bytes per cell of the bricks in use;
//! [`heap_bytes`](PerParticle::heap_bytes) reports the exact capacities. (The sand fill's
//! lattice at 1e6 particles, before the fall: 171 bytes a particle, of which 108 the entries,
//! 11 their slack and 50 the records; with a record for every cell of the domain it was 256,
//! with 2 more entries of slack a list 200.)
//!
//! # Extent
//!
//! The grid is the one [`LinkedCells`](super::LinkedCells) fits (same cells, hence the same
//! candidates and false neighbours): fixed at the first update, points outside clamped to the
//! edge cells, never a miss (see [`grid`](super::grid)). It is refitted (a rebuild) only when
//! the number of particles changes.

use super::cell_table::{CellTable, Record};
use super::grid::Grid;
use super::linked_cells::fit_fixed_grid;
use super::{NeighbourSearch, ParticleLists};
use crate::particles::{Particles, PerParticle, Renumbering};
use crate::{Real, Vec3};

/// Free room given to a block holding `len` entries when it is laid out (at the build and at
/// a compaction): an eighth, rounded down, so a short list gets none.
#[inline]
pub fn slack(len: u32) -> u32 {
    len / 8
}

/// Neighbourhood-list grid.
#[derive(Debug, Clone)]
pub struct NeighbourhoodGrid {
    radius: Real,
    /// A grid imposed at construction instead of fitting one.
    given: Option<Grid>,
    grid: Option<Grid>,
    /// Per cell that holds a list: its block in `entries`.
    cells: CellTable,
    /// The arena of all lists.
    entries: Vec<u32>,
    /// Per particle: the key of its cell in `cells`.
    cell: Vec<u32>,
    /// Arena entries no block owns any more.
    garbage: usize,
    builds: u64,
    moves: u64,
    compactions: u64,
}

impl NeighbourhoodGrid {
    /// Neighbourhood grid for search radius `radius`, m. Nothing is allocated before the first
    /// update.
    pub fn new(radius: Real) -> Self {
        NeighbourhoodGrid {
            radius,
            given: None,
            grid: None,
            cells: CellTable::default(),
            entries: Vec::new(),
            cell: Vec::new(),
            garbage: 0,
            builds: 0,
            moves: 0,
            compactions: 0,
        }
    }

    /// NeighbourhoodGrid on a given grid instead of one fitted at the first update (to share a grid
    /// between structures, or to cover a known domain). Panics if the cell side is smaller
    /// than `radius`, which could miss neighbours.
    pub fn with_grid(radius: Real, grid: Grid) -> Self {
        assert!(
            grid.side() >= radius,
            "cell side {} m below the search radius {radius} m",
            grid.side()
        );
        Self {
            given: Some(grid),
            ..Self::new(radius)
        }
    }

    /// The grid, once fitted.
    pub fn grid(&self) -> Option<&Grid> {
        self.grid.as_ref()
    }

    /// The list L_c of the grid's cell `c`: every particle in `c` or one of its neighbours, in
    /// increasing order.
    pub fn list(&self, c: u32) -> &[u32] {
        match &self.grid {
            Some(grid) => self.list_at(self.cells.key(grid.coords_of(c))),
            None => &[],
        }
    }

    /// The list of the cell of key `key`.
    #[inline]
    fn list_at(&self, key: u32) -> &[u32] {
        let r = self.cells.get(key);
        &self.entries[r.start as usize..(r.start + r.len) as usize]
    }

    /// The grid's cell particle `i` was in at the last update.
    pub fn cell_of_particle(&self, i: u32) -> u32 {
        let grid = self.grid.as_ref().expect("a particle implies an update");
        grid.index(self.cells.coords(self.cell[i as usize]))
    }

    /// Sum of all list lengths: 27 per particle whose cell is off the grid's edges, 18 or 12
    /// or 8 at a face, edge or corner.
    pub fn total_entries(&self) -> usize {
        self.cells.records().iter().map(|r| r.len as usize).sum()
    }

    /// Bricks of 4 x 4 x 4 cells holding records (see [`cell_table`](super::cell_table)).
    pub fn bricks_in_use(&self) -> usize {
        self.cells.bricks_in_use()
    }

    /// Full builds so far: 1 in normal operation (more only if the particle count changed).
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Particle cell changes handled incrementally so far.
    pub fn moves(&self) -> u64 {
        self.moves
    }

    /// Arena compactions so far.
    pub fn compactions(&self) -> u64 {
        self.compactions
    }

    fn build(&mut self, positions: &[Vec3]) {
        let grid = self
            .given
            .unwrap_or_else(|| fit_fixed_grid(positions, self.radius));
        let mut cells = CellTable::new(&grid);
        self.cell = positions
            .iter()
            .map(|x| cells.key(grid.coords(x)))
            .collect();
        for &key in &self.cell {
            grid.for_each_neighbour_coords(cells.coords(key), |c| {
                cells.get_mut(cells.key(c)).len += 1
            });
        }
        // Blocks laid out in the grid's row-major order, the order of a lattice's particles,
        // so that a sweep over the particles reads the arena forwards (in brick order, a
        // 1e6 fill's narrow phase took twice as long). A block with no room starts at 0, so
        // that it stays a valid empty slice whatever the arena's length becomes.
        let mut total = 0u32;
        let d = grid.dims();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let key = cells.key([x, y, z]);
                    let len = cells.get(key).len;
                    if len > 0 {
                        let cap = len + slack(len);
                        *cells.get_mut(key) = Record {
                            start: total,
                            len: 0,
                            cap,
                        };
                        total += cap;
                    }
                }
            }
        }
        self.entries = Vec::new();
        self.entries.reserve_exact(total as usize);
        self.entries.resize(total as usize, 0);
        for (i, &key) in self.cell.iter().enumerate() {
            grid.for_each_neighbour_coords(cells.coords(key), |c| {
                let r = cells.get_mut(cells.key(c));
                self.entries[(r.start + r.len) as usize] = i as u32;
                r.len += 1;
            });
        }
        self.cells = cells;
        self.garbage = 0;
        self.grid = Some(grid);
        self.builds += 1;
    }

    fn remove(&mut self, key: u32, i: u32) {
        let r = self.cells.get_mut(key);
        let block = &mut self.entries[r.start as usize..(r.start + r.len) as usize];
        let at = block.binary_search(&i);
        debug_assert!(
            at.is_ok(),
            "particle {i} missing from the list of cell key {key}"
        );
        if let Ok(at) = at {
            block.copy_within(at + 1.., at);
            r.len -= 1;
        }
    }

    fn insert(&mut self, key: u32, i: u32) {
        let mut r = *self.cells.get_mut(key);
        if r.len == r.cap {
            r = self.relocate(r);
        }
        let block = &mut self.entries[r.start as usize..=(r.start + r.len) as usize];
        let at = block[..r.len as usize].partition_point(|&e| e < i);
        block.copy_within(at..r.len as usize, at + 1);
        block[at] = i;
        r.len += 1;
        *self.cells.get_mut(key) = r;
    }

    /// Moves the full block `r` to the end of the arena with more room; returns its new record.
    fn relocate(&mut self, r: Record) -> Record {
        let (s, l, cap) = (r.start as usize, r.len as usize, r.cap as usize);
        let new_cap = cap + cap / 4 + 4;
        let end = self.entries.len();
        if end + new_cap > self.entries.capacity() {
            self.entries.reserve_exact(new_cap.max(end / 8));
        }
        self.entries.extend_from_within(s..s + l);
        self.entries.resize(end + new_cap, 0);
        self.garbage += cap;
        Record {
            start: u32::try_from(end).expect("arena index fits in u32"),
            len: r.len,
            cap: new_cap as u32,
        }
    }

    /// Packs the blocks to the left of the arena, trimming each to its length plus slack, and
    /// gives back the bricks left with no block.
    fn compact(&mut self) {
        let records = self.cells.records_mut();
        let mut order: Vec<u32> = (0..records.len() as u32)
            .filter(|&k| records[k as usize].cap > 0)
            .collect();
        order.sort_unstable_by_key(|&k| records[k as usize].start);
        let mut at = 0u32;
        for k in order {
            let r = &mut records[k as usize];
            let cap = if r.len == 0 {
                0
            } else {
                r.cap.min(r.len + slack(r.len))
            };
            self.entries
                .copy_within(r.start as usize..(r.start + r.len) as usize, at as usize);
            r.start = if cap == 0 { 0 } else { at };
            r.cap = cap;
            at += cap;
        }
        let at = at as usize;
        self.entries.truncate(at);
        self.entries.shrink_to(at + at / 8);
        self.cells.release_empty_bricks();
        self.garbage = 0;
        self.compactions += 1;
    }

    /// Moves particle `i` from the cell of key `a` to the cell at coordinates `cb` (any
    /// distance apart).
    fn move_particle(&mut self, grid: &Grid, i: u32, a: u32, cb: [u32; 3]) {
        let ca = self.cells.coords(a);
        // At most 27 cells each way; fixed arrays keep the move allocation-free.
        let (mut leave, mut n_leave) = ([0u32; 27], 0);
        let (mut enter, mut n_enter) = ([0u32; 27], 0);
        grid.for_each_neighbour_coords(ca, |c| {
            if !grid.adjacent(c, cb) {
                leave[n_leave] = self.cells.key(c);
                n_leave += 1;
            }
        });
        grid.for_each_neighbour_coords(cb, |c| {
            if !grid.adjacent(c, ca) {
                enter[n_enter] = self.cells.key(c);
                n_enter += 1;
            }
        });
        for &c in &leave[..n_leave] {
            self.remove(c, i);
        }
        for &c in &enter[..n_enter] {
            self.insert(c, i);
        }
        self.cell[i as usize] = self.cells.key(cb);
        self.moves += 1;
    }
}

impl ParticleLists for NeighbourhoodGrid {
    fn particles(&self) -> usize {
        self.cell.len()
    }

    fn list_of(&self, i: u32) -> &[u32] {
        self.list_at(self.cell[i as usize])
    }
}

impl NeighbourSearch for NeighbourhoodGrid {
    fn name(&self) -> &'static str {
        "neighbourhood-grid"
    }

    fn radius(&self) -> Real {
        self.radius
    }

    fn update(&mut self, positions: &[Vec3]) {
        let Some(grid) = self.grid.filter(|_| self.cell.len() == positions.len()) else {
            self.build(positions);
            return;
        };
        for (i, x) in positions.iter().enumerate() {
            let cb = grid.coords(x);
            let a = self.cell[i];
            if a != self.cells.key(cb) {
                self.move_particle(&grid, i as u32, a, cb);
            }
        }
        if self.garbage > self.entries.len() / 4 {
            self.compact();
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        if let Some(grid) = &self.grid {
            out.extend_from_slice(self.list_at(self.cells.key(grid.coords(x))));
        }
    }

    fn candidate_pairs(&self, _positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        out.clear();
        for (i, &c) in self.cell.iter().enumerate() {
            let i = i as u32;
            out.extend(self.list_at(c).iter().filter(|&&j| j > i).map(|&j| (i, j)));
        }
    }

    fn particle_lists(&self) -> Option<&dyn ParticleLists> {
        Some(self)
    }
}

/// Keeps no per-particle state that must follow a renumbering or cross a checkpoint:
/// the next [`update`](NeighbourSearch::update) builds from the positions it is given
/// (see [`crate::neighbour`]).
impl PerParticle for NeighbourhoodGrid {
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn heap_bytes(&self) -> usize {
        self.cells.heap_bytes()
            + (self.entries.capacity() + self.cell.capacity()) * std::mem::size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The build packs the lists: an eighth of room at most, so that a set-up's memory (often
    /// the run's peak) is its entries and little more; the arena reserves no more than that.
    #[test]
    fn the_build_packs_the_lists() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let x: Vec<Vec3> = (0..2000)
            .map(|_| Vec3::from_fn(|_, _| rng.gen_range(0.0..3.0)))
            .collect();
        let mut g = NeighbourhoodGrid::new(0.1);
        g.update(&x);
        let used = g.total_entries();
        assert!(used > 20 * x.len(), "{used} entries: mostly inside cells");
        assert!(
            g.entries.len() <= used + used / 8,
            "{} entries laid out for {used}",
            g.entries.len()
        );
        assert_eq!(g.entries.capacity(), g.entries.len(), "reserved exactly");
    }
}
