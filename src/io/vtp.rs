//! VTK XML PolyData files (`.vtp`), binary, for ParaView and VTK's readers: the spheres, the
//! walls and the contacts (force chains) of a simulation's state, one file a step (the
//! `.pvd` collections that list them are [`super::snapshots`]'s).
//!
//! Layout: `VTKFile` version 1.0, `byte_order="LittleEndian"`, `header_type="UInt64"`; every
//! array `format="appended"` into one `AppendedData` block, `encoding="raw"`: after its `_`,
//! each array is its byte count (u64) then its values (Float64 or Int64, little-endian), in
//! the order the XML names them, at the offset it gives. The file is streamed, never held
//! whole in memory, and each array's byte count is checked against what was written (a
//! mismatch is an error, not a file a reader misreads). A `FieldData` holds the step
//! (`step`) and the time (`TimeValue`, s).

use super::contacts::{self, PairForce};
use crate::simulation::Simulation;
use crate::walls::{Placed, Shape};
use crate::{Real, Vec3};
use std::io::Write;

/// The element type of an array.
#[derive(Debug, Clone, Copy)]
enum Kind {
    Float64,
    Int64,
}

type Fill<'a> = Box<dyn Fn(&mut dyn Write) -> std::io::Result<()> + 'a>;

/// One data array: its name, type, components, tuples and how to write its values.
struct Array<'a> {
    name: &'static str,
    kind: Kind,
    components: usize,
    tuples: usize,
    fill: Fill<'a>,
}

impl<'a> Array<'a> {
    fn f64s<I: Iterator<Item = Real>>(
        name: &'static str,
        components: usize,
        tuples: usize,
        values: impl Fn() -> I + 'a,
    ) -> Self {
        let bytes = move || values().map(Real::to_le_bytes);
        Array::eight_bytes(name, Kind::Float64, components, tuples, bytes)
    }

    fn i64s<I: Iterator<Item = i64>>(
        name: &'static str,
        components: usize,
        tuples: usize,
        values: impl Fn() -> I + 'a,
    ) -> Self {
        let bytes = move || values().map(i64::to_le_bytes);
        Array::eight_bytes(name, Kind::Int64, components, tuples, bytes)
    }

    /// An array of 8-byte numbers, each given as its little-endian bytes.
    fn eight_bytes<I: Iterator<Item = [u8; 8]>>(
        name: &'static str,
        kind: Kind,
        components: usize,
        tuples: usize,
        values: impl Fn() -> I + 'a,
    ) -> Self {
        Array {
            name,
            kind,
            components,
            tuples,
            fill: Box::new(move |w| {
                for v in values() {
                    w.write_all(&v)?;
                }
                Ok(())
            }),
        }
    }

    /// Vectors, three components each.
    fn vectors<I: Iterator<Item = Vec3>>(
        name: &'static str,
        tuples: usize,
        values: impl Fn() -> I + 'a,
    ) -> Self {
        Array::f64s(name, 3, tuples, move || {
            values().flat_map(|v| [v.x, v.y, v.z])
        })
    }

    fn bytes(&self) -> u64 {
        (self.tuples * self.components * 8) as u64
    }

    fn xml(&self, offset: u64) -> String {
        let kind = match self.kind {
            Kind::Float64 => "Float64",
            Kind::Int64 => "Int64",
        };
        format!(
            "<DataArray type=\"{kind}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{offset}\"/>",
            self.name, self.components
        )
    }
}

/// The cells of a piece: vertices, lines or polygons.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cells {
    Verts,
    Lines,
    Polys,
}

impl Cells {
    fn tag(self) -> &'static str {
        match self {
            Cells::Verts => "Verts",
            Cells::Lines => "Lines",
            Cells::Polys => "Polys",
        }
    }
}

/// A PolyData piece of one kind of cell.
struct Piece<'a> {
    points: Array<'a>,
    cells: Cells,
    cell_count: usize,
    connectivity: Array<'a>,
    offsets: Array<'a>,
    point_data: Vec<Array<'a>>,
    cell_data: Vec<Array<'a>>,
}

/// Counts the bytes written through it.
struct Counting<'w> {
    inner: &'w mut dyn Write,
    written: u64,
}

