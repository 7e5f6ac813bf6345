//! Moving walls and cylinders against closed forms and bookkeeping.
//!
//! - A wall translating at u is the still wall seen from a frame moving at u (Galilean
//!   invariance): the sphere's trajectory relative to the wall is the still wall's, to
//!   round-off (1e-12 of the radius and of the speed), with gravity, spin and sliding friction.
//! - Momentum: the impulse the walls receive, summed over the steps, is minus the sphere's
//!   change of momentum (Verlet's trapezoidal kick, zero force at both ends: exact to round-off).
//! - A turntable (a floor turning about its normal) drags a resting sphere along omega x r,
//!   at the Coulomb limit while it slides, and its torque about the axis is -r F_t.
//! - A sphere bouncing radially inside a cylinder has the closed-form restitution and contact
//!   time of the spring-dashpot, as against a plane; outside a rod the same.

use crate::common;

use common::*;
use gbpm::contact::closed_form::spring_dashpot;
use gbpm::integrate::CorrectorSet;
use gbpm::particles::Particles;
use gbpm::simulation::Simulation;
use gbpm::walls::{Motion, Shape, Wall};
use gbpm::{Real, Vec3};
use std::f64::consts::PI;

const R: Real = 1e-3;
const RHO: Real = 2500.0;
const G: Vec3 = Vec3::new(0.0, 0.0, -9.81);

fn mass() -> Real {
    4.0 / 3.0 * PI * R.powi(3) * RHO
}

fn sphere(x: Vec3, v: Vec3, w: Vec3) -> Particles {
    let mut p = Particles::new();
    p.push(R, RHO, x, v, w);
    p
}

fn verlet() -> Box<dyn gbpm::integrate::Integrator> {
    integrator("verlet", CorrectorSet::VelocityDependent)
}

fn contact_time() -> Real {
    spring_dashpot(mass(), 2000.0, 0.044, true).1
}

fn moving_floor(velocity: Vec3) -> Wall {
    let mut floor = Wall::plane(2, 0.0, 1.0, 0);
    floor.motion = Motion {
        velocity,
        ..Motion::default()
    };
    floor
}

/// A spinning sphere falls obliquely on the floor; with the floor moving at `u`, its
/// trajectory relative to the floor is the still floor's.
#[test]
fn a_translating_wall_is_the_still_wall_seen_from_a_moving_frame() {
    let dt = contact_time() / 500.0;
    let (x0, v0, w0) = (
        Vec3::new(0.0, 0.0, R + 2e-5),
        Vec3::new(0.3, -0.1, -0.4),
        Vec3::new(5.0, 20.0, -3.0),
    );
    // In-plane and normal components: the floor slides under the sphere and rises to meet it.
    let u = Vec3::new(-0.5, 0.2, 0.05);
    let mut still = simulation(
        sphere(x0, v0 - u, w0),
        hooke_law(0.5),
        vec![moving_floor(Vec3::zeros())],
        G,
        verlet(),
        dt,
    );
    let mut moving = simulation(
        sphere(x0, v0, w0),
        hooke_law(0.5),
        vec![moving_floor(u)],
        G,
        verlet(),
        dt,
    );
    let mut touched = 0;
    for _ in 0..4000 {
        still.step().unwrap();
        moving.step().unwrap();
        touched += usize::from(moving.contacts.wall_contacts() > 0);
        let t = moving.time;
        let (a, b) = (&still.particles, &moving.particles);
        let dx = (b.position[0] - u * t - a.position[0]).norm();
        let dv = (b.velocity[0] - u - a.velocity[0]).norm();
        let dw = (b.omega[0] - a.omega[0]).norm();
        assert!(
            dx < 1e-12 * R,
            "step {}: position off by {dx:e} m",
            moving.step
        );
        assert!(
            dv < 1e-12 * v0.norm(),
            "step {}: velocity off by {dv:e} m/s",
            moving.step
        );
        assert!(
            dw * R < 1e-12 * v0.norm(),
            "step {}: spin off by {dw:e} rad/s",
            moving.step
        );
    }
    assert!(
        touched > 100,
        "the sphere must stay in contact a while, touched {touched} steps"
    );
}

