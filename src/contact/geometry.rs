//! Contact geometry: overlap, normal and lever arms, the exact narrow phase.

use crate::{Real, Vec3};

/// Where and how deep two surfaces touch.
///
/// Conventions are LIGGGHTS's (`surface_model_default.h`): `normal` points from body j (or the
/// wall) to body i, so the force on i is `+Fn * normal`; the lever arms are measured from each
/// centre to the contact point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Unit normal from j to i.
    pub normal: Vec3,
    /// Overlap depth delta_n > 0, m.
    pub overlap: Real,
    /// Lever arm of i, m: distance from centre i to the contact point.
    pub lever_i: Real,
    /// Lever arm of j, m (0 for a wall).
    pub lever_j: Real,
}

/// Sphere-sphere narrow phase: `Some` when the spheres overlap (distance strictly below the sum
/// of radii, LIGGGHTS's `rsq < radsum*radsum`).
#[inline]
pub fn sphere_sphere(xi: &Vec3, ri: Real, xj: &Vec3, rj: Real) -> Option<Geometry> {
    let delta = xi - xj;
    let rsq = delta.norm_squared();
    let radsum = ri + rj;
    if rsq >= radsum * radsum {
        return None;
    }
    Some(overlapping(&delta, rsq, ri, rj))
}

/// The geometry of two spheres already known to overlap: `delta` = x_i - x_j, `rsq` its
/// squared length, below (r_i + r_j)^2.
#[inline]
pub fn overlapping(delta: &Vec3, rsq: Real, ri: Real, rj: Real) -> Geometry {
    let r = rsq.sqrt();
    let overlap = ri + rj - r;
    Geometry {
        normal: delta / r,
        overlap,
        // The contact point sits in the middle of the overlap lens, as in LIGGGHTS.
        lever_i: ri - 0.5 * overlap,
        lever_j: rj - 0.5 * overlap,
    }
}
