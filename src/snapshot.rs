//! Everything the next step of a [`Simulation`] reads, as plain data: the particles' state and
//! last forces, the integrator's carried derivatives, the tangential springs of pairs and
//! walls, the step and time. A simulation built from the same set-up and given a snapshot back
//! continues with the same bits as the one the snapshot was taken from (`tests/run/restart.rs`);
//! the search structure is not part of it, since no result depends on which candidates it
//! returns (the guarantee of [`crate::neighbour`]).

use crate::flow::FlowCounts;
use crate::particles::{Carried, PerParticle, Renumbering};
use crate::simulation::Simulation;
use crate::{Real, Vec3};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Vectors as the doubles they hold: the serialised form of a `[Vec3]`, borrowed when written
/// and owned when read.
pub type Vectors<'a> = Cow<'a, [[Real; 3]]>;

/// A simulation's state between two steps; see the module documentation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot<'a> {
    /// Steps done.
    pub step: u64,
    /// Simulated time, s.
    pub time: Real,
    /// Time step, s.
    pub dt: Real,
    /// Radius, mass, inertia and material of every particle: constants of the set-up, kept
    /// to check that the simulation given the snapshot back is the same one.
    pub radius: Cow<'a, [Real]>,
    /// Mass, kg.
    pub mass: Cow<'a, [Real]>,
    /// Moment of inertia, kg m^2.
    pub inertia: Cow<'a, [Real]>,
    /// Material index.
    pub material: Cow<'a, [u16]>,
    /// Positions, m.
    pub position: Vectors<'a>,
    /// Velocities, m/s.
    pub velocity: Vectors<'a>,
    /// Rotation vectors, rad.
    pub rotation: Vectors<'a>,
    /// Angular velocities, rad/s.
    pub omega: Vectors<'a>,
    /// Forces of the last evaluation (velocity Verlet's next half kick reads them), N.
    pub force: Vectors<'a>,
    /// Torques of the last evaluation, N m.
    pub torque: Vectors<'a>,
    /// The integrator's carried state, in its own layout (Gear: the higher derivatives of
    /// position and rotation; Verlet: none).
    pub carried: Vec<Vectors<'a>>,
    /// Touching pairs (i < j, sorted) and their tangential springs, m.
    pub pair_springs: Vec<((u32, u32), [Real; 3])>,
    /// Touching (particle, wall) contacts, sorted, and their springs, m.
    pub wall_springs: Vec<((u32, u32), [Real; 3])>,
    /// What insertion and outlets did up to this step.
    pub flow: FlowCounts,
}

fn vectors(v: &[Vec3]) -> Vectors<'_> {
    Cow::Borrowed(bytemuck::cast_slice(v))
}

fn owned(v: &[[Real; 3]]) -> Vec<Vec3> {
    v.iter().map(|c| Vec3::from(*c)).collect()
}

