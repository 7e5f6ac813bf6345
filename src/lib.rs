//! gbpm: a discrete element method (DEM) core for spheres, after the thesis chapter
//! "GBPM: integração e busca por vizinhos", with the validation harness around it.
//!
//! The step has one fixed order (see [`simulation`]): predict, search, narrow phase, forces,
//! correct, check. Every stage is a concept with its own module.
//!
//! # A first simulation
//!
//! Two 1 mm grains of sand meet head-on at 1 m/s under the sand fill's linear spring-dashpot
//! and fly apart slower, their relative speed times the law's restitution:
//!
//! ```
//! use gbpm::contact::{ContactLaw, NormalModel};
//! use gbpm::forces::ForceField;
//! use gbpm::integrate::{CorrectorSet, IntegratorKind};
//! use gbpm::neighbour::BruteForce;
//! use gbpm::particles::Particles;
//! use gbpm::simulation::{Domain, Simulation};
//! use gbpm::Vec3;
//!
//! let mut spheres = Particles::new();
//! // radius (m), density (kg/m^3), position (m), velocity (m/s), spin (rad/s)
//! spheres.push(1e-3, 2500.0, Vec3::new(-1.001e-3, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0), Vec3::zeros());
//! spheres.push(1e-3, 2500.0, Vec3::new(1.001e-3, 0.0, 0.0), Vec3::new(-0.5, 0.0, 0.0), Vec3::zeros());
//! let law = ContactLaw {
//!     normal: NormalModel::Hooke(gbpm::contact::model::Hooke { kn: 2000.0, kt: 500.0, gamma_n: 0.044, gamma_t: 0.0 }),
//!     friction: 0.5,
//!     limit_force: true,
//!     tangential_damping: false,
//!     conventions: gbpm::contact::Conventions::Liggghts,
//! };
//! let forces = ForceField { laws: law.into(), walls: Vec::new(), gravity: Vec3::zeros() };
//! let domain = Domain::new(Vec3::repeat(-0.01), Vec3::repeat(0.01));
//! let search = Box::new(BruteForce::new(2e-3));
//! let integrator = IntegratorKind::Verlet.build(CorrectorSet::default());
//! let mut sim = Simulation::new(spheres, forces, integrator, search, domain, 1e-7)?;
//!
//! sim.run(4000, |_| {})?;
//! let v = &sim.particles.velocity;
//! let restitution = (v[1].x - v[0].x) / 1.0;
//! assert!(0.5 < restitution && restitution < 0.6, "{restitution}");
//! # Ok::<(), gbpm::Error>(())
//! ```
//!
//! The same scene as a case file, run from Rust: [`case::load()`] and [`case::Case::simulation`]
//! (`examples/run_case_file.rs`). More in `examples/`: a sphere dropped on a plane, a Hertz
//! collision, a custom observable.
//!
//! # The core and the harness
//!
//! The core is the simulation a user builds on: [`particles`], [`contact`], [`walls`],
//! [`mesh`], [`forces`], [`integrate`], [`neighbour`], [`domain`], [`flow`], [`simulation`],
//! [`snapshot`], [`metrics`], [`limits`], [`parallel`], [`vector`], [`error`]; the scenes:
//! [`scenario`] and [`sandfill`] (the chapter's sand fill), [`case`] (case files), [`run`]
//! (a run with its output files) and [`io`] (gbpm's own files). The [`harness`] validates
//! the core against LIGGGHTS, YADE and LAMMPS and holds the studies and benchmarks; it depends on
//! the core, never the reverse, and no module uses one that uses it back
//! (`tests/core/module_graph.rs`).
//!
//! # Features
//!
//! - `cli` (default): the `gbpm` command line, its progress bars and the harness's plots
//!   (clap, indicatif, plotters). With `default-features = false` the library builds without
//!   them; everything else, the harness included, is still there, without the figures.
//! - `parallel` (default): the step's loops on a rayon pool; the results are bitwise the same
//!   with and without it, for any number of threads.
#![warn(missing_docs)]
// Numerical kernels index several arrays by the same particle or derivative index.
#![allow(clippy::needless_range_loop)]

pub mod case;
pub mod contact;
pub mod domain;
pub mod error;
pub mod flow;
pub mod forces;
pub mod fs;
pub mod harness;
pub mod integrate;
pub mod io;
pub mod limits;
pub mod mesh;
pub mod metrics;
pub mod neighbour;
pub mod parallel;
pub mod particles;
pub mod run;
pub mod sandfill;
pub mod scenario;
pub mod simulation;
pub mod snapshot;
pub mod vector;
pub mod walls;

/// The one floating-point precision of gbpm.
pub type Real = f64;
/// A 3-vector of [`Real`].
pub type Vec3 = nalgebra::Vector3<Real>;

pub use error::{Error, Result};
