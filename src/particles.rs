//! Spheres: constant properties and the state the force pass reads and writes.
//!
//! Stored as structure of arrays, indexed by particle id, so the force pass and the
//! integrators stream through memory.

use crate::{Real, Vec3};
use std::borrow::Cow;

/// A material's index: a particle's or a wall's, into the force field's
/// [`crate::contact::LawTable`].
pub type Material = u16;

/// Moment of inertia factor of a solid sphere, I = 2/5 m r^2.
pub const SPHERE_INERTIA_FACTOR: Real = 0.4;

/// N spheres: properties, state at the point where forces are evaluated, and the forces.
#[derive(Debug, Clone, Default)]
pub struct Particles {
    /// Radius, m.
    pub radius: Vec<Real>,
    /// Mass, kg.
    pub mass: Vec<Real>,
    /// Moment of inertia about the centre, kg m^2.
    pub inertia: Vec<Real>,
    /// Centre position, m.
    pub position: Vec<Vec3>,
    /// Velocity, m/s.
    pub velocity: Vec<Vec3>,
    /// Accumulated rotation vector phi (integral of omega), rad. Spheres' forces do not depend
    /// on it; it is integrated so that rotation is handled like translation.
    pub rotation: Vec<Vec3>,
    /// Angular velocity, rad/s.
    pub omega: Vec<Vec3>,
    /// Total force of the last force evaluation, N.
    pub force: Vec<Vec3>,
    /// Total torque of the last force evaluation, N m.
    pub torque: Vec<Vec3>,
    /// Material index into the force field's [`crate::contact::LawTable`].
    pub material: Vec<Material>,
}

impl Particles {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set with room for `n` spheres (so that a set built sphere by sphere holds no
    /// more than it needs).
    pub fn with_capacity(n: usize) -> Self {
        Particles {
            radius: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
            position: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            rotation: Vec::with_capacity(n),
            omega: Vec::with_capacity(n),
            force: Vec::with_capacity(n),
            torque: Vec::with_capacity(n),
            material: Vec::with_capacity(n),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.radius.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }

    /// Adds a sphere of material 0, radius `radius` (m) and density `density` (kg/m^3);
    /// returns its id.
    pub fn push(
        &mut self,
        radius: Real,
        density: Real,
        position: Vec3,
        velocity: Vec3,
        omega: Vec3,
    ) -> usize {
        self.push_material(0, radius, density, position, velocity, omega)
    }

    /// Adds a sphere of material `material`; see [`Self::push`].
    pub fn push_material(
        &mut self,
        material: Material,
        radius: Real,
        density: Real,
        position: Vec3,
        velocity: Vec3,
        omega: Vec3,
    ) -> usize {
        self.material.push(material);
        let mass = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) * density;
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia
            .push(SPHERE_INERTIA_FACTOR * mass * radius * radius);
        self.position.push(position);
        self.velocity.push(velocity);
        self.rotation.push(Vec3::zeros());
        self.omega.push(omega);
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.len() - 1
    }

    /// Keeps only the particles `survivors` (increasing old indices), in that order.
    pub fn keep(&mut self, survivors: &[u32]) {
        fn pick<T: Copy>(v: &mut Vec<T>, survivors: &[u32]) {
            for (new, &old) in survivors.iter().enumerate() {
                v[new] = v[old as usize];
            }
            v.truncate(survivors.len());
        }
        pick(&mut self.radius, survivors);
        pick(&mut self.mass, survivors);
        pick(&mut self.inertia, survivors);
        pick(&mut self.material, survivors);
        for v in [
            &mut self.position,
            &mut self.velocity,
            &mut self.rotation,
            &mut self.omega,
            &mut self.force,
            &mut self.torque,
        ] {
            pick(v, survivors);
        }
    }

    /// Largest radius, m (0 when empty).
    pub fn max_radius(&self) -> Real {
        self.radius.iter().copied().fold(0.0, Real::max)
    }

    /// Translational kinetic energy, J.
    pub fn kinetic_energy(&self) -> Real {
        self.mass
            .iter()
            .zip(&self.velocity)
            .map(|(m, v)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// Rotational kinetic energy, J.
    pub fn rotational_energy(&self) -> Real {
        self.inertia
            .iter()
            .zip(&self.omega)
            .map(|(i, w)| 0.5 * i * w.norm_squared())
            .sum()
    }
}

/// A change of the particle set: the old particles kept, in order (new index = position in
/// the list), then new ones appended from `survivors.len()`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Renumbering {
    /// The old indices of the particles kept, increasing.
    pub survivors: Vec<u32>,
    /// The number of particles before the change.
    pub before: usize,
    /// The number after (survivors and the appended new ones).
    pub after: usize,
}

impl Renumbering {
    /// Each old index's new one, or `None` for a removed particle.
    pub fn new_index(&self) -> Vec<Option<u32>> {
        let mut map = vec![None; self.before];
        for (new, &old) in self.survivors.iter().enumerate() {
            map[old as usize] = Some(new as u32);
        }
        map
    }
}

/// A (particle, particle) or (particle, wall) key and the spring it holds, m.
pub type Keyed = ((u32, u32), [Real; 3]);

/// What a holder of per-particle state carries across a checkpoint, in its own layout:
/// columns of vectors (Gear's higher derivatives) and sorted keyed lists (the contact
/// springs). Borrowed from the holder when saved, from the checkpoint when put back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Carried<'a> {
    /// Columns of vectors.
    pub columns: Vec<&'a [Vec3]>,
    /// Lists of keyed springs, each sorted by key.
    pub keyed: Vec<Cow<'a, [Keyed]>>,
}

/// State kept per particle beside [`Particles`], by the integrators, the contact store and
/// the searches: the one interface through which it follows a change of the particle set,
/// crosses a checkpoint and is counted.
pub trait PerParticle {
    /// The particle set changed between two steps (see [`Renumbering`]; `p` is the new set):
    /// the survivors keep their state under their new index; an appended particle starts as
    /// a new one would.
    fn renumber(&mut self, p: &Particles, change: &Renumbering);
    /// Heap bytes held.
    fn heap_bytes(&self) -> usize;
    /// What must cross a checkpoint for the next step to give the same bits (by default
    /// nothing).
    fn carried(&self) -> Carried<'_> {
        Carried::default()
    }
    /// Puts back what [`carried`](Self::carried) gave, into a holder set up on the same
    /// particles `p` and time step; an error (and nothing changed) when the shapes differ.
    fn restore_carried(&mut self, _p: &Particles, carried: &Carried<'_>) -> Result<(), String> {
        if carried.columns.is_empty() && carried.keyed.is_empty() {
            Ok(())
        } else {
            Err("it carries state where this set-up keeps none".into())
        }
    }
}