impl Write for Counting<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.written += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl Piece<'_> {
    fn write(&self, w: &mut dyn Write, step: u64, time: Real) -> std::io::Result<()> {
        // The arrays in the order of the XML, which is the order of the appended data.
        let mut order: Vec<&Array> = Vec::new();
        order.extend(&self.point_data);
        order.extend(&self.cell_data);
        order.push(&self.points);
        order.push(&self.connectivity);
        order.push(&self.offsets);
        let mut offsets = Vec::with_capacity(order.len());
        let mut at = 0u64;
        for a in &order {
            offsets.push(at);
            at += 8 + a.bytes();
        }
        let xml = |k: usize| order[k].xml(offsets[k]);
        let (np, nc) = (self.point_data.len(), self.cell_data.len());
        let counts = [Cells::Verts, Cells::Lines, Cells::Polys].map(|c| {
            let n = if c == self.cells { self.cell_count } else { 0 };
            format!("NumberOf{}=\"{n}\"", c.tag())
        });
        let mut s = String::new();
        s += "<?xml version=\"1.0\"?>\n";
        s += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
        s += "<PolyData>\n<FieldData>\n";
        s += &format!(
            "<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{step}</DataArray>\n"
        );
        s += &format!(
            "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time:e}</DataArray>\n"
        );
        s += "</FieldData>\n";
        s += &format!(
            "<Piece NumberOfPoints=\"{}\" {} NumberOfStrips=\"0\" {} {}>\n",
            self.points.tuples, counts[0], counts[1], counts[2]
        );
        s += "<PointData>\n";
        for k in 0..np {
            s += &xml(k);
            s += "\n";
        }
        s += "</PointData>\n<CellData>\n";
        for k in np..np + nc {
            s += &xml(k);
            s += "\n";
        }
        s += "</CellData>\n<Points>\n";
        s += &xml(np + nc);
        s += "\n</Points>\n";
        s += &format!(
            "<{tag}>\n{}\n{}\n</{tag}>\n",
            xml(np + nc + 1),
            xml(np + nc + 2),
            tag = self.cells.tag()
        );
        s += "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
        w.write_all(s.as_bytes())?;
        for a in order {
            w.write_all(&a.bytes().to_le_bytes())?;
            let mut c = Counting {
                inner: w,
                written: 0,
            };
            (a.fill)(&mut c)?;
            if c.written != a.bytes() {
                return Err(std::io::Error::other(format!(
                    "array `{}`: {} bytes written, {} declared",
                    a.name,
                    c.written,
                    a.bytes()
                )));
            }
        }
        w.write_all(b"\n</AppendedData>\n</VTKFile>\n")
    }
}

/// Writes the spheres of `sim` as vertices: point data `id` (gbpm's 0-based index),
/// `material` (0-based), `radius` (m; scale a Glyph filter by it), `velocity` (m/s), `omega`
/// (rad/s) and `force` (N, the last force pass's total, gravity included).
pub fn write_particles(w: &mut dyn Write, sim: &Simulation) -> std::io::Result<()> {
    let p = &sim.particles;
    let n = p.len();
    Piece {
        points: Array::vectors("Points", n, || p.position.iter().copied()),
        cells: Cells::Verts,
        cell_count: n,
        connectivity: Array::i64s("connectivity", 1, n, || 0..n as i64),
        offsets: Array::i64s("offsets", 1, n, || 1..=n as i64),
        point_data: vec![
            Array::i64s("id", 1, n, || 0..n as i64),
            Array::i64s("material", 1, n, || p.material.iter().map(|&m| m as i64)),
            Array::f64s("radius", 1, n, || p.radius.iter().copied()),
            Array::vectors("velocity", n, || p.velocity.iter().copied()),
            Array::vectors("omega", n, || p.omega.iter().copied()),
            Array::vectors("force", n, || p.force.iter().copied()),
        ],
        cell_data: Vec::new(),
    }
    .write(w, sim.step, sim.time)
}