/// The walls' impulse balances the sphere's momentum change, for a moving plane and a cylinder.
#[test]
fn the_walls_receive_the_impulse_the_sphere_loses() {
    let dt = contact_time() / 500.0;
    let plate = moving_floor(Vec3::new(0.2, 0.0, 0.3));
    let rod = Wall {
        shape: Shape::Cylinder {
            axis: 1,
            centre: Vec3::new(0.0, 0.0, -5.0 * R),
            radius: 3.0 * R,
            inside: false,
        },
        material: 0,
        motion: Motion::default(),
    };
    for (name, wall, x0) in [
        ("moving plate", plate, Vec3::new(0.0, 0.0, R + 2e-5)),
        ("rod", rod, Vec3::new(1e-3, 0.0, -5.0 * R + 4.0 * R + 2e-5)),
    ] {
        let v0 = Vec3::new(0.1, 0.05, -0.5);
        let mut sim = simulation(
            sphere(x0, v0, Vec3::zeros()),
            hooke_law(0.5),
            vec![wall],
            Vec3::zeros(),
            verlet(),
            dt,
        );
        let mut impulse = Vec3::zeros();
        let mut touched = false;
        for _ in 0..100_000 {
            sim.step().unwrap();
            impulse += sim.wall_loads[0].force * dt;
            let touching = sim.contacts.wall_contacts() > 0;
            if touched && !touching {
                break;
            }
            touched |= touching;
        }
        assert!(touched, "{name}: no contact");
        let gained = mass() * (sim.particles.velocity[0] - v0);
        assert!(
            gained.norm() > 0.5 * mass() * v0.z.abs(),
            "{name}: no bounce"
        );
        let off = (gained + impulse).norm() / gained.norm();
        assert!(
            off < 1e-12,
            "{name}: wall impulse {impulse:?} vs sphere's {gained:?}: off {off:e}"
        );
    }
}

/// A sphere set down on a turning floor slides along omega x r at the Coulomb limit; the
/// floor's torque about its axis is -r F_t.
#[test]
fn a_turntable_drags_a_resting_sphere_along_omega_cross_r() {
    let dt = contact_time() / 200.0;
    let omega = Vec3::new(0.0, 0.0, 3.0);
    let mut floor = Wall::plane(2, 0.0, 1.0, 0);
    floor.motion = Motion {
        angular_velocity: omega,
        pivot: Vec3::new(0.01, 0.0, 0.0),
        ..Motion::default()
    };
    // Set down on the floor (touching, at rest) 5 mm from the axis, along -x from the pivot.
    let x0 = Vec3::new(0.005, 0.0, R);
    let mut sim: Simulation = simulation(
        sphere(x0, Vec3::zeros(), Vec3::zeros()),
        hooke_law(0.3),
        vec![floor],
        G,
        verlet(),
        dt,
    );
    // The floor's point under the sphere moves at omega x (x - pivot) = (0, -0.015, 0) m/s.
    let surface = omega.cross(&(x0 - Vec3::new(0.01, 0.0, 0.0)));
    let mut checked = 0;
    for _ in 0..2000 {
        sim.step().unwrap();
        let load = sim.wall_loads[0];
        if sim.step < 20 {
            continue; // the spring builds up to the Coulomb limit
        }
        let slip = surface
            - sim.particles.velocity[0]
            - sim.particles.omega[0].cross(&Vec3::new(0.0, 0.0, -R));
        if slip.norm() < 0.5 * surface.norm() || sim.contacts.wall_contacts() == 0 {
            break;
        }
        // The force on the sphere is -load.force; its tangential part along the slip.
        let f = -load.force;
        let tangential = Vec3::new(f.x, f.y, 0.0);
        let along = tangential.dot(&surface.normalize());
        assert!(
            along > 0.999 * tangential.norm(),
            "step {}: friction {tangential:?} not along {surface:?}",
            sim.step
        );
        assert!(
            (tangential.norm() - 0.3 * f.z).abs() < 1e-9 * f.z,
            "step {}: |F_t| {} vs mu F_n {}",
            sim.step,
            tangential.norm(),
            0.3 * f.z
        );
        // Torque about the pivot's axis: (r x F_wall).z, r from the pivot to the contact point.
        let r = sim.particles.position[0] - Vec3::new(0.01, 0.0, 0.0);
        let expected = r.x * load.force.y - r.y * load.force.x;
        assert!(
            (load.torque.z - expected).abs() < 1e-9 * expected.abs(),
            "step {}: torque {} vs {expected}",
            sim.step,
            load.torque.z
        );
        checked += 1;
    }
    assert!(checked > 50, "slid only {checked} steps");
}

