//! Verlet lists (chapter section 7.2, SPEC section 3 item 2): per particle, the particles
//! within eps + skin at the last build; the lists stay valid while no particle has moved more
//! than the skin allows since then, which [`update`](NeighbourSearch::update) checks every
//! step. Once one has, all lists are rebuilt: by brute force (`verlet-list`, as in the chapter)
//! or with a cell grid (`verlet-list-cells`, see [`verlet_list_cells`](super::verlet_list_cells)).
//!
//! What the skin allows: if |x_i - x_j| < eps now, and d_i, d_j are the displacements since the
//! build, then |x_i0 - x_j0| <= |x_i - x_j| + |d_i - d_j| < eps + |d_i - d_j|, so j is in i's
//! list (or i in j's) while |d_i - d_j| <= skin for every pair. For any common vector c,
//! |d_i - d_j| <= |d_i - c| + |d_j - c|, so the lists stand while every |d - c| <= skin / 2:
//! the textbook rule is c = 0. Every step checks that against the list's current c (one pass,
//! a maximum); only when it fails does a second pass measure the box holding every d: if its
//! diagonal is within the skin (every |d_i - d_j| is at most the diagonal), c moves to the
//! box's centre and the lists stand; if not, and the textbook rule fails too, they are
//! rebuilt. Spheres falling together do not move relative to each other, so the lists of a
//! free fall stay valid however far it goes; one grain bouncing on a bed at rest may cross a
//! whole skin, not half. Point queries use c too (see below).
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
//! returns the particles j with |x - c - x_j0| < eps + d, where x_j0 is j's position at the
//! last build, c the list's common displacement and d the largest |d_j - c| (measured at the
//! last update): every j with |x - x_j| < eps satisfies it, so there is never a miss, for any
//! x. The brute-force variant tests all particles; the cell variant scans the 27 cells of its
//! rebuild grid.

use super::NeighbourSearch;
use super::verlet_list_cells::CellBins;
use crate::domain::Periodic;
use crate::particles::{Particles, PerParticle, Renumbering};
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
    /// Separations and displacements are measured to the nearest image along these axes (a
    /// centre wrapped through a face has moved by its short displacement, not by L).
    periodic: Periodic,
    reference: Vec<Vec3>,
    offsets: Vec<u32>,
    neighbours: Vec<u32>,
    /// The row (i) of every entry of `neighbours`: the pairs read out in parallel.
    owner: Vec<u32>,
    /// The common displacement c the particles' own are measured from (see the module), m.
    common: Vec3,
    /// Largest |d - c| at the last update (a bound on it, half the box's diagonal, when that
    /// update moved c), m.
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
            periodic: Periodic::NONE,
            reference: Vec::new(),
            offsets: Vec::new(),
            neighbours: Vec::new(),
            owner: Vec::new(),
            common: Vec3::zeros(),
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

    /// The same lists in a box periodic along the axes of `periodic`, each at least
    /// [`super::shortest_period`] long (what [`super::by_name_in`] checks).
    pub fn in_box(self, periodic: Periodic) -> Self {
        VerletList { periodic, ..self }
    }

    /// The separation `b - a`, to its nearest image.
    #[inline]
    fn separation(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        separation(&self.periodic, a, b)
    }

    /// The skin, m.
    pub fn skin(&self) -> Real {
        self.skin
    }

    /// List builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Largest displacement since the last build, relative to the common one, at the last
    /// update (or the bound on it, see the field), m.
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
        let periodic = self.periodic;
        let within = |a: &Vec3, b: &Vec3| {
            let d = separation(&periodic, a, b);
            d.x.abs() < r && d.y.abs() < r && d.z.abs() < r && d.norm_squared() < r2
        };
        let n = positions.len();
        if let Some(bins) = &mut self.bins {
            bins.build(positions, r, &self.periodic);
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
                            // Every particle of a run is written, the end advancing only for a
                            // neighbour: no branch to mispredict on the half that is not.
                            // (Needs no per-axis test first: a component's square never
                            // exceeds the rounded sum of the three.)
                            bins.for_each_near_run(&xi, |run| {
                                let mut end = list.len();
                                list.resize(end + run.len(), 0);
                                for &j in run {
                                    let near = separation(&periodic, &xi, &positions[j as usize])
                                        .norm_squared()
                                        < r2;
                                    list[end] = j;
                                    end += usize::from((j as usize > i) & near);
                                }
                                list.truncate(end);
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
        self.common = Vec3::zeros();
        self.max_displacement = 0.0;
        self.builds += 1;
    }
}

/// The separation `b - a`, to its nearest image along the axes of `periodic` (the test
/// first, so that without periodic axes the hot loops keep the plain difference).
#[inline]
fn separation(periodic: &Periodic, a: &Vec3, b: &Vec3) -> Vec3 {
    if periodic.any() {
        periodic.image(b - a)
    } else {
        b - a
    }
}

/// The box (component-wise extremes) holding the displacements d since the last build, and
/// the largest |d|^2.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Drift {
    lo: Vec3,
    hi: Vec3,
    largest: Real,
}

