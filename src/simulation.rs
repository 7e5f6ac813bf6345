//! The simulation and its step, in one fixed order:
//!
//! 1. integrator predict (Gear predictor, or Verlet's half kick and drift);
//! 2. neighbour search: update the structure, collect candidate pairs;
//! 3. narrow phase: keep touching pairs, sorted by (i, j) (the canonical order);
//! 4. force pass: pair contacts, wall contacts, gravity;
//! 5. integrator correct, and centres that left through a periodic face brought back;
//! 6. check the new state (finite, inside the domain), block by block as the corrector
//!    leaves it; on failure the step is not counted (nothing of the state before it is kept:
//!    a run replays to it, [`crate::run::step_and_write`]);
//! 7. after a sound step, spheres past an outlet leave and insertion batches add theirs
//!    ([`crate::flow`]).

use crate::contact::ContactStore;
use crate::contact::geometry::sphere_sphere;
pub use crate::domain::Domain;
use crate::flow::{FlowCounts, Insertion};
use crate::forces::{ForceField, PassAt};
use crate::integrate::Integrator;
use crate::neighbour::narrow::{Candidates, NarrowPhase};
use crate::neighbour::{BruteForce, NeighbourSearch};
use crate::particles::{Particles, PerParticle, Renumbering};
use crate::walls::WallLoad;
use crate::{Error, Real, Result, Vec3};
use rayon::prelude::*;
use std::time::Instant;

/// Particles per parallel task of the state check.
const CHECK_CHUNK: usize = 1024;

/// True when every component of `v` is finite (counted, as [`Domain::holds_all`]).
fn all_finite(v: &[Vec3]) -> bool {
    let components: &[Real] = bytemuck::cast_slice(v);
    let bad = components
        .iter()
        .fold(0u32, |n, c| n + u32::from(!c.is_finite()));
    bad == 0
}

/// Counts of the last step's search and narrow phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Candidate pairs returned by the search.
    pub candidates: usize,
    /// Candidates farther apart than the search radius.
    pub false_neighbours: usize,
    /// Touching particle pairs.
    pub contacts: usize,
}

/// Wall time spent in each phase of the step since the start, s: the split LIGGGHTS prints
/// after a run (Pair, Neigh, Modify), so that the two codes' profiles read side by side.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PhaseTimes {
    /// Integrator predict and correct (LIGGGHTS: the nve/sphere part of Modify).
    pub integrate_s: Real,
    /// Search update and candidate pairs (LIGGGHTS: Neigh).
    pub search_s: Real,
    /// Narrow phase: distance test and canonical sort of the touching pairs.
    pub narrow_s: Real,
    /// Force pass: the contact law on pairs (LIGGGHTS: Pair).
    pub force_s: Real,
    /// The per-particle part of the force pass: wall contacts and loads, gravity, the sums
    /// (LIGGGHTS: the wall and gravity fixes, part of Modify).
    #[serde(default)]
    pub walls_s: Real,
    /// State checks after a failed one: the search for the particle to name. (The check
    /// runs in the corrector's sweep, in `integrate_s`.)
    pub check_s: Real,
}

impl PhaseTimes {
    /// Sum of the phases, s.
    pub fn total_s(&self) -> Real {
        self.integrate_s
            + self.search_s
            + self.narrow_s
            + self.force_s
            + self.walls_s
            + self.check_s
    }
}

/// Seconds since `*t`, and moves `*t` to now.
fn lap(t: &mut Instant) -> Real {
    let now = Instant::now();
    let s = (now - *t).as_secs_f64();
    *t = now;
    s
}

/// A running DEM simulation.
pub struct Simulation {
    /// The spheres.
    pub particles: Particles,
    /// Law, walls, gravity.
    pub forces: ForceField,
    /// Contact histories.
    pub contacts: ContactStore,
    /// Time integrator.
    pub integrator: Box<dyn Integrator>,
    /// Neighbour search.
    pub search: Box<dyn NeighbourSearch>,
    /// Where particles must stay.
    pub domain: Domain,
    /// Time step, s: fixed at [`Simulation::new`] (the integrator keeps it from its start).
    dt: Real,
    /// Steps done.
    pub step: u64,
    /// Simulated time, s.
    pub time: Real,
    /// Counts of the last step.
    pub stats: StepStats,
    /// Check every step that the search missed no neighbour (against brute force).
    pub check_search: bool,
    /// Wall time per phase of [`step`](Self::step), accumulated.
    pub phase_times: PhaseTimes,
    /// The load on each wall at the last force pass, in wall order.
    pub wall_loads: Vec<WallLoad>,
    /// Where spheres are added during the run (see [`Simulation::with_insertions`]).
    insertions: Vec<Insertion>,
    /// What insertion and outlets did so far.
    pub flow: FlowCounts,
    candidates: Vec<(u32, u32)>,
    narrow: NarrowPhase,
    /// Overlapping pairs of the last narrow phase, sorted.
    touching: Vec<(u32, u32)>,
}

