//! Walls: rigid surfaces that push spheres away with the particles' contact law (LIGGGHTS
//! `fix wall/gran`), still or moving, and the loads the spheres put on them.

mod shape;

pub use shape::{Shape, Touch};

use crate::mesh::MeshContact;
use crate::particles::Material;
use crate::{Real, Vec3};
use nalgebra::Rotation3;

/// The contact history keeps up to this many touches of one sphere with one wall (a mesh
/// touched at a concave corner); a sphere's contacts with wall w are keyed w * this + slot,
/// the slot being the touch's rank in the mesh's contact order. Further touches are dropped.
pub const SLOTS_PER_WALL: u32 = 8;

/// A wall: its shape at time 0, its material and its prescribed rigid motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// The surface at time 0.
    pub shape: Shape,
    /// Material index into the force field's [`crate::contact::LawTable`].
    pub material: Material,
    /// How the wall moves (still by default).
    pub motion: Motion,
}

/// A rigid motion at constant velocities (LIGGGHTS `fix move/mesh linear` and `rotate`; YADE
/// `TranslationEngine` and `RotationEngine`): at time t the wall is its time-0 shape turned by
/// `angular_velocity * t` about the line through `pivot` along `angular_velocity`, then shifted
/// by `velocity * t`. The placement is computed from t, never accumulated step by step, so a
/// restart at step n places the wall where a straight run does.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Velocity of translation, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s (its direction is the axis of rotation).
    pub angular_velocity: Vec3,
    /// A point of the axis of rotation at time 0, m.
    pub pivot: Vec3,
}

impl Motion {
    /// True when the wall does not move.
    pub fn is_still(&self) -> bool {
        self.velocity == Vec3::zeros() && self.angular_velocity == Vec3::zeros()
    }
}

/// A wall where it is at one time, and the velocity of its points.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// The surface at that time (a moving mesh: at time 0, with `frame` placing it).
    pub shape: Shape,
    /// Where a moving mesh is: its own frame's rotation (about the time-0 pivot) and shift.
    pub frame: Option<(Rotation3<Real>, Vec3)>,
    /// Velocity of translation, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vec3,
    /// Where the axis of rotation passes at that time, m (the point the wall's torque is about).
    pub pivot: Vec3,
}

impl Placed {
    /// Every touch of a sphere at `x` with the wall, appended to `out` in the wall's order (one
    /// at most but for a mesh); `scratch` is working space.
    pub fn touches(
        &self,
        x: &Vec3,
        radius: Real,
        scratch: &mut Vec<MeshContact>,
        out: &mut Vec<Touch>,
    ) {
        let Shape::Mesh(mesh) = &self.shape else {
            out.extend(self.shape.touch(x, radius));
            return;
        };
        scratch.clear();
        // The sphere in the mesh's frame, its touches back in the world's.
        mesh.contacts(&self.in_mesh_frame(x), radius, scratch);
        out.extend(scratch.iter().map(|c| {
            let mut t = shape::mesh_touch(c, radius);
            if let Some((rotation, shift)) = &self.frame {
                t.geometry.normal = rotation * c.normal;
                t.point = self.pivot + rotation * (c.point - (self.pivot - shift));
            }
            t
        }));
    }

    /// True when a sphere at `x` may touch the wall: exact for planes and cylinders (a NaN
    /// centre counts as touching), the mesh's box grown by `radius` for a mesh.
    #[inline]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // !(d >= r): NaN counts as near.
    pub fn may_touch(&self, x: &Vec3, radius: Real) -> bool {
        match &self.shape {
            Shape::Mesh(mesh) => {
                let local = self.in_mesh_frame(x);
                let (lo, hi) = mesh.bounds();
                // The mesh's own test of a sphere's box, in its arithmetic (`x + r` against
                // the box's low corner), so that no sphere it would touch is left unmarked.
                (0..3).all(|k| local[k] + radius >= lo[k] && local[k] - radius <= hi[k])
            }
            shape => !(shape.distance(x) >= radius),
        }
    }

    /// `x` in a mesh's own frame (the world's at time 0).
    #[inline]
    fn in_mesh_frame(&self, x: &Vec3) -> Vec3 {
        match &self.frame {
            None => *x,
            Some((rotation, shift)) => {
                let pivot = self.pivot - shift;
                pivot + rotation.inverse_transform_vector(&(x - self.pivot))
            }
        }
    }

    /// Velocity of the wall's point `x`, m/s.
    #[inline]
    pub fn velocity_at(&self, x: &Vec3) -> Vec3 {
        if self.angular_velocity == Vec3::zeros() {
            self.velocity
        } else {
            self.velocity + self.angular_velocity.cross(&(x - self.pivot))
        }
    }
}

impl Wall {
    /// A still axis-aligned plane `x[axis] = position`, acting on its `inward` side.
    pub fn plane(axis: usize, position: Real, inward: Real, material: Material) -> Wall {
        Wall {
            shape: Shape::AxisPlane {
                axis,
                position,
                inward,
            },
            material,
            motion: Motion::default(),
        }
    }

