//! The Hertz-Mindlin tangential stiffness against its closed form: a sphere resting on the
//! floor under gravity, pushed sideways too gently to slide, oscillates about its rolling
//! motion with the period of the tangential spring kt = 8 G* sqrt(R delta) acting on the
//! contact point, whose effective mass couples translation and rotation:
//! 1/m_t = 1/m + R^2/I = 7/(2m) for a solid sphere, so T = 2 pi sqrt(2 m / (7 kt)).
//! G* = E / (4 (2 - nu)(1 + nu)) (sphere and wall of one material: 1/G* = sum of
//! 2 (2 - nu)(1 + nu) / E), and the static overlap delta from Hertz's m g = 4/3 Y* sqrt(R)
//! delta^(3/2), Y* = E / (2 (1 - nu^2)): every number from the published forms, none from gbpm.
//!
//! Tolerance: the period is measured from 20 zero crossings of the tangential force,
//! interpolated linearly, at dt = T/1000; it comes out 2.9e-6 (every Gear) and -1.6e-6
//! (Verlet) off the closed form, the integrators' phase error at this dt. The bound 1e-5 is far
//! below what any error in the law moves: a stiffness off by 1 % moves the period by 0.5 %,
//! and leaving out the lever arm's R - delta/2 by 4.5e-5.

use crate::common;

use common::*;
use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::integrate::CorrectorSet;
use gbpm::particles::Particles;
use gbpm::walls::Wall;
use gbpm::{Real, Vec3};
use std::f64::consts::PI;

const R: Real = 1e-3;
const RHO: Real = 2500.0;
const E: Real = 1e8;
const NU: Real = 0.3;
const G: Real = 9.81;
const FRICTION: Real = 0.5;

/// The closed-form period of the small tangential oscillation, s.
fn mindlin_period() -> Real {
    let m = 4.0 / 3.0 * PI * R.powi(3) * RHO;
    let y_star = E / (2.0 * (1.0 - NU * NU));
    let g_star = E / (4.0 * (2.0 - NU) * (1.0 + NU));
    let delta = (m * G / (4.0 / 3.0 * y_star * R.sqrt())).powf(2.0 / 3.0);
    let kt = 8.0 * g_star * (R * delta).sqrt();
    // The spring acts at the contact point, in the middle of the overlap (LIGGGHTS's lever
    // arm R - delta/2; leaving it out moves T by delta / (2 R) x 5/7 = 4.5e-5 here).
    let lever = R - delta / 2.0;
    let inertia = 0.4 * m * R * R;
    2.0 * PI * (1.0 / (kt * (1.0 / m + lever * lever / inertia))).sqrt()
}

/// Settles a sphere on the floor, pushes it sideways at `v0` and measures the period of the
/// tangential force over `crossings` zero crossings; returns it and the largest |Ft| / (mu Fn).
fn measured_period(name: &str, crossings: usize) -> (Real, Real) {
    let (half, peak, _) = oscillation(name, crossings, 0.3, false);
    (2.0 * half, peak)
}