impl Simulation {
    /// Sets up a simulation: checks the initial state (finite, inside the domain, no overlap
    /// between spheres or with a wall), evaluates the initial forces without advancing the
    /// tangential springs (as LIGGGHTS's set-up does) and starts the integrator.
    pub fn new(
        particles: Particles,
        forces: ForceField,
        integrator: Box<dyn Integrator>,
        search: Box<dyn NeighbourSearch>,
        domain: Domain,
        dt: Real,
    ) -> Result<Self> {
        let mut sim = Simulation {
            contacts: ContactStore::default(),
            particles,
            forces,
            integrator,
            search,
            domain,
            dt,
            step: 0,
            time: 0.0,
            stats: StepStats::default(),
            check_search: false,
            phase_times: PhaseTimes::default(),
            candidates: Vec::new(),
            narrow: NarrowPhase::default(),
            touching: Vec::new(),
            wall_loads: Vec::new(),
            insertions: Vec::new(),
            flow: FlowCounts::default(),
        };
        sim.check_state()?;
        sim.evaluate_forces(false)?;
        sim.check_initial_overlaps()?;
        sim.integrator.start(&sim.particles, dt);
        Ok(sim)
    }

    /// The time step, s, fixed at set-up: nothing changes it after the integrator started
    /// on it (Gear's coefficients are scaled by it).
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// Adds spheres during the run through `insertions`; an error when one inserts spheres
    /// larger than the search was built for (its radius is the contact distance of the
    /// largest spheres).
    pub fn with_insertions(mut self, insertions: Vec<Insertion>) -> Result<Self> {
        let reach = self.search.radius();
        for (k, ins) in insertions.iter().enumerate() {
            if 2.0 * ins.radius.largest > reach * (1.0 + 1e-12) {
                return Err(Error::Field {
                    field: format!("insert[{k}].radius"),
                    reason: format!(
                        "its largest radius {:e} m exceeds half the search radius {reach:e} m: \
                         build the search for the largest sphere the run will hold",
                        ins.radius.largest
                    ),
                });
            }
        }
        self.insertions = insertions;
        Ok(self)
    }

    /// The insertions of the run.
    pub fn insertions(&self) -> &[Insertion] {
        &self.insertions
    }

    /// Spheres past an outlet leave (counted), then the insertion batches due after this
    /// step add theirs; everything holding per-particle state is renumbered.
    fn exchange(&mut self) {
        let domain = self.domain;
        let due = self
            .insertions
            .iter()
            .any(|i| i.batch_after(self.step).is_some());
        let leaving =
            domain.has_outlets() && self.particles.position.iter().any(|x| domain.discharges(x));
        if !due && !leaving {
            return;
        }
        let before = self.particles.len();
        let p = &self.particles;
        let (mut survivors, mut mass) = (Vec::with_capacity(before), 0.0);
        for i in 0..before {
            if leaving && domain.discharges(&p.position[i]) {
                self.flow.discharged += 1;
                mass += p.mass[i];
            } else {
                survivors.push(i as u32);
            }
        }
        if leaving {
            self.flow.discharged_mass_kg += mass;
            self.particles.keep(&survivors);
        }
        let periodic = domain.periodic();
        for ins in &self.insertions {
            if let Some(batch) = ins.batch_after(self.step) {
                let p = &mut self.particles;
                let first = p.len();
                let (placed, missed) =
                    ins.place(batch, self.dt, p, &self.forces.walls, self.time, &periodic);
                // Clear of every sphere and wall, a new sphere feels gravity alone.
                for i in first..p.len() {
                    p.force[i] = p.mass[i] * self.forces.gravity;
                }
                self.flow.inserted += placed;
                self.flow.missed += missed;
            }
        }
        let after = self.particles.len();
        if !leaving && after == before {
            return;
        }
        let change = Renumbering {
            survivors,
            before,
            after,
        };
        self.contacts.renumber(&self.particles, &change);
        self.integrator.renumber(&self.particles, &change);
        self.search.renumber(&self.particles, &change);
    }

