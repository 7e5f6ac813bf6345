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
//! per cell, described by three `u32` per cell: `start`, `len`, `cap`. Each particle occupies
//! 27 entries (fewer at the grid's edges) plus its own cell index, `cell: Vec<u32>`. There is
//! no heap block per cell.
//!
//! - A block is sized at build time to its count plus [`slack`] (1/8 + 2 entries), so most
//!   insertions land in place; an insertion into a full block moves the block to the end of the
//!   arena with 1/4 + 4 more room, leaving its old place as garbage.
//! - When the garbage exceeds 1/4 of the arena, the blocks are compacted in place, in the
//!   order of their starts (every block moves left, so no scratch arena is needed), each
//!   trimmed back to its length plus slack. That reorganises memory only; no list changes.
//! - The arena grows by `reserve_exact` of 1/8 of its length, not by doubling, so its
//!   capacity stays close to its length.
//!
//! So the heap is about 27 x 4 x (1 + 1/8 + garbage <= 1/4) bytes per particle, plus 4 bytes
//! per particle and 12 bytes per cell; [`heap_bytes`](NeighbourSearch::heap_bytes) reports the
//! exact capacities.
//!
//! # Extent
//!
//! The grid is the one [`LinkedCells`](super::LinkedCells) fits (same cells, hence the same
//! candidates and false neighbours): fixed at the first update, points outside clamped to the
//! edge cells, never a miss (see [`grid`](super::grid)). It is refitted (a rebuild) only when
//! the number of particles changes.

use super::NeighbourSearch;
use super::grid::Grid;
use super::linked_cells::fit_fixed_grid;
use crate::{Real, Vec3};

/// Free room given to a block holding `len` entries when it is laid out.
#[inline]
pub fn slack(len: u32) -> u32 {
    len / 8 + 2
}

/// Neighbourhood-list grid.
#[derive(Debug, Clone)]
pub struct NeighbourhoodGrid {
    radius: Real,
    /// A grid imposed at construction instead of fitting one.
    given: Option<Grid>,
    grid: Option<Grid>,
    /// Per cell: first entry of its block in `entries`.
    start: Vec<u32>,
    /// Per cell: entries in use.
    len: Vec<u32>,
    /// Per cell: entries reserved.
    cap: Vec<u32>,
    /// The arena of all lists.
    entries: Vec<u32>,
    /// Per particle: its cell.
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
            start: Vec::new(),
            len: Vec::new(),
            cap: Vec::new(),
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

    /// The list L_c of cell `c`: every particle in `c` or one of its neighbours, in no
    /// particular order. Inspection for tests and diagnostics.
    pub fn list(&self, c: u32) -> &[u32] {
        let s = self.start[c as usize] as usize;
        &self.entries[s..s + self.len[c as usize] as usize]
    }

    /// The cell particle `i` was in at the last update.
    pub fn cell_of_particle(&self, i: u32) -> u32 {
        self.cell[i as usize]
    }

    /// Sum of all list lengths: 27 per particle whose cell is off the grid's edges, 18 or 12
    /// or 8 at a face, edge or corner.
    pub fn total_entries(&self) -> usize {
        self.len.iter().map(|&l| l as usize).sum()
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
        let cells = grid.cells();
        self.cell = positions.iter().map(|x| grid.cell_of(x)).collect();
        self.len = vec![0; cells];
        for &c in &self.cell {
            grid.for_each_neighbour(grid.coords_of(c), |n| self.len[n as usize] += 1);
        }
        self.cap = self
            .len
            .iter()
            .map(|&l| if l == 0 { 0 } else { l + slack(l) })
            .collect();
        self.start = Vec::with_capacity(cells);
        let mut total = 0u32;
        for &cap in &self.cap {
            self.start.push(total);
            total += cap;
        }
        self.entries = Vec::new();
        self.entries.reserve_exact(total as usize);
        self.entries.resize(total as usize, 0);
        self.len.iter_mut().for_each(|l| *l = 0);
        for i in 0..self.cell.len() {
            let c = grid.coords_of(self.cell[i]);
            grid.for_each_neighbour(c, |n| {
                let n = n as usize;
                self.entries[(self.start[n] + self.len[n]) as usize] = i as u32;
                self.len[n] += 1;
            });
        }
        self.garbage = 0;
        self.grid = Some(grid);
        self.builds += 1;
    }

