//! The sand fill (chapter section 7.5, SPEC section 4): spheres at rest on a jittered lattice
//! above an open box fall under gravity and settle.

use crate::particles::Particles;
use crate::scenario::Scenario;
use crate::simulation::Domain;
use crate::walls::{Wall, open_box};
use crate::{Real, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The initial state and boundaries of a sand fill.
#[derive(Debug, Clone)]
pub struct SandFill {
    /// The spheres, at rest.
    pub particles: Particles,
    /// Floor and four side walls.
    pub walls: Vec<Wall>,
    /// Where particle centres must stay.
    pub domain: Domain,
    /// Box width W, m.
    pub width: Real,
}

/// Builds the initial state of `s` (which must be valid).
///
/// Each particle draws its three jitters (x, y, z) and then, if polydisperse, its radius,
/// from one ChaCha8 stream seeded with `fill.seed` (see [`lattice`]).
pub fn build(s: &Scenario) -> SandFill {
    let spacing = s.fill.spacing;
    let width = s.box_width();
    let (largest, p) = (s.particles.radius, s.particles.polydispersity);
    let spheres = lattice(
        s.particles.count,
        spacing,
        s.fill.jitter,
        s.fill.seed,
        |rng| {
            if p > 0.0 {
                largest * (1.0 - p * rng.gen_range(0.0..=1.0))
            } else {
                largest
            }
        },
    );
    let mut particles = Particles::with_capacity(spheres.len());
    for (position, radius) in spheres {
        particles.push(
            radius,
            s.particles.density,
            position,
            Vec3::zeros(),
            Vec3::zeros(),
        );
    }
    let top = s.column_top() + spacing;
    SandFill {
        particles,
        walls: open_box(width),
        // Twice the column height leaves room for any rebound (restitution < 1 cannot lift a
        // grain above its start); beyond it a particle has been shot out by a blown-up force.
        domain: Domain::new(Vec3::zeros(), Vec3::new(width, width, 2.0 * top)),
        width,
    }
}

/// Columns per side of the lattice of `count` spheres: round((N/2)^(1/3)), at least 1.
pub use crate::scenario::lattice_columns as columns;

/// The sand fill's jittered lattice: `count` centres on n x n layers (n = [`columns`]), layer
/// k at z = W/2 + S/2 + k S (W = n S), the last layer partly filled in x-fastest order. Each
/// sphere draws its three jitters (x, y, z, when `jitter` > 0) and then its radius
/// (`radius`, which may draw nothing) from one ChaCha8 stream seeded with `seed`.
pub fn lattice(
    count: usize,
    spacing: Real,
    jitter: Real,
    seed: u64,
    mut radius: impl FnMut(&mut ChaCha8Rng) -> Real,
) -> Vec<(Vec3, Real)> {
    let n = columns(count);
    let width = n as Real * spacing;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|id| {
            let (ix, iy, layer) = (id % n, (id / n) % n, id / (n * n));
            let lattice = Vec3::new(
                spacing / 2.0 + ix as Real * spacing,
                spacing / 2.0 + iy as Real * spacing,
                width / 2.0 + spacing / 2.0 + layer as Real * spacing,
            );
            let mut draw = || {
                if jitter > 0.0 {
                    rng.gen_range(-jitter..=jitter)
                } else {
                    0.0
                }
            };
            let offset = Vec3::new(draw(), draw(), draw());
            (lattice + offset, radius(&mut rng))
        })
        .collect()
}