    /// The wall at time `t`.
    pub fn at(&self, t: Real) -> Placed {
        let m = &self.motion;
        if m.is_still() {
            return Placed {
                shape: self.shape.clone(),
                frame: None,
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
                pivot: m.pivot,
            };
        }
        let shift = m.velocity * t;
        let turn = m.angular_velocity * t;
        let rotation =
            (m.angular_velocity != Vec3::zeros()).then(|| Rotation3::from_scaled_axis(turn));
        let frame = match self.shape {
            Shape::Mesh(_) => Some((rotation.unwrap_or_else(Rotation3::identity), shift)),
            _ => None,
        };
        Placed {
            shape: self.shape.moved(rotation.as_ref(), &m.pivot, &shift),
            frame,
            velocity: m.velocity,
            angular_velocity: m.angular_velocity,
            pivot: m.pivot + shift,
        }
    }

    /// The unit normal into the domain of an axis-aligned plane; `None` for other shapes.
    pub fn plane_normal(&self) -> Option<Vec3> {
        match self.shape {
            Shape::AxisPlane { .. } => Some(self.shape.normal_at(&Vec3::zeros())),
            _ => None,
        }
    }

    /// True when the wall cuts across axis `k` (a plane not parallel to it, a cylinder along
    /// another axis), which a periodic axis cannot have: its particles come back through the
    /// opposite face. A mesh is not imaged across periodic faces; a floor spanning the box
    /// along the axis is as it should be.
    pub fn blocks_axis(&self, k: usize) -> bool {
        match &self.shape {
            Shape::AxisPlane { axis, .. } => *axis == k,
            Shape::Plane { normal, .. } => normal[k] != 0.0,
            Shape::Cylinder { axis, .. } => *axis != k,
            Shape::Mesh(_) => false,
        }
    }

    /// Signed distance from the wall at time 0 to `x`, positive on the spheres' side.
    pub fn distance(&self, x: &Vec3) -> Real {
        self.shape.distance(x)
    }

    /// A short description for messages.
    pub fn describe(&self) -> String {
        let moving = if self.motion.is_still() {
            ""
        } else {
            "moving "
        };
        format!("{moving}{}", self.shape.describe())
    }
}

/// The force and torque the spheres exert on one wall, summed over its contacts: the
/// reactions of the contact forces, the torque taken about the wall's pivot with each force
/// applied at its contact point on the wall (a drum's driving torque, a plate's load).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WallLoad {
    /// N.
    pub force: Vec3,
    /// N m.
    pub torque: Vec3,
}

/// The index of the first wall that turns (a drum, a turntable): the wall whose driving torque
/// the runs and the decks report.
pub fn first_turning(walls: &[Wall]) -> Option<usize> {
    walls
        .iter()
        .position(|w| w.motion.angular_velocity != Vec3::zeros())
}

/// The sand-fill box: the floor z = 0 and the four side walls x = 0, W and y = 0, W.
/// The top is open; the side planes are unbounded, so they also confine the falling column.
pub fn open_box(width: Real) -> Vec<Wall> {
    vec![
        Wall::plane(2, 0.0, 1.0, 0),
        Wall::plane(0, 0.0, 1.0, 0),
        Wall::plane(0, width, -1.0, 0),
        Wall::plane(1, 0.0, 1.0, 0),
        Wall::plane(1, width, -1.0, 0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turning_wall_moves_its_points_at_omega_cross_r() {
        let mut wall = Wall::plane(2, 0.0, 1.0, 0);
        wall.motion = Motion {
            velocity: Vec3::new(0.0, 0.0, 0.5),
            angular_velocity: Vec3::new(0.0, 2.0, 0.0),
            pivot: Vec3::new(1.0, 0.0, 0.0),
        };
        let t = 0.1;
        let placed = wall.at(t);
        assert_eq!(placed.pivot, Vec3::new(1.0, 0.0, 0.05));
        // The floor's point under the pivot moves with the translation only.
        assert_eq!(placed.velocity_at(&placed.pivot), Vec3::new(0.0, 0.0, 0.5));
        // A point 1 m along +x from the pivot: omega x r = (0, 2, 0) x (1, 0, 0) = (0, 0, -2).
        let x = placed.pivot + Vec3::new(1.0, 0.0, 0.0);
        assert!((placed.velocity_at(&x) - Vec3::new(0.0, 0.0, -1.5)).norm() < 1e-15);
        // The pivot's point stays on the plane, which has turned by 0.2 rad about y.
        assert!(placed.shape.distance(&placed.pivot).abs() < 1e-15);
        let n = placed.shape.normal_at(&x);
        assert!((n - Vec3::new(0.2f64.sin(), 0.0, 0.2f64.cos())).norm() < 1e-15);
    }
}
