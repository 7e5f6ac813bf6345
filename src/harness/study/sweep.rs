//! Sweeps over the time step: the grid of steps per contact time, the stability limit by
//! bisection, and the observed order as a least-squares log-log slope over a fit window.

use super::problems::{self, Variant};
use crate::integrate::{Gear, Integrator};
use crate::particles::Particles;
use crate::{Real, Vec3};
use std::f64::consts::PI;

/// One point of a sweep: `n = t_c / dt` and the error there (infinite or NaN if unstable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Steps per contact time t_c / dt.
    pub n: Real,
    /// The case's error measure.
    pub error: Real,
}

/// The observed order: minus the slope of log(error) against log(n), i.e. the slope against
/// log(dt), over the points with `n_lo <= n <= n_hi` whose error is finite and above `floor`
/// (round-off). `None` with fewer than three such points.
pub(crate) fn observed_order(
    points: &[Point],
    n_lo: Real,
    n_hi: Real,
    floor: Real,
) -> Option<Real> {
    let (xs, ys): (Vec<Real>, Vec<Real>) = points
        .iter()
        .filter(|p| p.n >= n_lo && p.n <= n_hi && p.error.is_finite() && p.error > floor)
        .map(|p| ((1.0 / p.n).ln(), p.error.ln()))
        .unzip();
    (xs.len() >= 3).then(|| problems::slope(&xs, &ys))
}

/// Steps per contact time from `n_max` down to `n_min`, geometric with `per_octave` points
/// per factor two.
pub fn grid(n_max: Real, n_min: Real, per_octave: usize) -> Vec<Real> {
    let ratio = (2.0 as Real).powf(1.0 / per_octave as Real);
    let mut out = Vec::new();
    let mut n = n_max;
    while n >= n_min * 0.999 {
        out.push(n);
        n /= ratio;
    }
    out
}

/// Largest stable omega dt on the undamped oscillator, by bisection on energy blow-up
/// (energy above twice its start within 20 000 steps, [`problems::oscillator_is_stable`]), to
/// relative precision 1e-4. For a linear contact spring, t_c = pi / omega, so the limit in
/// steps per contact is `pi / omega_dt`.
pub fn stability_limit(v: Variant) -> Real {
    let (mut lo, mut hi) = (0.05, 4.0);
    assert!(problems::oscillator_is_stable(v, lo));
    if problems::oscillator_is_stable(v, hi) {
        return hi;
    }
    while (hi - lo) > 1e-4 * lo {
        let mid = 0.5 * (lo + hi);
        if problems::oscillator_is_stable(v, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Steps per contact time at the stability limit, pi / (omega dt)_max.
pub fn min_steps_per_contact(omega_dt_max: Real) -> Real {
    PI / omega_dt_max
}

/// Evaluates `error(n)` at every grid point down to (and including) the variant's
/// stability limit `n_limit`.
pub fn sweep(grid: &[Real], n_limit: Real, mut error: impl FnMut(Real) -> Real) -> Vec<Point> {
    let mut ns: Vec<Real> = grid.iter().copied().filter(|&n| n > n_limit).collect();
    ns.push(n_limit * 1.0001);
    ns.into_iter()
        .map(|n| Point { n, error: error(n) })
        .collect()
}

/// Spectral radius of one step of the variant on the undamped oscillator x'' = -x at
/// omega dt = `omega_dt`: the step is linear in the carried state (x, v, and Gear's higher
/// derivatives), so it is a matrix, built column by column by stepping unit states. Above 1
/// the energy grows as rho^(2 k) over k steps, however slowly; below 1 it decays.
pub fn amplification(v: Variant, omega_dt: Real) -> Real {
    let dt = omega_dt;
    let q = v.gear_values().unwrap_or(2);
    let mut m = nalgebra::DMatrix::<Real>::zeros(q, q);
    for j in 0..q {
        let mut e = vec![0.0; q];
        e[j] = 1.0;
        let mut p = Particles::new();
        p.push(
            1.0,
            1.0,
            Vec3::new(e[0], 0.0, 0.0),
            Vec3::new(e[1], 0.0, 0.0),
            Vec3::zeros(),
        );
        p.mass[0] = 1.0;
        p.inertia[0] = 1.0;
        p.force[0] = -p.position[0];
        match v.gear_values() {
            Some(q) => {
                let mut g = Gear::new(q, v.set);
                g.start(&p, dt);
                let d: Vec<Vec3> = (2..q).map(|k| Vec3::new(e[k], 0.0, 0.0)).collect();
                g.set_translation_derivatives(0, &d);
                g.predict(&mut p);
                p.force[0] = -p.position[0];
                g.correct(&mut p);
                for k in 2..q {
                    m[(k, j)] = g.translation_derivative(k, 0).x;
                }
            }
            None => {
                let mut i = v.build();
                i.start(&p, dt);
                i.predict(&mut p);
                p.force[0] = -p.position[0];
                i.correct(&mut p);
            }
        }
        m[(0, j)] = p.position[0].x;
        m[(1, j)] = p.velocity[0].x;
    }
    m.complex_eigenvalues()
        .iter()
        .map(|c| c.norm())
        .fold(0.0, Real::max)
}
