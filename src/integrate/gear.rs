//! Gear predictor-corrector with 4, 5 or 6 values, chapter section 7.1.1.
//!
//! Each coordinate (the position, and the rotation vector phi) carries its value and its
//! derivatives up to order q-1. The predictor is the Taylor (Pascal-triangle) extrapolation;
//! after the one force evaluation, the prediction error of the acceleration
//! Delta a = a_cor - a_pr (7-1) corrects the n-th derivative by c_n n!/dt^n dt^2/2 Delta a (7-2).

use super::{BlockCheck, CHUNK, Integrator};
use crate::particles::{Carried, Particles, PerParticle, Renumbering};
use crate::vector::Width;
use crate::{Real, Vec3};
use rayon::prelude::*;

/// Largest number of values carried.
const MAX_VALUES: usize = 6;

/// Below this magnitude (SI units) a carried higher derivative is zero: its products with
/// the predictor's dt^k / k! stay normal (> 2.2e-308) for any dt above 1e-21 s, and no
/// physical motion has a derivative this small. Order 2 included: with a zero force, the
/// corrected acceleration is the prediction times the round-off of c2 2!/dt^2 dt^2/2 - 1,
/// and decays like the others. A deliberate change of the scheme, not of rounding: the full
/// 4060 and 11350 fills came out bitwise unchanged, since a term below 1e-200 only moves a
/// sum whose other terms are below ~1e-184.
pub const NEGLIGIBLE: Real = 1e-200;

/// Which corrector coefficients c0 to use for 5 and 6 values (c1..c5 are shared).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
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

/// The derivatives of order 2..q-1 of one coordinate for all particles, by block of
/// [`CHUNK`] particles and, inside a block, by order: order k of particle i (block b = i /
/// CHUNK, of `len` particles) at `higher[b * CHUNK * (q - 2) + (k - 2) * len + i % CHUNK]`.
/// A block is one slice (a parallel task); inside it each order is contiguous, like the
/// position and the velocity, so that the sweep runs down all of them in vector lanes.
#[derive(Debug, Clone, Default)]
struct Derivatives {
    higher: Vec<Vec3>,
}

impl Derivatives {
    /// Where order `order` (>= 2) of particle `i` lives, of `n` particles carrying `m` orders.
    fn slot(n: usize, m: usize, order: usize, i: usize) -> usize {
        debug_assert!(
            i < n && (2..m + 2).contains(&order),
            "no order {order} of particle {i}"
        );
        let block = i / CHUNK;
        let len = CHUNK.min(n - block * CHUNK);
        block * CHUNK * m + (order - 2) * len + i % CHUNK
    }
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
        let (n, m) = (self.particles(), self.values - 2);
        assert!(
            n > 0 && derivatives.len() <= m,
            "start first; at most {m} derivatives"
        );
        for (k, d) in derivatives.iter().enumerate() {
            self.translation.higher[Derivatives::slot(n, m, k + 2, i)] = *d;
        }
    }

    /// Carried derivative of order `order` (>= 2) of particle `i`'s position.
    pub fn translation_derivative(&self, order: usize, i: usize) -> Vec3 {
        let (n, m) = (self.particles(), self.values - 2);
        self.translation.higher[Derivatives::slot(n, m, order, i)]
    }

    /// Number of particles carried (0 before `start`).
    fn particles(&self) -> usize {
        self.translation.higher.len() / (self.values - 2)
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
    /// `sound` is run on each corrected block (see [`Integrator::correct_checked`]); the
    /// returned flag is whether it held for all.
    fn sweep(&mut self, p: &mut Particles, correct: bool, sound: &BlockCheck) -> bool {
        match (self.values, correct) {
            (4, false) => self.sweep_carrying::<2, false>(p, sound),
            (4, true) => self.sweep_carrying::<2, true>(p, sound),
            (5, false) => self.sweep_carrying::<3, false>(p, sound),
            (5, true) => self.sweep_carrying::<3, true>(p, sound),
            (_, false) => self.sweep_carrying::<4, false>(p, sound),
            (_, true) => self.sweep_carrying::<4, true>(p, sound),
        }
    }

    /// The sweep with `M` = q - 2 carried higher derivatives and the phase known at compile
    /// time, so that the Pascal-triangle loops unroll and the predictor divides nothing.
    fn sweep_carrying<const M: usize, const CORRECT: bool>(
        &mut self,
        p: &mut Particles,
        sound: &BlockCheck,
    ) -> bool {
        let (taylor, correction) = (&self.taylor, &self.correction);
        debug_assert_eq!(self.translation.higher.len(), p.len() * M, "start first");
        let width = crate::vector::width();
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
        let sound_blocks = chunks.map(
            |(((((((((x, v), phi), omega), dx), dphi), force), torque), mass), inertia)| {
                let coordinates = [
                    (&mut *x, &mut *v, dx, force, mass),
                    (phi, &mut *omega, dphi, torque, inertia),
                ];
                for (value, first, higher, cause, resistance) in coordinates {
                    // Every component of every particle follows the same recurrence: the
                    // block as flat arrays of doubles, one per order.
                    let mut orders = higher.chunks_exact_mut(value.len());
                    let higher: [&mut [Real]; M] =
                        std::array::from_fn(|_| flat_mut(orders.next().unwrap()));
                    let (value, first) = (flat_mut(value), flat_mut(first));
                    // F / m (and M / I) as the Vec3 division makes it, component by component.
                    let mut acceleration = [0.0; 3 * CHUNK];
                    let a = if CORRECT {
                        for (i, (f, m)) in cause.iter().zip(resistance).enumerate() {
                            acceleration[3 * i..3 * i + 3].copy_from_slice((f / *m).as_slice());
                        }
                        &acceleration[..value.len()]
                    } else {
                        &[]
                    };
                    let block = Block {
                        value,
                        first,
                        higher,
                        acceleration: a,
                        taylor,
                        correction,
                    };
                    sweep::<M, CORRECT>(width, block);
                }
                !CORRECT || sound(x, v, omega)
            },
        );
        // Not `all`: it would stop sweeping at the first unsound block.
        sound_blocks.filter(|sound| !sound).count() == 0
    }
}