    fn remove(&mut self, c: u32, i: u32) {
        let c = c as usize;
        let s = self.start[c] as usize;
        let l = self.len[c] as usize;
        let block = &mut self.entries[s..s + l];
        let at = block.iter().position(|&e| e == i);
        debug_assert!(at.is_some(), "particle {i} missing from list {c}");
        if let Some(at) = at {
            block[at] = block[l - 1];
            self.len[c] -= 1;
        }
    }

    fn insert(&mut self, c: u32, i: u32) {
        let c = c as usize;
        if self.len[c] == self.cap[c] {
            self.relocate(c);
        }
        self.entries[(self.start[c] + self.len[c]) as usize] = i;
        self.len[c] += 1;
    }

    /// Moves the full block of cell `c` to the end of the arena with more room.
    fn relocate(&mut self, c: usize) {
        let (s, l, cap) = (
            self.start[c] as usize,
            self.len[c] as usize,
            self.cap[c] as usize,
        );
        let new_cap = cap + cap / 4 + 4;
        let end = self.entries.len();
        if end + new_cap > self.entries.capacity() {
            self.entries.reserve_exact(new_cap.max(end / 8));
        }
        self.entries.extend_from_within(s..s + l);
        self.entries.resize(end + new_cap, 0);
        self.garbage += cap;
        self.start[c] = u32::try_from(end).expect("arena index fits in u32");
        self.cap[c] = new_cap as u32;
    }

    /// Packs the blocks to the left of the arena, trimming each to its length plus slack.
    fn compact(&mut self) {
        let mut order: Vec<u32> = (0..self.cap.len() as u32)
            .filter(|&c| self.cap[c as usize] > 0)
            .collect();
        order.sort_unstable_by_key(|&c| self.start[c as usize]);
        let mut at = 0usize;
        for c in order {
            let c = c as usize;
            let (s, l) = (self.start[c] as usize, self.len[c]);
            let cap = if l == 0 {
                0
            } else {
                self.cap[c].min(l + slack(l))
            };
            self.entries.copy_within(s..s + l as usize, at);
            self.start[c] = at as u32;
            self.cap[c] = cap;
            at += cap as usize;
        }
        self.entries.truncate(at);
        self.entries.shrink_to(at + at / 8);
        self.garbage = 0;
        self.compactions += 1;
    }

    /// Moves particle `i` from cell `a` to cell `b` (any distance apart).
    fn move_particle(&mut self, grid: &Grid, i: u32, a: u32, b: u32) {
        let (ca, cb) = (grid.coords_of(a), grid.coords_of(b));
        // At most 27 cells each way; fixed arrays keep the move allocation-free.
        let (mut leave, mut n_leave) = ([0u32; 27], 0);
        let (mut enter, mut n_enter) = ([0u32; 27], 0);
        for_each_neighbour_coords(grid, ca, |c| {
            if !Grid::adjacent(c, cb) {
                leave[n_leave] = grid.index(c);
                n_leave += 1;
            }
        });
        for_each_neighbour_coords(grid, cb, |c| {
            if !Grid::adjacent(c, ca) {
                enter[n_enter] = grid.index(c);
                n_enter += 1;
            }
        });
        for &c in &leave[..n_leave] {
            self.remove(c, i);
        }
        for &c in &enter[..n_enter] {
            self.insert(c, i);
        }
        self.cell[i as usize] = b;
        self.moves += 1;
    }
}

/// Calls `f` with the coordinates of every cell of the clipped 3x3x3 neighbourhood of `c`.
#[inline]
fn for_each_neighbour_coords(grid: &Grid, c: [u32; 3], mut f: impl FnMut([u32; 3])) {
    let s = grid.span(c);
    for z in s[2].0..=s[2].1 {
        for y in s[1].0..=s[1].1 {
            for x in s[0].0..=s[0].1 {
                f([x, y, z]);
            }
        }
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
            let b = grid.cell_of(x);
            let a = self.cell[i];
            if a != b {
                self.move_particle(&grid, i as u32, a, b);
            }
        }
        if self.garbage > self.entries.len() / 4 {
            self.compact();
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        if let Some(grid) = &self.grid {
            out.extend_from_slice(self.list(grid.cell_of(x)));
        }
    }

    fn candidate_pairs(&self, _positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        out.clear();
        for (i, &c) in self.cell.iter().enumerate() {
            let i = i as u32;
            out.extend(self.list(c).iter().filter(|&&j| j > i).map(|&j| (i, j)));
        }
    }

    fn heap_bytes(&self) -> usize {
        (self.start.capacity()
            + self.len.capacity()
            + self.cap.capacity()
            + self.entries.capacity()
            + self.cell.capacity())
            * std::mem::size_of::<u32>()
    }
}
