//! gbpm: a discrete element method (DEM) core for spheres, after the thesis chapter
//! "GBPM: integração e busca por vizinhos", with the validation harness around it.
//!
//! The step has one fixed order (see [`simulation`]): predict, search, narrow phase, forces,
//! correct, check. Every stage is a concept with its own module.
#![warn(missing_docs)]
// Numerical kernels index several arrays by the same particle or derivative index.
#![allow(clippy::needless_range_loop)]

pub mod bench;
pub mod case;
pub mod compare;
pub mod contact;
pub mod domain;
pub mod error;
pub mod flow;
pub mod forces;
pub mod integrate;
pub mod io;
pub mod limits;
pub mod mesh;
pub mod metrics;
pub mod neighbour;
pub mod parallel;
pub mod particles;
pub mod plot;
pub mod run;
pub mod sandfill;
pub mod scenario;
pub mod simulation;
pub mod snapshot;
pub mod study;
pub mod vector;
pub mod walls;

/// The one floating-point precision of gbpm.
pub type Real = f64;
/// A 3-vector of [`Real`].
pub type Vec3 = nalgebra::Vector3<Real>;

pub use error::{Error, Result};