/// A slice of vectors as the doubles it holds, x, y, z of each in turn.
fn flat_mut(v: &mut [Vec3]) -> &mut [Real] {
    bytemuck::cast_slice_mut(v)
}

/// One block of a sweep: the value, first and `M` higher derivatives of its components, the
/// accelerations (read only when correcting) and the scheme's coefficients.
struct Block<'a, const M: usize> {
    value: &'a mut [Real],
    first: &'a mut [Real],
    higher: [&'a mut [Real]; M],
    acceleration: &'a [Real],
    taylor: &'a [Real; MAX_VALUES],
    correction: &'a [Real; MAX_VALUES],
}

/// [`sweep_lanes`] in the lanes of `width`, which the CPU must have.
fn sweep<const M: usize, const CORRECT: bool>(width: Width, block: Block<'_, M>) {
    assert!(
        crate::vector::has(width),
        "{width:?} lanes on a CPU without them"
    );
    match width {
        // SAFETY: the CPU has the width's instructions, asserted just above.
        #[cfg(target_arch = "x86_64")]
        Width::Avx512 => unsafe { sweep_avx512::<M, CORRECT>(block) },
        #[cfg(target_arch = "x86_64")]
        Width::Avx2 => unsafe { sweep_avx2::<M, CORRECT>(block) },
        _ => sweep_lanes::<M, CORRECT>(block),
    }
}

/// [`sweep_lanes`] compiled for AVX-512 (see [`crate::vector`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn sweep_avx512<const M: usize, const CORRECT: bool>(block: Block<'_, M>) {
    sweep_lanes::<M, CORRECT>(block);
}

/// [`sweep_lanes`] compiled for AVX2 (see [`crate::vector`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn sweep_avx2<const M: usize, const CORRECT: bool>(block: Block<'_, M>) {
    sweep_lanes::<M, CORRECT>(block);
}

