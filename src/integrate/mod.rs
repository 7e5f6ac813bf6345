//! Time integrators behind one interface, chosen at run time.
//!
//! A step is split around the single force evaluation: [`Integrator::predict`] moves the state
//! to where the forces are evaluated, the force pass fills `force` and `torque`, then
//! [`Integrator::correct`] finishes the step. Gear predictor-correctors and velocity Verlet
//! both fit this shape with one force evaluation per step.

pub mod gear;
pub mod verlet;

pub use gear::{CorrectorSet, Gear};
pub use verlet::VelocityVerlet;

use crate::particles::{Kinematics, Particles};
use crate::{Error, Real, Result, Vec3};

/// Particles per parallel task of the integrators' sweeps (a few microseconds: see
/// [`crate::parallel`]).
pub const CHUNK: usize = 512;

/// One time-stepping scheme for translation and rotation of spheres.
pub trait Integrator: Send {
    /// A name for reports, e.g. `gear5 (velocity-dependent corrector)`.
    fn describe(&self) -> String;
    /// Called once with the forces of the initial state already in `p`. The time step is fixed
    /// from here on: `predict` and `correct` must be given the same `dt` (Gear's scaled
    /// coefficients are computed here).
    fn start(&mut self, p: &Particles, dt: Real);
    /// Before the force evaluation: move positions, velocities, rotations and angular
    /// velocities to the point where the forces of the new step are evaluated, keeping the
    /// values it started from ([`started_from`](Self::started_from)) in the same sweep.
    fn predict(&mut self, p: &mut Particles, dt: Real);
    /// After the force evaluation (forces at the predicted state in `p`): finish the step.
    fn correct(&mut self, p: &mut Particles, dt: Real);
    /// The kinematics the last `predict` started from: the state before the step, to undo a
    /// step that failed. (Kept by the predictor while each block is at hand: a copy taken
    /// after the step read the whole state a second time, 5.6 of 81 ns a particle-step at
    /// 1e6.) The carried higher derivatives are not kept: a run whose step failed stops.
    fn started_from(&self) -> &Kinematics;
    /// The state the integrator carries from one step to the next besides the particles'
    /// (Gear: the higher derivatives of position and rotation, in its own layout), for a
    /// checkpoint.
    fn carried(&self) -> Vec<&[Vec3]>;
    /// Puts back what [`carried`](Self::carried) gave, into an integrator started on the same
    /// particles and time step; an error (and nothing changed) when the shapes differ.
    fn restore_carried(&mut self, carried: &[Vec<Vec3>]) -> std::result::Result<(), String>;
    /// Heap bytes of the integrator's own state (the derivatives it carries, the kinematics
    /// it started the step from).
    fn heap_bytes(&self) -> usize;
}

/// The integrator names accepted on the command line and in scenario files.
pub const NAMES: [&str; 4] = ["gear4", "gear5", "gear6", "verlet"];

/// Builds an integrator from its name.
pub fn by_name(name: &str, corrector: CorrectorSet) -> Result<Box<dyn Integrator>> {
    Ok(match name {
        "gear4" => Box::new(Gear::new(4, corrector)),
        "gear5" => Box::new(Gear::new(5, corrector)),
        "gear6" => Box::new(Gear::new(6, corrector)),
        "verlet" => Box::new(VelocityVerlet::default()),
        _ => {
            return Err(Error::UnknownName {
                kind: "integrator",
                name: name.into(),
                expected: NAMES.join(", "),
            });
        }
    })
}
