//! The named validation cases: one definition drives gbpm, the LIGGGHTS deck and the YADE
//! script, so that all three codes start from the same bits (SPEC section 5).

use crate::forces::ForceField;
use crate::integrate::{self, CorrectorSet};
use crate::neighbour;
use crate::particles::Particles;
use crate::scenario::{ContactSpec, ModelKind, Scenario};
use crate::simulation::{Domain, Simulation};
use crate::walls::{Wall, open_box};
use crate::{Error, Real, Result, Vec3, sandfill};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The case names accepted by `--case`.
pub const NAMES: [&str; 8] = [
    "two-sphere",
    "two-sphere-oblique",
    "sphere-wall",
    "sphere-wall-oblique",
    "cluster",
    "sandfill-706",
    "sandfill-4060",
    "two-sphere-hertz",
];

/// What a case is compared on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseKind {
    /// A few bodies over one collision: exact trajectories are meaningful.
    Collision,
    /// A small cluster: contact sets per dump, and the step where trajectories diverge.
    Cluster,
    /// A full sand fill: statistics only (granular flow is chaotic).
    SandFill {
        /// Box width, m (for the core region of the packing fraction).
        width: Real,
    },
}

/// A validation case: initial state, law, walls, time stepping and output cadence.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its name.
    pub name: String,
    /// What is compared.
    pub kind: CaseKind,
    /// Initial state (all codes start from these bits).
    pub particles: Particles,
    /// Density of every sphere, kg/m^3.
    pub density: Real,
    /// The contact law's parameters, as the decks need them.
    pub contact: ContactSpec,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Gravity along -z, m/s^2 (0: none).
    pub gravity: Real,
    /// Time step, s.
    pub dt: Real,
    /// Steps to run.
    pub steps: u64,
    /// A state dump every this many steps (and at step 0).
    pub dump_every: u64,
    /// The box particles must stay in; also the LIGGGHTS simulation box.
    pub domain: Domain,
    /// Scenario behind a sand-fill case.
    pub scenario: Option<Scenario>,
}

const R: Real = 1e-3;
const RHO: Real = 2500.0;

fn hooke() -> ContactSpec {
    Scenario::default().contact
}

fn collision(
    name: &str,
    bodies: &[(Vec3, Vec3, Vec3)],
    walls: Vec<Wall>,
    gravity: Real,
    steps: u64,
    contact: ContactSpec,
) -> Case {
    let mut particles = Particles::new();
    for (x, v, w) in bodies {
        particles.push(R, RHO, *x, *v, *w);
    }
    Case {
        name: name.into(),
        kind: CaseKind::Collision,
        particles,
        density: RHO,
        contact,
        walls,
        gravity,
        // t_c / 1600 for the sand-fill constants: fine enough that the integrators' first-order
        // error at contact onset (5e-3 in restitution at t_c / 160, measured) is below 1e-3.
        dt: 1e-7,
        steps: 10 * steps,
        dump_every: 100,
        domain: Domain {
            min: Vec3::repeat(-0.01),
            max: Vec3::repeat(0.01),
        },
        scenario: None,
    }
}

fn floor() -> Vec<Wall> {
    vec![Wall {
        axis: 2,
        position: 0.0,
        inward: 1.0,
    }]
}

/// A cluster of `n` spheres on a tight jittered lattice just above the floor of a small box,
/// with seeded random velocities: collisions start within a few hundred steps.
fn cluster(n: usize) -> Case {
    let columns = 3;
    let spacing = 2.1e-3;
    let width = columns as Real * spacing;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut particles = Particles::new();
    for id in 0..n {
        let (ix, iy, layer) = (
            id % columns,
            (id / columns) % columns,
            id / (columns * columns),
        );
        let lattice = Vec3::new(
            spacing / 2.0 + ix as Real * spacing,
            spacing / 2.0 + iy as Real * spacing,
            R + 0.05e-3 + layer as Real * spacing,
        );
        let mut jitter = |a: Real| rng.gen_range(-a..=a);
        let x = lattice + Vec3::new(jitter(0.04e-3), jitter(0.04e-3), jitter(0.02e-3));
        let v = Vec3::new(jitter(0.1), jitter(0.1), jitter(0.1));
        particles.push(R, RHO, x, v, Vec3::zeros());
    }
    Case {
        name: "cluster".into(),
        kind: CaseKind::Cluster,
        particles,
        density: RHO,
        contact: hooke(),
        walls: open_box(width),
        gravity: 9.81,
        dt: 1e-5,
        steps: 2000,
        dump_every: 20,
        domain: Domain {
            min: Vec3::zeros(),
            max: Vec3::new(width, width, 0.05),
        },
        scenario: None,
    }
}

