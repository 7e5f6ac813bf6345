//! `auto`: several structures held at once; the one that measures fastest does the work.
//!
//! The chapter found Verlet lists fastest while the fill is dilute and the neighbourhood grid
//! once it is dense. Which wins on a given machine, N and phase is a measurement, not a rule,
//! so `auto` measures: a trial gives each structure [`TRIAL`] steps, times what the choice
//! changes (search and narrow phase, reported by the simulation through
//! [`observe_cost`](NeighbourSearch::observe_cost)), and runs the fastest until the next
//! trial. Trials start [`PERIOD`] steps apart; the gap doubles each time the winner stays
//! (a losing structure costs while it is tried) and falls back to [`PERIOD`] when it changes.
//! Every structure returns every neighbour and the narrow phase sorts the touching pairs, so
//! switching changes the time only, never the bits.

use super::NeighbourSearch;
use crate::particles::{Particles, PerParticle, Renumbering};
use crate::{Real, Vec3};

/// Shortest gap between the starts of two trials, steps.
pub const PERIOD: u64 = 4000;
/// Steps a structure runs in a trial.
pub const TRIAL: u64 = 40;
/// First steps of a trial left out of its timing (a structure resumed rebuilds).
pub const WARM_UP: u64 = 10;

/// The structures `auto` chooses from.
pub const CHOICES: [&str; 2] = ["verlet-list-cells", "neighbourhood-grid"];

/// Several searches, the measured-fastest one active.
pub struct Auto {
    structures: Vec<Box<dyn NeighbourSearch>>,
    active: usize,
    best: usize,
    /// Steps seen (updates).
    step: u64,
    /// Step at which the current (or next) trial starts, and the gap to the one after.
    trial_start: u64,
    gap: u64,
    /// Seconds and counted steps of each structure in the current trial.
    cost: Vec<(Real, u64)>,
    /// Whether the cost of the current step counts.
    counting: bool,
    /// (step, structure) at every change of the running choice.
    choices: Vec<(u64, &'static str)>,
}

impl Auto {
    /// `auto` over `structures` (at least one), all with the same search radius.
    pub fn new(structures: Vec<Box<dyn NeighbourSearch>>) -> Self {
        let k = structures.len();
        assert!(k > 0, "auto needs at least one structure");
        Auto {
            structures,
            active: 0,
            best: 0,
            step: 0,
            trial_start: 0,
            gap: PERIOD,
            cost: vec![(0.0, 0); k],
            counting: false,
            choices: Vec::new(),
        }
    }

    /// Every change of the running structure: (step, name).
    pub fn choices(&self) -> &[(u64, &'static str)] {
        &self.choices
    }

    fn active(&self) -> &dyn NeighbourSearch {
        self.structures[self.active].as_ref()
    }

    /// Picks the structure for this step: a trial slot, or the best of the last trial.
    fn schedule(&mut self) {
        let k = self.structures.len() as u64;
        let Some(r) = self.step.checked_sub(self.trial_start) else {
            self.active = self.best;
            self.counting = false;
            return;
        };
        if r == 0 {
            self.cost.iter_mut().for_each(|c| *c = (0.0, 0));
        }
        if r < k * TRIAL {
            self.active = (r / TRIAL) as usize;
            self.counting = r % TRIAL >= WARM_UP;
            return;
        }
        // The trial is over: run its winner until the next.
        let mean = |c: &(Real, u64)| c.0 / c.1.max(1) as Real;
        let best = (0..self.cost.len())
            .min_by(|&a, &b| mean(&self.cost[a]).total_cmp(&mean(&self.cost[b])))
            .unwrap_or(0);
        let name = self.structures[best].name();
        if self.choices.last().map(|c| c.1) == Some(name) {
            self.gap *= 2;
        } else {
            self.choices.push((self.step, name));
            self.gap = PERIOD;
        }
        self.best = best;
        self.trial_start += self.gap;
        self.active = best;
        self.counting = false;
    }
}

impl NeighbourSearch for Auto {
    fn name(&self) -> &'static str {
        "auto"
    }

    fn describe(&self) -> String {
        let choices: Vec<String> = self
            .choices
            .iter()
            .map(|(step, name)| format!("{name} from step {step}"))
            .collect();
        format!("auto ({})", choices.join(", "))
    }

    fn radius(&self) -> Real {
        self.structures[0].radius()
    }

    fn update(&mut self, positions: &[Vec3]) {
        self.schedule();
        self.step += 1;
        self.structures[self.active].update(positions);
    }

    fn query_point(&self, positions: &[Vec3], x: &Vec3, out: &mut Vec<u32>) {
        self.active().query_point(positions, x, out)
    }

    fn candidate_pairs(&self, positions: &[Vec3], out: &mut Vec<(u32, u32)>) {
        self.active().candidate_pairs(positions, out)
    }

    fn pair_columns(&self) -> Option<(&[u32], &[u32])> {
        self.active().pair_columns()
    }

    fn particle_lists(&self) -> Option<&dyn super::ParticleLists> {
        self.active().particle_lists()
    }

    fn observe_cost(&mut self, seconds: Real) {
        if self.counting {
            let c = &mut self.cost[self.active];
            *c = (c.0 + seconds, c.1 + 1);
        }
    }
}

/// Its structures keep no per-particle state that must follow a renumbering or cross a checkpoint:
/// the next [`update`](NeighbourSearch::update) builds from the positions it is given
/// (see [`crate::neighbour`]).
impl PerParticle for Auto {
    fn renumber(&mut self, _p: &Particles, _change: &Renumbering) {}

    fn heap_bytes(&self) -> usize {
        self.structures.iter().map(|s| s.heap_bytes()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbour::{BruteForce, VerletList};

    /// Drives `auto` over two structures with made-up costs; returns the active name per step.
    fn drive(steps: u64, cost: impl Fn(u64, &str) -> Real) -> (Auto, Vec<&'static str>) {
        let mut auto = Auto::new(vec![
            Box::new(BruteForce::new(1.0)),
            Box::new(VerletList::new(1.0, 0.1)),
        ]);
        let x = vec![Vec3::zeros(); 3];
        let mut active = Vec::new();
        for step in 0..steps {
            auto.update(&x);
            let name = auto.active().name();
            active.push(name);
            auto.observe_cost(cost(step, name));
        }
        (auto, active)
    }

    #[test]
    fn runs_the_structure_measured_fastest_and_follows_a_change() {
        // Brute force is cheaper until step 10000, then dearer.
        let (auto, active) = drive(40_000, |step, name| match (name, step < 10_000) {
            ("brute-force", true) | ("verlet-list", false) => 1.0,
            _ => 2.0,
        });
        let k = 2;
        assert_eq!(active[(k * TRIAL) as usize + 1], "brute-force");
        assert_eq!(active[9_000], "brute-force");
        assert_eq!(active[39_000], "verlet-list");
        let names: Vec<&str> = auto.choices().iter().map(|c| c.1).collect();
        assert_eq!(names, ["brute-force", "verlet-list"]);
        // Trials at 0, 4000, 12000 (gap doubled: same winner), then the switch at 12080.
        assert_eq!(auto.choices()[1].0, 12_000 + k * TRIAL);
    }
}