/// Radial bounces inside a drum and outside a rod give the spring-dashpot's restitution and
/// contact time (the wall has infinite mass: m_eff = m).
#[test]
fn a_radial_bounce_on_a_cylinder_matches_the_closed_form() {
    let (e, tc) = spring_dashpot(mass(), 2000.0, 0.044, true);
    let dt = tc / 1000.0;
    let dir = Vec3::new(0.6, 0.0, 0.8);
    let centre = Vec3::new(0.002, 0.0, -0.001);
    for (inside, x0, v0) in [
        (true, centre + (0.01 - R - 1e-6) * dir, 1.0 * dir),
        (false, centre + (0.004 + R + 1e-6) * dir, -1.0 * dir),
    ] {
        let wall = Wall {
            shape: Shape::Cylinder {
                axis: 1,
                centre,
                radius: if inside { 0.01 } else { 0.004 },
                inside,
            },
            material: 0,
            motion: Motion::default(),
        };
        let mut sim = simulation(
            sphere(x0, v0, Vec3::zeros()),
            hooke_law(0.5),
            vec![wall],
            Vec3::zeros(),
            verlet(),
            dt,
        );
        let (mut steps, mut touched) = (0u64, false);
        for _ in 0..100_000 {
            sim.step().unwrap();
            if sim.contacts.wall_contacts() > 0 {
                steps += 1;
                touched = true;
            } else if touched {
                break;
            }
        }
        let v = sim.particles.velocity[0];
        let restitution = -v.dot(&v0) / v0.norm_squared();
        let what = if inside {
            "inside a drum"
        } else {
            "outside a rod"
        };
        assert!(
            (restitution - e).abs() < 1e-3 * e,
            "{what}: e {restitution} vs {e}"
        );
        assert!(
            (steps as Real * dt - tc).abs() < 3e-3 * tc,
            "{what}: t_c {} vs {tc}",
            steps as Real * dt
        );
        // Radial in, radial out: no sideways velocity, no spin.
        assert!(
            (v - v.dot(&dir) * dir).norm() < 1e-12,
            "{what}: v {v:?} left the radial line"
        );
    }
}

/// Newton's third law over a sand fill falling into its box: at every step the particles'
/// total force is their weight minus the loads on the five walls (pair forces cancel).
#[test]
fn the_box_walls_carry_what_the_bed_does_not() {
    let mut scenario = gbpm::scenario::Scenario::default();
    scenario.particles.count = 300;
    let case = gbpm::case::Case::from_scenario(&scenario).unwrap();
    let mut sim = case.simulation(case.integrator, case.search).unwrap();
    let weight: Real = sim.particles.mass.iter().sum::<Real>() * sim.forces.gravity.norm();
    let mut floor_loaded = 0;
    for _ in 0..6000 {
        sim.step().unwrap();
        let p = &sim.particles;
        let total: Vec3 = p.force.iter().sum();
        let loads: Vec3 = sim.wall_loads.iter().map(|l| l.force).sum();
        let mass: Real = p.mass.iter().sum();
        let off = (total - (mass * sim.forces.gravity - loads)).norm();
        assert!(
            off < 1e-12 * weight,
            "step {}: off by {off:e} N of {weight:e}",
            sim.step
        );
        floor_loaded += usize::from(sim.wall_loads[0].force.z < 0.0);
    }
    assert!(
        floor_loaded > 100,
        "the bed must reach the floor ({floor_loaded} steps loaded)"
    );
}

