//! Binary and wall collisions against closed forms: restitution and contact duration of the
//! linear spring-dashpot (LIGGGHTS hooke/stiffness, with and without limitForce) for every
//! integrator; Hertz contact duration; oblique wall impact with spin (Coulomb impulse);
//! a sliding sphere ends rolling at 5/7 of its speed.
//!
//! Tolerances. dt is t_c/1000, so counting the steps in contact resolves t_c to 2 dt = 0.2 %:
//! the contact-time bound is 0.3 %. Restitution: the largest measured integrator error at this
//! dt is 4.1e-4 relative (gear4: the force has a kink at contact onset and at the clamp, so
//! the error there is first order in dt); the bound 1e-3 still catches any error in the law
//! (a factor 2 in the damping changes e by 40 %). Rolling: 5/7 holds once sliding stops; the
//! tangential spring keeps a residual oscillation of 1.3e-3 v0 (measured), the bound is 3e-3.

use crate::common;

use common::*;
use gbpm::contact::closed_form::{hertz_elastic_duration, spring_dashpot};
use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::integrate::CorrectorSet;
use gbpm::particles::Particles;
use gbpm::walls::Wall;
use gbpm::{Real, Vec3};
use std::f64::consts::PI;

const R: Real = 1e-3;
const RHO: Real = 2500.0;

fn mass() -> Real {
    4.0 / 3.0 * PI * R.powi(3) * RHO
}

struct Outcome {
    restitution: Real,
    duration: Real,
}

/// Two spheres approach head-on at relative speed `v`; runs until they separate.
fn head_on(law: ContactLaw, name: &str, set: CorrectorSet, v: Real, dt: Real) -> Outcome {
    let mut p = Particles::new();
    p.push(
        R,
        RHO,
        Vec3::new(-R - 1e-6, 0.0, 0.0),
        Vec3::new(v / 2.0, 0.0, 0.0),
        Vec3::zeros(),
    );
    p.push(
        R,
        RHO,
        Vec3::new(R + 1e-6, 0.0, 0.0),
        Vec3::new(-v / 2.0, 0.0, 0.0),
        Vec3::zeros(),
    );
    let mut sim = simulation(p, law, vec![], Vec3::zeros(), integrator(name, set), dt);
    let mut in_contact = 0u64;
    let mut touched = false;
    for _ in 0..1_000_000 {
        sim.step().unwrap();
        if sim.stats.contacts > 0 {
            in_contact += 1;
            touched = true;
        } else if touched {
            break;
        }
    }
    let vrel = sim.particles.velocity[1].x - sim.particles.velocity[0].x;
    Outcome {
        restitution: vrel / v,
        duration: in_contact as Real * dt,
    }
}

#[test]
fn head_on_spring_dashpot_matches_closed_form_for_every_integrator() {
    for limit_force in [true, false] {
        let mut law = hooke_law(0.5);
        law.limit_force = limit_force;
        let (e, tc) = spring_dashpot(mass() / 2.0, 2000.0, 0.044, limit_force);
        for (name, set) in VARIANTS {
            let o = head_on(law, name, set, 1.0, tc / 1000.0);
            let tag = format!("{name} {set:?} limitForce {limit_force}");
            assert!(
                (o.restitution - e).abs() < 1e-3 * e,
                "{tag}: e {} vs {e}",
                o.restitution
            );
            assert!(
                (o.duration - tc).abs() < 3e-3 * tc,
                "{tag}: t_c {} vs {tc}",
                o.duration
            );
        }
    }
}

#[test]
fn sand_fill_constants_give_restitution_one_half() {
    // SPEC section 4 states restitution ~0.5 and dt ~ t_c / 16 for the default constants.
    // That is the unclamped spring-dashpot (e = exp(-pi beta / omega) = 0.501); limitForce
    // ends the contact when the force reaches zero, before the overlap closes, so less energy
    // is damped: e = 0.551 with the clamp (measured here from the closed form). The constants
    // are the default scenario's, which a test holds to cases/sandfill-4060.toml.
    let s = gbpm::scenario::Scenario::default();
    let p = &s.particles;
    let m = 4.0 / 3.0 * PI * p.radius.powi(3) * p.density;
    let (kn, gamma_n) = (s.contact.kn, s.contact.gamma_n);
    let (e_free, tc) = spring_dashpot(m / 2.0, kn, gamma_n, false);
    let (e_clamped, _) = spring_dashpot(m / 2.0, kn, gamma_n, true);
    assert!((e_free - 0.5).abs() < 0.01, "e = {e_free}");
    assert!(
        e_clamped > e_free + 0.04 && e_clamped < e_free + 0.06,
        "clamped e = {e_clamped}"
    );
    assert!(
        (tc / s.time.dt - 16.0).abs() < 1.0,
        "t_c / dt = {}",
        tc / s.time.dt
    );
}