/// The sand fill of SPEC section 4 at `n` particles with jitter seed `seed`.
pub fn sand_fill(n: usize, seed: u64) -> Case {
    let mut s = Scenario::default();
    s.particles.count = n;
    s.fill.seed = seed;
    let fill = sandfill::build(&s);
    Case {
        name: format!("sandfill-{n}"),
        kind: CaseKind::SandFill { width: fill.width },
        particles: fill.particles,
        density: s.particles.density,
        contact: s.contact.clone(),
        walls: fill.walls,
        gravity: s.time.gravity,
        dt: s.time.dt,
        steps: s.steps(),
        // Kinetic energy every 100 steps resolves its decay time to 1e-3 s; states are
        // compared at the end only (see `compare::frame_every`).
        dump_every: 100,
        domain: fill.domain,
        scenario: Some(s),
    }
}

/// The case called `name`.
pub fn by_name(name: &str) -> Result<Case> {
    let none = Vec3::zeros();
    Ok(match name {
        "two-sphere" => collision(
            name,
            &[
                (
                    Vec3::new(-R - 1e-6, 0.0, 0.0),
                    Vec3::new(0.5, 0.0, 0.0),
                    none,
                ),
                (
                    Vec3::new(R + 1e-6, 0.0, 0.0),
                    Vec3::new(-0.5, 0.0, 0.0),
                    none,
                ),
            ],
            vec![],
            0.0,
            400,
            hooke(),
        ),
        // Motion in the x-y plane with spins along z: the spins are normal to the plane of
        // motion, so YADE's twist rotation of the shear force (absent in LIGGGHTS) is zero.
        "two-sphere-oblique" => collision(
            name,
            &[
                (
                    Vec3::new(-1.1 * R, -0.4 * R, 0.0),
                    Vec3::new(1.0, 0.0, 0.0),
                    Vec3::new(0.0, 0.0, 100.0),
                ),
                (
                    Vec3::new(1.1 * R, 0.4 * R, 0.0),
                    Vec3::new(-1.0, 0.1, 0.0),
                    Vec3::new(0.0, 0.0, -30.0),
                ),
            ],
            vec![],
            0.0,
            600,
            hooke(),
        ),
        "sphere-wall" => collision(
            name,
            &[(
                Vec3::new(0.0, 0.0, R + 1e-6),
                Vec3::new(0.0, 0.0, -1.0),
                none,
            )],
            floor(),
            0.0,
            400,
            hooke(),
        ),
        "sphere-wall-oblique" => collision(
            name,
            &[(
                Vec3::new(0.0, 0.0, R + 1e-6),
                Vec3::new(0.6, 0.2, -1.0),
                Vec3::new(10.0, -40.0, 25.0),
            )],
            floor(),
            9.81,
            400,
            hooke(),
        ),
        "two-sphere-hertz" => {
            let mut c = hooke();
            c.model = ModelKind::Hertz;
            c.youngs_modulus = 1e9;
            c.poisson_ratio = 0.3;
            c.restitution = 0.5;
            collision(
                name,
                &[
                    (
                        Vec3::new(-R - 1e-6, 0.0, 0.0),
                        Vec3::new(0.1, 0.0, 0.0),
                        none,
                    ),
                    (
                        Vec3::new(R + 1e-6, 0.0, 0.0),
                        Vec3::new(-0.1, 0.0, 0.0),
                        none,
                    ),
                ],
                vec![],
                0.0,
                400,
                c,
            )
        }
        "cluster" => cluster(30),
        "sandfill-706" => sand_fill(706, 1),
        "sandfill-4060" => sand_fill(4060, 1),
        _ => {
            return Err(Error::UnknownName {
                kind: "case",
                name: name.into(),
                expected: NAMES.join(", "),
            });
        }
    })
}

/// Verlet-list skin used by the reference codes' decks, m: half a radius, LIGGGHTS's usual
/// choice for granular runs (it only changes how often lists are rebuilt, not the physics).
pub fn skin(case: &Case) -> Real {
    0.5 * case.particles.max_radius()
}

impl Case {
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

    /// The contact law of this case.
    pub fn law(&self) -> crate::contact::ContactLaw {
        Scenario {
            contact: self.contact.clone(),
            ..Default::default()
        }
        .contact_law()
    }

    /// A gbpm simulation of this case with `integrator` and `search`.
    pub fn simulation(&self, integrator: &str, search: &str) -> Result<Simulation> {
        let forces = ForceField {
            law: self.law(),
            walls: self.walls.clone(),
            gravity: Vec3::new(0.0, 0.0, -self.gravity),
        };
        let integ = integrate::by_name(integrator, CorrectorSet::VelocityDependent)?;
        let search =
            neighbour::for_contacts(search, &self.particles, self.domain.min, self.domain.max)?;
        Simulation::new(
            self.particles.clone(),
            forces,
            integ,
            search,
            self.domain,
            self.dt,
        )
    }
}
