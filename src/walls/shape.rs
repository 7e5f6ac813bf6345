//! The shapes of walls, in place: the sphere-wall narrow phase of each.

use crate::contact::Geometry;
use crate::mesh::TriMesh;
use crate::{Real, Vec3};
use std::sync::Arc;

/// A wall's surface, placed in space.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// The plane `x[axis] = position`, acting on spheres on its `inward` side (LIGGGHTS
    /// `xplane`/`yplane`/`zplane`; YADE `utils.wall`).
    AxisPlane {
        /// 0, 1 or 2 for x, y, z.
        axis: usize,
        /// Plane coordinate, m.
        position: Real,
        /// +1 if the spheres lie at larger coordinates than the plane, -1 otherwise.
        inward: Real,
    },
    /// The plane through `point` with unit `normal`, acting on spheres on the normal's side
    /// (LIGGGHTS `general_plane`-like; a rotated [`Shape::AxisPlane`] becomes one).
    Plane {
        /// A point of the plane, m.
        point: Vec3,
        /// Unit normal pointing to the spheres.
        normal: Vec3,
    },
    /// The infinite cylinder of `radius` about the line through `centre` along `axis`, acting on
    /// spheres inside it (a drum, a silo) or outside it (a rod) (LIGGGHTS `xcylinder`/
    /// `ycylinder`/`zcylinder`).
    Cylinder {
        /// 0, 1 or 2 for x, y, z.
        axis: usize,
        /// A point of the axis, m (its `axis` component is not used).
        centre: Vec3,
        /// m.
        radius: Real,
        /// Spheres inside (true) or outside (false).
        inside: bool,
    },
    /// A triangle mesh, double-sided, in its own frame (the world's at time 0; a moving mesh
    /// is queried in it, see [`crate::walls::Placed`]) (LIGGGHTS `fix mesh/surface`; YADE
    /// facets from `ymport.stl`). One contact per touch: see [`TriMesh::contacts`].
    Mesh(Arc<TriMesh>),
}

/// A sphere touching a wall: the contact's geometry (normal from the wall to the sphere, lever
/// arm r - delta/2 as LIGGGHTS's `surface_model_default.h`) and the point of the wall's surface
/// nearest to the centre, where the wall's velocity is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Normal, overlap, lever arms.
    pub geometry: Geometry,
    /// Point of the wall's surface nearest to the sphere's centre, m.
    pub point: Vec3,
}

impl Shape {
    /// Signed distance from the surface to `x`, positive on the spheres' side.
    #[inline]
    pub fn distance(&self, x: &Vec3) -> Real {
        match *self {
            Shape::AxisPlane {
                axis,
                position,
                inward,
            } => inward * (x[axis] - position),
            Shape::Plane { point, normal } => normal.dot(&(x - point)),
            Shape::Cylinder {
                axis,
                centre,
                radius,
                inside,
            } => {
                let r = radial(axis, x, &centre).norm();
                if inside { radius - r } else { r - radius }
            }
            Shape::Mesh(ref mesh) => mesh.nearest(x).map_or(Real::INFINITY, |(_, d, _)| d),
        }
    }

    /// Sphere-wall narrow phase: `Some` when the sphere's surface crosses the wall (distance
    /// strictly below the radius, also when the centre lies behind the wall). For a mesh,
    /// the deepest of its contacts (the force pass takes them all).
    #[inline]
    pub fn touch(&self, x: &Vec3, radius: Real) -> Option<Touch> {
        if let Shape::Mesh(mesh) = self {
            let mut contacts = Vec::new();
            mesh.contacts(x, radius, &mut contacts);
            let deepest = contacts
                .iter()
                .max_by(|a, b| a.overlap.total_cmp(&b.overlap))?;
            return Some(mesh_touch(deepest, radius));
        }
        let d = self.distance(x);
        if d >= radius {
            return None;
        }
        let normal = self.normal_at(x);
        let overlap = radius - d;
        Some(Touch {
            geometry: Geometry {
                normal,
                overlap,
                lever_i: radius - 0.5 * overlap,
                lever_j: 0.0,
            },
            point: x - d * normal,
        })
    }

    /// The unit normal pointing to the spheres' side at the point of the surface nearest to
    /// `x`. On a cylinder's axis, where every radial direction is nearest, the first axis
    /// after `axis` is taken.
    pub fn normal_at(&self, x: &Vec3) -> Vec3 {
        match *self {
            Shape::AxisPlane { axis, inward, .. } => {
                let mut n = Vec3::zeros();
                n[axis] = inward;
                n
            }
            Shape::Plane { normal, .. } => normal,
            Shape::Cylinder {
                axis,
                centre,
                inside,
                ..
            } => {
                let d = radial(axis, x, &centre);
                let r = d.norm();
                let outward = if r > 0.0 {
                    d / r
                } else {
                    let mut e = Vec3::zeros();
                    e[(axis + 1) % 3] = 1.0;
                    e
                };
                if inside { -outward } else { outward }
            }
            Shape::Mesh(ref mesh) => (mesh.nearest(x)).map_or(Vec3::zeros(), |(p, d, t)| {
                if d > 0.0 { (x - p) / d } else { mesh.normal(t) }
            }),
        }
    }

