//! Gear predictor-corrector with 4, 5 or 6 values, chapter section 7.1.1.
//!
//! Each coordinate (the position, and the rotation vector phi) carries its value and its
//! derivatives up to order q-1. The predictor is the Taylor (Pascal-triangle) extrapolation;
//! after the one force evaluation, the prediction error of the acceleration
//! Delta a = a_cor - a_pr (7-1) corrects the n-th derivative by c_n n!/dt^n dt^2/2 Delta a (7-2).

use super::{CHUNK, Integrator};
use crate::particles::Particles;
use crate::{Real, Vec3};
use rayon::prelude::*;

/// Largest number of values carried.
const MAX_VALUES: usize = 6;

/// Which corrector coefficients c0 to use for 5 and 6 values (c1..c5 are shared).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CorrectorSet {
    /// The chapter's set, recommended for velocity-dependent forces: c0 = 19/90 (5), 3/16 (6).
    #[default]
    VelocityDependent,
    /// The textbook set for forces depending on positions only: c0 = 19/120 (5), 3/20 (6).
    PositionOnly,
}

/// The corrector coefficients c0..c_{q-1} for `values` = q in 4..=6 (SPEC section 2).
/// The 4-value scheme has one set: c0 = 1/6 in both.
pub fn coefficients(values: usize, set: CorrectorSet) -> Vec<Real> {
    let velocity = set == CorrectorSet::VelocityDependent;
    match values {
        4 => vec![1.0 / 6.0, 5.0 / 6.0, 1.0, 1.0 / 3.0],
        5 => vec![
            if velocity { 19.0 / 90.0 } else { 19.0 / 120.0 },
            3.0 / 4.0,
            1.0,
            1.0 / 2.0,
            1.0 / 12.0,
        ],
        6 => vec![
            if velocity { 3.0 / 16.0 } else { 3.0 / 20.0 },
            251.0 / 360.0,
            1.0,
            11.0 / 18.0,
            1.0 / 6.0,
            1.0 / 60.0,
        ],
        _ => panic!("Gear is defined for 4, 5 or 6 values, not {values}"),
    }
}

/// The derivatives of order 2..q-1 of one coordinate for all particles, particle-major:
/// order k of particle i at `higher[i * (q - 2) + k - 2]`, so that a chunk of particles is
/// one slice (for the parallel sweep) and one particle's derivatives share a cache line.
#[derive(Debug, Clone, Default)]
struct Derivatives {
    higher: Vec<Vec3>,
}

/// Gear predictor-corrector carrying `values` values per coordinate.
#[derive(Debug, Clone)]
pub struct Gear {
    values: usize,
    set: CorrectorSet,
    coefficient: Vec<Real>,
    translation: Derivatives,
    rotation: Derivatives,
    /// dt^k / k!, for the predictor.
    taylor: [Real; MAX_VALUES],
    /// c_k k! / dt^k dt^2 / 2, for the corrector.
    correction: [Real; MAX_VALUES],
}

impl Gear {
    /// A Gear scheme with `values` in 4..=6 and the given corrector set.
    pub fn new(values: usize, set: CorrectorSet) -> Self {
        assert!(
            (4..=MAX_VALUES).contains(&values),
            "Gear is defined for 4, 5 or 6 values"
        );
        Gear {
            values,
            set,
            coefficient: coefficients(values, set),
            translation: Derivatives::default(),
            rotation: Derivatives::default(),
            taylor: [0.0; MAX_VALUES],
            correction: [0.0; MAX_VALUES],
        }
    }

    /// Number of values carried (q).
    pub fn values(&self) -> usize {
        self.values
    }

    /// Sets the carried derivatives of order 2..q-1 of particle `i`'s position (for tests of
    /// the predictor on polynomial motion).
    pub fn set_translation_derivatives(&mut self, i: usize, derivatives: &[Vec3]) {
        let m = self.values - 2;
        self.translation.higher[i * m..i * m + derivatives.len()].copy_from_slice(derivatives);
    }

    /// Carried derivative of order `order` (>= 2) of particle `i`'s position.
    pub fn translation_derivative(&self, order: usize, i: usize) -> Vec3 {
        self.translation.higher[i * (self.values - 2) + order - 2]
    }

    fn set_step(&mut self, dt: Real) {
        let mut factorial = 1.0;
        for k in 0..self.values {
            if k > 0 {
                factorial *= k as Real;
            }
            self.taylor[k] = dt.powi(k as i32) / factorial;
            self.correction[k] =
                self.coefficient[k] * factorial / dt.powi(k as i32) * dt * dt / 2.0;
        }
    }

