//! Regular grid with linked cells (chapter section 7.3, SPEC section 3 item 3): cubic cells of
//! side >= eps, each holding the particles inside it; a query scans the 27 cells around the
//! point; a particle that changes cell is unlinked from one list and linked into another.
//!
//! Memory layout (all `u32`): `head` per cell (first particle of the cell, or [`NONE`]);
//! `next` and `prev` per particle (a doubly linked list, so that unlinking is O(1)); `cell`
//! per particle (its current cell). That is 12 bytes per particle plus 4 bytes per cell.
//!
//! The grid extent is fixed at the first [`update`](NeighbourSearch::update) (bounding box
//! padded by [`PAD_FRACTION`] and [`PAD_CELLS`]); points outside are clamped to the edge cells
//! (see [`grid`](super::grid)): never a miss. The grid is refitted only when the number of
//! particles changes.

use super::NeighbourSearch;
use super::grid::Grid;
use crate::particles::{Particles, PerParticle, Renumbering};
use crate::{Real, Vec3};

/// End-of-list marker.
pub const NONE: u32 = u32::MAX;

/// Padding of the fixed grid extent on each side, as a fraction of the initial bounding box:
/// room for a packing to spread or fall without piling into the clamped edge cells, at the
/// price of (mostly empty) cells.
pub const PAD_FRACTION: Real = 0.25;
/// Extra cells of padding on each side.
pub const PAD_CELLS: u32 = 2;

/// Cell budget of the fixed grids: at most this many cells per particle (plus 4096), beyond
/// which the cell side grows (a far outlier at the first update would otherwise blow the
/// grid up).
pub const MAX_CELLS_PER_PARTICLE: usize = 32;

/// Fits the fixed grid shared by [`LinkedCells`] and the neighbourhood grid, so both see the
/// same cells and return the same candidates.
pub(crate) fn fit_fixed_grid(positions: &[Vec3], eps: Real) -> Grid {
    Grid::fit(
        positions,
        eps,
        PAD_FRACTION,
        PAD_CELLS,
        MAX_CELLS_PER_PARTICLE * positions.len() + 4096,
    )
}

/// Linked-cell grid.
#[derive(Debug, Clone)]
pub struct LinkedCells {
    radius: Real,
    /// A grid imposed at construction instead of fitting one.
    given: Option<Grid>,
    grid: Option<Grid>,
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    cell: Vec<u32>,
    cell_changes: u64,
}

impl LinkedCells {
    /// Linked cells for search radius `radius`, m. Nothing is allocated before the first
    /// update.
    pub fn new(radius: Real) -> Self {
        LinkedCells {
            radius,
            given: None,
            grid: None,
            head: Vec::new(),
            next: Vec::new(),
            prev: Vec::new(),
            cell: Vec::new(),
            cell_changes: 0,
        }
    }

    /// LinkedCells on a given grid instead of one fitted at the first update (to share a grid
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

    /// Particles that changed cell since construction (incremental updates done).
    pub fn cell_changes(&self) -> u64 {
        self.cell_changes
    }

    /// The particles of cell `c`, in list order.
    pub fn members(&self, c: u32) -> Vec<u32> {
        let mut out = Vec::new();
        let mut i = self.head[c as usize];
        while i != NONE {
            out.push(i);
            i = self.next[i as usize];
        }
        out
    }

    fn link(&mut self, i: u32, c: u32) {
        let h = self.head[c as usize];
        self.next[i as usize] = h;
        self.prev[i as usize] = NONE;
        if h != NONE {
            self.prev[h as usize] = i;
        }
        self.head[c as usize] = i;
        self.cell[i as usize] = c;
    }

    fn unlink(&mut self, i: u32) {
        let (p, n) = (self.prev[i as usize], self.next[i as usize]);
        if p == NONE {
            self.head[self.cell[i as usize] as usize] = n;
        } else {
            self.next[p as usize] = n;
        }
        if n != NONE {
            self.prev[n as usize] = p;
        }
    }

    fn build(&mut self, positions: &[Vec3]) {
        let grid = self
            .given
            .unwrap_or_else(|| fit_fixed_grid(positions, self.radius));
        let n = positions.len();
        self.head = vec![NONE; grid.cells()];
        self.next = vec![NONE; n];
        self.prev = vec![NONE; n];
        self.cell = vec![0; n];
        // Linking in reverse leaves each cell's list in increasing particle order.
        for i in (0..n).rev() {
            self.link(i as u32, grid.cell_of(&positions[i]));
        }
        self.grid = Some(grid);
    }

    #[inline]
    fn scan(&self, grid: &Grid, c: [u32; 3], mut f: impl FnMut(u32)) {
        grid.for_each_neighbour(c, |cell| {
            let mut j = self.head[cell as usize];
            while j != NONE {
                f(j);
                j = self.next[j as usize];
            }
        });
    }
}

impl NeighbourSearch for LinkedCells {
    fn name(&self) -> &'static str {
        "linked-cells"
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
            let c = grid.cell_of(x);
            if c != self.cell[i] {
                self.unlink(i as u32);
                self.link(i as u32, c);
                self.cell_changes += 1;
            }
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        if let Some(grid) = &self.grid {
            self.scan(grid, grid.coords(x), |j| out.push(j));
        }
    }

    fn candidate_pairs(&self, _positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        out.clear();
        let Some(grid) = &self.grid else { return };
        for i in 0..self.cell.len() as u32 {
            let c = grid.coords_of(self.cell[i as usize]);
            self.scan(grid, c, |j| {
                if j > i {
                    out.push((i, j));
                }
            });
        }
    }
}

/// Keeps no per-particle state that must follow a renumbering or cross a checkpoint:
/// the next [`update`](NeighbourSearch::update) builds from the positions it is given
/// (see [`crate::neighbour`]).
impl PerParticle for LinkedCells {
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn heap_bytes(&self) -> usize {
        (self.head.capacity() + self.next.capacity() + self.prev.capacity() + self.cell.capacity())
            * std::mem::size_of::<u32>()
    }
}
