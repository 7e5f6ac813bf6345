//! The regular cubic grid shared by the cell-based structures: its extent, cell side and the
//! mapping from a point to its cell.
//!
//! **Clamping.** The extent is fixed when the grid is fitted (bounding box of the positions,
//! padded). A point outside it is mapped to the nearest edge cell: its integer cell coordinate
//! is clamped to `0..dims[k]` on each axis. Clamping is 1-Lipschitz, so two points whose cell
//! coordinates differ by at most one on an axis still do after clamping; since the cell side
//! exceeds the search radius eps, two points within eps always land in the same or adjacent
//! cells, inside the extent or not. Points outside therefore cost false neighbours (the edge
//! cells gather them), never a miss.
//!
//! **Rounding.** Cell coordinates are `floor((x - origin) / h)`, computed in floating point. The
//! cell side h is the requested minimum side enlarged by a relative margin larger than the
//! rounding error of that expression over the grid (see [`Grid::fit`]), so that two points less
//! than eps apart never get coordinates two apart. A point exactly on a face or corner goes to
//! the cell `floor` gives, the same way every time.
//!
//! **Periodic axes** ([`Grid::wrapped`]). Along an axis of a periodic box the grid tiles the
//! box exactly, with cells of side L / floor(L / h) (at least h), and the neighbours of the
//! last cell include the first: two centres within eps across the faces are in adjacent cells,
//! counted modulo the cells. Such an axis needs at least three cells, so that a cell's
//! neighbours on either side are different cells.

use crate::domain::Periodic;
use crate::{Real, Vec3};

/// Relative margin of a periodic axis's cell side over the minimum side, against the rounding
/// of the cell coordinates (far above it, far below anything the false neighbours notice).
const PERIODIC_MARGIN: Real = 1e-9;

/// A regular grid of cells, numbered x-fastest: cubes, except along a periodic axis, where the
/// side is stretched to tile the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Lower corner of cell (0, 0, 0), m.
    origin: Vec3,
    /// Cell side along each axis, m.
    side: Vec3,
    /// 1 / side, 1/m.
    inv_side: Vec3,
    /// Cells per axis, each >= 1.
    dims: [u32; 3],
    /// Per axis, whether the cells wrap around.
    periodic: [bool; 3],
}

impl Grid {
    /// Fits a grid over the finite entries of `positions`: bounding box, padded on each side by
    /// `pad_fraction` of its extent plus `pad_cells` cells; cell side at least `min_side` (and
    /// larger if that would make more than `max_cells` cells). Non-finite positions are ignored
    /// here and clamped like any outside point later.
    pub fn fit(
        positions: &[Vec3],
        min_side: Real,
        pad_fraction: Real,
        pad_cells: u32,
        max_cells: usize,
    ) -> Grid {
        let mut lo = Vec3::repeat(Real::INFINITY);
        let mut hi = Vec3::repeat(Real::NEG_INFINITY);
        for p in positions.iter().filter(|p| p.iter().all(|c| c.is_finite())) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if lo.x > hi.x {
            lo = Vec3::zeros();
            hi = Vec3::zeros();
        }
        let extent = hi - lo;
        let mut side = min_side;
        let dims_for = |side: Real| -> [Real; 3] {
            let mut d = [1.0; 3];
            for k in 0..3 {
                let padded = extent[k] * (1.0 + 2.0 * pad_fraction);
                d[k] = (padded / side).floor() + 1.0 + 2.0 * pad_cells as Real;
            }
            d
        };
        // Enlarge the side until the cell count is affordable (a far outlier would otherwise
        // make a huge, empty grid).
        let max_cells = max_cells.max(1) as Real;
        loop {
            let d = dims_for(side);
            if d[0] * d[1] * d[2] <= max_cells {
                break;
            }
            side *= 1.25;
        }
        let d = dims_for(side);
        // Relative rounding error of (x - origin) / h: a few ulps of the largest cell
        // coordinate and of the largest coordinate measured in cells; the margin exceeds it by
        // far, and 1e-9 on its own is invisible in the number of false neighbours.
        let reach = (lo.abs().max() + hi.abs().max() + extent.max()) / side + d[0] + d[1] + d[2];
        let margin = 1e-9 + 64.0 * Real::EPSILON * reach;
        let side = side * (1.0 + margin);
        let mut origin = Vec3::zeros();
        let mut dims = [1u32; 3];
        for k in 0..3 {
            dims[k] = d[k] as u32;
            // Centre the padded extent in the cells.
            let centre = 0.5 * (lo[k] + hi[k]);
            origin[k] = centre - 0.5 * dims[k] as Real * side;
        }
        Grid {
            origin,
            side: Vec3::repeat(side),
            inv_side: Vec3::repeat(1.0 / side),
            dims,
            periodic: [false; 3],
        }
    }

    /// This grid with every periodic axis of `periodic` tiled exactly: origin at the box's
    /// lower face, floor(L / h) cells of side L / floor(L / h) >= h, but at least three (of
    /// side L / 3, below an h the cell budget enlarged) as long as L / 3 is at least
    /// `min_side` with a rounding margin. `None` when L is shorter: see
    /// [`super::shortest_period`].
    pub fn wrapped(mut self, periodic: &Periodic, min_side: Real) -> Option<Grid> {
        for k in 0..3 {
            if periodic.axes[k] {
                let l = periodic.length[k];
                if l.is_nan() || l < 3.0 * min_side * (1.0 + PERIODIC_MARGIN) {
                    return None;
                }
                let cells = (l / self.side[k]).floor().max(3.0);
                if cells > u32::MAX as Real {
                    return None;
                }
                self.origin[k] = periodic.min[k];
                self.dims[k] = cells as u32;
                self.side[k] = l / cells;
                self.inv_side[k] = cells / l;
                self.periodic[k] = true;
            }
        }
        Some(self)
    }

