//! Gear predictor-corrector (chapter 7.1.1): the coefficient tables are the chapter's, the
//! predictor is exact for polynomial motion of degree up to q-1 (and not beyond), and the
//! global error on the harmonic oscillator falls at the rate each variant should have.
//!
//! Tolerances: polynomial prediction is exact arithmetic up to round-off (1e-12 relative on
//! values of order 1). Convergence slopes are fitted on the three finest step sizes
//! (T/320..T/1280 over T = 10 / omega), where the error is asymptotic but above round-off;
//! the bands around the nominal order are the measured pre-asymptotic spread (see each test).

use crate::common;

use approx::assert_relative_eq;
use common::*;
use gbpm::Vec3;
use gbpm::integrate::gear::coefficients;
use gbpm::integrate::{CorrectorSet, Gear, Integrator};
use gbpm::particles::Particles;

#[test]
fn coefficient_tables_are_the_chapters() {
    use CorrectorSet::*;
    assert_eq!(
        coefficients(4, VelocityDependent),
        vec![1.0 / 6.0, 5.0 / 6.0, 1.0, 1.0 / 3.0]
    );
    assert_eq!(
        coefficients(4, PositionOnly),
        coefficients(4, VelocityDependent)
    );
    assert_eq!(
        coefficients(5, VelocityDependent),
        vec![19.0 / 90.0, 3.0 / 4.0, 1.0, 1.0 / 2.0, 1.0 / 12.0]
    );
    assert_eq!(
        coefficients(5, PositionOnly),
        vec![19.0 / 120.0, 3.0 / 4.0, 1.0, 1.0 / 2.0, 1.0 / 12.0]
    );
    assert_eq!(
        coefficients(6, VelocityDependent),
        vec![
            3.0 / 16.0,
            251.0 / 360.0,
            1.0,
            11.0 / 18.0,
            1.0 / 6.0,
            1.0 / 60.0
        ]
    );
    assert_eq!(
        coefficients(6, PositionOnly),
        vec![
            3.0 / 20.0,
            251.0 / 360.0,
            1.0,
            11.0 / 18.0,
            1.0 / 6.0,
            1.0 / 60.0
        ]
    );
}

/// Sets particle 0 on the polynomial x(t) = sum a_k t^k (per axis the same), predicts one step
/// and returns (predicted position, exact position).
fn predict_polynomial(q: usize, degree: usize, dt: f64) -> (Vec3, Vec3) {
    let a: Vec<f64> = (0..=degree).map(|k| 0.3 + 0.7 * k as f64).collect();
    let derivative = |order: usize, t: f64| -> f64 {
        (order..=degree)
            .map(|k| {
                let falling: f64 = (k - order + 1..=k).map(|m| m as f64).product();
                a[k] * falling * t.powi((k - order) as i32)
            })
            .sum()
    };
    let mut p = Particles::new();
    let axis = Vec3::new(1.0, -2.0, 0.5);
    p.push(
        1.0,
        1.0,
        axis * derivative(0, 0.0),
        axis * derivative(1, 0.0),
        Vec3::zeros(),
    );
    p.force[0] = p.mass[0] * axis * derivative(2, 0.0);
    let mut g = Gear::new(q, CorrectorSet::VelocityDependent);
    g.start(&p, dt);
    let higher: Vec<Vec3> = (2..q).map(|k| axis * derivative(k, 0.0)).collect();
    g.set_translation_derivatives(0, &higher);
    g.predict(&mut p);
    (p.position[0], axis * derivative(0, dt))
}

#[test]
fn predictor_is_exact_for_polynomials_up_to_degree_q_minus_1() {
    for q in 4..=6 {
        for degree in 0..q {
            let (predicted, exact) = predict_polynomial(q, degree, 0.37);
            assert_relative_eq!(predicted, exact, max_relative = 1e-12);
        }
        // One degree more is beyond what q values can carry: the predictor must miss it.
        let (predicted, exact) = predict_polynomial(q, q, 0.37);
        assert!(
            (predicted - exact).norm() > 1e-6 * exact.norm(),
            "gear{q} cannot be exact at degree {q}"
        );
    }
}

#[test]
fn free_fall_is_exact_for_every_gear_variant() {
    // Constant force: the prediction error of the acceleration is zero, the corrector does
    // nothing, and the parabola is reproduced to round-off over many steps.
    for (name, set) in VARIANTS {
        let mut integ = integrator(name, set);
        let mut p = Particles::new();
        p.push(
            1e-3,
            2500.0,
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.2, 0.0, 0.0),
            Vec3::zeros(),
        );
        let g = Vec3::new(0.0, 0.0, -9.81);
        p.force[0] = p.mass[0] * g;
        let dt = 1e-4;
        integ.start(&p, dt);
        for _ in 0..1000 {
            integ.predict(&mut p);
            p.force[0] = p.mass[0] * g;
            integ.correct(&mut p);
        }
        let t = 0.1;
        let exact = Vec3::new(0.2 * t, 0.0, 1.0 - 0.5 * 9.81 * t * t);
        assert_relative_eq!(p.position[0], exact, max_relative = 1e-12);
    }
}