/// A triangulated floor moves as the plane it triangulates: a sphere dropped on a square of
/// two triangles sliding and turning about a vertical axis follows the trajectory it has on
/// the moving plane, to round-off (the mesh is queried in its own frame).
#[test]
fn a_moving_mesh_floor_is_the_moving_plane() {
    use gbpm::mesh::TriMesh;
    let l = 0.02;
    let square = TriMesh::from_triangles(
        vec![
            Vec3::new(-l, -l, 0.0),
            Vec3::new(l, -l, 0.0),
            Vec3::new(l, l, 0.0),
            Vec3::new(-l, l, 0.0),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .unwrap();
    let motion = Motion {
        velocity: Vec3::new(0.3, -0.1, 0.0),
        angular_velocity: Vec3::new(0.0, 0.0, 40.0),
        pivot: Vec3::new(0.004, -0.002, 0.0),
    };
    let mut plane = Wall::plane(2, 0.0, 1.0, 0);
    plane.motion = motion;
    let mesh = Wall {
        shape: Shape::Mesh(std::sync::Arc::new(square)),
        material: 0,
        motion,
    };
    let dt = contact_time() / 500.0;
    let start = || {
        sphere(
            Vec3::new(0.003, 0.004, R + 1e-6),
            Vec3::new(0.2, 0.1, -0.3),
            Vec3::new(30.0, -10.0, 5.0),
        )
    };
    let mut on_plane = simulation(start(), hooke_law(0.5), vec![plane], G, verlet(), dt);
    let mut on_mesh = simulation(start(), hooke_law(0.5), vec![mesh], G, verlet(), dt);
    let mut touched = 0;
    for _ in 0..3000 {
        on_plane.step().unwrap();
        on_mesh.step().unwrap();
        touched += usize::from(on_mesh.contacts.wall_contacts() > 0);
        let (a, b) = (&on_plane.particles, &on_mesh.particles);
        let dx = (a.position[0] - b.position[0]).norm();
        let dv = (a.velocity[0] - b.velocity[0]).norm();
        assert!(
            dx < 1e-12 * R && dv < 1e-10,
            "step {}: off by {dx:e} m, {dv:e} m/s",
            on_mesh.step
        );
        let (la, lb) = (on_plane.wall_loads[0], on_mesh.wall_loads[0]);
        assert!(
            (la.force - lb.force).norm() <= 1e-9 * la.force.norm().max(1e-12),
            "step {}: loads {la:?} vs {lb:?}",
            on_mesh.step
        );
    }
    assert!(touched > 100, "touched {touched} steps");
}

/// Energy bookkeeping: an elastic, frictionless sphere hitting a plate that rises at u leaves
/// with the kinetic energy the plate's work gave it (the plate's force on it times the plate's
/// velocity, summed over the steps), and with the closed form v' = 2u - v.
#[test]
fn a_moving_plate_gives_the_sphere_the_work_it_does() {
    let mut law = hooke_law(0.0);
    if let gbpm::contact::NormalModel::Hooke(gbpm::contact::model::Hooke { gamma_n, .. }) =
        &mut law.normal
    {
        *gamma_n = 0.0;
    }
    let u = Vec3::new(0.0, 0.0, 0.3);
    let dt = contact_time() / 2000.0;
    let v0 = Vec3::new(0.0, 0.0, -0.5);
    let start = sphere(Vec3::new(0.0, 0.0, R + 1e-6), v0, Vec3::zeros());
    let mut sim = simulation(
        start,
        law,
        vec![moving_floor(u)],
        Vec3::zeros(),
        verlet(),
        dt,
    );
    let (mut work, mut touched) = (0.0, false);
    let mut last_force = Vec3::zeros();
    for _ in 0..100_000 {
        sim.step().unwrap();
        // Trapezoidal, as Verlet's kicks: the power at both ends of the step.
        let force = -sim.wall_loads[0].force;
        work += 0.5 * (last_force + force).dot(&u) * dt;
        last_force = force;
        let touching = sim.contacts.wall_contacts() > 0;
        if touched && !touching {
            break;
        }
        touched |= touching;
    }
    let v = sim.particles.velocity[0];
    let gained = 0.5 * mass() * (v.norm_squared() - v0.norm_squared());
    assert!(gained > 0.0, "the rising plate must speed the sphere up");
    let off = (gained - work).abs() / gained;
    assert!(
        off < 1e-6,
        "kinetic energy gained {gained:e} J, plate's work {work:e} J: off {off:e}"
    );
    let closed = 2.0 * u - v0;
    assert!(
        (v - closed).norm() < 1e-5 * closed.norm(),
        "v' = {v:?}, closed form {closed:?}"
    );
}