/// Writes the sphere-sphere contacts of `sim` (see [`super::contacts`]) as lines from the
/// centre of i to the centre of j's nearest image: cell data `id` (i and j, two components),
/// `normal_force` (N, signed, positive apart), `force` (on i, N) and `overlap` (m).
/// Sphere-wall contacts are not written.
pub fn write_contacts(w: &mut dyn Write, sim: &Simulation) -> std::io::Result<()> {
    let n = contacts::count(sim);
    let each = || contacts::pair_forces(sim);
    Piece {
        points: Array::vectors("Points", 2 * n, move || {
            each().flat_map(|c: PairForce| [c.xi, c.xj])
        }),
        cells: Cells::Lines,
        cell_count: n,
        connectivity: Array::i64s("connectivity", 1, 2 * n, || 0..2 * n as i64),
        offsets: Array::i64s("offsets", 1, n, || (1..=n as i64).map(|k| 2 * k)),
        point_data: Vec::new(),
        cell_data: vec![
            Array::i64s("id", 2, n, move || {
                each().flat_map(|c| [c.i as i64, c.j as i64])
            }),
            Array::f64s("normal_force", 1, n, move || each().map(|c| c.normal_force)),
            Array::vectors("force", n, move || each().map(|c| c.force_i)),
            Array::f64s("overlap", 1, n, move || each().map(|c| c.overlap)),
        ],
    }
    .write(w, sim.step, sim.time)
}

/// Sides of the polygon a cylinder is drawn with.
pub const CYLINDER_SIDES: usize = 64;

/// The walls' surfaces at the simulation's time, as polygons: a mesh's triangles at its
/// current pose; a plane as the polygon where it cuts the domain box (none when it misses
/// the box); a cylinder as [`CYLINDER_SIDES`] quads spanning the box along its axis.
pub fn wall_polygons(sim: &Simulation) -> (Vec<Vec3>, Vec<Vec<usize>>, Vec<usize>) {
    let (lo, hi) = (sim.domain.min, sim.domain.max);
    let (mut points, mut polygons, mut walls) = (Vec::new(), Vec::new(), Vec::new());
    for (k, wall) in sim.forces.walls.iter().enumerate() {
        let placed = wall.at(sim.time);
        let mut add = |corners: Vec<Vec3>| {
            let first = points.len();
            polygons.push((first..first + corners.len()).collect());
            points.extend(corners);
            walls.push(k);
        };
        match &placed.shape {
            Shape::AxisPlane {
                axis,
                position,
                inward,
            } => {
                let (mut point, mut normal) = (Vec3::zeros(), Vec3::zeros());
                (point[*axis], normal[*axis]) = (*position, *inward);
                let corners = plane_patch(&point, &normal, &lo, &hi);
                if corners.len() >= 3 {
                    add(corners);
                }
            }
            Shape::Plane { point, normal } => {
                let corners = plane_patch(point, normal, &lo, &hi);
                if corners.len() >= 3 {
                    add(corners);
                }
            }
            Shape::Cylinder {
                axis,
                centre,
                radius,
                ..
            } => {
                let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                let at = |s: usize, end: Real| {
                    let angle = std::f64::consts::TAU * (s % CYLINDER_SIDES) as Real
                        / CYLINDER_SIDES as Real;
                    let mut x = *centre;
                    x[a] += radius * angle.cos();
                    x[b] += radius * angle.sin();
                    x[*axis] = end;
                    x
                };
                for s in 0..CYLINDER_SIDES {
                    add(vec![
                        at(s, lo[*axis]),
                        at(s + 1, lo[*axis]),
                        at(s + 1, hi[*axis]),
                        at(s, hi[*axis]),
                    ]);
                }
            }
            Shape::Mesh(mesh) => {
                let first = points.len();
                points.extend(mesh.vertices().iter().map(|v| mesh_vertex(&placed, v)));
                for t in mesh.triangles() {
                    polygons.push(t.iter().map(|&v| first + v as usize).collect());
                    walls.push(k);
                }
            }
        }
    }
    (points, polygons, walls)
}

/// A mesh vertex (in the mesh's own frame, the world's at time 0) where the wall is.
fn mesh_vertex(placed: &Placed, v: &Vec3) -> Vec3 {
    match &placed.frame {
        None => *v,
        Some((rotation, shift)) => placed.pivot + rotation * (v - (placed.pivot - shift)),
    }
}

