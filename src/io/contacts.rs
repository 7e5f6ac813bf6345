//! The sphere-sphere contacts of a simulation's state, with their forces, for the contact
//! outputs (VTK force chains, LIGGGHTS `dump local`).
//!
//! The pairs are those of the last force pass (the contact store's, sorted by (i, j)). Their
//! forces are evaluated again here, by each pair's own law, at the state written (positions,
//! velocities, spins) from the spring the pass left, the spring not advanced: as LIGGGHTS's
//! `compute pair/gran/local` does, so they need not equal to the last bit the forces summed
//! in the step (an integrator evaluates forces at predicted positions). Nothing of the
//! simulation is changed: the outputs alter no result.

use crate::contact::geometry::overlapping;
use crate::contact::law::Motion;
use crate::simulation::Simulation;
use crate::{Real, Vec3};

/// One contact at the written state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairForce {
    /// The lower id (gbpm's 0-based index).
    pub i: usize,
    /// The higher id.
    pub j: usize,
    /// Centre of i, m.
    pub xi: Vec3,
    /// Centre of j's image nearest to i (across a periodic boundary: outside the box), m.
    pub xj: Vec3,
    /// True when j's nearest image is not j itself (the pair touches across a periodic face).
    pub periodic: bool,
    /// Overlap r_i + r_j - |x_i - x_j|, m; negative when the pair no longer overlaps.
    pub overlap: Real,
    /// Signed normal force Fn, N (positive pushes the spheres apart; 0 without overlap).
    pub normal_force: Real,
    /// Unit normal from j to i.
    pub normal: Vec3,
    /// Total contact force on i (normal and tangential), N; j receives its opposite.
    pub force_i: Vec3,
}

/// Number of pairs [`pair_force`] reads.
pub fn count(sim: &Simulation) -> usize {
    sim.contacts.pairs().len()
}

/// The `k`-th contact of the last force pass (in (i, j) order), `k < count(sim)`.
pub fn pair_force(sim: &Simulation, k: usize) -> PairForce {
    let p = &sim.particles;
    let (i, j) = sim.contacts.pairs()[k];
    let (i, j) = (i as usize, j as usize);
    let raw = p.position[i] - p.position[j];
    let periodic = sim.domain.periodic();
    let delta = if periodic.any() {
        periodic.image(raw)
    } else {
        raw
    };
    let (ri, rj) = (p.radius[i], p.radius[j]);
    let rsq = delta.norm_squared();
    let xi = p.position[i];
    let xj = xi - delta;
    let mut pair = PairForce {
        i,
        j,
        xi,
        xj,
        periodic: delta != raw,
        overlap: ri + rj - rsq.sqrt(),
        normal_force: 0.0,
        normal: if rsq > 0.0 {
            delta / rsq.sqrt()
        } else {
            Vec3::zeros()
        },
        force_i: Vec3::zeros(),
    };
    if rsq == 0.0 || rsq >= (ri + rj) * (ri + rj) {
        return pair;
    }
    let g = overlapping(&delta, rsq, ri, rj);
    let motion = Motion::of_pair(p, i, j);
    let mut spring = sim.contacts.pairs.shear.get(k).copied().unwrap_or_default();
    let law = sim.forces.laws.get(p.material[i], p.material[j]);
    let r = law.respond(&g, &motion, &mut spring, sim.dt(), false);
    pair.normal_force = r.normal_force;
    pair.force_i = r.force_i;
    pair
}

/// Every contact of the last force pass, in (i, j) order, evaluated one at a time (nothing
/// is gathered: a million spheres' contacts are streamed).
pub fn pair_forces(sim: &Simulation) -> impl Iterator<Item = PairForce> + '_ {
    (0..count(sim)).map(move |k| pair_force(sim, k))
}