/// Predicts (or corrects, with the accelerations `acceleration`) the value, first and
/// higher derivatives of every component of a block: a loop the compiler runs in vector
/// lanes, each lane the scalar recurrence of one component.
#[inline(always)]
fn sweep_lanes<const M: usize, const CORRECT: bool>(block: Block<'_, M>) {
    let Block {
        value,
        first,
        higher,
        acceleration,
        taylor,
        correction,
    } = block;
    // Every slice cut to the block's length: no bounds check left in the loop.
    let n = value.len();
    let first = &mut first[..n];
    // Read only when correcting (the predictor is given none).
    let acceleration = if CORRECT {
        &acceleration[..n]
    } else {
        acceleration
    };
    let higher = higher.map(|h| &mut h[..n]);
    for c in 0..n {
        let mut d = [0.0; MAX_VALUES];
        d[0] = value[c];
        d[1] = first[c];
        for m in 0..M {
            d[2 + m] = higher[m][c];
        }
        if CORRECT {
            correct_one(M + 2, correction, &mut d, acceleration[c]);
        } else {
            predict_one(M + 2, taylor, &mut d);
        }
        value[c] = d[0];
        first[c] = d[1];
        for m in 0..M {
            higher[m][c] = d[2 + m];
        }
    }
}

/// Taylor-extrapolates `d[0..q]` by one step, in place; `taylor[k]` = dt^k / k! (ascending
/// order reads only not-yet-updated higher derivatives).
#[inline(always)]
fn predict_one(q: usize, taylor: &[Real; MAX_VALUES], d: &mut [Real; MAX_VALUES]) {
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
#[inline(always)]
fn correct_one(
    q: usize,
    correction: &[Real; MAX_VALUES],
    d: &mut [Real; MAX_VALUES],
    acceleration: Real,
) {
    let error = acceleration - d[2];
    for k in 0..q {
        d[k] += correction[k] * error;
    }
    // Once the force is steady, the corrector's error modes decay geometrically: left alone,
    // the higher derivatives reach the subnormal range, where every operation on them is
    // ~100x slower (Gear's sweeps took most of a settled fill). Set to zero far above it.
    for dk in &mut d[2..q] {
        if dk.abs() < NEGLIGIBLE {
            *dk = 0.0;
        }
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
        // Start-up: the acceleration from the initial forces, higher derivatives zero, as for
        // particles appended to none.
        for d in [&mut self.translation, &mut self.rotation] {
            d.higher.clear();
        }
        let all_new = Renumbering {
            survivors: Vec::new(),
            before: 0,
            after: p.len(),
        };
        self.renumber(p, &all_new);
    }

    fn predict(&mut self, p: &mut Particles) {
        self.sweep(p, false, &|_, _, _| true);
    }

    fn correct(&mut self, p: &mut Particles) {
        self.sweep(p, true, &|_, _, _| true);
    }

    fn correct_checked(&mut self, p: &mut Particles, sound: &BlockCheck) -> bool {
        self.sweep(p, true, sound)
    }
}

impl PerParticle for Gear {
    fn renumber(&mut self, p: &Particles, change: &Renumbering) {
        let m = self.values - 2;
        let (before, after) = (change.before, p.len());
        debug_assert_eq!(self.particles(), before, "start first");
        let kept = change.survivors.len();
        for (d, cause, resistance) in [
            (&mut self.translation, &p.force, &p.mass),
            (&mut self.rotation, &p.torque, &p.inertia),
        ] {
            let mut higher = vec![Vec3::zeros(); after * m];
            for (new, &old) in change.survivors.iter().enumerate() {
                for order in 2..m + 2 {
                    higher[Derivatives::slot(after, m, order, new)] =
                        d.higher[Derivatives::slot(before, m, order, old as usize)];
                }
            }
            for i in kept..after {
                higher[Derivatives::slot(after, m, 2, i)] = cause[i] / resistance[i];
            }
            d.higher = higher;
        }
    }

    fn carried(&self) -> Carried<'_> {
        Carried {
            columns: vec![&self.translation.higher, &self.rotation.higher],
            keyed: Vec::new(),
        }
    }

    fn restore_carried(&mut self, _p: &Particles, carried: &Carried<'_>) -> Result<(), String> {
        let len = self.translation.higher.len();
        match carried.columns[..] {
            [t, r] if t.len() == len && r.len() == len && carried.keyed.is_empty() => {
                self.translation.higher.clear();
                self.translation.higher.extend_from_slice(t);
                self.rotation.higher.clear();
                self.rotation.higher.extend_from_slice(r);
                Ok(())
            }
            _ => Err(format!(
                "its carried derivatives do not fit a {}-value Gear scheme of {} particles",
                self.values,
                self.particles()
            )),
        }
    }

    fn heap_bytes(&self) -> usize {
        (self.translation.higher.capacity() + self.rotation.higher.capacity())
            * std::mem::size_of::<Vec3>()
    }
}