    /// The shape moved rigidly: rotated by `rotation` about `pivot`, then shifted by
    /// `shift`. A rotated axis-aligned plane becomes a [`Shape::Plane`]; a cylinder may only
    /// turn about its own axis, which leaves it in place (the loader refuses other turns).
    pub fn moved(
        &self,
        rotation: Option<&nalgebra::Rotation3<Real>>,
        pivot: &Vec3,
        shift: &Vec3,
    ) -> Shape {
        let turn = |p: Vec3| rotation.map_or(p, |r| pivot + r * (p - pivot));
        match *self {
            Shape::AxisPlane {
                axis,
                position,
                inward,
            } => match rotation {
                None => Shape::AxisPlane {
                    axis,
                    position: position + shift[axis],
                    inward,
                },
                Some(r) => {
                    let (mut point, mut normal) = (Vec3::zeros(), Vec3::zeros());
                    (point[axis], normal[axis]) = (position, inward);
                    Shape::Plane {
                        point: turn(point) + shift,
                        normal: r * normal,
                    }
                }
            },
            Shape::Plane { point, normal } => Shape::Plane {
                point: turn(point) + shift,
                normal: rotation.map_or(normal, |r| r * normal),
            },
            Shape::Cylinder {
                axis,
                centre,
                radius,
                inside,
            } => Shape::Cylinder {
                axis,
                centre: centre + shift,
                radius,
                inside,
            },
            // Queried in its own frame: see `Placed`.
            Shape::Mesh(ref mesh) => Shape::Mesh(mesh.clone()),
        }
    }

    /// LIGGGHTS's primitive and its arguments (`zplane 0.0`, `zcylinder R cx cy`); `None` for a
    /// plane of any other orientation (written as a mesh).
    pub fn liggghts_primitive(&self) -> Option<String> {
        match *self {
            Shape::AxisPlane { axis, position, .. } => Some(format!(
                "{} {position:.17e}",
                ["xplane", "yplane", "zplane"][axis]
            )),
            Shape::Plane { .. } => None,
            Shape::Cylinder {
                axis,
                centre,
                radius,
                ..
            } => {
                // LIGGGHTS's centre coordinates are the two axes after `axis`, cyclically.
                let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                Some(format!(
                    "{}cylinder {radius:.17e} {:.17e} {:.17e}",
                    ["x", "y", "z"][axis],
                    centre[a],
                    centre[b]
                ))
            }
            Shape::Mesh(_) => None,
        }
    }

    /// A short description for messages (`the z plane at 0`, `the z cylinder of radius 0.05`).
    pub fn describe(&self) -> String {
        let name = |axis: usize| ["x", "y", "z"][axis];
        match *self {
            Shape::AxisPlane { axis, position, .. } => {
                format!("the {} plane at {position}", name(axis))
            }
            Shape::Plane { point, normal } => format!(
                "the plane through {:?} of normal {:?}",
                point.as_slice(),
                normal.as_slice()
            ),
            Shape::Cylinder {
                axis,
                radius,
                inside,
                ..
            } => format!(
                "the {} cylinder of radius {radius} ({})",
                name(axis),
                if inside { "inside" } else { "outside" }
            ),
            Shape::Mesh(ref mesh) => format!("the mesh of {} triangles", mesh.triangles().len()),
        }
    }
}

/// A mesh contact as a touch: the geometry of a sphere on the touched point (LIGGGHTS's lever
/// r - delta/2, as for the other walls).
#[inline]
pub(crate) fn mesh_touch(c: &crate::mesh::MeshContact, radius: Real) -> Touch {
    Touch {
        geometry: Geometry {
            normal: c.normal,
            overlap: c.overlap,
            lever_i: radius - 0.5 * c.overlap,
            lever_j: 0.0,
        },
        point: c.point,
    }
}

/// The part of `x - centre` across `axis`.
#[inline]
fn radial(axis: usize, x: &Vec3, centre: &Vec3) -> Vec3 {
    let mut d = x - centre;
    d[axis] = 0.0;
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_inside_a_cylinder_touches_it_radially() {
        let drum = Shape::Cylinder {
            axis: 2,
            centre: Vec3::new(1.0, 2.0, 0.0),
            radius: 0.5,
            inside: true,
        };
        let x = Vec3::new(1.0 + 0.3 * 0.6, 2.0 + 0.3 * 0.8, 7.0);
        assert!(drum.touch(&x, 0.19).is_none());
        let t = drum.touch(&x, 0.25).expect("touching");
        assert!((t.geometry.overlap - 0.05).abs() < 1e-12);
        assert!((t.geometry.normal - Vec3::new(-0.6, -0.8, 0.0)).norm() < 1e-15);
        assert!((t.point - Vec3::new(1.3, 2.4, 7.0)).norm() < 1e-12);
        let rod = Shape::Cylinder {
            axis: 2,
            centre: Vec3::new(1.0, 2.0, 0.0),
            radius: 0.5,
            inside: false,
        };
        let t = rod.touch(&Vec3::new(1.0, 2.6, 0.0), 0.2).expect("touching");
        assert!((t.geometry.overlap - 0.1).abs() < 1e-12);
        assert_eq!(t.geometry.normal, Vec3::new(0.0, 1.0, 0.0));
    }

    #[test]
    fn a_turned_axis_plane_is_the_same_plane_turned() {
        let floor = Shape::AxisPlane {
            axis: 2,
            position: 1.0,
            inward: 1.0,
        };
        let quarter =
            nalgebra::Rotation3::from_scaled_axis(Vec3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
        // A quarter turn about x through the origin: z = 1 (normal +z) becomes y = -1 (normal -y).
        let wall = floor.moved(Some(&quarter), &Vec3::zeros(), &Vec3::zeros());
        let x = Vec3::new(0.3, -1.5, 0.2);
        assert!((wall.distance(&x) - 0.5).abs() < 1e-12);
        assert!((wall.normal_at(&x) - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
        let shifted = floor.moved(None, &Vec3::zeros(), &Vec3::new(5.0, 5.0, 0.25));
        assert_eq!(shifted.distance(&Vec3::new(0.0, 0.0, 2.0)), 0.75);
    }
}
