//! Triangle-mesh wall geometry: a mesh read from STL (or built in code), its topology, and the
//! contacts of a sphere with it, in the mesh's own frame.
//!
//! A sphere touching a mesh touches it once per place, however many triangles meet there: the
//! contact rules of [`TriMesh::contacts`] report one contact per touch, so that a sphere
//! resting on a flat triangulated floor feels one force, not one per triangle under it. What
//! LIGGGHTS and YADE do instead is in `docs/mesh-contacts.md`.

mod closest;
mod grid;
mod stl;
#[cfg(test)]
mod tests;

pub use closest::{Region, closest_point_on_triangle};
pub use grid::MAX_CELLS;

use crate::{Error, Real, Result, Vec3};
use grid::Grid;
use std::collections::HashMap;
use std::path::Path;

/// The feature of a mesh a contact's closest point lies on, in the mesh's global numbering.
/// Ordered face < edge < vertex, then by id: the order of [`TriMesh::contacts`]' output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Feature {
    /// The interior of a triangle (its index).
    Face(u32),
    /// The interior of an edge (its global id, see [`TriMesh::edge`]).
    Edge(u32),
    /// A vertex (its index).
    Vertex(u32),
}

/// One touch of a sphere with a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshContact {
    /// The point of the surface closest to the sphere's centre.
    pub point: Vec3,
    /// Unit vector from `point` towards the centre: the direction the mesh pushes the sphere.
    pub normal: Vec3,
    /// `radius - distance` from the centre to `point`, > 0.
    pub overlap: Real,
    /// What `point` lies on.
    pub feature: Feature,
    /// The triangle that reported the touch (for an edge or a vertex, one of those sharing it:
    /// the lowest-numbered of the nearest).
    pub triangle: u32,
}

/// A triangle mesh with its edges, adjacency and a grid of cells over it.
///
/// Triangles are non-degenerate and indexed into welded vertices; their normals follow the
/// vertex order (right hand). Edges are numbered in order of first appearance, triangle by
/// triangle, local edge `k` of a triangle joining its vertices `k` and `(k + 1) % 3`.
#[derive(Clone, Debug)]
pub struct TriMesh {
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vec3>,
    triangle_edges: Vec<[u32; 3]>,
    edges: Vec<[u32; 2]>,
    edge_triangles: Adjacency,
    vertex_triangles: Adjacency,
    boxes: Vec<[Vec3; 2]>,
    lo: Vec3,
    hi: Vec3,
    /// Closest points closer than this are the same touch (see [`TriMesh::contacts`]).
    coincident: Real,
    grid: Grid,
}

/// Two meshes are equal when their vertices and triangles are (the rest follows from them).
impl PartialEq for TriMesh {
    fn eq(&self, other: &TriMesh) -> bool {
        self.vertices == other.vertices && self.triangles == other.triangles
    }
}

/// Lists of triangles per item (edge or vertex), compressed: `items[start[i]..start[i + 1]]`.
#[derive(Clone, Debug)]
struct Adjacency {
    start: Vec<u32>,
    items: Vec<u32>,
}

