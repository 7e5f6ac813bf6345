//! The force pass: contact forces of every touching pair and sphere-wall contact, and gravity,
//! summed into each particle in one fixed order.

use crate::contact::law::Motion;
use crate::contact::{ContactLaw, ContactStore, Geometry};
use crate::particles::Particles;
use crate::walls::Wall;
use crate::{Real, Vec3};

/// A touching pair found by the narrow phase, i < j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Lower id.
    pub i: u32,
    /// Higher id.
    pub j: u32,
    /// Contact geometry.
    pub geometry: Geometry,
}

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
    /// Overwrites `p.force` and `p.torque` with the forces at the current state. `touches` must be
    /// sorted by (i, j) (the canonical order that makes sums independent of the search).
    pub fn evaluate(
        &self,
        p: &mut Particles,
        touches: &[Touch],
        store: &mut ContactStore,
        dt: Real,
        shear_update: bool,
    ) {
        p.force.iter_mut().for_each(|f| *f = Vec3::zeros());
        p.torque.iter_mut().for_each(|t| *t = Vec3::zeros());

        store.begin_pairs();
        for t in touches {
            let (i, j) = (t.i as usize, t.j as usize);
            let (mi, mj) = (p.mass[i], p.mass[j]);
            let (ri, rj) = (p.radius[i], p.radius[j]);
            let motion = Motion {
                relative_velocity: p.velocity[i] - p.velocity[j],
                omega_i: p.omega[i],
                omega_j: p.omega[j],
                mass_eff: mi * mj / (mi + mj),
                radius_eff: ri * rj / (ri + rj),
            };
            let mut shear = store.pair_shear(t.i, t.j);
            let r = self
                .law
                .respond(&t.geometry, &motion, &mut shear, dt, shear_update);
            store.keep_pair(t.i, t.j, shear);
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
