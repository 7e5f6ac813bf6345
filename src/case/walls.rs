//! A case's `[[wall]]` tables checked and turned into walls: each shape takes its own fields
//! and refuses the others' (naming them), and a motion must keep the shape what it is.

use super::file::{Side, WallFile, WallShape};
use super::validate;
use crate::mesh::TriMesh;
use crate::walls::{Motion, Shape, Wall};
use crate::{Error, Real, Result, Vec3};
use std::path::Path;
use std::sync::Arc;

/// `err(field, reason)`: an error naming the field (and its line).
pub(super) type FieldError<'a> = &'a dyn Fn(&str, String) -> Error;

/// The walls of `walls`, in order; `material(field, name)` is the material's index.
/// Meshes are read from files relative to `dir` and binned in cells of `cell` (the largest
/// sphere diameter).
pub(super) fn resolve(
    walls: &[WallFile],
    err: FieldError,
    material: &dyn Fn(&str, &str) -> Result<usize>,
    dir: &Path,
    cell: Real,
) -> Result<Vec<Wall>> {
    walls
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let field = |n: &str| match n {
                "" => format!("wall.{k}"),
                n => format!("wall.{k}.{n}"),
            };
            let shape = shape(w, &field, err, dir, cell)?;
            let motion = motion(w, &shape, &field, err)?;
            let material = material(&field("material"), &w.material)? as u16;
            Ok(Wall {
                shape,
                material,
                motion,
            })
        })
        .collect()
}

fn finite(field: &str, v: Real, err: FieldError) -> Result<Real> {
    validate::finite(v).map_err(|r| err(field, r))
}

fn finite3(field: &str, v: [Real; 3], err: FieldError) -> Result<Vec3> {
    validate::finite3(v).map_err(|r| err(field, r))
}

fn positive(field: &str, v: Real, err: FieldError) -> Result<Real> {
    validate::positive(v).map_err(|r| err(field, r))
}

/// The shape, from exactly the fields it reads.
fn shape(
    w: &WallFile,
    field: &dyn Fn(&str) -> String,
    err: FieldError,
    dir: &Path,
    cell: Real,
) -> Result<Shape> {
    let given = [
        ("axis", w.axis.is_some()),
        ("position", w.position.is_some()),
        ("inward", w.inward.is_some()),
        ("point", w.point.is_some()),
        ("normal", w.normal.is_some()),
        ("centre", w.centre.is_some()),
        ("radius", w.radius.is_some()),
        ("side", w.side.is_some()),
        ("file", w.file.is_some()),
        ("scale", w.scale.is_some()),
    ];
    let only = |wanted: &[&str], what: &str| -> Result<()> {
        for (name, present) in given {
            if present && !wanted.contains(&name) {
                return Err(err(
                    &field(name),
                    format!(
                        "{what} does not read `{name}`; it takes {}",
                        wanted.join(", ")
                    ),
                ));
            }
        }
        for name in wanted {
            if *name != "scale" && !given.iter().any(|(n, present)| n == name && *present) {
                return Err(err(
                    &field(""),
                    format!("{what} needs `{name}` (it takes {})", wanted.join(", ")),
                ));
            }
        }
        Ok(())
    };
    match w.shape {
        WallShape::Plane if w.point.is_some() || w.normal.is_some() => {
            only(&["point", "normal"], "a plane through a point")?;
            let point = finite3(&field("point"), w.point.unwrap_or_default(), err)?;
            let normal = finite3(&field("normal"), w.normal.unwrap_or_default(), err)?;
            let length = normal.norm();
            if length == 0.0 {
                return Err(err(&field("normal"), "must not be zero".into()));
            }
            Ok(Shape::Plane {
                point,
                normal: normal / length,
            })
        }
        WallShape::Plane => {
            only(&["axis", "position", "inward"], "an axis-aligned plane")?;
            let inward = w.inward.unwrap_or_default();
            if inward != 1.0 && inward != -1.0 {
                return Err(err(
                    &field("inward"),
                    format!("must be 1 or -1, got {inward}"),
                ));
            }
            Ok(Shape::AxisPlane {
                axis: w.axis.map_or(0, |a| a as usize),
                position: finite(&field("position"), w.position.unwrap_or_default(), err)?,
                inward,
            })
        }
        WallShape::Cylinder => {
            only(&["axis", "centre", "radius", "side"], "a cylinder")?;
            let radius = positive(&field("radius"), w.radius.unwrap_or_default(), err)?;
            Ok(Shape::Cylinder {
                axis: w.axis.map_or(0, |a| a as usize),
                centre: finite3(&field("centre"), w.centre.unwrap_or_default(), err)?,
                radius,
                inside: w.side == Some(Side::Inside),
            })
        }
        WallShape::Mesh => {
            only(&["file", "scale"], "a mesh")?;
            let scale = positive(&field("scale"), w.scale.unwrap_or(1.0), err)?;
            let path = dir.join(w.file.as_deref().unwrap_or_default());
            let mut mesh =
                TriMesh::from_stl(&path, scale).map_err(|e| err(&field("file"), e.to_string()))?;
            if cell > 0.0 && cell.is_finite() {
                mesh.index(cell)
                    .map_err(|e| err(&field("file"), e.to_string()))?;
            }
            Ok(Shape::Mesh(Arc::new(mesh)))
        }
    }
}

/// The motion; a cylinder may turn only about its own axis (a drum), which keeps it in place.
fn motion(
    w: &WallFile,
    shape: &Shape,
    field: &dyn Fn(&str) -> String,
    err: FieldError,
) -> Result<Motion> {
    let vector = |name: &str, v: Option<[Real; 3]>| {
        v.map_or(Ok(Vec3::zeros()), |v| finite3(&field(name), v, err))
    };
    let motion = Motion {
        velocity: vector("velocity", w.velocity)?,
        angular_velocity: vector("angular_velocity", w.angular_velocity)?,
        pivot: vector("pivot", w.pivot)?,
    };
    if let Shape::Cylinder { axis, centre, .. } = *shape
        && motion.angular_velocity != Vec3::zeros()
    {
        let omega = motion.angular_velocity;
        let (mut along, mut off_axis) = (omega, motion.pivot - centre);
        along[axis] = 0.0;
        off_axis[axis] = 0.0;
        if along != Vec3::zeros() || off_axis != Vec3::zeros() {
            return Err(err(
                &field("angular_velocity"),
                format!(
                    "a cylinder turns only about its own axis: `angular_velocity` along {} and `pivot` on the axis through `centre`",
                    ["x", "y", "z"][axis]
                ),
            ));
        }
    }
    Ok(motion)
}
