//! Velocity Verlet is time-reversible (stepping back from flipped velocities retraces the
//! path) and symplectic (the energy of an undamped oscillator oscillates but does not drift,
//! over 1e6 steps).
//!
//! Tolerances: reversal is exact in exact arithmetic; 1e-10 relative leaves room for 1e4
//! steps of round-off (~1e-16 each) and would be missed by any first-order error, which is of
//! size dt = 1e-3 here. The energy bound is the amplitude of Verlet's energy oscillation on
//! the harmonic oscillator, (omega dt)^2 / 4 = 6.25e-4 at omega dt = 0.05 (its conserved
//! shadow energy differs from E by that factor), with 1 % margin.

use crate::common;

use common::*;
use gbpm::Vec3;
use gbpm::integrate::{Integrator, VelocityVerlet};
use gbpm::particles::Particles;

/// Anharmonic spring force with a position-dependent torque, so rotation is reversed too.
fn force(p: &mut Particles) {
    let x = p.position[0];
    p.force[0] = -(x + 0.5 * x * x.norm_squared());
    p.torque[0] = -0.3 * p.rotation[0];
}

#[test]
fn verlet_retraces_its_path_after_velocity_reversal() {
    let mut p = Particles::new();
    p.push(
        1.0,
        1.0,
        Vec3::new(1.0, 0.2, -0.4),
        Vec3::new(0.0, 0.5, 0.1),
        Vec3::new(0.3, 0.0, -0.2),
    );
    p.mass[0] = 1.0;
    p.inertia[0] = 0.4;
    let start = p.clone();
    let mut v = VelocityVerlet::default();
    let dt = 1e-3;
    force(&mut p);
    v.start(&p, dt);
    let advance = |p: &mut Particles, v: &mut VelocityVerlet| {
        for _ in 0..10_000 {
            v.predict(p);
            force(p);
            v.correct(p);
        }
    };
    advance(&mut p, &mut v);
    assert!(
        (p.position[0] - start.position[0]).norm() > 0.1,
        "the particle must have moved"
    );
    p.velocity[0] = -p.velocity[0];
    p.omega[0] = -p.omega[0];
    advance(&mut p, &mut v);
    let scale = 1.0;
    assert!(
        (p.position[0] - start.position[0]).norm() < 1e-10 * scale,
        "position {:?}",
        p.position[0]
    );
    assert!(
        (p.velocity[0] + start.velocity[0]).norm() < 1e-10 * scale,
        "velocity {:?}",
        p.velocity[0]
    );
    assert!(
        (p.rotation[0] - start.rotation[0]).norm() < 1e-10 * scale,
        "rotation {:?}",
        p.rotation[0]
    );
    assert!(
        (p.omega[0] + start.omega[0]).norm() < 1e-10 * scale,
        "omega {:?}",
        p.omega[0]
    );
}

#[test]
fn verlet_energy_is_bounded_over_a_million_steps() {
    let omega = 1.0;
    let dt = 0.05;
    let mut p = Particles::new();
    p.push(
        1.0,
        1.0,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    p.mass[0] = 1.0;
    let energy = |p: &Particles| {
        0.5 * p.velocity[0].norm_squared() + 0.5 * omega * omega * p.position[0].norm_squared()
    };
    let spring = |p: &mut Particles| p.force[0] = -omega * omega * p.position[0];
    let e0 = energy(&p);
    spring(&mut p);
    let mut v = VelocityVerlet::default();
    v.start(&p, dt);
    let steps = 1_000_000;
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for k in 0..steps {
        v.predict(&mut p);
        spring(&mut p);
        v.correct(&mut p);
        let dev = (energy(&p) - e0).abs() / e0;
        if k < steps / 10 {
            first = first.max(dev);
        } else if k >= steps - steps / 10 {
            last = last.max(dev);
        }
    }
    let bound = 1.01 * (omega * dt).powi(2) / 4.0;
    assert!(
        first < bound && last < bound,
        "energy error {first:.3e} (first 10 %), {last:.3e} (last 10 %) > {bound:.3e}"
    );
    // No secular drift: the envelope at the end is the envelope at the start.
    assert!(
        (last - first).abs() < 0.01 * first,
        "drift: {first:.6e} -> {last:.6e}"
    );
}

#[test]
fn gear_is_not_time_reversible() {
    // The contrast that makes the reversal test meaningful: Gear's corrector is dissipative in
    // phase space, so the same experiment misses the start by far more than round-off.
    let mut p = Particles::new();
    p.push(
        1.0,
        1.0,
        Vec3::new(1.0, 0.2, -0.4),
        Vec3::new(0.0, 0.5, 0.1),
        Vec3::zeros(),
    );
    p.mass[0] = 1.0;
    let start = p.position[0];
    let mut g = integrator("gear5", gbpm::integrate::CorrectorSet::VelocityDependent);
    let dt = 1e-2;
    force(&mut p);
    g.start(&p, dt);
    for k in 0..2000 {
        if k == 1000 {
            p.velocity[0] = -p.velocity[0];
            force(&mut p);
            g.start(&p, dt);
        }
        g.predict(&mut p);
        force(&mut p);
        g.correct(&mut p);
    }
    assert!((p.position[0] - start).norm() > 1e-9);
}
