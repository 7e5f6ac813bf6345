//! The neighbourhood grid's per-cell records, kept only where the grid holds lists.
//!
//! The sand fill's grid covers the whole domain, twice the column's height, while the
//! particles fill a fraction of it at any time: at 1e6 particles the grid has 8.9 cells a
//! particle, of which 3.5 hold a list. A record per cell would cost 107 bytes a particle. So the
//! cells are grouped in bricks of 4 x 4 x 4, and a brick's 64 records exist only once one of
//! its cells has been given a list (3.8 cells a particle at 1e6 before the fall); bricks whose
//! every list is gone are given back when the arena is compacted.
//!
//! Cells are addressed by a *key*, brick-major (brick number times 64 plus the cell's place in
//! its brick), computed from the cell's coordinates without a division.

use super::grid::Grid;

/// Cells per brick along each axis (a power of two: a cell's place in its brick is bits).
const BRICK: u32 = 4;
/// Cells per brick.
const BRICK_CELLS: usize = (BRICK * BRICK * BRICK) as usize;
/// No brick.
const NONE: u32 = u32::MAX;

/// A cell's block in the arena of lists.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Record {
    /// First entry.
    pub start: u32,
    /// Entries in use.
    pub len: u32,
    /// Entries reserved.
    pub cap: u32,
}

/// Records of the cells of a grid, in bricks allocated on first use.
#[derive(Debug, Clone, Default)]
pub struct CellTable {
    /// The grid's size in bricks.
    bricks_per_axis: [u32; 3],
    /// Per brick: where its records start in `records`, divided by 64, or [`NONE`].
    slot: Vec<u32>,
    /// 64 records per brick slot, the cells of a brick x-fastest.
    records: Vec<Record>,
    /// Per brick slot: its brick (to find the brick of a record).
    brick_of_slot: Vec<u32>,
    /// Slots given back, to be reused.
    free: Vec<u32>,
}

impl CellTable {
    /// An empty table for `grid`. Panics if its keys would not fit in 32 bits.
    pub fn new(grid: &Grid) -> Self {
        let bricks_per_axis = grid.dims().map(|d| d.div_ceil(BRICK));
        let bricks: u64 = bricks_per_axis.iter().map(|&b| u64::from(b)).product();
        assert!(
            bricks * BRICK_CELLS as u64 <= u64::from(u32::MAX),
            "grid of {:?} cells too large for 32-bit cell keys",
            grid.dims()
        );
        CellTable {
            bricks_per_axis,
            slot: vec![NONE; bricks as usize],
            ..CellTable::default()
        }
    }

    /// The key of the cell at coordinates `c`.
    #[inline]
    pub fn key(&self, c: [u32; 3]) -> u32 {
        let [bx, by, _] = self.bricks_per_axis;
        let brick = c[0] / BRICK + bx * (c[1] / BRICK + by * (c[2] / BRICK));
        let place = c[0] % BRICK + BRICK * (c[1] % BRICK + BRICK * (c[2] % BRICK));
        brick * BRICK_CELLS as u32 + place
    }

    /// The coordinates of the cell of `key`.
    pub fn coords(&self, key: u32) -> [u32; 3] {
        let [bx, by, _] = self.bricks_per_axis;
        let (brick, place) = (key / BRICK_CELLS as u32, key % BRICK_CELLS as u32);
        let b = [brick % bx, (brick / bx) % by, brick / (bx * by)];
        let p = [
            place % BRICK,
            (place / BRICK) % BRICK,
            place / (BRICK * BRICK),
        ];
        [0, 1, 2].map(|k| b[k] * BRICK + p[k])
    }

    /// The record of cell `key` (an empty one if its brick holds no record).
    #[inline]
    pub fn get(&self, key: u32) -> Record {
        match self.slot[(key / BRICK_CELLS as u32) as usize] {
            NONE => Record::default(),
            s => self.records[s as usize * BRICK_CELLS + (key as usize % BRICK_CELLS)],
        }
    }

