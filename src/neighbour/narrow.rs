//! The narrow phase: of the search's candidate pairs, those that overlap, as (i, j) with
//! i < j in sorted order (the canonical order the force pass sums in), and how many
//! candidates were false neighbours (beyond the search radius).
//!
//! Blocks of candidates run in parallel, each into its own buffer (kept from step to step),
//! and are copied into place in parallel: the result is the serial loop's, for any number of
//! threads. The loop has no data-dependent branch: every candidate is written, and the end
//! advances only for an overlap (half the candidates are not, which a branch mispredicts);
//! a small buffer takes the writes, so that a block keeps only its overlaps.
//!
//! The candidates come as a list of pairs or, from a structure that keeps them so, read in
//! place ([`Candidates`]): two columns (the Verlet lists) or one list per particle (the
//! neighbourhood grid), because copying them into a list every step cost time and, at a
//! million spheres, memory (docs/kernels.md).

use super::{NeighbourSearch, ParticleLists};
use crate::domain::Periodic;
use crate::{Real, Vec3};
use rayon::prelude::*;

/// Candidate pairs per parallel task (a few microseconds: see [`crate::parallel`]).
const CHUNK: usize = 1024;
/// Candidate pairs per write buffer of a task.
const BUFFER: usize = 256;
/// Particles per parallel task when the candidates are lists per particle (a dense pile's
/// lists hold ~60 entries, so about four [`CHUNK`]s).
const LIST_CHUNK: usize = 64;

/// The search's candidate pairs, as the structure holds them.
#[derive(Debug, Clone, Copy)]
pub enum Candidates<'a> {
    /// A list of pairs, in any order, either way round.
    Pairs(&'a [(u32, u32)]),
    /// Columns of the same length: pair k is (`i[k]`, `j[k]`).
    Columns {
        /// First particles.
        i: &'a [u32],
        /// Second particles.
        j: &'a [u32],
    },
    /// One list per particle, in increasing order: pair (i, j) for every j > i in the list
    /// of i.
    Lists(&'a dyn ParticleLists),
}

impl<'a> Candidates<'a> {
    /// The candidates of `search`: its own columns or lists when it keeps them, else the
    /// `list` it filled through [`candidate_pairs`](NeighbourSearch::candidate_pairs).
    pub fn of(search: &'a dyn NeighbourSearch, list: &'a [(u32, u32)]) -> Candidates<'a> {
        if let Some((i, j)) = search.pair_columns() {
            Candidates::Columns { i, j }
        } else if let Some(lists) = search.particle_lists() {
            Candidates::Lists(lists)
        } else {
            Candidates::Pairs(list)
        }
    }

    /// As [`of`](Self::of), filling `list` first when `search` keeps its candidates in no
    /// form that can be read in place.
    pub fn gather(
        search: &'a dyn NeighbourSearch,
        positions: &[Vec3],
        list: &'a mut Vec<(u32, u32)>,
    ) -> Candidates<'a> {
        list.clear();
        if search.pair_columns().is_none() && search.particle_lists().is_none() {
            search.candidate_pairs(positions, list);
        }
        Candidates::of(search, list)
    }

    /// Every candidate, in order, as a list of pairs.
    pub fn to_vec(&self) -> Vec<(u32, u32)> {
        match *self {
            Candidates::Pairs(pairs) => pairs.to_vec(),
            Candidates::Columns { i, j } => i.iter().copied().zip(j.iter().copied()).collect(),
            Candidates::Lists(lists) => (0..lists.particles() as u32)
                .flat_map(|i| {
                    let later = lists.list_of(i).iter().filter(move |&&j| j > i);
                    later.map(move |&j| (i, j))
                })
                .collect(),
        }
    }
}

/// What a narrow phase counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Candidate pairs.
    pub candidates: usize,
    /// Candidates at the search radius or more.
    pub false_neighbours: usize,
}

/// The buffers of the narrow phase.
#[derive(Debug, Clone, Default)]
pub struct NarrowPhase {
    blocks: Vec<Block>,
}

#[derive(Debug, Clone, Default)]
struct Block {
    /// The block's overlapping pairs.
    touching: Vec<(u32, u32)>,
    counts: Counts,
    /// Whether the block's pairs came in increasing order.
    sorted: bool,
}