fn floor() -> Wall {
    Wall::plane(2, 0.0, 1.0, 0)
}

/// A sphere hits the floor with velocity `v` and spin `w`; runs until it leaves the floor.
fn wall_impact(law: ContactLaw, name: &str, v: Vec3, w: Vec3, dt: Real) -> (Particles, Outcome) {
    let mut p = Particles::new();
    p.push(R, RHO, Vec3::new(0.0, 0.0, R + 1e-6), v, w);
    let mut sim = simulation(
        p,
        law,
        vec![floor()],
        Vec3::zeros(),
        integrator(name, CorrectorSet::VelocityDependent),
        dt,
    );
    let (mut in_contact, mut touched) = (0u64, false);
    for _ in 0..1_000_000 {
        sim.step().unwrap();
        if sim.contacts.wall_contacts() > 0 {
            in_contact += 1;
            touched = true;
        } else if touched {
            break;
        }
    }
    let restitution = sim.particles.velocity[0].z / -v.z;
    (
        sim.particles.clone(),
        Outcome {
            restitution,
            duration: in_contact as Real * dt,
        },
    )
}

#[test]
fn normal_wall_impact_matches_closed_form() {
    // The wall has infinite mass: m_eff = m.
    let (e, tc) = spring_dashpot(mass(), 2000.0, 0.044, true);
    for (name, _) in VARIANTS {
        let (_, o) = wall_impact(
            hooke_law(0.5),
            name,
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::zeros(),
            tc / 1000.0,
        );
        assert!(
            (o.restitution - e).abs() < 1e-3 * e,
            "{name}: e {} vs {e}",
            o.restitution
        );
        assert!(
            (o.duration - tc).abs() < 3e-3 * tc,
            "{name}: t_c {} vs {tc}",
            o.duration
        );
    }
}

#[test]
fn oblique_wall_impact_with_spin_slides_with_the_coulomb_impulse() {
    // Tangential speed 5 m/s against normal 1 m/s, no normal damping: the spring force
    // kt v_t t outgrows mu kn v_n t from the first step, so the contact slides throughout and
    // the tangential impulse is exactly mu times the normal one: dv_t = -mu (1 + e) v_n.
    // (With damping the normal force starts at gamma_n v_n > 0 while the spring starts at 0:
    // the first 4 % of the contact sticks and the impulse is 0.9 % short, as measured.)
    // The spin changes by the same impulse times the lever arm, between R - overlap_max/2 and R.
    let mu = 0.3;
    let mut law = hooke_law(mu);
    law.normal = NormalModel::Hooke(gbpm::contact::model::Hooke {
        kn: 2000.0,
        kt: 500.0,
        gamma_n: 0.0,
        gamma_t: 0.0,
    });
    let (e, tc) = spring_dashpot(mass(), 2000.0, 0.0, true);
    let v = Vec3::new(5.0, 0.0, -1.0);
    let w0 = Vec3::new(0.0, 40.0, 0.0);
    for (name, _) in VARIANTS {
        let (p, o) = wall_impact(law, name, v, w0, tc / 1000.0);
        assert!(
            (o.restitution - e).abs() < 1e-3 * e,
            "{name}: normal e {} vs {e}",
            o.restitution
        );
        let dvt = p.velocity[0].x - v.x;
        let expected = -mu * (1.0 + o.restitution) * 1.0;
        assert!(
            (dvt - expected).abs() < 1e-3 * expected.abs(),
            "{name}: dv_t {dvt} vs {expected}"
        );
        let i = 0.4 * mass() * R * R;
        let dw = p.omega[0].y - w0.y;
        let impulse = mass() * dvt; // tangential impulse along x (negative)
        let overlap_max = 1.0 * (mass() / 2000.0).sqrt(); // undamped bound v / omega0
        let (lo, hi) = (
            impulse.abs() * (R - overlap_max / 2.0) / i,
            impulse.abs() * R / i,
        );
        // The force -|F| x at the contact point -lever z gives the torque
        // (-lever z) x (-|F| x) = +lever |F| y: the sphere spins up towards rolling forward.
        assert!(
            dw > lo * 0.999 && dw < hi * 1.001,
            "{name}: dw {dw}, expected in [{lo}, {hi}]"
        );
        assert!(
            p.omega[0].x.abs() < 1e-12 && p.omega[0].z.abs() < 1e-12,
            "{name}: spin left the y axis"
        );
    }
}

