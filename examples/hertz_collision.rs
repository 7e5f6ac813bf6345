//! Two spheres collide head-on under the Hertz law (LIGGGHTS's `hertz` with Young's modulus,
//! Poisson ratio and restitution): prints the contact duration, the largest overlap and the
//! restitution measured from the velocities before and after.
//!
//! `cargo run --example hertz_collision`

use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::forces::ForceField;
use gbpm::integrate::{CorrectorSet, IntegratorKind};
use gbpm::neighbour::BruteForce;
use gbpm::particles::Particles;
use gbpm::simulation::{Domain, Simulation};
use gbpm::{Real, Vec3};

fn main() -> gbpm::Result<()> {
    let (radius, density, speed) = (1e-3, 2500.0, 0.5);
    let mut spheres = Particles::new();
    for side in [-1.0, 1.0] {
        spheres.push(
            radius,
            density,
            Vec3::new(side * 1.01 * radius, 0.0, 0.0),
            Vec3::new(-side * speed, 0.0, 0.0),
            Vec3::zeros(),
        );
    }
    // E = 5 MPa, Poisson ratio 0.45, restitution 0.9.
    let law = ContactLaw {
        normal: NormalModel::from(gbpm::contact::model::Hertz::new(5e6, 0.45, 0.9)),
        friction: 0.5,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let forces = ForceField {
        laws: law.into(),
        walls: Vec::new(),
        gravity: Vec3::zeros(),
    };
    let domain = Domain::new(Vec3::repeat(-0.01), Vec3::repeat(0.01));
    let search = Box::new(BruteForce::new(2.0 * radius));
    let integrator = IntegratorKind::Gear5.build(CorrectorSet::VelocityDependent);
    let mut sim = Simulation::new(spheres, forces, integrator, search, domain, 1e-7)?;

    let approach = |s: &Simulation| s.particles.velocity[0].x - s.particles.velocity[1].x;
    let before = approach(&sim);
    let (mut touching_s, mut max_overlap): (Real, Real) = (0.0, 0.0);
    sim.run(20_000, |s| {
        let gap = (s.particles.position[1] - s.particles.position[0]).norm() - 2.0 * radius;
        if gap < 0.0 {
            touching_s += s.dt();
            max_overlap = max_overlap.max(-gap);
        }
    })?;
    println!("contact duration {:.4e} s", touching_s);
    println!("largest overlap  {:.4e} m", max_overlap);
    println!(
        "restitution      {:.5} (the law's coefficient: 0.9)",
        -approach(&sim) / before
    );
    Ok(())
}