impl Simulation {
    /// The state the next step reads, borrowed from the simulation.
    pub fn snapshot(&self) -> Snapshot<'_> {
        let p = &self.particles;
        let mut springs = (self.contacts.carried().keyed.into_iter()).map(Cow::into_owned);
        Snapshot {
            step: self.step,
            time: self.time,
            dt: self.dt(),
            radius: Cow::Borrowed(&p.radius),
            mass: Cow::Borrowed(&p.mass),
            inertia: Cow::Borrowed(&p.inertia),
            material: Cow::Borrowed(&p.material),
            position: vectors(&p.position),
            velocity: vectors(&p.velocity),
            rotation: vectors(&p.rotation),
            omega: vectors(&p.omega),
            force: vectors(&p.force),
            torque: vectors(&p.torque),
            carried: self
                .integrator
                .carried()
                .columns
                .into_iter()
                .map(vectors)
                .collect(),
            pair_springs: springs.next().unwrap_or_default(),
            wall_springs: springs.next().unwrap_or_default(),
            flow: self.flow,
        }
    }

    /// Puts `s` back: from here the simulation steps as the one `s` was taken from. The
    /// simulation must be built from the same set-up (same particles and constants, the same
    /// integrator and time step); otherwise an error says what differs and nothing is changed.
    /// A run whose spheres come and go (insertions, outlets) holds other spheres than its
    /// set-up: its snapshot's particle set replaces the set-up's, and a snapshot that does not
    /// fit the integrator leaves the simulation unfit to step (the error says so).
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), String> {
        let changing = self.domain.has_outlets() || !self.insertions().is_empty();
        // Even at the same count: the spheres that came and went need not be the same.
        if changing {
            self.take_particle_set(s)?;
        }
        let p = &self.particles;
        let n = p.len();
        if s.radius.len() != n {
            return Err(format!(
                "it holds {} particles, this set-up {n}",
                s.radius.len()
            ));
        }
        if s.dt.to_bits() != self.dt().to_bits() {
            return Err(format!(
                "its time step is {:e} s, this set-up's {:e} s",
                s.dt,
                self.dt()
            ));
        }
        for (what, theirs, ours) in [
            ("radius", &s.radius[..], &p.radius[..]),
            ("mass", &s.mass[..], &p.mass[..]),
            ("inertia", &s.inertia[..], &p.inertia[..]),
        ] {
            if let Some(i) = (0..n).find(|&i| theirs[i].to_bits() != ours[i].to_bits()) {
                return Err(format!("particle {i}'s {what} differs from this set-up's"));
            }
        }
        if s.material[..] != p.material[..] {
            return Err("the particles' materials differ from this set-up's".into());
        }
        let columns = [
            &s.position,
            &s.velocity,
            &s.rotation,
            &s.omega,
            &s.force,
            &s.torque,
        ];
        if columns.iter().any(|c| c.len() != n) {
            return Err("a state column does not have one row per particle".into());
        }
        let within = |&((i, j), _): &((u32, u32), [Real; 3])| (i as usize) < n && (j as usize) < n;
        let walls = self.forces.walls.len();
        let wall_within = |&((i, key), _): &((u32, u32), [Real; 3])| {
            (i as usize) < n && ((key / crate::walls::SLOTS_PER_WALL) as usize) < walls
        };
        let sorted = |v: &[((u32, u32), [Real; 3])]| v.windows(2).all(|w| w[0].0 < w[1].0);
        let pairs_sound = s.pair_springs.iter().all(within)
            && s.pair_springs.iter().all(|((i, j), _)| i < j)
            && sorted(&s.pair_springs);
        if !pairs_sound || !s.wall_springs.iter().all(wall_within) || !sorted(&s.wall_springs) {
            return Err("its contact springs name particles or walls this set-up lacks".into());
        }
        let carried = Carried {
            columns: s.carried.iter().map(|c| bytemuck::cast_slice(c)).collect(),
            keyed: Vec::new(),
        };
        self.integrator.restore_carried(&self.particles, &carried)?;
        let p = &mut self.particles;
        p.position = owned(&s.position);
        p.velocity = owned(&s.velocity);
        p.rotation = owned(&s.rotation);
        p.omega = owned(&s.omega);
        p.force = owned(&s.force);
        p.torque = owned(&s.torque);
        let springs = Carried {
            columns: Vec::new(),
            keyed: vec![
                Cow::Borrowed(&s.pair_springs),
                Cow::Borrowed(&s.wall_springs),
            ],
        };
        self.contacts.restore_carried(&self.particles, &springs)?;
        self.step = s.step;
        self.time = s.time;
        self.flow = s.flow;
        // The contacts of the last pass (the summary's coordination); the search's counts
        // come with the next step.
        self.stats = crate::simulation::StepStats {
            contacts: s.pair_springs.len(),
            ..Default::default()
        };
        Ok(())
    }

    /// The constants of `s`'s spheres in place of the set-up's, the integrator sized for them: the first half of restoring a run whose particle set changed.
    fn take_particle_set(&mut self, s: &Snapshot) -> Result<(), String> {
        let m = s.radius.len();
        if [
            s.mass.len(),
            s.inertia.len(),
            s.material.len(),
            s.force.len(),
            s.torque.len(),
        ]
        .iter()
        .any(|&l| l != m)
        {
            return Err("a constant column does not have one row per particle".into());
        }
        let sound = |v: &[Real]| v.iter().all(|x| x.is_finite() && *x > 0.0);
        if !(sound(&s.radius) && sound(&s.mass) && sound(&s.inertia)) {
            return Err("a radius, mass or inertia is not finite and positive".into());
        }
        let laws = self.forces.laws.materials();
        if let Some(i) = s.material.iter().position(|&k| usize::from(k) >= laws) {
            return Err(format!("particle {i}'s material is not of this set-up"));
        }
        let before = self.particles.len();
        let p = &mut self.particles;
        p.radius = s.radius.to_vec();
        p.mass = s.mass.to_vec();
        p.inertia = s.inertia.to_vec();
        p.material = s.material.to_vec();
        for v in [
            &mut p.position,
            &mut p.velocity,
            &mut p.rotation,
            &mut p.omega,
        ] {
            v.resize(m, Vec3::zeros());
        }
        p.force = owned(&s.force);
        p.torque = owned(&s.torque);
        let all_new = Renumbering {
            survivors: Vec::new(),
            before,
            after: m,
        };
        self.integrator.renumber(&self.particles, &all_new);
        Ok(())
    }
}