#[test]
fn sliding_sphere_ends_rolling_at_five_sevenths() {
    // A sphere put on the floor sliding at v0 without spin: friction decelerates it and spins
    // it up until v = omega R, after which it rolls at 5/7 v0 (angular momentum about the
    // contact point is conserved). This needs the torque and the tangential law together.
    let v0 = 0.5;
    for (name, set) in VARIANTS {
        let mut p = Particles::new();
        p.push(
            R,
            RHO,
            Vec3::new(0.0, 0.0, R),
            Vec3::new(v0, 0.0, 0.0),
            Vec3::zeros(),
        );
        let g = Vec3::new(0.0, 0.0, -9.81);
        let mut sim = simulation(
            p,
            hooke_law(0.5),
            vec![floor()],
            g,
            integrator(name, set),
            1e-5,
        );
        // Sliding lasts 2 v0 / (7 mu g) = 29 ms; run 100 ms.
        for _ in 0..10_000 {
            sim.step().unwrap();
        }
        let v = sim.particles.velocity[0].x;
        let w = sim.particles.omega[0].y;
        assert!(
            (v - 5.0 / 7.0 * v0).abs() < 3e-3 * v0,
            "{name} {set:?}: v = {v}, expected {}",
            5.0 / 7.0 * v0
        );
        // Rolling without slipping: the contact point is at rest, v = omega R (about +y).
        assert!(
            (v - w * R).abs() < 3e-3 * v0,
            "{name} {set:?}: v = {v}, omega R = {}",
            w * R
        );
    }
}

#[test]
fn hertz_contact_duration_matches_hertz_theory() {
    // Elastic Hertz (restitution 1, so no damping): t_c = 2.9432 d_max / v with
    // d_max = (15 m_eff v^2 / (16 Y* sqrt(R_eff)))^(2/5) (Landau & Lifshitz).
    let (youngs, nu) = (1e8, 0.3);
    let law = ContactLaw {
        normal: NormalModel::from(gbpm::contact::model::Hertz::new(youngs, nu, 1.0)),
        friction: 0.5,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let v = 0.5;
    let tc = hertz_elastic_duration(mass() / 2.0, youngs / (2.0 * (1.0 - nu * nu)), R / 2.0, v);
    for (name, set) in VARIANTS {
        let o = head_on(law, name, set, v, tc / 1000.0);
        assert!(
            (o.duration - tc).abs() < 3e-3 * tc,
            "{name} {set:?}: t_c {} vs {tc}",
            o.duration
        );
        assert!(
            (o.restitution - 1.0).abs() < 1e-3,
            "{name} {set:?}: elastic, e = {}",
            o.restitution
        );
    }
}

/// Damped Hertz head-on (LIGGGHTS `hertz` with restitution 0.5) against the normal equation
/// of motion integrated independently (RK4 at t_c / 20000) from the manual's formulas:
/// kn = 4/3 Y* sqrt(R* d), S_n = 2 Y* sqrt(R* d), gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),
/// beta = ln e / sqrt(ln^2 e + pi^2), F = kn d + gamma_n d' clamped at 0. The damping's
/// restitution is not e itself (0.550 here); the bound is the integrators' 1e-3.
#[test]
fn damped_hertz_restitution_matches_the_integrated_equation_of_motion() {
    let (youngs, nu, e) = (1e8, 0.3, 0.5);
    let law = ContactLaw {
        normal: NormalModel::from(gbpm::contact::model::Hertz::new(youngs, nu, e)),
        friction: 0.5,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let (m, y, r) = (mass() / 2.0, youngs / (2.0 * (1.0 - nu * nu)), R / 2.0);
    let beta = e.ln() / (e.ln().powi(2) + PI * PI).sqrt();
    let accel = |d: Real, rate: Real| {
        let root = (r * d).sqrt();
        let (kn, sn) = (4.0 / 3.0 * y * root, 2.0 * y * root);
        let gn = -2.0 * (5.0 / 6.0 as Real).sqrt() * beta * (sn * m).sqrt();
        -(kn * d + gn * rate).max(0.0) / m
    };
    let v = 0.5;
    let tc = hertz_elastic_duration(m, y, r, v);
    let h = tc / 20_000.0;
    let (mut d, mut rate) = (0.0, v);
    while d >= 0.0 {
        let (k1d, k1v) = (rate, accel(d, rate));
        let (k2d, k2v) = (
            rate + 0.5 * h * k1v,
            accel(d + 0.5 * h * k1d, rate + 0.5 * h * k1v),
        );
        let (k3d, k3v) = (
            rate + 0.5 * h * k2v,
            accel(d + 0.5 * h * k2d, rate + 0.5 * h * k2v),
        );
        let (k4d, k4v) = (rate + h * k3v, accel(d + h * k3d, rate + h * k3v));
        d += h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
        rate += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    let expected = -rate / v;
    assert!(
        (0.5..0.6).contains(&expected),
        "the damping's restitution {expected}"
    );
    for (name, set) in VARIANTS {
        let o = head_on(law, name, set, v, tc / 1000.0);
        assert!(
            (o.restitution - expected).abs() < 1e-3 * expected,
            "{name} {set:?}: e = {} vs {expected}",
            o.restitution
        );
    }
}
