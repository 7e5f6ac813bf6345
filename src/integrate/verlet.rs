//! Velocity Verlet in the order of LIGGGHTS's `fix nve/sphere`: half kick, drift, forces at the
//! new positions with the half-step velocities, half kick. YADE's leapfrog is the same scheme
//! with velocities stored at half steps.

use super::{BlockCheck, CHUNK, Integrator};
use crate::Real;
use crate::particles::{Carried, Particles, PerParticle, Renumbering};
use rayon::prelude::*;

/// Velocity Verlet for translation and rotation.
#[derive(Debug, Clone, Default)]
pub struct VelocityVerlet {
    /// The time step fixed at [`Integrator::start`], s.
    dt: Real,
}

impl Integrator for VelocityVerlet {
    fn describe(&self) -> String {
        "verlet (velocity Verlet, fix nve/sphere order)".into()
    }

    fn start(&mut self, _p: &Particles, dt: Real) {
        self.dt = dt;
    }

    fn predict(&mut self, p: &mut Particles) {
        let dt = self.dt;
        let half = 0.5 * dt;
        let chunks = p
            .velocity
            .par_chunks_mut(CHUNK)
            .zip(p.position.par_chunks_mut(CHUNK))
            .zip(p.omega.par_chunks_mut(CHUNK))
            .zip(p.rotation.par_chunks_mut(CHUNK))
            .zip(p.force.par_chunks(CHUNK))
            .zip(p.torque.par_chunks(CHUNK))
            .zip(p.mass.par_chunks(CHUNK))
            .zip(p.inertia.par_chunks(CHUNK))
            .with_max_len(1);
        chunks.for_each(
            |(((((((v, x), omega), phi), force), torque), mass), inertia)| {
                for i in 0..v.len() {
                    v[i] += half / mass[i] * force[i];
                    x[i] += dt * v[i];
                    omega[i] += half / inertia[i] * torque[i];
                    phi[i] += dt * omega[i];
                }
            },
        );
    }

    fn correct(&mut self, p: &mut Particles) {
        self.correct_checked(p, &|_, _, _| true);
    }

    fn correct_checked(&mut self, p: &mut Particles, sound: &BlockCheck) -> bool {
        let half = 0.5 * self.dt;
        let chunks = p
            .velocity
            .par_chunks_mut(CHUNK)
            .zip(p.omega.par_chunks_mut(CHUNK))
            .zip(p.position.par_chunks_mut(CHUNK))
            .zip(p.force.par_chunks(CHUNK))
            .zip(p.torque.par_chunks(CHUNK))
            .zip(p.mass.par_chunks(CHUNK))
            .zip(p.inertia.par_chunks(CHUNK))
            .with_max_len(1);
        let sound_blocks = chunks.map(|((((((v, omega), x), force), torque), mass), inertia)| {
            for i in 0..v.len() {
                v[i] += half / mass[i] * force[i];
                omega[i] += half / inertia[i] * torque[i];
            }
            sound(x, v, omega)
        });
        // Not `all`: it would stop correcting at the first unsound block.
        sound_blocks.filter(|sound| !sound).count() == 0
    }
}

impl PerParticle for VelocityVerlet {
    /// Nothing carried: the next half kick reads the forces in `p`.
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn restore_carried(&mut self, _p: &Particles, carried: &Carried<'_>) -> Result<(), String> {
        match carried.columns.len() + carried.keyed.len() {
            0 => Ok(()),
            k => Err(format!(
                "it carries {k} derivative arrays, velocity Verlet none"
            )),
        }
    }

    fn heap_bytes(&self) -> usize {
        0
    }
}
