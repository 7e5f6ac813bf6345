//! The bed statistics used by the cross-code comparisons measure what they claim on beds whose
//! answer is known: a simple cubic packing has packing fraction pi/6 and coordination 6, and
//! its bed height is its top face. Tolerance 2e-3 on the packing fraction: spheres inside the
//! core count exactly, those cut by its faces through a 24^3 sample lattice (about 1e-3 of
//! each such sphere); the regular packing adds no statistical noise.

use gbpm::Vec3;
use gbpm::metrics::{bed_height, core_region, mean_coordination, packing_fraction};
use gbpm::particles::Particles;

fn cubic_bed(columns: usize, layers: usize, r: f64) -> Particles {
    let mut p = Particles::new();
    for k in 0..layers {
        for j in 0..columns {
            for i in 0..columns {
                let x = Vec3::new(
                    (2 * i + 1) as f64 * r,
                    (2 * j + 1) as f64 * r,
                    (2 * k + 1) as f64 * r,
                );
                p.push(r, 2500.0, x, Vec3::zeros(), Vec3::zeros());
            }
        }
    }
    p
}

#[test]
fn simple_cubic_packing_is_pi_over_six() {
    let r = 1e-3;
    let (columns, layers) = (14, 12);
    let p = cubic_bed(columns, layers, r);
    let width = 2.0 * r * columns as f64;
    assert!((bed_height(&p) - 2.0 * r * layers as f64).abs() < 1e-12);
    let phi = packing_fraction(&p, width);
    assert!(
        (phi - std::f64::consts::PI / 6.0).abs() < 2e-3,
        "phi = {phi}"
    );
    // Shifting the lattice by a fraction of a sphere moves spheres across the region's faces;
    // the estimate must not care (centre counting would jump by whole spheres).
    let mut shifted = p.clone();
    shifted
        .position
        .iter_mut()
        .for_each(|x| *x += Vec3::new(0.37 * r, 0.61 * r, 0.0));
    let phi_shifted = packing_fraction(&shifted, width + 2.0 * r);
    assert!(
        (phi_shifted - std::f64::consts::PI / 6.0).abs() < 2e-3,
        "shifted phi = {phi_shifted}"
    );
}

#[test]
fn too_small_a_bed_has_no_core() {
    let p = cubic_bed(3, 2, 1e-3);
    assert!(core_region(&p, 6e-3).is_none());
    assert_eq!(packing_fraction(&p, 6e-3), 0.0);
}

#[test]
fn coordination_counts_each_contact_for_both_particles() {
    assert_eq!(mean_coordination(6, 4), 3.0);
    assert_eq!(mean_coordination(0, 0), 0.0);
}