impl NarrowPhase {
    /// Writes into `touching` the overlapping pairs among `candidates`, sorted; counts the
    /// candidates and the false neighbours (candidates at `search_radius` or more). Separations
    /// are measured to the nearest image along the axes of `periodic`.
    pub fn run(
        &mut self,
        candidates: Candidates,
        x: &[Vec3],
        radius: &[Real],
        search_radius: Real,
        periodic: &Periodic,
        touching: &mut Vec<(u32, u32)>,
    ) -> Counts {
        if periodic.any() {
            self.run_in::<true>(candidates, x, radius, search_radius, periodic, touching)
        } else {
            self.run_in::<false>(candidates, x, radius, search_radius, periodic, touching)
        }
    }

    /// [`Self::run`], with `WRAP` whether separations need their nearest image: the loops of
    /// a box without periodic axes are those of the plain distance.
    fn run_in<const WRAP: bool>(
        &mut self,
        candidates: Candidates,
        x: &[Vec3],
        radius: &[Real],
        search_radius: Real,
        periodic: &Periodic,
        touching: &mut Vec<(u32, u32)>,
    ) -> Counts {
        let eps2 = search_radius * search_radius;
        let blocks = match candidates {
            Candidates::Pairs(pairs) => pairs.len().div_ceil(CHUNK),
            Candidates::Columns { i, .. } => i.len().div_ceil(CHUNK),
            Candidates::Lists(lists) => lists.particles().div_ceil(LIST_CHUNK),
        };
        self.blocks.resize_with(blocks, Block::default);
        let blocks = self.blocks.par_iter_mut();
        match candidates {
            Candidates::Pairs(pairs) => pairs
                .par_chunks(CHUNK)
                .zip(blocks)
                .with_max_len(1)
                .for_each(|(pairs, block)| {
                    let parts = pairs.chunks(BUFFER).map(|p| p.iter().copied());
                    block.run::<WRAP, _>(parts, x, radius, eps2, periodic)
                }),
            Candidates::Columns { i, j } => {
                assert_eq!(i.len(), j.len(), "candidate columns of different lengths");
                i.par_chunks(CHUNK)
                    .zip(j.par_chunks(CHUNK))
                    .zip(blocks)
                    .with_max_len(1)
                    .for_each(|((i, j), block)| {
                        let parts = (i.chunks(BUFFER).zip(j.chunks(BUFFER)))
                            .map(|(i, j)| i.iter().copied().zip(j.iter().copied()));
                        block.run::<WRAP, _>(parts, x, radius, eps2, periodic)
                    })
            }
            Candidates::Lists(lists) => {
                blocks.enumerate().with_max_len(1).for_each(|(k, block)| {
                    let first = k * LIST_CHUNK;
                    let last = (first + LIST_CHUNK).min(lists.particles());
                    block.run_lists::<WRAP>(
                        lists,
                        first as u32..last as u32,
                        x,
                        radius,
                        eps2,
                        periodic,
                    )
                })
            }
        }

        let total = self.blocks.iter().map(|b| b.touching.len()).sum();
        // Every entry is overwritten below: only a growth writes first.
        if touching.len() < total {
            touching.resize(total, (0, 0));
        }
        touching.truncate(total);
        let mut rest = &mut touching[..];
        let places: Vec<&mut [(u32, u32)]> = self
            .blocks
            .iter()
            .map(|b| {
                let (place, after) = std::mem::take(&mut rest).split_at_mut(b.touching.len());
                rest = after;
                place
            })
            .collect();
        places
            .into_par_iter()
            .zip(self.blocks.par_iter())
            .with_max_len(1)
            .for_each(|(place, b)| place.copy_from_slice(&b.touching));

        // Sorted if every block is, and each block starts above the last pair before it.
        let mut last = None;
        let sorted = self.blocks.iter().all(|b| {
            let follows = match (last, b.touching.first()) {
                (Some(l), Some(f)) => l < *f,
                _ => true,
            };
            last = b.touching.last().copied().or(last);
            b.sorted && follows
        });
        // Columns (the Verlet lists) and sorted lists (the neighbourhood grid) deliver sorted
        // pairs; a list of pairs need not. The keys are unique, so the sorted order is one,
        // however it is reached.
        if !sorted {
            touching.par_sort_unstable();
        }
        self.blocks.iter().fold(Counts::default(), |sum, b| Counts {
            candidates: sum.candidates + b.counts.candidates,
            false_neighbours: sum.false_neighbours + b.counts.false_neighbours,
        })
    }
}

