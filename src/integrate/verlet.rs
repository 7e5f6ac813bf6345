//! Velocity Verlet in the order of LIGGGHTS's `fix nve/sphere`: half kick, drift, forces at the
//! new positions with the half-step velocities, half kick. YADE's leapfrog is the same scheme
//! with velocities stored at half steps.

use super::Integrator;
use crate::Real;
use crate::particles::Particles;

/// Velocity Verlet for translation and rotation.
#[derive(Debug, Clone, Copy, Default)]
pub struct VelocityVerlet;

impl Integrator for VelocityVerlet {
    fn describe(&self) -> String {
        "verlet (velocity Verlet, fix nve/sphere order)".into()
    }

    fn start(&mut self, _p: &Particles, _dt: Real) {}

    fn predict(&mut self, p: &mut Particles, dt: Real) {
        let half = 0.5 * dt;
        for i in 0..p.len() {
            p.velocity[i] += half / p.mass[i] * p.force[i];
            p.position[i] += dt * p.velocity[i];
            p.omega[i] += half / p.inertia[i] * p.torque[i];
            p.rotation[i] += dt * p.omega[i];
        }
    }

    fn correct(&mut self, p: &mut Particles, dt: Real) {
        let half = 0.5 * dt;
        for i in 0..p.len() {
            p.velocity[i] += half / p.mass[i] * p.force[i];
            p.omega[i] += half / p.inertia[i] * p.torque[i];
        }
    }

    fn heap_bytes(&self) -> usize {
        0
    }
}
