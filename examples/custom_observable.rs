//! A custom observable: a quantity the case files do not list, measured on a run as it
//! goes. Here a sphere hitting a wall (`cases/sphere-wall.toml`): the closure given to
//! [`gbpm::simulation::Simulation::run`] sees the state after every step and records the
//! largest force the wall takes and when the sphere leaves it.
//!
//! `cargo run --example custom_observable`

use gbpm::Real;
use std::path::PathBuf;

/// What the observable keeps between steps.
#[derive(Default)]
struct WallImpact {
    /// Largest |force| on wall 0, N.
    peak_force: Real,
    /// Time of the peak, s.
    peak_at: Real,
    /// Time the wall last carried a load, s.
    last_touch: Real,
}

impl WallImpact {
    fn observe(&mut self, sim: &gbpm::simulation::Simulation) {
        let f = sim.wall_loads.first().map_or(0.0, |l| l.force.norm());
        if f > self.peak_force {
            (self.peak_force, self.peak_at) = (f, sim.time);
        }
        if f > 0.0 {
            self.last_touch = sim.time;
        }
    }
}

fn main() -> gbpm::Result<()> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases/sphere-wall.toml");
    let case = gbpm::case::load(&path)?.remove(0);
    let mut sim = case.simulation(case.integrator, case.search)?;
    let mut impact = WallImpact::default();
    sim.run(case.steps, |s| impact.observe(s))?;
    println!(
        "{}: peak wall force {:.4e} N at t = {:.4e} s; the sphere left at t = {:.4e} s \
         (estimated contact time {:.4e} s)",
        case.name, impact.peak_force, impact.peak_at, impact.last_touch, case.contact_time.0
    );
    Ok(())
}