impl Block {
    /// `parts`: the block's candidates, at most [`BUFFER`] a part.
    fn run<const WRAP: bool, P: Iterator<Item = (u32, u32)>>(
        &mut self,
        parts: impl Iterator<Item = P>,
        x: &[Vec3],
        radius: &[Real],
        eps2: Real,
        periodic: &Periodic,
    ) {
        let mut buffer = [(0u32, 0u32); BUFFER];
        self.touching.clear();
        let (mut candidates, mut false_neighbours) = (0, 0);
        for part in parts {
            let mut len = 0;
            for (a, b) in part {
                candidates += 1;
                let (i, j) = (a.min(b), a.max(b));
                let (iu, ju) = (i as usize, j as usize);
                let radsum = radius[iu] + radius[ju];
                let (far, touching) = classify::<WRAP>(x[iu], x[ju], radsum, eps2, periodic);
                false_neighbours += usize::from(far);
                buffer[len] = (i, j);
                len += usize::from(touching);
            }
            self.touching.extend_from_slice(&buffer[..len]);
        }
        self.counts = Counts {
            candidates,
            false_neighbours,
        };
        self.sorted = self.touching.is_sorted();
    }

    /// The same over the lists of `particles`: the later particles of each list, its tail.
    /// The buffer is shared by consecutive particles (a lattice's tails hold ~4 entries),
    /// emptied when the next tail might not fit.
    fn run_lists<const WRAP: bool>(
        &mut self,
        lists: &dyn ParticleLists,
        particles: std::ops::Range<u32>,
        x: &[Vec3],
        radius: &[Real],
        eps2: Real,
        periodic: &Periodic,
    ) {
        let mut buffer = [(0u32, 0u32); BUFFER];
        self.touching.clear();
        let (mut candidates, mut false_neighbours, mut len) = (0, 0, 0);
        for i in particles {
            let (xi, ri) = (x[i as usize], radius[i as usize]);
            let list = lists.list_of(i);
            // A count, not a binary search: the lists are short (~8 entries in a lattice,
            // ~60 in a pile) and a search's branches mispredict.
            let earlier = list.iter().map(|&j| usize::from(j <= i)).sum::<usize>();
            let later = &list[earlier..];
            candidates += later.len();
            for part in later.chunks(BUFFER) {
                if len + part.len() > BUFFER {
                    self.touching.extend_from_slice(&buffer[..len]);
                    len = 0;
                }
                for &j in part {
                    let radsum = ri + radius[j as usize];
                    let (far, touching) =
                        classify::<WRAP>(xi, x[j as usize], radsum, eps2, periodic);
                    false_neighbours += usize::from(far);
                    buffer[len] = (i, j);
                    len += usize::from(touching);
                }
            }
        }
        self.touching.extend_from_slice(&buffer[..len]);
        self.counts = Counts {
            candidates,
            false_neighbours,
        };
        self.sorted = self.touching.is_sorted();
    }
}

