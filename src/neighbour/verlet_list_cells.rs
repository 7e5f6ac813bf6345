//! The cell-accelerated rebuild of the Verlet lists, `verlet-list-cells` (the variant SPEC
//! section 3 item 2 allows, named as such): at each rebuild the particles are counting-sorted
//! into a grid of cubic cells of side >= eps + skin fitted to their current bounding box, and
//! each particle's list is gathered from its 27 cells instead of from all particles. The grid
//! is kept until the next rebuild to answer point queries (points outside it are clamped to
//! its edge cells, see [`grid`](super::grid): never a miss).
//!
//! Memory: `cell_start: Vec<u32>` (cells + 1) and `sorted: Vec<u32>` (n), on top of the lists
//! of [`VerletList`](super::VerletList).

use super::grid::Grid;
use crate::domain::Periodic;
use crate::{Real, Vec3};

/// Cell budget of the rebuild grid: at most this many cells per particle (plus 64).
pub const MAX_CELLS_PER_PARTICLE: usize = 4;

/// Particles counting-sorted by cell.
#[derive(Debug, Clone, Default)]
pub struct CellBins {
    grid: Option<Grid>,
    /// Cell c holds `sorted[cell_start[c]..cell_start[c + 1]]`.
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl CellBins {
    /// Empty bins.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sorts `positions` into a fresh grid of side >= `side` over their bounding box, tiling
    /// the box exactly along the periodic axes of `periodic` (which [`super::by_name_in`] has
    /// checked are at least three cells long).
    pub fn build(&mut self, positions: &[Vec3], side: Real, periodic: &Periodic) {
        let fitted = Grid::fit(
            positions,
            side,
            0.0,
            0,
            MAX_CELLS_PER_PARTICLE * positions.len() + 64,
        );
        // by_name_in checked each periodic length against the rule `wrapped` applies.
        let grid = fitted
            .wrapped(periodic, side)
            .expect("a periodic axis of three cells");
        let cells = grid.cells();
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        for x in positions {
            self.cell_start[grid.cell_of(x) as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(positions.len(), 0);
        // Fill from the back so that each cell ends up in increasing particle order.
        for (i, x) in positions.iter().enumerate().rev() {
            let c = grid.cell_of(x) as usize + 1;
            self.cell_start[c] -= 1;
            self.sorted[self.cell_start[c] as usize] = i as u32;
        }
        // cell_start[c + 1] now points at cell c's first particle: shift back by one cell.
        self.cell_start.rotate_left(1);
        self.cell_start[cells] = positions.len() as u32;
        self.grid = Some(grid);
    }

    /// Calls `f` on every particle in the 27 cells around `x`.
    #[inline]
    pub fn for_each_near(&self, x: &Vec3, mut f: impl FnMut(u32)) {
        self.for_each_near_run(x, |run| run.iter().for_each(|&j| f(j)));
    }

    /// Calls `f` on the particles of the 27 cells around `x` as 9 runs, one per row of three
    /// cells along x: consecutive cells are consecutive in the sort, so a row is one slice.
    #[inline]
    pub fn for_each_near_run(&self, x: &Vec3, mut f: impl FnMut(&[u32])) {
        let Some(grid) = &self.grid else { return };
        let c = grid.coords(x);
        let (rx, nx) = grid.neighbour_ranges(c, 0);
        let (ry, ny) = grid.neighbour_ranges(c, 1);
        let (rz, nz) = grid.neighbour_ranges(c, 2);
        let [dx, dy, _] = grid.dims();
        for &(z0, z1) in &rz[..nz] {
            for z in z0..=z1 {
                for &(y0, y1) in &ry[..ny] {
                    for y in y0..=y1 {
                        let row = (dx * (y + dy * z)) as usize;
                        for &(x0, x1) in &rx[..nx] {
                            let start = self.cell_start[row + x0 as usize] as usize;
                            let end = self.cell_start[row + x1 as usize + 1] as usize;
                            f(&self.sorted[start..end]);
                        }
                    }
                }
            }
        }
    }

    /// Exact heap bytes.
    pub fn heap_bytes(&self) -> usize {
        (self.cell_start.capacity() + self.sorted.capacity()) * std::mem::size_of::<u32>()
    }
}
