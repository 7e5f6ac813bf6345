//! The force pass: contact forces of every touching pair and sphere-wall contact, and gravity,
//! summed into each particle in one fixed order.

use crate::contact::law::Motion;
use crate::contact::geometry::overlapping;
use crate::contact::{ContactLaw, ContactStore};
use crate::particles::Particles;
use crate::walls::Wall;
use crate::{Real, Vec3};

/// Everything that exerts force: the contact law, the walls, gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceField {
    /// The law of every contact, pair or wall.
    pub law: ContactLaw,
    /// The walls.
    pub walls: Vec<Wall>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec3,
}

impl ForceField {
    /// Overwrites `p.force` and `p.torque` with the forces at the current state. `touching`
    /// holds the overlapping pairs (i, j), i < j, sorted (the canonical order that makes sums
    /// independent of the search); their geometry is computed here, where it is used.
    pub fn evaluate(
        &self,
        p: &mut Particles,
        touching: &[(u32, u32)],
        store: &mut ContactStore,
        dt: Real,
        shear_update: bool,
    ) {
        p.force.iter_mut().for_each(|f| *f = Vec3::zeros());
        p.torque.iter_mut().for_each(|t| *t = Vec3::zeros());

        let effective = self.law.uses_effective_properties();
        store.begin_pairs();
        for &(a, b) in touching {
            let (i, j) = (a as usize, b as usize);
            let delta = p.position[i] - p.position[j];
            let geometry = overlapping(&delta, delta.norm_squared(), p.radius[i], p.radius[j]);
            // Two divisions a contact that Hooke never reads: computed for Hertz only.
            let (mass_eff, radius_eff) = if effective {
                let (mi, mj) = (p.mass[i], p.mass[j]);
                let (ri, rj) = (p.radius[i], p.radius[j]);
                (mi * mj / (mi + mj), ri * rj / (ri + rj))
            } else {
                (Real::NAN, Real::NAN)
            };
            let motion = Motion {
                relative_velocity: p.velocity[i] - p.velocity[j],
                omega_i: p.omega[i],
                omega_j: p.omega[j],
                mass_eff,
                radius_eff,
            };
            let mut shear = store.pair_shear(a, b);
            let r = self
                .law
                .respond(&geometry, &motion, &mut shear, dt, shear_update);
            store.keep_pair(a, b, shear);
            p.force[i] += r.force_i;
            p.force[j] -= r.force_i;
            p.torque[i] += r.torque_i;
            p.torque[j] += r.torque_j;
        }
        store.end_pairs();

        for i in 0..p.len() {
            for (w, wall) in self.walls.iter().enumerate() {
                let geometry = wall.contact(&p.position[i], p.radius[i]);
                let shear = store.wall_shear(i, w, geometry.is_some());
                if let Some(g) = geometry {
                    let motion = Motion {
                        relative_velocity: p.velocity[i],
                        omega_i: p.omega[i],
                        omega_j: Vec3::zeros(),
                        mass_eff: p.mass[i],
                        radius_eff: p.radius[i],
                    };
                    let r = self.law.respond(&g, &motion, shear, dt, shear_update);
                    p.force[i] += r.force_i;
                    p.torque[i] += r.torque_i;
                }
            }
            p.force[i] += p.mass[i] * self.gravity;
        }
    }
}