/// One candidate's test: (farther than eps: a false neighbour, closer than the sum of the
/// radii: touching). Two flags, not a branch, so that the loops above stay branch-free. With
/// `WRAP`, the separation's nearest image along the axes of `periodic`.
#[inline(always)]
fn classify<const WRAP: bool>(
    xi: Vec3,
    xj: Vec3,
    radsum: Real,
    eps2: Real,
    periodic: &Periodic,
) -> (bool, bool) {
    let d = if WRAP {
        periodic.image(xi - xj)
    } else {
        xi - xj
    };
    let rsq = d.norm_squared();
    (rsq >= eps2, rsq < radsum * radsum)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The serial definition: filter, order each pair, sort.
    fn serial(candidates: &[(u32, u32)], x: &[Vec3], radius: &[Real]) -> Vec<(u32, u32)> {
        let mut out: Vec<_> = candidates
            .iter()
            .map(|&(a, b)| (a.min(b), a.max(b)))
            .filter(|&(i, j)| {
                let r = radius[i as usize] + radius[j as usize];
                (x[i as usize] - x[j as usize]).norm_squared() < r * r
            })
            .collect();
        out.sort_unstable();
        out
    }

    /// The candidates of a structure that keeps them are read where they are, never copied
    /// into the list (a fifth of the search phase, and memory at 1e6: docs/kernels.md); a
    /// structure that keeps none fills it. Read back as pairs, each form gives every pair once.
    #[test]
    fn candidates_kept_by_the_structure_are_not_copied() {
        use crate::neighbour::{BruteForce, NeighbourhoodGrid, VerletList};
        let x: Vec<Vec3> = (0..50)
            .map(|k| Vec3::new(k as Real * 1e-3, 0.0, 0.0))
            .collect();
        let searches: [(Box<dyn NeighbourSearch>, bool); 3] = [
            (Box::new(VerletList::new(2e-3, 1e-3)), false),
            (Box::new(NeighbourhoodGrid::new(2e-3)), false),
            (Box::new(BruteForce::new(2e-3)), true),
        ];
        for (mut search, fills) in searches {
            search.update(&x);
            let mut list = Vec::new();
            let found = Candidates::gather(search.as_ref(), &x, &mut list).to_vec();
            assert_eq!(list.is_empty(), !fills, "{}", search.name());
            // As pairs (i, j), i < j, each once, the nearest neighbours among them.
            let name = search.name();
            assert!(found.iter().all(|&(i, j)| i < j), "{name}: {found:?}");
            let unique: std::collections::BTreeSet<_> = found.iter().collect();
            assert_eq!(unique.len(), found.len(), "{name}: a pair twice");
            assert!(
                (0..49).all(|k| unique.contains(&(k, k + 1))),
                "{name}: {found:?}"
            );
        }
    }

    /// A particle's list longer than the write buffer, every entry touching, in buffers
    /// filled to the brim and one entry past (the neighbourhood grid's lists).
    #[test]
    fn a_list_longer_than_the_buffer_keeps_every_overlap() {
        use crate::neighbour::NeighbourhoodGrid;
        let n = BUFFER + 2;
        let x: Vec<Vec3> = (0..n)
            .map(|k| Vec3::new(k as Real * 1e-7, 0.0, 0.0))
            .collect();
        let radius = vec![1e-3; n];
        let mut grid = NeighbourhoodGrid::new(2.1e-3);
        grid.update(&x);
        let mut list = Vec::new();
        let candidates = Candidates::gather(&grid, &x, &mut list);
        let mut touching = Vec::new();
        NarrowPhase::default().run(
            candidates,
            &x,
            &radius,
            2.1e-3,
            &Periodic::NONE,
            &mut touching,
        );
        let all: Vec<(u32, u32)> = (0..n as u32)
            .flat_map(|i| (i + 1..n as u32).map(move |j| (i, j)))
            .collect();
        assert_eq!(touching, all);
    }

    /// In a periodic box a pair touches across the faces by its nearest image, and one that
    /// touches only through a face's far side in the plain separation does not: the phase
    /// gives the serial definition with `Periodic::image`, from pairs and from columns.
    #[test]
    fn touching_across_periodic_faces_is_by_the_nearest_image() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let periodic = Periodic {
            axes: [true, true, false],
            min: Vec3::new(-0.05, -0.05, 0.0),
            length: Vec3::new(0.1, 0.1, 0.1),
        };
        let n = 1500;
        let x: Vec<Vec3> = (0..n)
            .map(|_| {
                let u = Vec3::new(rng.r#gen(), rng.r#gen(), rng.r#gen());
                periodic.min + u.component_mul(&periodic.length)
            })
            .collect();
        let radius: Vec<Real> = (0..n).map(|_| rng.gen_range(0.003..0.006)).collect();
        let mut pairs = Vec::new();
        for i in 0..n as u32 {
            for j in i + 1..n as u32 {
                pairs.push((i, j));
            }
        }
        let touch = |&(i, j): &(u32, u32)| {
            let d = periodic.image(x[i as usize] - x[j as usize]);
            let r = radius[i as usize] + radius[j as usize];
            d.norm_squared() < r * r
        };
        let expected: Vec<_> = pairs.iter().copied().filter(touch).collect();
        let across = expected
            .iter()
            .filter(|&&(i, j)| (x[i as usize] - x[j as usize]).x.abs() > 0.05)
            .count();
        assert!(across > 10, "{across} pairs touch across a face");
        let (ci, cj): (Vec<u32>, Vec<u32>) = pairs.iter().copied().unzip();
        for candidates in [
            Candidates::Pairs(&pairs),
            Candidates::Columns { i: &ci, j: &cj },
        ] {
            let mut touching = Vec::new();
            NarrowPhase::default().run(candidates, &x, &radius, 1.0, &periodic, &mut touching);
            assert_eq!(touching, expected);
        }
    }

    #[test]
    fn keeps_every_candidate_when_all_overlap() {
        // More overlaps in a block than its write buffer holds.
        let n = 3 * CHUNK as u32;
        let x: Vec<Vec3> = (0..=n)
            .map(|k| Vec3::new(k as Real * 1e-3, 0.0, 0.0))
            .collect();
        let radius = vec![1.0; x.len()];
        let (i, j): (Vec<u32>, Vec<u32>) = (0..n).map(|k| (k, k + 1)).unzip();
        let mut touching = Vec::new();
        let f = NarrowPhase::default().run(
            Candidates::Columns { i: &i, j: &j },
            &x,
            &radius,
            1.0,
            &Periodic::NONE,
            &mut touching,
        );
        assert_eq!(
            f,
            Counts {
                candidates: n as usize,
                false_neighbours: 0
            }
        );
        assert_eq!(touching, i.into_iter().zip(j).collect::<Vec<_>>());
    }

    #[test]
    fn gives_the_serial_pairs_whatever_the_candidate_order_and_threads() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 3000;
        let x: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.r#gen(), rng.r#gen(), rng.r#gen()) * 0.3)
            .collect();
        let radius: Vec<Real> = (0..n).map(|_| rng.gen_range(0.01..0.02)).collect();
        // Every pair (i, j), i < j, within 0.05: sorted, as a Verlet list gives them, over
        // several blocks.
        let mut sorted = Vec::new();
        for i in 0..n as u32 {
            for j in i + 1..n as u32 {
                if (x[i as usize] - x[j as usize]).norm() < 0.05 {
                    sorted.push((i, j));
                }
            }
        }
        assert!(sorted.len() > 3 * CHUNK, "{} candidates", sorted.len());
        // Sorted within each block but not across them (blocks swapped), and shuffled with
        // some pairs reversed, as a grid gives them.
        let mut swapped = sorted[CHUNK..2 * CHUNK].to_vec();
        swapped.extend_from_slice(&sorted[..CHUNK]);
        swapped.extend_from_slice(&sorted[2 * CHUNK..]);
        let mut shuffled = sorted.clone();
        for k in (1..shuffled.len()).rev() {
            shuffled.swap(k, rng.gen_range(0..=k));
            if rng.gen_bool(0.5) {
                shuffled[k] = (shuffled[k].1, shuffled[k].0);
            }
        }
        let expected = serial(&sorted, &x, &radius);
        let eps = 0.04;
        let expected_false = sorted
            .iter()
            .filter(|&&(i, j)| (x[i as usize] - x[j as usize]).norm_squared() >= eps * eps)
            .count();
        assert!(!expected.is_empty() && expected_false > 0);
        // Per particle, every candidate either way round and the particle itself, in
        // increasing order, as the neighbourhood grid's lists hold them.
        let mut lists = Lists(vec![Vec::new(); n]);
        for &(i, j) in &shuffled {
            lists.0[i as usize].push(j);
            lists.0[j as usize].push(i);
        }
        for (i, list) in lists.0.iter_mut().enumerate() {
            list.push(i as u32);
            list.sort_unstable();
        }
        let expected_counts = Counts {
            candidates: sorted.len(),
            false_neighbours: expected_false,
        };
        for threads in [1, 2, 3] {
            crate::parallel::run_in_pool(threads, || {
                let mut narrow = NarrowPhase::default();
                let (i, j): (Vec<u32>, Vec<u32>) = sorted.iter().copied().unzip();
                let columns = Candidates::Columns { i: &i, j: &j };
                for candidates in [&sorted, &swapped, &shuffled]
                    .map(|c| Candidates::Pairs(c))
                    .into_iter()
                    .chain([columns, Candidates::Lists(&lists)])
                {
                    let mut touching = vec![(9, 9); 5];
                    let f =
                        narrow.run(candidates, &x, &radius, eps, &Periodic::NONE, &mut touching);
                    assert_eq!(touching, expected, "{threads} threads");
                    assert_eq!(f, expected_counts, "{threads} threads");
                }
            });
        }
    }

    #[derive(Debug)]
    struct Lists(Vec<Vec<u32>>);

    impl ParticleLists for Lists {
        fn particles(&self) -> usize {
            self.0.len()
        }

        fn list_of(&self, i: u32) -> &[u32] {
            &self.0[i as usize]
        }
    }
}
