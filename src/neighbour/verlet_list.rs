//! Verlet lists (chapter section 7.2, SPEC section 3 item 2): per particle, the particles
//! within eps + skin at the last build; the lists stay valid while no particle has moved more
//! than skin / 2 since then, which [`update`](NeighbourSearch::update) checks every step. Once
//! one has, all lists are rebuilt: by brute force (`verlet-list`, as in the chapter) or with a
//! cell grid (`verlet-list-cells`, see [`verlet_list_cells`](super::verlet_list_cells)).
//!
//! Why skin / 2 suffices: if |x_i - x_j| < eps now and each moved at most skin / 2 since the
//! build, then |x_i0 - x_j0| < eps + skin, so j is in i's list (or i in j's).
//!
//! # Memory layout
//!
//! Half lists (j > i only, each pair once) in compressed sparse rows: `offsets: Vec<u32>`
//! (n + 1) and `neighbours: Vec<u32>` (with `owner: Vec<u32>`, the row of each entry, so that
//! the pairs are read out in parallel), plus the positions of the last build
//! (`reference: Vec<Vec3>`, needed for the displacement check and for point queries).
//!
//! # Point queries
//!
//! A Verlet list has no point structure. [`query_point`](NeighbourSearch::query_point)`(x)`
//! returns the particles j with |x - x_j0| < eps + d, where x_j0 is j's position at the last
//! build and d the largest displacement since (measured at the last update): every j with
//! |x - x_j| < eps satisfies it, so there is never a miss, for any x. The brute-force variant
//! tests all particles; the cell variant scans the 27 cells of its rebuild grid.

use super::NeighbourSearch;
use super::verlet_list_cells::CellBins;
use crate::{Real, Vec3};
use rayon::prelude::*;

/// Rows of the lists per parallel task of a build (a few microseconds: see [`crate::parallel`]).
const BUILD_ROWS: usize = 32;

/// Default skin as a fraction of the search radius eps: 1/4, i.e. half a particle radius for
/// monodisperse spheres (eps = 2 r).
///
/// Why: the list volume grows as (eps + skin)^3 (x 1.95 at eps / 4, x 3.4 at eps / 2) while
/// rebuilds become rarer only linearly in the skin. LIGGGHTS granular inputs commonly use a
/// skin of about r / 2 to r (`neighbor 0.0005 bin` for 1 mm grains, the LIGGGHTS rule of
/// thumb). In the sand fill (r = 1 mm, dt = 1e-5 s, grains reaching ~1 m/s) r / 2 gives a
/// rebuild every ~25 steps at the fastest, and none once the pile has settled.
pub const DEFAULT_SKIN_FRACTION: Real = 0.25;

/// Relative safety margin on the list and query radii against rounding in the distance tests.
const ROUND_MARGIN: Real = 1e-12;

/// Verlet lists with a brute-force or a cell-grid rebuild.
#[derive(Debug, Clone)]
pub struct VerletList {
    radius: Real,
    skin: Real,
    reference: Vec<Vec3>,
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
    /// The row (i) of every entry of `neighbours`: the pairs read out in parallel.
    owner: Vec<u32>,
    /// Largest displacement since the last build, at the last update, m.
    max_displacement: Real,
    builds: u64,
    /// The rebuild grid of the cell variant.
    bins: Option<CellBins>,
}

impl VerletList {
    /// Verlet lists rebuilt by brute force, for search radius `radius` and `skin` (m).
    pub fn new(radius: Real, skin: Real) -> Self {
        VerletList {
            radius,
            skin: skin.max(0.0),
            reference: Vec::new(),
            offsets: Vec::new(),
            neighbours: Vec::new(),
            owner: Vec::new(),
            max_displacement: 0.0,
            builds: 0,
            bins: None,
        }
    }

    /// Verlet lists rebuilt with a cell grid of side eps + skin.
    pub fn with_cells(radius: Real, skin: Real) -> Self {
        VerletList {
            bins: Some(CellBins::new()),
            ..Self::new(radius, skin)
        }
    }

    /// The skin, m.
    pub fn skin(&self) -> Real {
        self.skin
    }

    /// List builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Largest displacement since the last build, at the last update, m.
    pub fn max_displacement(&self) -> Real {
        self.max_displacement
    }

