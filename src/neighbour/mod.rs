//! Neighbour search: which particles may be within the search radius eps of a point, or of
//! each other (chapter sections 7.2-7.4).
//!
//! Every structure answers through [`NeighbourSearch`], whose contract is the one that matters
//! for physics: **never a miss**. A candidate outside eps (a *false neighbour*) costs time and
//! is counted; a true neighbour left out would silently drop a contact.
//!
//! The structures (SPEC section 3), by `--search` name:
//! - `brute-force`: [`BruteForce`], every particle tested, no false neighbour;
//! - `verlet-list`: [`VerletList`], half lists within eps + skin, rebuilt by brute force once
//!   two particles may have closed in by more than the skin;
//! - `verlet-list-cells`: the same lists rebuilt through a cell grid
//!   ([`verlet_list_cells`]);
//! - `linked-cells`: [`LinkedCells`], cells of side >= eps holding their particles;
//! - `neighbourhood-grid`: [`NeighbourhoodGrid`], the chapter's proposal: each cell lists the
//!   particles of its 27-cell neighbourhood, updated incrementally;
//! - `auto`: [`Auto`], holds several of these and runs the one measured fastest, re-measured
//!   as the fill goes from dilute to dense.
//!
//! The two grid methods share one fixed [`Grid`] (extent set at the first update, outside
//! points clamped to the edge cells: more false neighbours, never a miss), hence return the
//! same candidates.
//!
//! In a box with periodic axes ([`crate::domain`]) every structure measures separations to the
//! nearest image and the grids wrap around, so that a neighbour across a periodic face is
//! never missed either: the contract below holds with |x_i - x_j| the periodic distance.
//!
//! The narrow phase ([`narrow`]) keeps, of the candidates, the overlapping pairs; it reads
//! the lists of the structures that keep them in place, so it sits with them.

pub mod auto;
pub mod brute_force;
pub mod cell_table;
pub mod grid;
pub mod linked_cells;
pub mod narrow;
pub mod neighbourhood_grid;
pub mod verlet_list;
pub mod verlet_list_cells;

pub use auto::Auto;
pub use brute_force::BruteForce;
pub use grid::Grid;
pub use linked_cells::LinkedCells;
pub use neighbourhood_grid::NeighbourhoodGrid;
pub use verlet_list::{DEFAULT_SKIN_FRACTION, VerletList};

use crate::domain::{Domain, Periodic};
use crate::particles::PerParticle;
use crate::{Error, Real, Result, Vec3};

/// A spatial search structure over the particle centres.
///
/// Contract, for the positions given to the last [`update`](Self::update):
/// - [`query_point`](Self::query_point)`(x)` returns every particle i with |x_i - x| < eps, each
///   once, possibly with false neighbours (|x_i - x| >= eps), for **any** point x, inside or
///   outside the structure's extent;
/// - [`candidate_pairs`](Self::candidate_pairs) returns every pair (i, j), i < j, with
///   |x_i - x_j| < eps, each pair once, possibly with false neighbours;
/// - the order of the answers is unspecified: callers that need a canonical order sort.
///
/// Its [`PerParticle::heap_bytes`] are the exact bytes the structure holds.
pub trait NeighbourSearch: PerParticle + Send {
    /// The name used on the command line.
    fn name(&self) -> &'static str;
    /// The name, with what a run should report about the structure's choices.
    fn describe(&self) -> String {
        self.name().into()
    }
    /// The search radius eps, m.
    fn radius(&self) -> Real;
    /// Brings the structure up to date with the current positions; called once per step
    /// before any query.
    fn update(&mut self, positions: &[Vec3]);
    /// Appends the candidates of b_eps(x) to `out`.
    fn query_point(&self, positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>);
    /// Replaces the content of `out` with the candidate pairs.
    fn candidate_pairs(&self, positions: &[Vec3], out: &mut Vec<(u32, u32)>);
    /// The candidate pairs as two columns (i, j), when the structure keeps them so (the
    /// Verlet lists): read in place, they need no copy per step. The same pairs as
    /// [`candidate_pairs`](Self::candidate_pairs).
    fn pair_columns(&self) -> Option<(&[u32], &[u32])> {
        None
    }
    /// The candidate pairs as one sorted list per particle, when the structure keeps them so
    /// (the neighbourhood grid): pair (i, j) for every j > i in the list of i, the same pairs
    /// as [`candidate_pairs`](Self::candidate_pairs), read in place.
    fn particle_lists(&self) -> Option<&dyn ParticleLists> {
        None
    }
    /// Told after each step's narrow phase what search and narrow phase cost, s (the part of
    /// the step the choice of structure changes); only [`Auto`] listens.
    fn observe_cost(&mut self, _seconds: Real) {}
}