    /// Any overlap of the initial state: a touching pair of the set-up's force pass (the
    /// search's contract, never a miss, makes that exact), or a sphere touching a wall.
    fn check_initial_overlaps(&self) -> Result<()> {
        let p = &self.particles;
        // The touching pairs of the set-up's force pass, in canonical order: the first is
        // reported. (Not a list of candidates of its own: at 1e6 spheres in a sparse lattice
        // that list alone was 27 MB of the run's peak memory.)
        if let Some(&(i, j)) = self.touching.first() {
            let (i, j) = (i as usize, j as usize);
            // j's image nearest to i.
            let periodic = self.domain.periodic();
            let xj = p.position[i] - periodic.image(p.position[i] - p.position[j]);
            let overlap = sphere_sphere(&p.position[i], p.radius[i], &xj, p.radius[j])
                .map_or(0.0, |g| g.overlap);
            return Err(Error::InitialOverlap { i, j, overlap });
        }
        for i in 0..p.len() {
            for w in &self.forces.walls {
                let placed = w.at(self.step as Real * self.dt);
                if let Some(touch) = placed.shape.touch(&p.position[i], p.radius[i]) {
                    return Err(Error::Run {
                        step: self.step,
                        particle: i,
                        reason: format!(
                            "initial state overlaps {} by {:.3e} m",
                            w.describe(),
                            touch.geometry.overlap
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// Search, narrow phase and force pass at the current state.
    fn evaluate_forces(&mut self, shear_update: bool) -> Result<()> {
        let mut clock = Instant::now();
        let p = &self.particles;
        self.search.update(&p.position);
        let candidates =
            Candidates::gather(self.search.as_ref(), &p.position, &mut self.candidates);
        let search_s = lap(&mut clock);
        self.phase_times.search_s += search_s;
        let counts = self.narrow.run(
            candidates,
            &p.position,
            &p.radius,
            self.search.radius(),
            &self.domain.periodic(),
            &mut self.touching,
        );
        self.stats = StepStats {
            candidates: counts.candidates,
            false_neighbours: counts.false_neighbours,
            contacts: self.touching.len(),
        };
        let narrow_s = lap(&mut clock);
        self.phase_times.narrow_s += narrow_s;
        self.search.observe_cost(search_s + narrow_s);
        if self.check_search {
            self.verify_search()?;
            lap(&mut clock);
        }
        let at = PassAt {
            dt: self.dt,
            time: self.step as Real * self.dt,
            shear_update,
            periodic: self.domain.periodic(),
        };
        let pass =
            (self.forces).evaluate(&mut self.particles, &self.touching, &mut self.contacts, &at);
        self.wall_loads = pass.wall_loads;
        self.phase_times.force_s += lap(&mut clock) - pass.walls_s;
        self.phase_times.walls_s += pass.walls_s;
        Ok(())
    }

    /// Compares the candidates with the exact neighbour set; a miss is an error.
    fn verify_search(&self) -> Result<()> {
        let p = &self.particles;
        let eps = self.search.radius();
        let candidates = Candidates::of(self.search.as_ref(), &self.candidates);
        let mut found = candidates.to_vec();
        found
            .iter_mut()
            .for_each(|p| *p = (p.0.min(p.1), p.0.max(p.1)));
        found.sort_unstable();
        let periodic = self.domain.periodic();
        let mut exact = BruteForce::new(eps).in_box(periodic);
        exact.update(&p.position);
        let mut truth = Vec::new();
        exact.candidate_pairs(&p.position, &mut truth);
        for (i, j) in truth {
            if found.binary_search(&(i, j)).is_err() {
                let (xi, xj) = (p.position[i as usize], p.position[j as usize]);
                let distance = periodic.image(xi - xj).norm();
                return Err(Error::MissedNeighbour {
                    step: self.step,
                    search: self.search.name().into(),
                    i: i as usize,
                    j: j as usize,
                    distance,
                    radius: eps,
                });
            }
        }
        Ok(())
    }

    /// True when every centre is inside the domain and every velocity and angular velocity
    /// finite: one pass over the three, without a branch (a NaN fails the comparisons).
    /// Non-finite forces and torques reach the velocities in the same step's correction, so
    /// they need no test of their own.
    fn state_is_sound(&self) -> bool {
        let (p, domain) = (&self.particles, &self.domain);
        let blocks = (p.position.par_chunks(CHECK_CHUNK))
            .zip(p.velocity.par_chunks(CHECK_CHUNK))
            .zip(p.omega.par_chunks(CHECK_CHUNK))
            .with_max_len(1);
        blocks.all(|((x, v), omega)| domain.holds_all(x) & all_finite(v) & all_finite(omega))
    }

    /// First particle whose state is not finite or whose centre left the domain.
    fn check_state(&self) -> Result<()> {
        if self.state_is_sound() {
            return Ok(());
        }
        let p = &self.particles;
        for i in 0..p.len() {
            let values = [
                &p.position[i],
                &p.velocity[i],
                &p.omega[i],
                &p.force[i],
                &p.torque[i],
            ];
            if values.iter().any(|v| !v.iter().all(|c| c.is_finite())) {
                return Err(Error::Run {
                    step: self.step,
                    particle: i,
                    reason: format!(
                        "non-finite state: x = {:?}, v = {:?}, omega = {:?}",
                        p.position[i].as_slice(),
                        p.velocity[i].as_slice(),
                        p.omega[i].as_slice()
                    ),
                });
            }
            if !self.domain.contains(&p.position[i]) {
                return Err(Error::Run {
                    step: self.step,
                    particle: i,
                    reason: format!(
                        "left the domain [{:?}, {:?}] m: x = {:?} m",
                        self.domain.min.as_slice(),
                        self.domain.max.as_slice(),
                        p.position[i].as_slice()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Advances one step. On error, `step` and `time` are those the failing step started
    /// from, and the particles and contacts are as the failed step left them (for a look at
    /// what went wrong; stepping on from there is meaningless). The state before the step is
    /// not kept, which saves a copy of the kinematics (96 B a particle) written every step: a
    /// run gets its last good state back by replaying ([`crate::run::step_and_write`]).
    pub fn step(&mut self) -> Result<()> {
        let mut clock = Instant::now();
        self.integrator.predict(&mut self.particles);
        self.phase_times.integrate_s += lap(&mut clock);
        self.step += 1;
        let outcome = self.evaluate_forces(true).and_then(|_| {
            let mut clock = Instant::now();
            // Each block is wrapped into a periodic box and checked as the corrector leaves
            // it (the state is not read a second time); the slow search for the particle
            // to name only after a failure.
            let domain = self.domain;
            let periodic = domain.periodic();
            let sound = move |x: &mut [Vec3], v: &[Vec3], omega: &[Vec3]| {
                periodic.wrap_all(x);
                domain.holds_all(x) & all_finite(v) & all_finite(omega)
            };
            let sound = (self.integrator).correct_checked(&mut self.particles, &sound);
            self.phase_times.integrate_s += lap(&mut clock);
            let checked = if sound { Ok(()) } else { self.check_state() };
            self.phase_times.check_s += lap(&mut clock);
            checked
        });
        match outcome {
            Ok(()) => {
                self.time = self.step as Real * self.dt;
                self.exchange();
                Ok(())
            }
            Err(e) => {
                self.step -= 1;
                Err(e)
            }
        }
    }

    /// Gives back the memory of a simulation whose step failed (spheres, contacts, search,
    /// the integrator's carried state), keeping its counters and phase times, so that a replay
    /// can be built beside it without two states held at once. It holds no sphere after.
    pub fn free_state(&mut self) {
        let before = self.particles.len();
        self.particles = Particles::default();
        let none = Renumbering {
            survivors: Vec::new(),
            before,
            after: 0,
        };
        self.integrator.renumber(&self.particles, &none);
        self.contacts = ContactStore::default();
        self.search = Box::new(BruteForce::new(self.search.radius()));
        (self.candidates, self.touching) = (Vec::new(), Vec::new());
        self.narrow = NarrowPhase::default();
    }

    /// Runs `steps` steps, calling `observe` after each.
    pub fn run(&mut self, steps: u64, mut observe: impl FnMut(&Simulation)) -> Result<()> {
        for _ in 0..steps {
            self.step()?;
            observe(self);
        }
        Ok(())
    }

    /// Heap bytes of the whole simulation state (particles, integrator, search, contacts).
    pub fn heap_bytes(&self) -> usize {
        let p = &self.particles;
        let scalars = (p.radius.capacity() + p.mass.capacity() + p.inertia.capacity()) * 8;
        let vectors = [
            &p.position,
            &p.velocity,
            &p.rotation,
            &p.omega,
            &p.force,
            &p.torque,
        ]
        .iter()
        .map(|v| v.capacity() * std::mem::size_of::<Vec3>())
        .sum::<usize>();
        scalars
            + vectors
            + self.integrator.heap_bytes()
            + self.search.heap_bytes()
            + self.contacts.heap_bytes()
    }
}