impl Drift {
    /// No displacement seen.
    const NONE: Drift = Drift {
        lo: Vec3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY),
        hi: Vec3::new(Real::NEG_INFINITY, Real::NEG_INFINITY, Real::NEG_INFINITY),
        largest: 0.0,
    };

    fn with(self, d: Vec3) -> Drift {
        Drift {
            lo: self.lo.inf(&d),
            hi: self.hi.sup(&d),
            largest: self.largest.max(d.norm_squared()),
        }
    }

    fn merge(a: Drift, b: Drift) -> Drift {
        Drift {
            lo: a.lo.inf(&b.lo),
            hi: a.hi.sup(&b.hi),
            largest: a.largest.max(b.largest),
        }
    }
}

impl VerletList {
    /// Largest |x - x0 - c|^2 over the particles, or NaN if a position is not finite (a
    /// maximum: the same for any split, hence in parallel).
    fn largest_drift2(&self, positions: &[Vec3]) -> Real {
        let c = self.common;
        positions
            .par_chunks(BUILD_ROWS)
            .zip(self.reference.par_chunks(BUILD_ROWS))
            .with_max_len(128)
            .map(|(x, x0)| {
                // A NaN is kept (f64::max would drop it): it fails every comparison below.
                x.iter().zip(x0).fold(0.0, |m: Real, (x, x0)| {
                    let d2 = (self.separation(x0, x) - c).norm_squared();
                    if d2 > m || d2.is_nan() { d2 } else { m }
                })
            })
            .reduce(|| 0.0, |a, b| if b > a || b.is_nan() { b } else { a })
    }

    /// The box and largest |d| of the displacements since the build (a second pass, run only
    /// when the first fails).
    fn drift(&self, positions: &[Vec3]) -> Drift {
        positions
            .par_chunks(BUILD_ROWS)
            .zip(self.reference.par_chunks(BUILD_ROWS))
            .with_max_len(128)
            .map(|(x, x0)| {
                x.iter().zip(x0).fold(Drift::NONE, |drift, (x, x0)| {
                    drift.with(self.separation(x0, x))
                })
            })
            .reduce(|| Drift::NONE, Drift::merge)
    }

    /// Whether the lists still hold every neighbour (module doc); moves `common` if the box
    /// rule is the one that holds.
    fn lists_stand(&mut self, positions: &[Vec3]) -> bool {
        let half = 0.5 * self.skin;
        let largest = self.largest_drift2(positions).sqrt();
        if largest <= half {
            self.max_displacement = largest;
            return true;
        }
        if largest.is_nan() {
            return false;
        }
        let drift = self.drift(positions);
        let spread = drift.hi - drift.lo;
        if spread.norm() <= self.skin {
            // Every d lies in the box, so |d - c| is at most half its diagonal.
            self.common = 0.5 * (drift.lo + drift.hi);
            self.max_displacement = 0.5 * spread.norm();
            return true;
        }
        if drift.largest.sqrt() <= half {
            self.common = Vec3::zeros();
            self.max_displacement = drift.largest.sqrt();
            return true;
        }
        false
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
        if !self.lists_stand(positions) {
            self.build(positions);
        }
    }

    fn query_point(&self, _positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        let r = (self.radius + self.max_displacement) * (1.0 + ROUND_MARGIN);
        let r2 = r * r;
        let x = &(x - self.common);
        let within = |j: u32| {
            self.separation(x, &self.reference[j as usize])
                .norm_squared()
                < r2
        };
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

    fn pair_columns(&self) -> Option<(&[u32], &[u32])> {
        Some((&self.owner, &self.neighbours))
    }
}

/// Keeps no per-particle state that must follow a renumbering or cross a checkpoint:
/// the next [`update`](NeighbourSearch::update) builds from the positions it is given
/// (see [`crate::neighbour`]).
impl PerParticle for VerletList {
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn heap_bytes(&self) -> usize {
        self.reference.capacity() * std::mem::size_of::<Vec3>()
            + (self.offsets.capacity() + self.neighbours.capacity() + self.owner.capacity())
                * std::mem::size_of::<u32>()
            + self.bins.as_ref().map_or(0, CellBins::heap_bytes)
    }
}