/// The convex polygon where the plane through `point` with `normal` cuts the box [lo, hi],
/// its corners in order around it; fewer than three when it misses the box.
pub fn plane_patch(point: &Vec3, normal: &Vec3, lo: &Vec3, hi: &Vec3) -> Vec<Vec3> {
    let corner = |bits: usize| {
        Vec3::new(
            if bits & 1 == 0 { lo.x } else { hi.x },
            if bits & 2 == 0 { lo.y } else { hi.y },
            if bits & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let distance = |x: &Vec3| normal.dot(&(x - point));
    let tolerance = 1e-12 * (hi - lo).norm();
    let mut cut: Vec<Vec3> = Vec::new();
    let mut push = |x: Vec3| {
        if !cut.iter().any(|c| (c - x).norm() <= tolerance) {
            cut.push(x);
        }
    };
    for a in 0..8 {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b == a {
                continue;
            }
            let (xa, xb) = (corner(a), corner(b));
            let (da, db) = (distance(&xa), distance(&xb));
            if da.abs() <= tolerance {
                push(xa);
            }
            if db.abs() <= tolerance {
                push(xb);
            }
            if (da > tolerance && db < -tolerance) || (da < -tolerance && db > tolerance) {
                push(xa + (xb - xa) * (da / (da - db)));
            }
        }
    }
    if cut.len() < 3 {
        return cut;
    }
    let centre = cut.iter().sum::<Vec3>() / cut.len() as Real;
    let n = normal.normalize();
    let helper = if n.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = n.cross(&helper).normalize();
    let v = n.cross(&u);
    let angle = |x: &Vec3| (x - centre).dot(&v).atan2((x - centre).dot(&u));
    cut.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    cut
}

/// Writes the walls of `sim` (see [`wall_polygons`]) as polygons, with cell data `wall` (the
/// wall's index in the case).
pub fn write_walls(w: &mut dyn Write, sim: &Simulation) -> std::io::Result<()> {
    let (points, polygons, walls) = wall_polygons(sim);
    let corners: usize = polygons.iter().map(Vec::len).sum();
    let n = polygons.len();
    Piece {
        points: Array::vectors("Points", points.len(), || points.iter().copied()),
        cells: Cells::Polys,
        cell_count: n,
        connectivity: Array::i64s("connectivity", 1, corners, || {
            polygons.iter().flatten().map(|&v| v as i64)
        }),
        offsets: Array::i64s("offsets", 1, n, || {
            polygons.iter().scan(0i64, |end, p| {
                *end += p.len() as i64;
                Some(*end)
            })
        }),
        point_data: Vec::new(),
        cell_data: vec![Array::i64s("wall", 1, n, || {
            walls.iter().map(|&k| k as i64)
        })],
    }
    .write(w, sim.step, sim.time)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A floor on the box's face is the face; a tilted plane through the centre cuts a
    /// hexagon or a quadrilateral; a plane outside the box cuts nothing.
    #[test]
    fn a_plane_is_cut_by_the_box() {
        let (lo, hi) = (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 2.0));
        let floor = plane_patch(&Vec3::zeros(), &Vec3::z(), &lo, &hi);
        assert_eq!(floor.len(), 4, "{floor:?}");
        assert!(floor.iter().all(|c| c.z == 0.0 && c.x.abs() == 1.0));
        let diagonal = Vec3::new(1.0, 1.0, 1.0).normalize();
        let hexagon = plane_patch(&Vec3::new(0.0, 0.0, 1.0), &diagonal, &lo, &hi);
        assert_eq!(hexagon.len(), 6, "{hexagon:?}");
        for c in &hexagon {
            assert!(diagonal.dot(&(c - Vec3::new(0.0, 0.0, 1.0))).abs() < 1e-12);
        }
        let tilted = plane_patch(
            &Vec3::new(0.0, 0.0, 1.0),
            &Vec3::new(0.0, 0.1, 1.0),
            &lo,
            &hi,
        );
        assert_eq!(tilted.len(), 4);
        assert!(plane_patch(&Vec3::new(0.0, 0.0, 5.0), &Vec3::z(), &lo, &hi).len() < 3);
    }
}