/// Per particle, a list in increasing order holding every neighbour of the particle, and
/// maybe the particle itself and false neighbours (the neighbourhood grid: the list of its
/// cell).
pub trait ParticleLists: Sync + std::fmt::Debug {
    /// Number of particles.
    fn particles(&self) -> usize;
    /// The list of particle `i`, in increasing order.
    fn list_of(&self, i: u32) -> &[u32];
}

/// The neighbour-search structures, by the names the command line (`--search`), scenario
/// files and case files (`run.search`) give them: the one list of them (serde and clap spell
/// each the same as [`SearchKind::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum SearchKind {
    /// Every pair, with a per-axis reject before the distance.
    BruteForce,
    /// Verlet lists rebuilt by brute force.
    VerletList,
    /// Verlet lists rebuilt through a cell grid (the fastest measured).
    VerletListCells,
    /// Linked cells.
    LinkedCells,
    /// The chapter's neighbourhood grid.
    NeighbourhoodGrid,
    /// Verlet lists with cells or the neighbourhood grid, whichever this machine times faster.
    Auto,
}

impl SearchKind {
    /// Every structure, in the order of [`NAMES`].
    pub const ALL: [SearchKind; 6] = [
        SearchKind::BruteForce,
        SearchKind::VerletList,
        SearchKind::VerletListCells,
        SearchKind::LinkedCells,
        SearchKind::NeighbourhoodGrid,
        SearchKind::Auto,
    ];

    /// Its name.
    pub const fn name(self) -> &'static str {
        match self {
            SearchKind::BruteForce => "brute-force",
            SearchKind::VerletList => "verlet-list",
            SearchKind::VerletListCells => "verlet-list-cells",
            SearchKind::LinkedCells => "linked-cells",
            SearchKind::NeighbourhoodGrid => "neighbourhood-grid",
            SearchKind::Auto => "auto",
        }
    }

    /// The structure called `name`; the error lists the names.
    pub fn by_name(name: &str) -> Result<SearchKind> {
        (Self::ALL.into_iter().find(|k| k.name() == name)).ok_or_else(|| Error::UnknownName {
            kind: "neighbour search",
            name: name.into(),
            expected: NAMES.join(", "),
        })
    }
}

impl std::fmt::Display for SearchKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The structure names accepted on the command line and in scenario files.
pub const NAMES: [&str; 6] = {
    let mut names = [""; 6];
    let mut k = 0;
    while k < names.len() {
        names[k] = SearchKind::ALL[k].name();
        k += 1;
    }
    names
};

/// Builds a search structure by name for search radius `radius` (m), with the default Verlet
/// skin ([`DEFAULT_SKIN_FRACTION`] x `radius`).
pub fn by_name(name: &str, radius: Real) -> Result<Box<dyn NeighbourSearch>> {
    by_name_with_skin(name, radius, None)
}

/// Builds a search structure by name for search radius `radius` (m); `skin` (m) sets the
/// Verlet skin (ignored by the other structures), the default when `None`.
pub fn by_name_with_skin(
    name: &str,
    radius: Real,
    skin: Option<Real>,
) -> Result<Box<dyn NeighbourSearch>> {
    by_name_in(
        SearchKind::by_name(name)?,
        radius,
        skin,
        None,
        &Periodic::NONE,
    )
}

/// The shortest periodic axis the structures take for search radius `radius` and Verlet skin
/// `skin`, m: three list radii, 3 (eps + skin), so that a pair meets through one image only
/// and a grid's cells have distinct neighbours on both sides; with a hair (1e-8) over the
/// grids' rounding margins.
pub fn shortest_period(radius: Real, skin: Real) -> Real {
    3.0 * (radius + skin) * (1.0 + 1e-8)
}

/// The periodic-length rule: axis `axis` (0, 1, 2) of length `length` (m) is at least
/// [`shortest_period`] long for search radius `radius` and skin `skin`; the reason otherwise.
/// The one rule and message for the search and the case file (which names its line).
pub fn check_period(
    axis: usize,
    length: Real,
    radius: Real,
    skin: Real,
) -> std::result::Result<(), String> {
    let reach = shortest_period(radius, skin);
    if length.is_nan() || length < reach {
        return Err(format!(
            "the box is {length:.4e} m along {}, shorter than the {reach:.4e} m a periodic axis \
             needs (three search radii with their skin, {:.2} x the largest diameter): a pair \
             would meet through two images",
            ["x", "y", "z"][axis],
            reach / radius
        ));
    }
    Ok(())
}