    /// Lower corner of cell (0, 0, 0), m.
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// Smallest cell side h, m (at least the requested minimum side).
    pub fn side(&self) -> Real {
        self.side.min()
    }

    /// Cells per axis.
    pub fn dims(&self) -> [u32; 3] {
        self.dims
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.dims.iter().map(|&d| d as usize).product()
    }

    /// Integer cell coordinates of `x`, clamped into the grid (NaN goes to 0).
    #[inline]
    pub fn coords(&self, x: &Vec3) -> [u32; 3] {
        let mut c = [0u32; 3];
        for k in 0..3 {
            let f = ((x[k] - self.origin[k]) * self.inv_side[k]).floor();
            let top = (self.dims[k] - 1) as Real;
            c[k] = if f.is_nan() || f < 0.0 {
                0
            } else if f >= top {
                self.dims[k] - 1
            } else {
                f as u32
            };
        }
        c
    }

    /// Index of the cell at coordinates `c`.
    #[inline]
    pub fn index(&self, c: [u32; 3]) -> u32 {
        c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])
    }

    /// Coordinates of cell `index`.
    #[inline]
    pub fn coords_of(&self, index: u32) -> [u32; 3] {
        let (dx, dy) = (self.dims[0], self.dims[1]);
        [index % dx, (index / dx) % dy, index / (dx * dy)]
    }

    /// Index of the cell holding `x` (clamped).
    #[inline]
    pub fn cell_of(&self, x: &Vec3) -> u32 {
        self.index(self.coords(x))
    }

    /// Along axis `k`, the cells next to coordinate `c` and `c` itself as at most two
    /// inclusive ranges, in increasing order: clipped to the grid, or wrapped around along a
    /// periodic axis (the first cell's left neighbour is the last).
    #[inline]
    pub fn neighbour_ranges(&self, c: [u32; 3], k: usize) -> ([(u32, u32); 2], usize) {
        let (c, d) = (c[k], self.dims[k]);
        if !self.periodic[k] {
            ([(c.saturating_sub(1), (c + 1).min(d - 1)), (0, 0)], 1)
        } else if c == 0 {
            ([(0, 1), (d - 1, d - 1)], 2)
        } else if c == d - 1 {
            ([(0, 0), (d - 2, d - 1)], 2)
        } else {
            ([(c - 1, c + 1), (0, 0)], 1)
        }
    }

    /// Calls `f` with the coordinates of every cell of the 3x3x3 neighbourhood of `c` (fewer
    /// at the edges of a non-periodic axis), x-fastest.
    #[inline]
    pub fn for_each_neighbour_coords(&self, c: [u32; 3], mut f: impl FnMut([u32; 3])) {
        let (rx, nx) = self.neighbour_ranges(c, 0);
        let (ry, ny) = self.neighbour_ranges(c, 1);
        let (rz, nz) = self.neighbour_ranges(c, 2);
        for &(z0, z1) in &rz[..nz] {
            for z in z0..=z1 {
                for &(y0, y1) in &ry[..ny] {
                    for y in y0..=y1 {
                        for &(x0, x1) in &rx[..nx] {
                            for x in x0..=x1 {
                                f([x, y, z]);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Calls `f` on every cell of the 3x3x3 neighbourhood of `c` (fewer at the edges of a
    /// non-periodic axis).
    #[inline]
    pub fn for_each_neighbour(&self, c: [u32; 3], mut f: impl FnMut(u32)) {
        self.for_each_neighbour_coords(c, |c| f(self.index(c)));
    }

    /// True when cells `a` and `b` are the same or adjacent (Chebyshev distance <= 1, modulo
    /// the cells along a periodic axis).
    #[inline]
    pub fn adjacent(&self, a: [u32; 3], b: [u32; 3]) -> bool {
        (0..3).all(|k| {
            let gap = a[k].abs_diff(b[k]);
            gap <= 1 || (self.periodic[k] && gap == self.dims[k] - 1)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A periodic axis keeps three cells when the cell budget enlarged the side past L / 3
    /// (a dilute box), and is refused only below three minimum sides.
    #[test]
    fn a_periodic_axis_keeps_three_cells_under_a_small_cell_budget() {
        let periodic = Periodic {
            axes: [true, false, false],
            min: Vec3::zeros(),
            length: Vec3::new(1.0, 5.0, 5.0),
        };
        let corners = [Vec3::zeros(), Vec3::new(1.0, 5.0, 5.0)];
        // A budget of 8 cells makes the side larger than the box.
        let coarse = Grid::fit(&corners, 0.3, 0.0, 0, 8);
        assert!(coarse.side() > 1.0 / 3.0, "side {}", coarse.side());
        let wrapped = coarse.wrapped(&periodic, 0.3).unwrap();
        assert_eq!(wrapped.dims()[0], 3);
        assert!(
            wrapped.adjacent([0, 0, 0], [2, 0, 0]),
            "the first and last cells meet"
        );
        let fine = Grid::fit(&corners, 0.1, 0.0, 0, 1 << 20)
            .wrapped(&periodic, 0.1)
            .unwrap();
        assert_eq!(
            fine.dims()[0],
            9,
            "floor(1 / side) with the rounding margin"
        );
        assert!(
            coarse.wrapped(&periodic, 0.34).is_none(),
            "1 m is under 3 x 0.34 m"
        );
    }
}
