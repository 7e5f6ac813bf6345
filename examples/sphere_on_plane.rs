//! A sphere dropped on a plane: a 1 mm grain of sand falls 2 mm under gravity onto the floor
//! z = 0, bounces a few times and comes to rest. Prints the height of each bounce's apex and
//! the overlap at rest against the static one, m g / kn.
//!
//! `cargo run --example sphere_on_plane` (builds without the `cli` feature too).

use gbpm::contact::{ContactLaw, NormalModel};
use gbpm::forces::ForceField;
use gbpm::integrate::{CorrectorSet, IntegratorKind};
use gbpm::neighbour::BruteForce;
use gbpm::particles::Particles;
use gbpm::simulation::{Domain, Simulation};
use gbpm::walls::Wall;
use gbpm::{Real, Vec3};

fn main() -> gbpm::Result<()> {
    let (radius, density, drop) = (1e-3, 2500.0, 3e-3);
    let mut spheres = Particles::new();
    spheres.push(
        radius,
        density,
        Vec3::new(0.0, 0.0, drop),
        Vec3::zeros(),
        Vec3::zeros(),
    );
    // The sand fill's linear spring-dashpot: kn in N/m, gamma_n in kg/s.
    let kn = 2000.0;
    let law = ContactLaw {
        normal: NormalModel::Hooke(gbpm::contact::model::Hooke {
            kn,
            kt: 500.0,
            gamma_n: 0.044,
            gamma_t: 0.0,
        }),
        friction: 0.5,
        limit_force: true,
        tangential_damping: false,
        conventions: gbpm::contact::Conventions::Liggghts,
    };
    let g = 9.81;
    let forces = ForceField {
        laws: law.into(),
        // The plane z = 0, acting upwards (+z), of material 0.
        walls: vec![Wall::plane(2, 0.0, 1.0, 0)],
        gravity: Vec3::new(0.0, 0.0, -g),
    };
    let domain = Domain::new(Vec3::repeat(-0.01), Vec3::repeat(0.01));
    let search = Box::new(BruteForce::new(2.0 * radius));
    let integrator = IntegratorKind::Verlet.build(CorrectorSet::default());
    let dt = 5e-6;
    let mut sim = Simulation::new(spheres, forces, integrator, search, domain, dt)?;

    let mut last_vz: Real = 0.0;
    let mut apexes = Vec::new();
    sim.run(40_000, |s| {
        let (z, vz) = (s.particles.position[0].z, s.particles.velocity[0].z);
        if last_vz > 0.0 && vz <= 0.0 {
            apexes.push((s.time, z));
        }
        last_vz = vz;
    })?;
    for (t, z) in apexes.iter().take(5) {
        println!("apex at t = {t:.4} s: z = {:.4} mm", z * 1e3);
    }
    let m = sim.particles.mass[0];
    let overlap = radius - sim.particles.position[0].z;
    println!(
        "at rest after {:.2} s: overlap {:.4e} m (m g / kn = {:.4e} m)",
        sim.time,
        overlap,
        m * g / kn
    );
    Ok(())
}