    /// Predicts (or, with `correct`, corrects with the accelerations F/m and M/I) both
    /// coordinates of every particle: position and rotation vector. Particles are
    /// independent: chunks run in parallel.
    fn sweep(&mut self, p: &mut Particles, correct: bool) {
        match (self.values, correct) {
            (4, false) => self.sweep_carrying::<2, false>(p),
            (4, true) => self.sweep_carrying::<2, true>(p),
            (5, false) => self.sweep_carrying::<3, false>(p),
            (5, true) => self.sweep_carrying::<3, true>(p),
            (_, false) => self.sweep_carrying::<4, false>(p),
            (_, true) => self.sweep_carrying::<4, true>(p),
        }
    }

    /// The sweep with `M` = q - 2 carried higher derivatives and the phase known at compile
    /// time, so that the Pascal-triangle loops unroll and the predictor divides nothing.
    fn sweep_carrying<const M: usize, const CORRECT: bool>(&mut self, p: &mut Particles) {
        let (taylor, correction) = (&self.taylor, &self.correction);
        let chunks = p
            .position
            .par_chunks_mut(CHUNK)
            .zip(p.velocity.par_chunks_mut(CHUNK))
            .zip(p.rotation.par_chunks_mut(CHUNK))
            .zip(p.omega.par_chunks_mut(CHUNK))
            .zip(self.translation.higher.par_chunks_mut(CHUNK * M))
            .zip(self.rotation.higher.par_chunks_mut(CHUNK * M))
            .zip(p.force.par_chunks(CHUNK))
            .zip(p.torque.par_chunks(CHUNK))
            .zip(p.mass.par_chunks(CHUNK))
            .zip(p.inertia.par_chunks(CHUNK))
            .with_max_len(1);
        chunks.for_each(
            |(((((((((x, v), phi), omega), dx), dphi), force), torque), mass), inertia)| {
                let particles = x
                    .iter_mut()
                    .zip(v.iter_mut())
                    .zip(dx.chunks_exact_mut(M))
                    .zip(
                        phi.iter_mut()
                            .zip(omega.iter_mut())
                            .zip(dphi.chunks_exact_mut(M)),
                    )
                    .enumerate();
                for (i, (translation, rotation)) in particles {
                    for (((value, first), higher), coordinate) in [(translation, 0), (rotation, 1)]
                    {
                        let mut d = [Vec3::zeros(); MAX_VALUES];
                        d[0] = *value;
                        d[1] = *first;
                        d[2..2 + M].copy_from_slice(higher);
                        if CORRECT {
                            let a = if coordinate == 0 {
                                force[i] / mass[i]
                            } else {
                                torque[i] / inertia[i]
                            };
                            correct_one(M + 2, correction, &mut d, a);
                        } else {
                            predict_one(M + 2, taylor, &mut d);
                        }
                        *value = d[0];
                        *first = d[1];
                        higher.copy_from_slice(&d[2..2 + M]);
                    }
                }
            },
        );
    }
}

/// Taylor-extrapolates `d[0..q]` by one step, in place; `taylor[k]` = dt^k / k! (ascending
/// order reads only not-yet-updated higher derivatives).
#[inline]
fn predict_one(q: usize, taylor: &[Real; MAX_VALUES], d: &mut [Vec3; MAX_VALUES]) {
    for k in 0..q {
        let mut sum = d[k];
        for m in k + 1..q {
            sum += taylor[m - k] * d[m];
        }
        d[k] = sum;
    }
}

/// Corrects `d[0..q]` with the prediction error of the acceleration (7-1, 7-2);
/// `correction[k]` = c_k k! / dt^k dt^2 / 2.
#[inline]
fn correct_one(
    q: usize,
    correction: &[Real; MAX_VALUES],
    d: &mut [Vec3; MAX_VALUES],
    acceleration: Vec3,
) {
    let error = acceleration - d[2];
    for k in 0..q {
        d[k] += correction[k] * error;
    }
}

impl Integrator for Gear {
    fn describe(&self) -> String {
        let set = match self.set {
            CorrectorSet::VelocityDependent => "velocity-dependent",
            CorrectorSet::PositionOnly => "position-only",
        };
        format!("gear{} ({set} corrector)", self.values)
    }

    fn start(&mut self, p: &Particles, dt: Real) {
        self.set_step(dt);
        let (n, m) = (p.len(), self.values - 2);
        // Start-up: the acceleration from the initial forces, higher derivatives zero.
        for d in [&mut self.translation, &mut self.rotation] {
            d.higher = vec![Vec3::zeros(); n * m];
        }
        for i in 0..n {
            self.translation.higher[i * m] = p.force[i] / p.mass[i];
            self.rotation.higher[i * m] = p.torque[i] / p.inertia[i];
        }
    }

    fn predict(&mut self, p: &mut Particles, _dt: Real) {
        self.sweep(p, false);
    }

    fn correct(&mut self, p: &mut Particles, _dt: Real) {
        self.sweep(p, true);
    }

    fn heap_bytes(&self) -> usize {
        (self.translation.higher.capacity() + self.rotation.higher.capacity())
            * std::mem::size_of::<Vec3>()
    }
}