/// Global phase-space error at t = 10 of the unit oscillator, for step counts 320, 640, 1280,
/// with `exact_start` setting the carried derivatives to their true values.
fn oscillator_slope(q: Option<usize>, name: &str, set: CorrectorSet, exact_start: bool) -> f64 {
    let (t, omega) = (10.0, 1.0);
    let mut dts = Vec::new();
    let mut errs = Vec::new();
    for steps in [320u64, 640, 1280] {
        let (x, v) = match q {
            Some(q) => {
                let mut g = Gear::new(q, set);
                oscillator_with(&mut g, omega, t, steps, |g| {
                    if exact_start {
                        // x = cos t: x'' = -1, x''' = 0, x'''' = 1, x^(5) = 0 at t = 0.
                        let exact = [-1.0, 0.0, 1.0, 0.0];
                        let d: Vec<Vec3> = exact[..q - 2]
                            .iter()
                            .map(|&c| Vec3::new(c, 0.0, 0.0))
                            .collect();
                        g.set_translation_derivatives(0, &d);
                    }
                })
            }
            None => oscillator(integrator(name, set).as_mut(), omega, t, steps),
        };
        errs.push(((x - t.cos()).powi(2) + (v + t.sin()).powi(2)).sqrt());
        dts.push(t / steps as f64);
    }
    log_slope(&dts, &errs)
}

#[test]
fn global_error_order_on_the_oscillator_is_q_minus_1_with_exact_start() {
    // Measured (2026-12-14): gear4 3.16, gear5 4.00 (velocity set) / 4.23 (position set),
    // gear6 5.02 / 5.28. The position-only sets converge to q-1 from above (their leading
    // error term is smaller), hence the asymmetric band [q-1-0.25, q-1+0.4].
    for q in 4..=6 {
        for set in [CorrectorSet::VelocityDependent, CorrectorSet::PositionOnly] {
            let slope = oscillator_slope(Some(q), "", set, true);
            let nominal = (q - 1) as f64;
            assert!(
                slope > nominal - 0.25 && slope < nominal + 0.4,
                "gear{q} {set:?}: slope {slope:.3}, nominal {nominal}"
            );
        }
    }
}

#[test]
fn zero_start_up_limits_gear5_and_gear6_to_fourth_order() {
    // With the chapter's start-up (derivatives above the acceleration set to zero) the fourth
    // derivative starts O(1) wrong, a one-off O(dt^4) position error that dominates for q >= 5.
    // Measured: gear5 4.00 / 4.19, gear6 4.26 / 3.96.
    for q in 5..=6 {
        for set in [CorrectorSet::VelocityDependent, CorrectorSet::PositionOnly] {
            let slope = oscillator_slope(Some(q), "", set, false);
            assert!(
                slope > 3.7 && slope < 4.4,
                "gear{q} {set:?}: slope {slope:.3}"
            );
        }
    }
}

#[test]
fn velocity_verlet_is_second_order() {
    // Measured 2.000.
    let slope = oscillator_slope(None, "verlet", CorrectorSet::VelocityDependent, false);
    assert!((slope - 2.0).abs() < 0.05, "verlet slope {slope:.3}");
}

/// After a force ends, the corrector's error modes decay (gear4: by round-off, ~1e-16 a
/// step); left alone they reach the subnormal range, where each operation is ~100x slower.
/// Gear sets them to zero first: every carried derivative stays zero or at least
/// `NEGLIGIBLE`, and the particle ends in free flight.
#[test]
fn decayed_derivatives_become_zero_not_subnormal() {
    use gbpm::integrate::gear::NEGLIGIBLE;
    let mut smallest = f64::INFINITY;
    for q in 4..=6 {
        let mut p = Particles::new();
        p.push(
            1.0,
            1.0,
            Vec3::zeros(),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::zeros(),
        );
        let mut g = Gear::new(q, CorrectorSet::VelocityDependent);
        let dt = 1e-3;
        g.start(&p, dt);
        // A jolt in the carried derivatives, then no force at all.
        let jolt: Vec<Vec3> = (2..q)
            .map(|k| Vec3::new(1.0, -2.0, 3.0) * k as f64)
            .collect();
        g.set_translation_derivatives(0, &jolt);
        for _ in 0..100 {
            g.predict(&mut p);
            g.correct(&mut p);
            for k in 2..q {
                for c in g.translation_derivative(k, 0).iter() {
                    assert!(
                        *c == 0.0 || c.abs() >= NEGLIGIBLE,
                        "gear{q}: derivative {k} = {c:e}"
                    );
                    if *c != 0.0 {
                        smallest = smallest.min(c.abs());
                    }
                }
            }
        }
        for k in 2..q {
            assert_eq!(
                g.translation_derivative(k, 0),
                Vec3::zeros(),
                "gear{q}, order {k}"
            );
        }
    }
    // Some derivative did decay through the range, so the check above saw small values.
    assert!(smallest < 1e-150, "smallest derivative {smallest:e}");
}
