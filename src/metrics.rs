//! Statistics of a granular state: the quantities compared across codes, where exact
//! trajectories stop being meaningful (SPEC section 5).

use crate::particles::Particles;
use crate::{Real, Vec3};

/// Bed height, m: twice the mean centre height. For a bed of uniform density resting on the
/// floor this is the height of its free surface, and unlike the highest grain it does not
/// follow one bouncing particle.
pub fn bed_height(p: &Particles) -> Real {
    if p.is_empty() {
        return 0.0;
    }
    2.0 * p.position.iter().map(|x| x.z).sum::<Real>() / p.len() as Real
}

/// The core region of a bed in a box of width `width`: two diameters (of the largest sphere)
/// away from the side walls and the floor, where wall ordering biases the packing, and one
/// diameter below the free surface. `None` when the bed is too small for a core at least two
/// diameters wide and high, or empty.
pub fn core_region(p: &Particles, width: Real) -> Option<(Vec3, Vec3)> {
    if p.is_empty() {
        return None;
    }
    let d = 2.0 * p.max_radius();
    let (lo, hi) = (
        Vec3::new(2.0 * d, 2.0 * d, 2.0 * d),
        Vec3::new(width - 2.0 * d, width - 2.0 * d, bed_height(p) - d),
    );
    (hi.x - lo.x >= 2.0 * d && hi.z - lo.z >= 2.0 * d).then_some((lo, hi))
}

/// Sample points per diameter when a sphere is cut by the core region's faces.
const SAMPLES_PER_DIAMETER: usize = 24;

/// Packing fraction in the core region: the volume of the spheres inside it over its volume.
/// A sphere cut by a face counts with the fraction of it inside (from a lattice of sample points
/// across the sphere, accurate to ~1e-3 of that sphere), so the estimate has no boundary noise:
/// counting whole spheres by their centres, the simpler estimator, fluctuates by ~1 % at 4060
/// particles from the grains straddling the faces alone. 0 when there is no core.
pub fn packing_fraction(p: &Particles, width: Real) -> Real {
    let Some((lo, hi)) = core_region(p, width) else {
        return 0.0;
    };
    let m = SAMPLES_PER_DIAMETER;
    let offsets: Vec<Real> = (0..m)
        .map(|k| (k as Real + 0.5) / m as Real * 2.0 - 1.0)
        .collect();
    let solid: Real = (0..p.len())
        .map(|i| {
            let (c, r) = (p.position[i], p.radius[i]);
            let volume = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
            if (0..3).any(|a| c[a] + r <= lo[a] || c[a] - r >= hi[a]) {
                return 0.0;
            }
            if (0..3).all(|a| c[a] - r >= lo[a] && c[a] + r <= hi[a]) {
                return volume;
            }
            let (mut in_sphere, mut in_both) = (0u32, 0u32);
            for &u in &offsets {
                for &v in &offsets {
                    for &w in &offsets {
                        if u * u + v * v + w * w < 1.0 {
                            in_sphere += 1;
                            let x = c + r * Vec3::new(u, v, w);
                            in_both += u32::from((0..3).all(|a| x[a] >= lo[a] && x[a] < hi[a]));
                        }
                    }
                }
            }
            volume * in_both as Real / in_sphere as Real
        })
        .sum();
    let d = hi - lo;
    solid / (d.x * d.y * d.z)
}

/// Mean coordination number: 2 (particle-particle contacts) / N.
pub fn mean_coordination(contacts: usize, particles: usize) -> Real {
    if particles == 0 {
        0.0
    } else {
        2.0 * contacts as Real / particles as Real
    }
}

/// Resident set size and its peak (VmRSS, VmHWM), bytes; zeros where /proc is not available.
pub fn rss_bytes() -> (u64, u64) {
    let Ok(status) = std::fs::read_to_string("/proc/self/status") else {
        return (0, 0);
    };
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|rest| rest.split_whitespace().next()?.parse::<u64>().ok())
            .map_or(0, |kib| kib * 1024)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No spheres (a run whose replay failed holds none): no core, a packing of 0, never
    /// 0/0, which a summary would write as null and then fail to read.
    #[test]
    fn no_spheres_have_no_core_and_no_packing() {
        let p = Particles::new();
        assert_eq!(core_region(&p, 0.01), None);
        assert_eq!(packing_fraction(&p, 0.01), 0.0);
    }
}
