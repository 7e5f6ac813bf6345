//! Time integrators behind one interface, chosen at run time.
//!
//! A step is split around the single force evaluation: [`Integrator::predict`] moves the state
//! to where the forces are evaluated, the force pass fills `force` and `torque`, then
//! [`Integrator::correct`] finishes the step. Gear predictor-correctors and velocity Verlet
//! both fit this shape with one force evaluation per step.

pub mod gear;
pub mod stability;
pub mod verlet;

pub use gear::{CorrectorSet, Gear};
pub use verlet::VelocityVerlet;

use crate::particles::{Particles, PerParticle};
use crate::{Error, Real, Result, Vec3};

/// Particles per parallel task of the integrators' sweeps (a few microseconds: see
/// [`crate::parallel`]).
pub const CHUNK: usize = 512;

/// A test of a block of the state after a step: positions (it may wrap them into a periodic
/// box), velocities, angular velocities of the same particles.
pub type BlockCheck = dyn Fn(&mut [Vec3], &[Vec3], &[Vec3]) -> bool + Sync;

/// One time-stepping scheme for translation and rotation of spheres. What it carries from
/// one step to the next besides the particles' state (Gear: the higher derivatives of
/// position and rotation, in its own layout) follows a renumbering and crosses a checkpoint
/// through [`PerParticle`]; an appended particle starts as at [`start`](Self::start), from
/// its force and torque.
pub trait Integrator: PerParticle + Send {
    /// A name for reports, e.g. `gear5 (velocity-dependent corrector)`.
    fn describe(&self) -> String;
    /// Called once with the forces of the initial state already in `p`: fixes the time step
    /// `dt` (s), which the integrator keeps for every step after (Gear's scaled coefficients
    /// are computed here). Called again, it starts over at that step.
    fn start(&mut self, p: &Particles, dt: Real);
    /// Before the force evaluation: move positions, velocities, rotations and angular
    /// velocities to the point where the forces of the new step are evaluated. Nothing of the
    /// state it started from is kept: a failed step is undone by replaying the run to the
    /// step before it ([`crate::run::step_and_write`]).
    fn predict(&mut self, p: &mut Particles);
    /// After the force evaluation (forces at the predicted state in `p`): finish the step.
    fn correct(&mut self, p: &mut Particles);
    /// [`correct`](Self::correct), then `sound` on each block of the finished state
    /// (positions, which it may change: a periodic wrap; velocities; angular velocities)
    /// while the block is at hand, so that the check reads nothing a second time. True when
    /// `sound` is true for every block; every block is corrected either way. By default the
    /// whole state is one block, after the correction.
    fn correct_checked(&mut self, p: &mut Particles, sound: &BlockCheck) -> bool {
        self.correct(p);
        sound(&mut p.position, &p.velocity, &p.omega)
    }
}

/// The integrators, by the names the command line (`--integrator`), scenario files and case
/// files (`run.integrator`) give them: the one list of them (serde and clap spell each the
/// same as [`IntegratorKind::name`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Gear predictor-corrector of 4 values.
    Gear4,
    /// Gear predictor-corrector of 5 values (the chapter's choice).
    Gear5,
    /// Gear predictor-corrector of 6 values.
    Gear6,
    /// Velocity Verlet.
    Verlet,
}

impl IntegratorKind {
    /// Every integrator, in the order of [`NAMES`].
    pub const ALL: [IntegratorKind; 4] = [
        IntegratorKind::Gear4,
        IntegratorKind::Gear5,
        IntegratorKind::Gear6,
        IntegratorKind::Verlet,
    ];

    /// Its name.
    pub const fn name(self) -> &'static str {
        match self {
            IntegratorKind::Gear4 => "gear4",
            IntegratorKind::Gear5 => "gear5",
            IntegratorKind::Gear6 => "gear6",
            IntegratorKind::Verlet => "verlet",
        }
    }

    /// The integrator called `name`; the error lists the names.
    pub fn by_name(name: &str) -> Result<IntegratorKind> {
        (Self::ALL.into_iter().find(|k| k.name() == name)).ok_or_else(|| Error::UnknownName {
            kind: "integrator",
            name: name.into(),
            expected: NAMES.join(", "),
        })
    }

    /// A new integrator of this kind (`corrector` chooses a Gear scheme's coefficients).
    pub fn build(self, corrector: CorrectorSet) -> Box<dyn Integrator> {
        match self {
            IntegratorKind::Gear4 => Box::new(Gear::new(4, corrector)),
            IntegratorKind::Gear5 => Box::new(Gear::new(5, corrector)),
            IntegratorKind::Gear6 => Box::new(Gear::new(6, corrector)),
            IntegratorKind::Verlet => Box::new(VelocityVerlet::default()),
        }
    }
}

impl std::fmt::Display for IntegratorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The integrator names accepted on the command line and in scenario files.
pub const NAMES: [&str; 4] = {
    let mut names = [""; 4];
    let mut k = 0;
    while k < names.len() {
        names[k] = IntegratorKind::ALL[k].name();
        k += 1;
    }
    names
};