impl Adjacency {
    /// From (item, triangle) pairs given in ascending triangle order; each list ascends.
    fn new(n: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Adjacency {
        let mut start = vec![0u32; n + 1];
        for (i, _) in pairs.clone() {
            start[i as usize + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut next = start.clone();
        let mut items = vec![0u32; start[n] as usize];
        for (i, t) in pairs {
            items[next[i as usize] as usize] = t;
            next[i as usize] += 1;
        }
        Adjacency { start, items }
    }

    fn get(&self, i: u32) -> &[u32] {
        &self.items[self.start[i as usize] as usize..self.start[i as usize + 1] as usize]
    }
}

/// A triangle whose doubled area is at most this times its longest edge squared is degenerate:
/// its height is below the rounding of its own coordinates.
const DEGENERATE: Real = Real::EPSILON;

/// Closest points of one sphere closer than this times the mesh's coordinate magnitude are one
/// touch: far above the rounding of a closest point (~1e-16), far below any geometric detail.
const COINCIDENT: Real = 1e-12;

fn mesh_error(path: &Path, triangle: Option<usize>, reason: impl Into<String>) -> Error {
    Error::Mesh {
        path: path.to_path_buf(),
        triangle,
        reason: reason.into(),
    }
}

impl TriMesh {
    /// A mesh from vertices and triangles (indices into `vertices`, counter-clockwise seen
    /// from the front). Vertices are used as given, not welded. Errors: no triangle, an index
    /// out of range, a non-finite coordinate, a degenerate (zero-area) triangle, more than
    /// 2^28 triangles. The grid's cells start at the mean triangle size; see [`Self::index`].
    pub fn from_triangles(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<TriMesh> {
        Self::build(vertices, triangles, Path::new(""))
    }

    /// Builds the mesh, naming `path` (empty for a mesh built in code) in its errors.
    fn build(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>, path: &Path) -> Result<TriMesh> {
        if triangles.is_empty() {
            return Err(mesh_error(path, None, "the mesh has no triangle"));
        }
        if triangles.len() > 1 << 28 || vertices.len() > u32::MAX as usize {
            return Err(mesh_error(
                path,
                None,
                format!(
                    "{} triangles and {} vertices: at most 2^28 triangles are supported",
                    triangles.len(),
                    vertices.len()
                ),
            ));
        }
        if let Some(i) = vertices
            .iter()
            .position(|v| !v.iter().all(|x| x.is_finite()))
        {
            let v = vertices[i];
            return Err(mesh_error(
                path,
                None,
                format!(
                    "vertex {i} has a non-finite coordinate ({}, {}, {})",
                    v.x, v.y, v.z
                ),
            ));
        }
        let mut normals = Vec::with_capacity(triangles.len());
        let mut boxes = Vec::with_capacity(triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(mesh_error(
                    path,
                    Some(t),
                    format!(
                        "vertex index {i} is out of range ({} vertices)",
                        vertices.len()
                    ),
                ));
            }
            let [a, b, c] = tri.map(|i| vertices[i as usize]);
            let n = (b - a).cross(&(c - a));
            let longest = [(b - a), (c - b), (a - c)]
                .iter()
                .map(|e| e.norm_squared())
                .fold(0.0, Real::max);
            if n.norm() <= DEGENERATE * longest || tri[0] == tri[1] || tri[1] == tri[2] {
                return Err(mesh_error(
                    path,
                    Some(t),
                    format!(
                        "degenerate (zero-area) triangle, vertices {} {} {} at ({}, {}, {}), ({}, {}, {}), ({}, {}, {})",
                        tri[0], tri[1], tri[2], a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z
                    ),
                ));
            }
            normals.push(n.normalize());
            boxes.push([a.inf(&b).inf(&c), a.sup(&b).sup(&c)]);
        }

        let mut ids: HashMap<[u32; 2], u32> = HashMap::new();
        let mut edges = Vec::new();
        let mut triangle_edges = Vec::with_capacity(triangles.len());
        for tri in &triangles {
            let mut local = [0u32; 3];
            for k in 0..3 {
                let (i, j) = (tri[k], tri[(k + 1) % 3]);
                let key = [i.min(j), i.max(j)];
                local[k] = *ids.entry(key).or_insert_with(|| {
                    edges.push(key);
                    edges.len() as u32 - 1
                });
            }
            triangle_edges.push(local);
        }
        let edge_triangles = Adjacency::new(
            edges.len(),
            triangle_edges
                .iter()
                .enumerate()
                .flat_map(|(t, e)| e.map(|e| (e, t as u32))),
        );
        let vertex_triangles = Adjacency::new(
            vertices.len(),
            triangles
                .iter()
                .enumerate()
                .flat_map(|(t, v)| v.map(|v| (v, t as u32))),
        );

        let lo = boxes.iter().fold(boxes[0][0], |m, b| m.inf(&b[0]));
        let hi = boxes.iter().fold(boxes[0][1], |m, b| m.sup(&b[1]));
        let magnitude = lo.abs().max().max(hi.abs().max());
        let mean_size =
            boxes.iter().map(|b| (b[1] - b[0]).max()).sum::<Real>() / boxes.len() as Real;
        let grid = Grid::new(&lo, &hi, &boxes, mean_size);
        Ok(TriMesh {
            vertices,
            triangles,
            normals,
            triangle_edges,
            edges,
            edge_triangles,
            vertex_triangles,
            boxes,
            lo,
            hi,
            coincident: COINCIDENT * magnitude,
            grid,
        })
    }

    /// Rebins the triangles in cells of side `cell` (at least; grown until there are at most
    /// [`MAX_CELLS`] cells and a bounded number of entries). A cell of about the largest
    /// sphere diameter keeps a query to a few cells. Error: `cell` not finite and > 0.
    pub fn index(&mut self, cell: Real) -> Result<()> {
        if !(cell.is_finite() && cell > 0.0) {
            return Err(mesh_error(
                Path::new(""),
                None,
                format!("cell size {cell} must be finite and > 0"),
            ));
        }
        self.grid = Grid::new(&self.lo, &self.hi, &self.boxes, cell);
        Ok(())
    }

    /// The side of the grid's cells in use.
    pub fn cell_size(&self) -> Real {
        self.grid.cell()
    }

    /// The number of cells along x, y and z.
    pub fn grid_dims(&self) -> [usize; 3] {
        self.grid.dims()
    }

    /// The welded vertices.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The triangles, as vertex indices.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The unit normal of triangle `t`, by the right hand from its vertex order.
    pub fn normal(&self, t: u32) -> Vec3 {
        self.normals[t as usize]
    }

    /// The global ids of triangle `t`'s edges; local edge `k` joins its vertices `k`, `k+1`.
    pub fn triangle_edges(&self, t: u32) -> [u32; 3] {
        self.triangle_edges[t as usize]
    }

    /// The number of distinct edges.
    pub fn n_edges(&self) -> usize {
        self.edges.len()
    }

    /// Edge `e`'s two vertices, the lower index first.
    pub fn edge(&self, e: u32) -> [u32; 2] {
        self.edges[e as usize]
    }

    /// The triangles sharing edge `e`, ascending (one on a boundary, two on a manifold).
    pub fn edge_triangles(&self, e: u32) -> &[u32] {
        self.edge_triangles.get(e)
    }

    /// The triangles sharing vertex `v`, ascending.
    pub fn vertex_triangles(&self, v: u32) -> &[u32] {
        self.vertex_triangles.get(v)
    }

    /// The global feature of a region of triangle `t`.
    pub fn feature(&self, t: u32, region: Region) -> Feature {
        match region {
            Region::Face => Feature::Face(t),
            Region::Edge(k) => Feature::Edge(self.triangle_edges[t as usize][k as usize]),
            Region::Vertex(k) => Feature::Vertex(self.triangles[t as usize][k as usize]),
        }
    }

    /// The point of triangle `t` closest to `p`, and its region.
    pub fn closest_point(&self, t: u32, p: &Vec3) -> (Vec3, Region) {
        let [a, b, c] = self.triangles[t as usize].map(|i| &self.vertices[i as usize]);
        closest_point_on_triangle(p, a, b, c)
    }

    /// Closest points of one sphere closer than this are one touch: 1e-12 of the largest
    /// coordinate magnitude of the mesh.
    pub fn coincidence_tolerance(&self) -> Real {
        self.coincident
    }

    /// Appends to `out` the contacts of the sphere (`centre`, `radius`) with the mesh, one per
    /// touch, sorted by feature then triangle (so bitwise reproducible).
    ///
    /// Each triangle within reach (from the grid, each visited once) gives its exact closest
    /// point; it touches when the distance is strictly below `radius`, from either side of
    /// the triangle. Then, in order:
    /// 1. an edge or vertex contact of triangle T is dropped when another triangle sharing
    ///    that edge or vertex has a strictly closer point: the sphere is over the neighbour's
    ///    face (a convex crease), and T's contact is a ghost of the neighbour's;
    /// 2. contacts whose closest points coincide ([`Self::coincidence_tolerance`]) are one,
    ///    the first in the output order. This makes the contacts on one edge or vertex from
    ///    several triangles one, reported by the lowest-numbered triangle (their points agree
    ///    to rounding); and a sphere exactly over a shared edge, which rounding may classify
    ///    face on one side and edge (or face) on the other, touches once.
    ///
    /// A concave crease keeps a contact per face touched, since their points differ.
    /// At distance 0 (the centre on the surface) the normal is the triangle's own normal.
    /// A non-finite centre or radius, a radius <= 0 and a sphere outside the mesh's box give
    /// no contact.
    pub fn contacts(&self, centre: &Vec3, radius: Real, out: &mut Vec<MeshContact>) {
        let Some((lo, hi)) = self.reach(centre, radius) else {
            return;
        };
        let start = out.len();
        self.grid.for_each_candidate(&lo, &hi, |t| {
            if let Some(contact) = self.touch(t, centre, radius)
                && !self.is_ghost(&contact, centre)
            {
                out.push(contact);
            }
        });
        self.merge(out, start);
    }

    /// The corners of the box holding every vertex.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    /// The point of the mesh nearest to `x`, its distance and its triangle (the lowest-numbered
    /// of the nearest), by a pass over every triangle: for set-up checks, not for stepping.
    /// `None` for a non-finite `x`.
    pub fn nearest(&self, x: &Vec3) -> Option<(Vec3, Real, u32)> {
        if !x.iter().all(|c| c.is_finite()) {
            return None;
        }
        let mut best: Option<(Vec3, Real, u32)> = None;
        for t in 0..self.triangles.len() as u32 {
            let (p, _) = self.closest_point(t, x);
            let d = (x - p).norm();
            if best.is_none_or(|(_, b, _)| d < b) {
                best = Some((p, d, t));
            }
        }
        best
    }

    /// Appends to `out` the triangles [`Self::contacts`] tests for the sphere: those listed in
    /// the grid cells its bounding box overlaps, each once, in visiting order. Nothing for the
    /// inputs `contacts` rejects.
    pub fn candidates(&self, centre: &Vec3, radius: Real, out: &mut Vec<u32>) {
        if let Some((lo, hi)) = self.reach(centre, radius) {
            self.grid.for_each_candidate(&lo, &hi, |t| out.push(t));
        }
    }

    /// The sphere's bounding box, or `None` when it cannot touch the mesh (outside the mesh's
    /// box, or a non-finite centre or radius, or a radius <= 0).
    fn reach(&self, centre: &Vec3, radius: Real) -> Option<(Vec3, Vec3)> {
        if !(radius > 0.0 && radius.is_finite() && centre.iter().all(|x| x.is_finite())) {
            return None;
        }
        let r = Vec3::repeat(radius);
        let (lo, hi) = (centre - r, centre + r);
        if (0..3).any(|k| hi[k] < self.lo[k] || lo[k] > self.hi[k]) {
            return None;
        }
        Some((lo, hi))
    }

    /// The contact of triangle `t` with the sphere, if it touches.
    fn touch(&self, t: u32, centre: &Vec3, radius: Real) -> Option<MeshContact> {
        let (point, region) = self.closest_point(t, centre);
        let d = centre - point;
        let distance = d.norm();
        if distance >= radius {
            return None;
        }
        let normal = if distance > 0.0 {
            d / distance
        } else {
            self.normals[t as usize]
        };
        Some(MeshContact {
            point,
            normal,
            overlap: radius - distance,
            feature: self.feature(t, region),
            triangle: t,
        })
    }

    /// Rule 1 of [`Self::contacts`]: another triangle sharing the contact's edge or vertex
    /// has a strictly closer point.
    fn is_ghost(&self, c: &MeshContact, centre: &Vec3) -> bool {
        let sharing = match c.feature {
            Feature::Face(_) => return false,
            Feature::Edge(e) => self.edge_triangles(e),
            Feature::Vertex(v) => self.vertex_triangles(v),
        };
        // Recomputed as `touch` did, bitwise: `radius - overlap` would round, and two
        // triangles sharing the feature could each find the other closer.
        let distance = (centre - c.point).norm();
        sharing.iter().any(|&u| {
            u != c.triangle && (centre - self.closest_point(u, centre).0).norm() < distance
        })
    }

    /// Rule 2 of [`Self::contacts`] on `out[start..]`, which ends sorted.
    fn merge(&self, out: &mut Vec<MeshContact>, start: usize) {
        out[start..].sort_unstable_by_key(|c| (c.feature, c.triangle));
        let mut kept = start;
        for i in start..out.len() {
            let c = out[i];
            let coincident = out[start..kept]
                .iter()
                .any(|k| (k.point - c.point).norm() <= self.coincident);
            if !coincident {
                out[kept] = c;
                kept += 1;
            }
        }
        out.truncate(kept);
    }
}