/// The grid over a known domain [lo, hi] for `particles` particles: one cell of padding, cell
/// side at least `radius`, within the same cell budget as a fitted grid. Giving it to the grid
/// structures avoids clamping the particles that later leave the first update's extent (the
/// sand fill falls out of its initial column).
pub fn domain_grid(lo: Vec3, hi: Vec3, radius: Real, particles: usize) -> Grid {
    Grid::fit(
        &[lo, hi],
        radius,
        0.0,
        1,
        linked_cells::MAX_CELLS_PER_PARTICLE * particles + 4096,
    )
}

/// The structure `name` for contact detection among `particles` whose centres stay in
/// `domain`: eps = twice the largest radius (the contact distance), default skin, and the grid
/// structures on the domain's grid.
pub fn for_contacts(
    name: &str,
    particles: &crate::particles::Particles,
    domain: &Domain,
) -> Result<Box<dyn NeighbourSearch>> {
    let kind = SearchKind::by_name(name)?;
    for_spheres_up_to(kind, particles.max_radius(), particles.len(), domain)
}

/// As [`for_contacts`], for a run that will hold up to `count` spheres of radius up to
/// `largest` (m): spheres inserted during the run included.
pub fn for_spheres_up_to(
    kind: SearchKind,
    largest: Real,
    count: usize,
    domain: &Domain,
) -> Result<Box<dyn NeighbourSearch>> {
    let eps = 2.0 * largest;
    let grid = domain_grid(domain.min, domain.max, eps, count);
    by_name_in(kind, eps, None, Some(grid), &domain.periodic())
}

/// As [`by_name_with_skin`]; `grid`, when given, is the fixed grid of `linked-cells` and
/// `neighbourhood-grid` (see [`domain_grid`]) instead of one fitted at the first update.
/// Separations are measured to the nearest image along the axes of `periodic`; each such axis
/// must be at least three list radii (eps + skin) long, an error naming `domain.periodic`
/// otherwise.
pub fn by_name_in(
    kind: SearchKind,
    radius: Real,
    skin: Option<Real>,
    grid: Option<Grid>,
    periodic: &Periodic,
) -> Result<Box<dyn NeighbourSearch>> {
    let skin = skin.unwrap_or(DEFAULT_SKIN_FRACTION * radius);
    let grid = match (grid, periodic.any()) {
        (grid, false) => grid,
        (grid, true) => {
            for k in (0..3).filter(|&k| periodic.axes[k]) {
                check_period(k, periodic.length[k], radius, skin).map_err(|reason| {
                    Error::Field {
                        field: "domain.periodic".into(),
                        reason,
                    }
                })?;
            }
            let box_hi = periodic.min + periodic.length;
            let fitted = grid.unwrap_or_else(|| domain_grid(periodic.min, box_hi, radius, 0));
            // The length was checked just above against the rule `wrapped` applies.
            Some(
                fitted
                    .wrapped(periodic, radius)
                    .expect("a periodic axis of three cells"),
            )
        }
    };
    let periodic = *periodic;
    match kind {
        SearchKind::BruteForce => Ok(Box::new(BruteForce::new(radius).in_box(periodic))),
        SearchKind::VerletList => Ok(Box::new(VerletList::new(radius, skin).in_box(periodic))),
        SearchKind::VerletListCells => Ok(Box::new(
            VerletList::with_cells(radius, skin).in_box(periodic),
        )),
        SearchKind::LinkedCells => Ok(Box::new(match grid {
            Some(g) => LinkedCells::with_grid(radius, g),
            None => LinkedCells::new(radius),
        })),
        SearchKind::NeighbourhoodGrid => Ok(Box::new(match grid {
            Some(g) => NeighbourhoodGrid::with_grid(radius, g),
            None => NeighbourhoodGrid::new(radius),
        })),
        SearchKind::Auto => Ok(Box::new(Auto::new(
            auto::CHOICES
                .iter()
                .map(|name| {
                    by_name_in(
                        SearchKind::by_name(name)?,
                        radius,
                        Some(skin),
                        grid,
                        &periodic,
                    )
                })
                .collect::<Result<_>>()?,
        ))),
    }
}
