//! Walls: axis-aligned planes that push spheres back into the domain, with the contact law of
//! the particles (LIGGGHTS `fix wall/gran ... primitive type 1 xplane|yplane|zplane`).

use crate::contact::Geometry;
use crate::contact::table::Material;
use crate::{Real, Vec3};

/// An axis-aligned plane `x[axis] = position`, acting on spheres on its `inward` side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// 0, 1 or 2 for x, y, z.
    pub axis: usize,
    /// Plane coordinate, m.
    pub position: Real,
    /// +1 if the domain lies at larger coordinates than the plane, -1 otherwise.
    pub inward: Real,
    /// Material index into the force field's [`crate::contact::LawTable`].
    pub material: Material,
}

impl Wall {
    /// The unit normal pointing into the domain.
    pub fn normal(&self) -> Vec3 {
        let mut n = Vec3::zeros();
        n[self.axis] = self.inward;
        n
    }

    /// Signed distance from the plane to `x`, positive inside.
    #[inline]
    pub fn distance(&self, x: &Vec3) -> Real {
        self.inward * (x[self.axis] - self.position)
    }

    /// Sphere-plane narrow phase: `Some` when the sphere's surface crosses the plane
    /// (distance strictly below the radius).
    #[inline]
    pub fn contact(&self, x: &Vec3, radius: Real) -> Option<Geometry> {
        let d = self.distance(x);
        if d >= radius {
            return None;
        }
        let overlap = radius - d;
        // LIGGGHTS's lever arm for walls is also radius - overlap/2 (`surface_model_default.h`).
        Some(Geometry {
            normal: self.normal(),
            overlap,
            lever_i: radius - 0.5 * overlap,
            lever_j: 0.0,
        })
    }

    /// LIGGGHTS's name of the plane, for decks.
    pub fn liggghts_primitive(&self) -> &'static str {
        ["xplane", "yplane", "zplane"][self.axis]
    }
}

/// The sand-fill box: the floor z = 0 and the four side walls x = 0, W and y = 0, W.
/// The top is open; the side planes are unbounded, so they also confine the falling column.
pub fn open_box(width: Real) -> Vec<Wall> {
    vec![
        Wall {
            axis: 2,
            position: 0.0,
            inward: 1.0,
            material: 0,
        },
        Wall {
            axis: 0,
            position: 0.0,
            inward: 1.0,
            material: 0,
        },
        Wall {
            axis: 0,
            position: width,
            inward: -1.0,
            material: 0,
        },
        Wall {
            axis: 1,
            position: 0.0,
            inward: 1.0,
            material: 0,
        },
        Wall {
            axis: 1,
            position: width,
            inward: -1.0,
            material: 0,
        },
    ]
}