    /// The record of cell `key`, its brick's records made if there are none.
    #[inline]
    pub fn get_mut(&mut self, key: u32) -> &mut Record {
        let brick = key / BRICK_CELLS as u32;
        let mut s = self.slot[brick as usize];
        if s == NONE {
            s = self.allocate(brick);
        }
        &mut self.records[s as usize * BRICK_CELLS + (key as usize % BRICK_CELLS)]
    }

    fn allocate(&mut self, brick: u32) -> u32 {
        let s = match self.free.pop() {
            Some(s) => {
                let at = s as usize * BRICK_CELLS;
                self.records[at..at + BRICK_CELLS].fill(Record::default());
                self.brick_of_slot[s as usize] = brick;
                s
            }
            None => {
                let s = u32::try_from(self.brick_of_slot.len()).expect("brick slots fit in u32");
                // Grown by an eighth, not doubled, as the arena of lists is.
                let len = self.records.len();
                if len + BRICK_CELLS > self.records.capacity() {
                    self.records.reserve_exact(BRICK_CELLS.max(len / 8));
                }
                self.records.resize(len + BRICK_CELLS, Record::default());
                self.brick_of_slot.push(brick);
                s
            }
        };
        self.slot[brick as usize] = s;
        s
    }

    /// Every record held, in slot order; those of free slots are empty (no entry reserved).
    pub fn records(&self) -> &[Record] {
        &self.records
    }

    /// The same, to lay out or move blocks.
    pub fn records_mut(&mut self) -> &mut [Record] {
        &mut self.records
    }

    /// Gives back the bricks none of whose cells reserves an entry.
    pub fn release_empty_bricks(&mut self) {
        for (s, records) in self.records.chunks(BRICK_CELLS).enumerate() {
            let brick = self.brick_of_slot[s];
            if brick != NONE && records.iter().all(|r| r.cap == 0) {
                self.slot[brick as usize] = NONE;
                self.brick_of_slot[s] = NONE;
                self.free.push(s as u32);
            }
        }
    }

    /// Bricks holding records.
    pub fn bricks_in_use(&self) -> usize {
        self.brick_of_slot.len() - self.free.len()
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.records.capacity() * std::mem::size_of::<Record>()
            + (self.slot.capacity() + self.brick_of_slot.capacity() + self.free.capacity())
                * std::mem::size_of::<u32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;

    #[test]
    fn keys_are_one_to_one_and_records_appear_on_first_use() {
        // Dimensions that are not multiples of the brick.
        let grid = Grid::fit(
            &[Vec3::zeros(), Vec3::new(5.0, 2.2, 9.1)],
            1.0,
            0.0,
            0,
            1 << 20,
        );
        let mut table = CellTable::new(&grid);
        let d = grid.dims();
        let mut seen = std::collections::HashSet::new();
        for z in 0..d[2] {
            for y in 0..d[1] {
                for x in 0..d[0] {
                    let key = table.key([x, y, z]);
                    assert_eq!(table.coords(key), [x, y, z]);
                    assert!(seen.insert(key), "key {key} twice");
                }
            }
        }
        let key = table.key([d[0] - 1, 1, d[2] - 1]);
        assert_eq!(table.get(key), Record::default());
        assert_eq!(table.bricks_in_use(), 0);
        table.get_mut(key).len = 3;
        assert_eq!(table.get(key).len, 3);
        assert_eq!(table.get(table.key([0, 0, 0])).len, 0);
        assert_eq!(table.bricks_in_use(), 1);
        // A brick reserving nothing is given back, and its slot reused empty.
        table.release_empty_bricks();
        assert_eq!(table.bricks_in_use(), 0);
        assert_eq!(table.get(key), Record::default());
        table.get_mut(table.key([0, 0, 0])).cap = 1;
        assert_eq!(table.records().len(), BRICK_CELLS);
        assert_eq!(table.get(key), Record::default());
    }
}
