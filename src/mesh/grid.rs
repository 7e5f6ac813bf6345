//! A uniform grid of cells over a mesh's bounding box, each cell listing the triangles whose
//! bounding box overlaps it: a sphere's query visits only the cells its own box overlaps.

use crate::{Real, Vec3};

/// At most this many cells (2^22, about 4.2 million, 16 MiB of offsets): a finer cell size is
/// grown until the grid fits, so a tiny requested cell cannot exhaust memory.
pub const MAX_CELLS: usize = 1 << 22;

/// At most this many (cell, triangle) entries beyond 8 per triangle: triangles much larger than
/// the cells would otherwise be listed in millions of cells each. The cell size is grown until
/// the entries fit. 8 per triangle is what a cell as large as the mesh needs at most.
const MAX_EXTRA_ENTRIES: usize = 1 << 25;

/// The grid: cell `(i, j, k)` covers `origin + cell * [i, i+1) x [j, j+1) x [k, k+1)`; the
/// last cell of an axis also takes everything beyond it (clamped), so every point of the
/// mesh's box is in exactly one cell.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    origin: Vec3,
    cell: Real,
    dims: [usize; 3],
    /// `items[start[c]..start[c + 1]]` are the triangles of cell `c`, ascending.
    start: Vec<u32>,
    items: Vec<u32>,
    /// The cell range (inclusive) of each triangle's bounding box.
    ranges: Vec<[[u32; 3]; 2]>,
}

impl Grid {
    /// Bins the triangles' boxes (`boxes[t] = [min, max]`) within the mesh box `[lo, hi]`,
    /// with cells of side `cell` or, if that gives more than [`MAX_CELLS`] cells or too many
    /// entries, the smallest larger side that does not. `cell` must be finite and > 0.
    pub(crate) fn new(lo: &Vec3, hi: &Vec3, boxes: &[[Vec3; 2]], cell: Real) -> Grid {
        let extent = hi - lo;
        let largest = extent.max();
        let max_entries = MAX_EXTRA_ENTRIES + 8 * boxes.len();
        let mut cell = cell;
        if largest > 0.0 {
            // Beyond the mesh's size every cell size gives the same one to eight cells.
            cell = cell.min(largest);
        }
        loop {
            let dims_f = extent.map(|e| (e / cell).floor() + 1.0);
            let cells = dims_f.x * dims_f.y * dims_f.z;
            if cells > MAX_CELLS as Real {
                cell = (cell * (cells / MAX_CELLS as Real).cbrt().max(1.01)).min(largest);
                continue;
            }
            let dims = [dims_f.x as usize, dims_f.y as usize, dims_f.z as usize];
            let mut grid = Grid {
                origin: *lo,
                cell,
                dims,
                start: Vec::new(),
                items: Vec::new(),
                ranges: Vec::with_capacity(boxes.len()),
            };
            let mut entries = 0usize;
            for b in boxes {
                let range = [grid.cell_of(&b[0]), grid.cell_of(&b[1])];
                entries += (0..3)
                    .map(|k| (range[1][k] - range[0][k]) as usize + 1)
                    .product::<usize>();
                grid.ranges.push(range);
            }
            if entries > max_entries {
                cell = (cell * 1.26).min(largest);
                continue;
            }
            grid.fill(entries);
            return grid;
        }
    }

    /// Counting sort of the triangles into their cells, each cell's list ascending.
    fn fill(&mut self, entries: usize) {
        let ncells = self.dims.iter().product::<usize>();
        let mut count = vec![0u32; ncells + 1];
        for range in &self.ranges {
            for_cells(range, |i, j, k| count[self.flat(i, j, k) + 1] += 1);
        }
        for c in 0..ncells {
            count[c + 1] += count[c];
        }
        let mut next = count.clone();
        let mut items = vec![0u32; entries];
        for (t, range) in self.ranges.iter().enumerate() {
            for_cells(range, |i, j, k| {
                let c = self.flat(i, j, k);
                items[next[c] as usize] = t as u32;
                next[c] += 1;
            });
        }
        self.start = count;
        self.items = items;
    }

    fn flat(&self, i: u32, j: u32, k: u32) -> usize {
        (k as usize * self.dims[1] + j as usize) * self.dims[0] + i as usize
    }

    /// The cell holding `x`, clamped to the grid (NaN goes to cell 0).
    fn cell_of(&self, x: &Vec3) -> [u32; 3] {
        let mut out = [0u32; 3];
        for k in 0..3 {
            let f = ((x[k] - self.origin[k]) / self.cell).floor();
            // `as` saturates (and maps NaN to 0), so huge or negative values clamp.
            out[k] = (f as i64).clamp(0, self.dims[k] as i64 - 1) as u32;
        }
        out
    }

    /// The cell side actually used (at least the one requested).
    pub(crate) fn cell(&self) -> Real {
        self.cell
    }

    /// Cells along x, y, z.
    pub(crate) fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// Calls `visit` once for every triangle listed in a cell that the box `[lo, hi]`
    /// overlaps (clamped to the grid). A triangle listed in
    /// several of those cells is visited only in the first cell (lowest i, j, k) that its own
    /// range and the box's range share, so no scratch set is needed.
    pub(crate) fn for_each_candidate(&self, lo: &Vec3, hi: &Vec3, mut visit: impl FnMut(u32)) {
        let q = [self.cell_of(lo), self.cell_of(hi)];
        for_cells(&q, |i, j, k| {
            let c = self.flat(i, j, k);
            let cell = [i, j, k];
            for &t in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                let r = &self.ranges[t as usize];
                if (0..3).all(|a| cell[a] == r[0][a].max(q[0][a])) {
                    visit(t);
                }
            }
        });
    }
}

/// Calls `f(i, j, k)` for every cell of an inclusive range, x fastest.
fn for_cells(range: &[[u32; 3]; 2], mut f: impl FnMut(u32, u32, u32)) {
    for k in range[0][2]..=range[1][2] {
        for j in range[0][1]..=range[1][1] {
            for i in range[0][0]..=range[1][0] {
                f(i, j, k);
            }
        }
    }
}