    /// Particle i's half list: the j > i within eps + skin at the last build.
    pub fn list(&self, i: u32) -> &[u32] {
        let i = i as usize;
        &self.neighbours[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// The list radius eps + skin, slightly enlarged against rounding.
    fn list_radius(&self) -> Real {
        (self.radius + self.skin) * (1.0 + ROUND_MARGIN)
    }

    fn build(&mut self, positions: &[Vec3]) {
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        let r = self.list_radius();
        let r2 = r * r;
        let within = |a: &Vec3, b: &Vec3| {
            let d = b - a;
            d.x.abs() < r && d.y.abs() < r && d.z.abs() < r && d.norm_squared() < r2
        };
        let n = positions.len();
        if let Some(bins) = &mut self.bins {
            bins.build(positions, r);
        }
        let bins = self.bins.as_ref();
        // Rows in parallel blocks, concatenated in row order: the lists of a serial build.
        let blocks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(BUILD_ROWS))
            .into_par_iter()
            .with_max_len(1)
            .map(|b| {
                let (mut list, mut ends) = (Vec::new(), Vec::new());
                for i in b * BUILD_ROWS..((b + 1) * BUILD_ROWS).min(n) {
                    let xi = positions[i];
                    match bins {
                        None => list.extend(
                            (i + 1..n)
                                .filter(|&j| within(&xi, &positions[j]))
                                .map(|j| j as u32),
                        ),
                        Some(bins) => {
                            let first = list.len();
                            bins.for_each_near(&xi, |j| {
                                if j as usize > i && within(&xi, &positions[j as usize]) {
                                    list.push(j);
                                }
                            });
                            // Bin order depends on the grid; sorted, the lists are brute
                            // force's.
                            list[first..].sort_unstable();
                        }
                    }
                    ends.push(list.len() as u32);
                }
                (list, ends)
            })
            .collect();
        self.offsets.clear();
        self.neighbours.clear();
        self.owner.clear();
        self.offsets.push(0);
        for (list, ends) in blocks {
            let base = self.neighbours.len() as u32;
            let row0 = self.offsets.len() as u32 - 1;
            let mut start = 0;
            for (k, &end) in ends.iter().enumerate() {
                self.offsets.push(base + end);
                self.owner
                    .extend(std::iter::repeat_n(row0 + k as u32, (end - start) as usize));
                start = end;
            }
            self.neighbours.extend_from_slice(&list);
        }
        self.max_displacement = 0.0;
        self.builds += 1;
    }
}

impl NeighbourSearch for VerletList {
    fn name(&self) -> &'static str {
        if self.bins.is_some() {
            "verlet-list-cells"
        } else {
            "verlet-list"
        }
    }

    fn radius(&self) -> Real {
        self.radius
    }

    fn update(&mut self, positions: &[Vec3]) {
        if self.builds == 0 || self.reference.len() != positions.len() {
            self.build(positions);
            return;
        }
        // A maximum: the same for any split, hence in parallel.
        let max2 = positions
            .par_chunks(BUILD_ROWS)
            .zip(self.reference.par_chunks(BUILD_ROWS))
            .with_max_len(128)
            .map(|(x, x0)| {
                x.iter()
                    .zip(x0)
                    .fold(0.0, |m: Real, (x, x0)| m.max((x - x0).norm_squared()))
            })
            .reduce(|| 0.0, Real::max);
        let max = max2.sqrt();
        // A non-finite position (NaN) also forces a rebuild.
        if max.is_nan() || max > 0.5 * self.skin {
            self.build(positions);
        } else {
            self.max_displacement = max;
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        let r = (self.radius + self.max_displacement) * (1.0 + ROUND_MARGIN);
        let r2 = r * r;
        let within = |j: u32| (self.reference[j as usize] - x).norm_squared() < r2;
        match &self.bins {
            None => out.extend((0..self.reference.len() as u32).filter(|&j| within(j))),
            Some(bins) => bins.for_each_near(x, |j| {
                if within(j) {
                    out.push(j);
                }
            }),
        }
    }

    fn candidate_pairs(&self, _positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        out.clear();
        out.par_extend(
            self.owner
                .par_iter()
                .zip(self.neighbours.par_iter())
                .map(|(&i, &j)| (i, j))
                .with_max_len(8192),
        );
    }

    fn heap_bytes(&self) -> usize {
        self.reference.capacity() * std::mem::size_of::<Vec3>()
            + (self.offsets.capacity() + self.neighbours.capacity() + self.owner.capacity())
                * std::mem::size_of::<u32>()
            + self.bins.as_ref().map_or(0, CellBins::heap_bytes)
    }
}