/// Settles a sphere on the floor under the Hertz law of restitution `e` (tangential damping
/// on or off), pushes it sideways and returns the mean half period of the tangential force
/// over `crossings` zero crossings, the largest |Ft| / (mu Fn), and the |Ft| peak between
/// each two crossings with its time.
fn oscillation(
    name: &str,
    crossings: usize,
    e: Real,
    tangential_damping: bool,
) -> (Real, Real, Vec<(Real, Real)>) {
    let law = ContactLaw {
        normal: NormalModel::from(gbpm::contact::model::Hertz::new(E, NU, e)),
        friction: FRICTION,
        limit_force: true,
        tangential_damping,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let floor = Wall::plane(2, 0.0, 1.0, 0);
    let mut p = Particles::new();
    p.push(
        R,
        RHO,
        Vec3::new(0.0, 0.0, R + 1e-9),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    let period = mindlin_period();
    let dt = period / 1000.0;
    let gravity = Vec3::new(0.0, 0.0, -G);
    let integ = integrator(name, CorrectorSet::VelocityDependent);
    let mut sim = simulation(p, law, vec![floor], gravity, integ, dt);
    // Settled: the normal bounce damped to nothing.
    let settle = if e < 0.5 { 30_000 } else { 150_000 };
    for _ in 0..settle {
        sim.step().unwrap();
    }
    assert!(
        sim.particles.velocity[0].z.abs() < 1e-9 && sim.contacts.wall_contacts() == 1,
        "{name}: not settled: vz = {:e}",
        sim.particles.velocity[0].z
    );
    let m = sim.particles.mass[0];
    sim.particles.velocity[0].x = 1e-5;
    let (mut last, mut times, mut peak) = (sim.particles.force[0].x, Vec::new(), 0.0);
    let (mut peaks, mut top) = (Vec::new(), (0.0, 0.0));
    while times.len() < crossings + 1 {
        let t0 = sim.time;
        sim.step().unwrap();
        let f = sim.particles.force[0].x;
        peak = Real::max(peak, f.abs() / (FRICTION * m * G));
        if f.abs() > top.0 {
            top = (f.abs(), sim.time);
        }
        if last != 0.0 && f.signum() != last.signum() {
            times.push(t0 + dt * last / (last - f));
            if times.len() > 1 {
                peaks.push(top);
            }
            top = (0.0, 0.0);
        }
        last = f;
        assert!(
            sim.step < 400_000,
            "{name}: too few crossings: {}",
            times.len()
        );
    }
    let half = (times[crossings] - times[0]) / crossings as Real;
    (half, peak, peaks)
}

#[test]
fn the_tangential_oscillation_has_mindlins_period_for_every_integrator() {
    let t = mindlin_period();
    for name in gbpm::integrate::NAMES {
        let (measured, peak) = measured_period(name, 20);
        println!("{name}: ratio {:.3e}, peak {peak:.2e}", measured / t - 1.0);
        assert!(
            peak < 0.1,
            "{name}: |Ft| reached {peak} of mu Fn: it would slide"
        );
        assert!(
            (measured / t - 1.0).abs() < 1e-5,
            "{name}: period {measured:e} s, Mindlin's {t:e} s (ratio {})",
            measured / t
        );
    }
}

/// Hertz-Mindlin tangential damping (LIGGGHTS `tangential_damping on`): gamma_t =
/// 2 sqrt(5/6) |beta| sqrt(S_t m), S_t = 8 G* sqrt(R delta), beta = ln e / sqrt(ln^2 e + pi^2),
/// acting on the contact point's effective mass m_t: the tangential oscillation's peaks decay
/// as exp(-gamma_t t / (2 m_t)). Measured from the peaks between 12 zero crossings (e = 0.9,
/// damping ratio 0.057) with Verlet, LIGGGHTS's scheme: 2.2e-4 off at dt = T/1000; bound
/// 1e-3, against errors of the law of tens of per cent. Gear-5 decays faster by an error first
/// order in dt (2.8 % at T/1000, 0.69 % at T/4000; docs/validation-notes.md), so it is not
/// held to this bound.
#[test]
fn the_tangential_damping_decays_the_oscillation_at_its_closed_form_rate() {
    let e: Real = 0.9;
    let m = 4.0 / 3.0 * PI * R.powi(3) * RHO;
    let y_star = E / (2.0 * (1.0 - NU * NU));
    let g_star = E / (4.0 * (2.0 - NU) * (1.0 + NU));
    let delta = (m * G / (4.0 / 3.0 * y_star * R.sqrt())).powf(2.0 / 3.0);
    let st = 8.0 * g_star * (R * delta).sqrt();
    let beta = e.ln() / (e.ln().powi(2) + PI * PI).sqrt();
    let gamma_t = 2.0 * (5.0 / 6.0 as Real).sqrt() * beta.abs() * (st * m).sqrt();
    let lever = R - delta / 2.0;
    let m_t = 1.0 / (1.0 / m + lever * lever / (0.4 * m * R * R));
    let rate = gamma_t / (2.0 * m_t);
    {
        let name = "verlet";
        let (_, _, peaks) = oscillation(name, 12, e, true);
        let ((f0, t0), (f1, t1)) = (peaks[1], peaks[peaks.len() - 1]);
        let measured = (f0 / f1).ln() / (t1 - t0);
        println!("{name}: decay rate {measured:.6e} 1/s vs {rate:.6e}");
        assert!(
            (measured / rate - 1.0).abs() < 1e-3,
            "{name}: decay rate {measured:e} 1/s, closed form {rate:e} 1/s"
        );
    }
}