/// Builds an integrator from its name.
pub fn by_name(name: &str, corrector: CorrectorSet) -> Result<Box<dyn Integrator>> {
    Ok(IntegratorKind::by_name(name)?.build(corrector))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three spheres with distinct states and forces (a spring to the origin, evaluated by
    /// `force`), for the interface's contract.
    fn spheres() -> Particles {
        let mut p = Particles::new();
        for k in 0..3 {
            let s = k as Real + 1.0;
            p.push(
                1e-3 * s,
                2500.0,
                Vec3::new(0.1 * s, -0.2, 0.05 * s),
                Vec3::new(-s, 0.5, 0.25),
                Vec3::new(3.0, -s, 7.0),
            );
        }
        force(&mut p);
        p
    }

    fn force(p: &mut Particles) {
        for i in 0..p.len() {
            p.force[i] = -10.0 * p.position[i];
            p.torque[i] = -1e-6 * p.omega[i];
        }
    }

    fn kinematics(p: &Particles) -> [Vec<Vec3>; 4] {
        [
            p.position.clone(),
            p.velocity.clone(),
            p.rotation.clone(),
            p.omega.clone(),
        ]
    }

    /// Columns as a checkpoint gives them back.
    fn columns(c: &[Vec<Vec3>]) -> crate::particles::Carried<'_> {
        crate::particles::Carried {
            columns: c.iter().map(Vec::as_slice).collect(),
            keyed: Vec::new(),
        }
    }

    fn all() -> Vec<Box<dyn Integrator>> {
        let mut out: Vec<_> = (NAMES.iter())
            .map(|n| by_name(n, CorrectorSet::VelocityDependent).unwrap())
            .collect();
        out.push(by_name("gear5", CorrectorSet::PositionOnly).unwrap());
        out
    }

    /// Every integrator names itself, counts the memory it holds (what it carries, nothing
    /// more), and its carried state round-trips (a checkpoint resumes to the same bits) while
    /// another scheme's is refused.
    #[test]
    fn every_integrator_counts_and_round_trips_what_it_carries() {
        let dt = 1e-4;
        for (k, name) in NAMES.iter().enumerate() {
            let mut a = all().remove(k);
            assert!(a.describe().starts_with(name), "{}", a.describe());
            let mut p = spheres();
            a.start(&p, dt);
            for _ in 0..5 {
                a.predict(&mut p);
                force(&mut p);
                a.correct(&mut p);
            }
            let before = kinematics(&p);
            // What a checkpoint between steps holds.
            let carried: Vec<Vec<Vec3>> = a.carried().columns.iter().map(|c| c.to_vec()).collect();
            a.predict(&mut p);
            assert_ne!(kinematics(&p), before, "{name}: predict moved nothing");
            let carried_bytes: usize = carried.iter().map(|c| c.len()).sum::<usize>() * 24;
            // What it carries, and not more than twice that (capacities may run ahead).
            assert!(
                (carried_bytes..=2 * carried_bytes).contains(&a.heap_bytes()),
                "{name}: {} bytes for {carried_bytes}",
                a.heap_bytes()
            );
            let values = name.strip_prefix("gear").map_or(2, |q| q.parse().unwrap());
            assert_eq!(carried.len(), if values > 2 { 2 } else { 0 }, "{name}");
            for c in &carried {
                assert_eq!(c.len(), p.len() * (values - 2), "{name}");
            }
            // A fresh integrator given the carried state steps to the same bits.
            let mut b = all().remove(k);
            let mut q = p.clone();
            force(&mut p);
            a.correct(&mut p);
            b.start(&q, dt);
            b.restore_carried(&q, &columns(&carried)).unwrap();
            // Undo b's start-up: its step resumes from the state a started from.
            [q.position, q.velocity, q.rotation, q.omega] = before.clone();
            b.predict(&mut q);
            force(&mut q);
            b.correct(&mut q);
            assert_eq!(
                kinematics(&p),
                kinematics(&q),
                "{name}: resumed to other bits"
            );
            // Another scheme's carried state is refused.
            let other = if values == 5 { 6 } else { 5 };
            let wrong = vec![vec![Vec3::zeros(); p.len() * (other - 2)]; 2];
            assert!(
                b.restore_carried(&q, &columns(&wrong)).is_err(),
                "{name} took gear{other}'s state"
            );
            // So is one whose rotational part alone does not fit.
            if let [t, _] = &carried[..] {
                let short = vec![t.clone(), vec![Vec3::zeros(); 1]];
                assert!(
                    b.restore_carried(&q, &columns(&short)).is_err(),
                    "{name} took a short rotation"
                );
            }
        }
    }

    /// A derivative set for one particle through the accessor is the one the predictor sweeps
    /// for it, in a full block and in the partial last one, for every carried order: the
    /// predictor then moves that particle, and no other.
    #[test]
    fn gear_derivatives_set_for_one_particle_move_that_particle_alone() {
        let n = CHUNK + CHUNK / 2 + 3;
        let dt = 1e-3;
        for i in [0, CHUNK - 1, CHUNK, CHUNK + 7, n - 1] {
            for order in 2..6 {
                let mut p = Particles::new();
                for k in 0..n {
                    let x = Vec3::new(k as Real, 0.0, 0.0);
                    p.push(0.1, 1000.0, x, Vec3::zeros(), Vec3::zeros());
                }
                let mut gear = Gear::new(6, CorrectorSet::VelocityDependent);
                assert_eq!(gear.values(), 6);
                gear.start(&p, dt);
                let mut d = vec![Vec3::zeros(); order - 1];
                // Across the line of centres (y = z = 0): any change shows, however small.
                d[order - 2] = Vec3::new(0.0, 2.0, 3.0);
                gear.set_translation_derivatives(i, &d);
                assert_eq!(gear.translation_derivative(order, i), d[order - 2]);
                let before = p.position.clone();
                gear.predict(&mut p);
                for k in 0..n {
                    let moved = p.position[k] != before[k];
                    assert_eq!(moved, k == i, "order {order} of particle {i}: {k} moved");
                }
            }
        }
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let e = by_name("gear7", CorrectorSet::VelocityDependent)
            .err()
            .unwrap();
        assert!(e.to_string().contains("gear4, gear5, gear6, verlet"), "{e}");
    }
}
