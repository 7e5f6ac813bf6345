//! A case: one scene (materials, particles, walls, time stepping) and what to compare on it,
//! read from a case file (`cases/*.toml`), so that gbpm, the LIGGGHTS deck and the YADE script
//! all start from the same bits (SPEC section 5). A file with a `[sweep]` expands into one
//! case per point.
//!
//! - [`file`]: the file's schema;
//! - [`load`]: reading, sweeping and checking it (errors name file, line and field);
//! - [`materials`]: the materials and pair values, and the contact law of every pair;
//! - [`particles`]: the spheres from lists, files and generators.

pub mod file;
pub mod load;
pub mod materials;
pub mod particles;

pub use load::{load, load_str};
pub use materials::Materials;

use crate::compare::observe::Observable;
use crate::forces::ForceField;
use crate::integrate::{self, CorrectorSet};
use crate::neighbour;
use crate::particles::Particles;
use crate::scenario::Scenario;
use crate::simulation::{Domain, Simulation};
use crate::walls::Wall;
use crate::{Real, Result, Vec3, sandfill};
use std::path::PathBuf;

/// A runnable case: one point of a case file's sweep.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its name: the file's, with the sweep point appended (`NAME/angle_deg=30`).
    pub name: String,
    /// The file it came from (none for a case built from a sand-fill scenario).
    pub source: Option<PathBuf>,
    /// The swept parameters' values at this point, in the file's order.
    pub point: Vec<(String, Real)>,
    /// Initial state (all codes start from these bits).
    pub particles: Particles,
    /// Materials and pair values.
    pub materials: Materials,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Gravitational acceleration, m/s^2.
    pub gravity: Vec3,
    /// Time step, s.
    pub dt: Real,
    /// Steps to run.
    pub steps: u64,
    /// A state dump every this many steps (and at step 0).
    pub dump_every: u64,
    /// The box particles must stay in; also the reference codes' simulation box.
    pub domain: Domain,
    /// gbpm's integrator.
    pub integrator: String,
    /// gbpm's neighbour search.
    pub search: String,
    /// What is compared.
    pub observables: Vec<Observable>,
    /// Set when the case raised the dt bound above 1/10 of the contact time: the bound used,
    /// as a fraction of the contact time.
    pub dt_fraction_raised: Option<Real>,
}

impl Case {
    /// The sand fill of a scenario (SPEC section 4) as a case, for the bench's reference runs.
    pub fn from_scenario(s: &Scenario) -> Case {
        let fill = sandfill::build(s);
        Case {
            name: format!("sandfill-{}", s.particles.count),
            source: None,
            point: Vec::new(),
            particles: fill.particles,
            materials: Materials::from_scenario(&s.contact, s.particles.density),
            walls: fill.walls,
            gravity: Vec3::new(0.0, 0.0, -s.time.gravity),
            dt: s.time.dt,
            steps: s.steps(),
            dump_every: 100,
            domain: fill.domain,
            integrator: s.run.integrator.clone(),
            search: s.run.search.clone(),
            observables: Vec::new(),
            dt_fraction_raised: None,
        }
    }

    /// Steps between state frames: every dump when some observable reads every frame, the
    /// first and last otherwise (statistics of a fill need only its end).
    pub fn frame_every(&self) -> u64 {
        if self.observables.iter().any(|o| o.quantity.every_frame()) {
            self.dump_every
        } else {
            self.steps
        }
    }

    /// A name fit for a folder: the sweep point's `/` and `=` made `-` and `_`.
    pub fn folder_name(&self) -> String {
        self.name.replace('/', "--").replace('=', "_")
    }

    /// The same case with a time step `k` times larger (and `k` times fewer steps and dumps):
    /// named `NAME-dtKx`, for convergence studies against the reference codes.
    pub fn with_dt_scale(mut self, k: u64) -> Case {
        if k > 1 {
            self.name = format!("{}-dt{k}x", self.name);
            self.dt *= k as Real;
            self.steps /= k;
            self.dump_every = (self.dump_every / k).max(1);
        }
        self
    }

    /// Verlet-list skin used by the reference codes' decks, m: half a radius, LIGGGHTS's usual
    /// choice for granular runs (it only changes how often lists are rebuilt, not the physics).
    pub fn skin(&self) -> Real {
        0.5 * self.particles.max_radius()
    }

    /// The force field of this case.
    pub fn forces(&self) -> ForceField {
        ForceField {
            laws: self.materials.table(),
            walls: self.walls.clone(),
            gravity: self.gravity,
        }
    }

    /// A gbpm simulation of this case with `integrator` and `search`.
    pub fn simulation(&self, integrator: &str, search: &str) -> Result<Simulation> {
        let integ = integrate::by_name(integrator, CorrectorSet::VelocityDependent)?;
        let search =
            neighbour::for_contacts(search, &self.particles, self.domain.min, self.domain.max)?;
        Simulation::new(
            self.particles.clone(),
            self.forces(),
            integ,
            search,
            self.domain,
            self.dt,
        )
    }
}

/// The commented example case file printed by `gbpm case --example` (`cases/example.toml`).
pub const EXAMPLE: &str = include_str!("../../cases/example.toml");
