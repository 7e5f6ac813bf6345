//! Cost per particle-step, every variant measured in the same invocation (so the numbers are
//! comparable as ratios, never as absolute speeds of another machine).
//!
//! Two numbers: the whole step on a short sand fill (search, forces and integrator, what a
//! user pays), and the integrator alone (predict + correct on the fill's particles with the
//! forces held fixed), which isolates what the Gear order costs. Rounds are interleaved and
//! the minimum over rounds is kept, the usual estimator of the undisturbed time on a shared
//! machine.

use super::problems::Variant;
use crate::run::build_simulation;
use crate::scenario::Scenario;
use crate::{Real, Result};
use std::time::Instant;

/// The measured cost of one variant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Whole sand-fill step, ns per particle-step (minimum over rounds).
    pub step_ns: Real,
    /// Integrator alone (predict + correct), ns per particle-step (minimum over rounds).
    pub integrator_ns: Real,
}

/// How to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CostOptions {
    /// Spheres in the fill.
    pub particles: usize,
    /// Sand-fill steps per round.
    pub steps: u64,
    /// Integrator-only steps per round.
    pub integrator_steps: u64,
    /// Interleaved rounds.
    pub rounds: usize,
}

fn scenario(v: Variant, particles: usize) -> Scenario {
    let mut s = Scenario::default();
    s.particles.count = particles;
    s.run.integrator = v.scheme.name().into();
    s.run.corrector = v.set;
    s
}

fn time_fill(v: Variant, o: &CostOptions) -> Result<Real> {
    let (mut sim, _) = build_simulation(&scenario(v, o.particles))?;
    let start = Instant::now();
    sim.run(o.steps, |_| {})?;
    Ok(start.elapsed().as_secs_f64() * 1e9 / (o.particles as Real * o.steps as Real))
}

fn time_integrator(v: Variant, o: &CostOptions) -> Result<Real> {
    let (sim, _) = build_simulation(&scenario(v, o.particles))?;
    let mut p = sim.particles.clone();
    let dt = sim.dt();
    let mut integ = v.build();
    integ.start(&p, dt);
    let start = Instant::now();
    for _ in 0..o.integrator_steps {
        integ.predict(&mut p);
        integ.correct(&mut p);
    }
    let ns =
        start.elapsed().as_secs_f64() * 1e9 / (o.particles as Real * o.integrator_steps as Real);
    // Keep the result observable so the loop is not optimised away.
    std::hint::black_box(&p.position);
    Ok(ns)
}

/// Measures every variant, interleaving rounds; returns one [`Cost`] per variant, in order.
pub fn measure(variants: &[Variant], o: &CostOptions) -> Result<Vec<Cost>> {
    let mut best = vec![
        Cost {
            step_ns: Real::INFINITY,
            integrator_ns: Real::INFINITY,
        };
        variants.len()
    ];
    for _ in 0..o.rounds {
        for (v, b) in variants.iter().zip(best.iter_mut()) {
            b.step_ns = b.step_ns.min(time_fill(*v, o)?);
            b.integrator_ns = b.integrator_ns.min(time_integrator(*v, o)?);
        }
    }
    Ok(best)
}
