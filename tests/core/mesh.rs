//! Invariants of `gbpm::mesh`, on random spheres near random meshes (an icosphere and a cube:
//! convex creases and vertices; a V-groove and a concave box corner: concave creases; a flat
//! fan with slivers; a bumpy height field: both), each rotated and shifted at random:
//!
//! - the nearest contact is parry3d's closest point of the surface (an independent library,
//!   the oracle): `TriMesh::project_local_point_and_get_location` with `solid = false`, on a
//!   `TriMesh` built without pseudo-normals (no inside test), so the projection is the nearest
//!   surface point from either side. Same distance, point and normal; the same feature (face,
//!   edge or vertex) as parry's `TrianglePointLocation` mapped to global ids; and no contact
//!   exactly when parry's distance is beyond the radius.
//! - the contact set of the binned query equals a brute-force reference that tests every
//!   triangle and applies the dedupe rules written out again here, bitwise, for several cell
//!   sizes.
//! - a sphere touches a flat (convex) fan, or a convex solid from outside, at most once.
//!
//! Tolerance 1e-12 of the mesh's coordinate magnitude M (~10 here, after the shift): both
//! codes project in f64 with a different operation order, rounding ~1e-16 M; the normal's
//! error is that over the distance, so it is checked to 1e-12 M / distance.
//!
//! Also STL: a known mesh written as ASCII and binary STL reads back with the same triangles;
//! malformed, empty, degenerate or non-finite files are clear errors, not panics.

use gbpm::mesh::{MeshContact, Region, TriMesh, closest_point_on_triangle};
use gbpm::{Real, Vec3};
use nalgebra::Rotation3;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQueryWithLocation;
use parry3d_f64::shape::{TriMesh as ParryMesh, TrianglePointLocation};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write;

const TOL: Real = 1e-12;

struct Case {
    name: &'static str,
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    /// Every sphere outside the solid touches it at most once (convex, or flat and convex).
    at_most_once: AtMostOnce,
}

#[derive(Clone, Copy, PartialEq)]
enum AtMostOnce {
    No,
    /// A flat convex polygon: any sphere.
    Always,
    /// A convex solid inside the unit ball (before the transform): spheres centred outside
    /// that ball, radius below 0.3.
    OutsideUnitBall,
}

fn v(x: Real, y: Real, z: Real) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The icosahedron subdivided `levels` times onto the unit sphere, outward normals.
fn icosphere(levels: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let t = (1.0 + Real::sqrt(5.0)) / 2.0;
    let mut vs: Vec<Vec3> = [
        (-1., t, 0.),
        (1., t, 0.),
        (-1., -t, 0.),
        (1., -t, 0.),
        (0., -1., t),
        (0., 1., t),
        (0., -1., -t),
        (0., 1., -t),
        (t, 0., -1.),
        (t, 0., 1.),
        (-t, 0., -1.),
        (-t, 0., 1.),
    ]
    .iter()
    .map(|&(x, y, z)| v(x, y, z).normalize())
    .collect();
    let mut ts: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, vs: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                vs.push(((vs[a as usize] + vs[b as usize]) / 2.0).normalize());
                vs.len() as u32 - 1
            })
        };
        let mut next = Vec::new();
        for [a, b, c] in ts {
            let (ab, bc, ca) = (
                midpoint(a, b, &mut vs),
                midpoint(b, c, &mut vs),
                midpoint(c, a, &mut vs),
            );
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        ts = next;
    }
    (vs, ts)
}

/// The cube [-0.5, 0.5]^3, two triangles a face, outward normals.
fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let vs = (0..8)
        .map(|i| {
            v(
                (i & 1) as Real,
                ((i >> 1) & 1) as Real,
                ((i >> 2) & 1) as Real,
            ) - v(0.5, 0.5, 0.5)
        })
        .collect();
    let ts = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    (vs, ts)
}

/// A grid of `n` x `n` squares over `[0, 1]^2`, each cut along a diagonal chosen by `cut`,
/// mapped by `f`; appends to `vs`, `ts`, sharing no vertex with what is there.
fn patch(
    vs: &mut Vec<Vec3>,
    ts: &mut Vec<[u32; 3]>,
    n: usize,
    f: impl Fn(Real, Real) -> Vec3,
    cut: impl Fn(usize, usize) -> bool,
) {
    let base = vs.len() as u32;
    for j in 0..=n {
        for i in 0..=n {
            vs.push(f(i as Real / n as Real, j as Real / n as Real));
        }
    }
    let id = |i: usize, j: usize| base + (j * (n + 1) + i) as u32;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if cut(i, j) {
                ts.extend([[a, b, c], [a, c, d]]);
            } else {
                ts.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
}

/// Merges bitwise-equal vertices (the patches' shared borders), keeping first appearances.
fn weld(vs: Vec<Vec3>, ts: Vec<[u32; 3]>) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut map = std::collections::HashMap::new();
    let mut out = Vec::new();
    let ids: Vec<u32> = vs
        .iter()
        .map(|p| {
            *map.entry(p.map(|x| (x + 0.0).to_bits()).data.0)
                .or_insert_with(|| {
                    out.push(*p);
                    out.len() as u32 - 1
                })
        })
        .collect();
    (out, ts.iter().map(|t| t.map(|i| ids[i as usize])).collect())
}

/// Two strips meeting in the valley x = 0, rising with slope 0.8 each side.
fn v_groove() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut vs, mut ts) = (Vec::new(), Vec::new());
    patch(
        &mut vs,
        &mut ts,
        4,
        |s, t| v(-1.0 + s, 2.0 * t - 1.0, 0.8 * (1.0 - s)),
        |i, j| (i + j) % 2 == 0,
    );
    patch(
        &mut vs,
        &mut ts,
        4,
        |s, t| v(s, 2.0 * t - 1.0, 0.8 * s),
        |i, _| i % 2 == 0,
    );
    weld(vs, ts)
}

/// The inside corner of a box: the floor z = 0 and the walls x = 0, y = 0 over [0, 1]^2.
fn box_corner() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut vs, mut ts) = (Vec::new(), Vec::new());
    patch(
        &mut vs,
        &mut ts,
        3,
        |s, t| v(s, t, 0.0),
        |i, j| (i + j) % 2 == 0,
    );
    patch(&mut vs, &mut ts, 3, |s, t| v(0.0, s, t), |_, _| true);
    patch(&mut vs, &mut ts, 3, |s, t| v(t, 0.0, s), |_, _| false);
    weld(vs, ts)
}

/// A flat fan of `n` triangles around the origin, ring on the unit circle at random angles
/// with gaps below pi (so the polygon is convex), some of them slivers (1e-7 rad).
fn flat_fan(rng: &mut ChaCha8Rng, n: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut angles = vec![0.0];
    let mut a: Real = 0.0;
    for k in 1..n {
        let step = if k % 4 == 1 {
            1e-7
        } else {
            rng.gen_range(0.2..0.9)
        };
        a += step;
        angles.push(a);
    }
    let scale = (2.0 * std::f64::consts::PI - 0.3) / a;
    let mut vs = vec![v(0., 0., 0.)];
    vs.extend(
        angles
            .iter()
            .map(|&t| v((t * scale).cos(), (t * scale).sin(), 0.0)),
    );
    let ts = (0..n as u32)
        .map(|k| [0, 1 + k, 1 + (k + 1) % n as u32])
        .collect();
    (vs, ts)
}

/// A 6 x 6 height field with random heights: creases of both kinds, saddles.
fn bumps(rng: &mut ChaCha8Rng) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let heights: Vec<Real> = (0..49).map(|_| rng.gen_range(-0.25..0.25)).collect();
    let (mut vs, mut ts) = (Vec::new(), Vec::new());
    patch(
        &mut vs,
        &mut ts,
        6,
        |s, t| {
            let (i, j) = ((s * 6.0).round() as usize, (t * 6.0).round() as usize);
            v(2.0 * s - 1.0, 2.0 * t - 1.0, heights[j * 7 + i])
        },
        |i, j| (i * 7 + j * 3) % 5 < 2,
    );
    (vs, ts)
}

fn cases(rng: &mut ChaCha8Rng) -> Vec<Case> {
    let mut out = Vec::new();
    let mut push = |name, (vertices, triangles): (Vec<Vec3>, Vec<[u32; 3]>), at_most_once| {
        out.push(Case {
            name,
            vertices,
            triangles,
            at_most_once,
        })
    };
    push("icosphere", icosphere(2), AtMostOnce::OutsideUnitBall);
    push("cube", cube(), AtMostOnce::OutsideUnitBall);
    push("v-groove", v_groove(), AtMostOnce::No);
    push("box corner", box_corner(), AtMostOnce::No);
    push("flat fan", flat_fan(rng, 11), AtMostOnce::Always);
    push("bumps", bumps(rng), AtMostOnce::No);
    out
}

/// A random rotation and a shift of about 10: coordinates no longer exact binary fractions.
fn transform(rng: &mut ChaCha8Rng, c: &Case) -> (Vec<Vec3>, Rotation3<Real>, Vec3) {
    let rot = Rotation3::from_euler_angles(
        rng.gen_range(-3.0..3.0),
        rng.gen_range(-1.5..1.5),
        rng.gen_range(-3.0..3.0),
    );
    let shift = v(
        rng.gen_range(-10.0..10.0),
        rng.gen_range(-10.0..10.0),
        rng.gen_range(-10.0..10.0),
    );
    (
        c.vertices.iter().map(|p| rot * p + shift).collect(),
        rot,
        shift,
    )
}

/// The contacts by the rules of `TriMesh::contacts`, written again: every triangle, the
/// sharing triangles found by scanning vertex lists (not the mesh's adjacency), no grid.
fn reference(mesh: &TriMesh, centre: &Vec3, radius: Real) -> Vec<MeshContact> {
    let ts = mesh.triangles();
    let vs = mesh.vertices();
    let closest = |t: usize| {
        let [a, b, c] = ts[t].map(|i| vs[i as usize]);
        closest_point_on_triangle(centre, &a, &b, &c)
    };
    let dist = |t: usize| (centre - closest(t).0).norm();
    let mut found = Vec::new();
    for t in 0..ts.len() {
        let (point, region) = closest(t);
        let d = (centre - point).norm();
        if d >= radius {
            continue;
        }
        let shared: Vec<u32> = match region {
            Region::Face => vec![],
            Region::Edge(k) => vec![ts[t][k as usize], ts[t][(k as usize + 1) % 3]],
            Region::Vertex(k) => vec![ts[t][k as usize]],
        };
        if !shared.is_empty()
            && (0..ts.len())
                .any(|u| u != t && shared.iter().all(|s| ts[u].contains(s)) && dist(u) < d)
        {
            continue;
        }
        let normal = if d > 0.0 {
            (centre - point) / d
        } else {
            mesh.normal(t as u32)
        };
        found.push(MeshContact {
            point,
            normal,
            overlap: radius - d,
            feature: mesh.feature(t as u32, region),
            triangle: t as u32,
        });
    }
    found.sort_by_key(|c| (c.feature, c.triangle));
    let mut kept: Vec<MeshContact> = Vec::new();
    for c in found {
        if kept
            .iter()
            .all(|k| (k.point - c.point).norm() > mesh.coincidence_tolerance())
        {
            kept.push(c);
        }
    }
    kept
}

/// The grid's candidates hold every triangle within `radius` of `centre` (by its closest
/// point), each once.
fn check_candidates(mesh: &TriMesh, centre: &Vec3, radius: Real, at: &str) {
    let mut out = Vec::new();
    mesh.candidates(centre, radius, &mut out);
    let mut sorted = out.clone();
    sorted.sort_unstable();
    sorted.dedup();
    let cell = mesh.cell_size();
    assert_eq!(
        sorted.len(),
        out.len(),
        "{at}: a triangle visited twice, cell {cell}"
    );
    for t in 0..mesh.triangles().len() as u32 {
        if (centre - mesh.closest_point(t, centre).0).norm() < radius {
            assert!(
                sorted.binary_search(&t).is_ok(),
                "{at}: triangle {t} missed, cell {cell}"
            );
        }
    }
}

fn to_parry(p: &Vec3) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

fn region_of(location: TrianglePointLocation) -> Region {
    match location {
        TrianglePointLocation::OnVertex(i) => Region::Vertex(i as u8),
        // parry's edge 2 is A-C, gbpm's is C-A: the same two vertices.
        TrianglePointLocation::OnEdge(i, _) => Region::Edge(i as u8),
        TrianglePointLocation::OnFace(..) => Region::Face,
        TrianglePointLocation::OnSolid => panic!("solid projection asked for none"),
    }
}

#[test]
fn contacts_match_parry_and_the_brute_force_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261218);
    let mut checked = [0usize; 3]; // touching, not touching, with several contacts
    for case in cases(&mut rng) {
        for trial in 0..2 {
            let (vertices, rot, shift) = transform(&mut rng, &case);
            let mut mesh =
                TriMesh::from_triangles(vertices.clone(), case.triangles.clone()).unwrap();
            let parry = ParryMesh::new(
                vertices.iter().map(to_parry).collect(),
                case.triangles.clone(),
            )
            .unwrap();
            let magnitude = vertices.iter().map(|p| p.abs().max()).fold(0.0, Real::max);
            let tol = TOL * magnitude;
            let cells = [rng.gen_range(0.05..0.6), 1e-6, 10.0];
            mesh.index(cells[0]).unwrap();
            let mut others = Vec::new();
            for &cell in &cells[1..] {
                let mut m = mesh.clone();
                m.index(cell).unwrap();
                others.push(m);
            }
            let (lo, hi) = vertices
                .iter()
                .fold((vertices[0], vertices[0]), |(lo, hi), p| {
                    (lo.inf(p), hi.sup(p))
                });
            let mut out = Vec::new();
            for s in 0..1500 {
                let radius = 10f64.powf(rng.gen_range(-2.0..-0.3));
                let centre = if s % 2 == 0 {
                    Vec3::from_fn(|k, _| rng.gen_range(lo[k] - radius..hi[k] + radius))
                } else {
                    // Near a point of a triangle drawn uniformly by index, not by area, so
                    // that the slivers and small triangles are hit too.
                    let t = case.triangles[rng.gen_range(0..case.triangles.len())];
                    let (u, w): (Real, Real) = (rng.r#gen(), rng.r#gen());
                    let (u, w) = if u + w > 1.0 {
                        (1.0 - u, 1.0 - w)
                    } else {
                        (u, w)
                    };
                    let [a, b, c] = t.map(|i| vertices[i as usize]);
                    let dir = Vec3::from_fn(|_, _| rng.gen_range(-1.0..1.0));
                    a + (b - a) * u + (c - a) * w + dir * (1.5 * radius)
                };
                let at = format!(
                    "{} trial {trial} sphere {s}: centre {centre:?} radius {radius}",
                    case.name
                );
                out.clear();
                mesh.contacts(&centre, radius, &mut out);

                assert_eq!(
                    out,
                    reference(&mesh, &centre, radius),
                    "{at}: brute-force reference"
                );
                for m in [&mesh].into_iter().chain(&others) {
                    check_candidates(m, &centre, radius, &at);
                    let mut again = Vec::new();
                    m.contacts(&centre, radius, &mut again);
                    assert_eq!(out, again, "{at}: cell size {}", m.cell_size());
                }

                let (proj, (tri, location)) =
                    parry.project_local_point_and_get_location(to_parry(&centre), false);
                let q = v(proj.point.x, proj.point.y, proj.point.z);
                let d = (centre - q).norm();
                if (d - radius).abs() <= 1e-9 * radius {
                    continue; // grazing: either answer is right within rounding
                }
                if d > radius {
                    assert!(
                        out.is_empty(),
                        "{at}: parry distance {d} > radius, got {out:?}"
                    );
                    checked[1] += 1;
                    continue;
                }
                let near = out
                    .iter()
                    .max_by(|a, b| a.overlap.total_cmp(&b.overlap))
                    .unwrap_or_else(|| panic!("{at}: parry distance {d} < radius, no contact"));
                let ours = radius - near.overlap;
                assert!(
                    (ours - d).abs() <= tol,
                    "{at}: distance {ours} != parry {d}"
                );
                assert!(
                    (near.point - q).norm() <= tol,
                    "{at}: point {:?} != parry {q:?}",
                    near.point
                );
                if d > 1e-6 * magnitude {
                    let n = (centre - q) / d;
                    assert!(
                        (near.normal - n).norm() <= tol / d,
                        "{at}: normal {:?} != {n:?}",
                        near.normal
                    );
                }
                assert_eq!(
                    near.feature,
                    mesh.feature(tri, region_of(location)),
                    "{at}: feature (parry triangle {tri})"
                );

                let local = rot.inverse() * (centre - shift);
                let once = match case.at_most_once {
                    AtMostOnce::No => false,
                    AtMostOnce::Always => true,
                    AtMostOnce::OutsideUnitBall => local.norm() > 1.0 && radius < 0.3,
                };
                if once {
                    assert_eq!(out.len(), 1, "{at}: one touch, {out:?}");
                }
                checked[0] += 1;
                checked[2] += (out.len() > 1) as usize;
            }
        }
    }
    // The draws reach every branch, many times.
    assert!(checked.iter().all(|&n| n > 200), "{checked:?}");
}

#[test]
fn the_tiniest_cells_are_capped_and_far_spheres_find_nothing() {
    let (vs, ts) = icosphere(1);
    let mut mesh = TriMesh::from_triangles(vs, ts).unwrap();
    mesh.index(1e-12).unwrap();
    let cells: usize = mesh.grid_dims().iter().product();
    assert!(cells <= gbpm::mesh::MAX_CELLS, "{cells}");
    let mut out = Vec::new();
    for centre in [v(5., 0., 0.), v(0., -1e200, 0.), v(1e308, 1e308, -1e308)] {
        mesh.contacts(&centre, 0.5, &mut out);
    }
    assert!(out.is_empty(), "{out:?}");
    mesh.contacts(&v(0., 0., 1.2), 0.5, &mut out);
    assert_eq!(out.len(), 1);
    // A sphere swallowing the mesh from its centre touches every face.
    out.clear();
    mesh.contacts(&v(0., 0., 0.), 1e300, &mut out);
    assert_eq!(out.len(), 80);
}

// ---- STL ----

/// A tetrahedron with outward normals, coordinates exact in f32.
fn tetrahedron() -> Vec<[[f32; 3]; 3]> {
    let p = [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.], [0., 0., 1.5]];
    [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
        .iter()
        .map(|t: &[usize; 3]| t.map(|i| p[i]))
        .collect()
}

fn write_binary(path: &std::path::Path, facets: &[[[f32; 3]; 3]]) {
    let mesh: Vec<stl_io::Triangle> = facets
        .iter()
        .map(|f| stl_io::Triangle {
            // A wrong stored normal: normals must come from the vertex order.
            normal: stl_io::Normal::new([0.0, 0.0, 1.0]),
            vertices: f.map(stl_io::Vertex::new),
        })
        .collect();
    let mut file = std::fs::File::create(path).unwrap();
    stl_io::write_stl(&mut file, mesh.iter()).unwrap();
}

/// stl_io writes binary only: the ASCII file is written by hand.
fn write_ascii(path: &std::path::Path, facets: &[[[f32; 3]; 3]]) {
    let mut s = String::from("solid test\n");
    for f in facets {
        s += "  facet normal 0 0 1\n    outer loop\n";
        for p in f {
            s += &format!("      vertex {:e} {:e} {:e}\n", p[0], p[1], p[2]);
        }
        s += "    endloop\n  endfacet\n";
    }
    s += "endsolid test\n";
    std::fs::write(path, s).unwrap();
}

fn check_tetrahedron(mesh: &TriMesh, scale: Real) {
    let facets = tetrahedron();
    assert_eq!(mesh.vertices().len(), 4, "welded");
    assert_eq!(mesh.triangles().len(), 4);
    assert_eq!(mesh.n_edges(), 6);
    for (t, f) in facets.iter().enumerate() {
        let got = mesh.triangles()[t].map(|i| mesh.vertices()[i as usize]);
        let want = f.map(|p| v(p[0] as Real, p[1] as Real, p[2] as Real) * scale);
        assert_eq!(got, want, "triangle {t}");
    }
    // Outward: the face z = 0 points down, whatever the file's normal said.
    assert_eq!(mesh.normal(0), v(0., 0., -1.));
    for e in 0..6 {
        assert_eq!(mesh.edge_triangles(e).len(), 2);
    }
}

#[test]
fn stl_round_trip_ascii_and_binary() {
    let dir = tempfile::tempdir().unwrap();
    let (bin, ascii) = (dir.path().join("t.stl"), dir.path().join("t_ascii.stl"));
    write_binary(&bin, &tetrahedron());
    write_ascii(&ascii, &tetrahedron());
    check_tetrahedron(&TriMesh::from_stl(&bin, 1.0).unwrap(), 1.0);
    check_tetrahedron(&TriMesh::from_stl(&ascii, 1.0).unwrap(), 1.0);
    check_tetrahedron(&TriMesh::from_stl(&ascii, 0.001).unwrap(), 0.001);

    // A binary file whose header begins with a line "solid ...", as some exporters write
    // (stl_io alone would take it for ASCII).
    let mut bytes = std::fs::read(&bin).unwrap();
    bytes[..14].copy_from_slice(b"solid binary\r\n");
    let solid = dir.path().join("solid_header.stl");
    std::fs::write(&solid, bytes).unwrap();
    check_tetrahedron(&TriMesh::from_stl(&solid, 1.0).unwrap(), 1.0);

    // -0 and +0 weld.
    let mut facets = tetrahedron();
    facets[1][0] = [-0.0, 0.0, -0.0];
    write_binary(&bin, &facets);
    check_tetrahedron(&TriMesh::from_stl(&bin, 1.0).unwrap(), 1.0);
}

#[test]
fn bad_stl_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name);
    let error = |p: &std::path::Path| TriMesh::from_stl(p, 1.0).unwrap_err().to_string();

    let missing = path("missing.stl");
    let m = error(&missing);
    assert!(
        m.contains("missing.stl") && m.contains("No such file"),
        "{m}"
    );

    std::fs::write(path("empty.stl"), b"").unwrap();
    let m = error(&path("empty.stl"));
    assert!(
        m.contains("empty.stl: not an ASCII or binary STL file"),
        "{m}"
    );

    std::fs::write(path("no_facet.stl"), b"solid x\nendsolid x\n").unwrap();
    let m = error(&path("no_facet.stl"));
    assert!(m.ends_with("no_facet.stl: the mesh has no triangle"), "{m}");
    write_binary(&path("no_facet_bin.stl"), &[]);
    let m = error(&path("no_facet_bin.stl"));
    assert!(
        m.ends_with("no_facet_bin.stl: the mesh has no triangle"),
        "{m}"
    );

    let mut f = std::fs::File::create(path("garbage.stl")).unwrap();
    f.write_all(b"solid x\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 zero\n")
        .unwrap();
    drop(f);
    let m = error(&path("garbage.stl"));
    assert!(
        m.contains("garbage.stl: triangle 0: unreadable facet"),
        "{m}"
    );

    // A binary file cut in its third facet.
    write_binary(&path("cut.stl"), &tetrahedron());
    let bytes = std::fs::read(path("cut.stl")).unwrap();
    std::fs::write(path("cut.stl"), &bytes[..84 + 50 * 2 + 20]).unwrap();
    let m = error(&path("cut.stl"));
    assert!(m.contains("cut.stl: triangle 2: unreadable facet"), "{m}");

    let mut facets = tetrahedron();
    facets[2][1] = facets[2][2];
    write_binary(&path("degenerate.stl"), &facets);
    let m = error(&path("degenerate.stl"));
    assert!(
        m.contains("degenerate.stl: triangle 2: degenerate (zero-area) triangle"),
        "{m}"
    );
    let mut facets = tetrahedron();
    facets[3][1] = [0.5, 0.5, 0.0];
    facets[3][2] = [1.0, 1.0, 0.0];
    write_ascii(&path("collinear.stl"), &facets);
    let m = error(&path("collinear.stl"));
    assert!(m.contains("collinear.stl: triangle 3: degenerate"), "{m}");

    let mut facets = tetrahedron();
    facets[1][2][0] = f32::NAN;
    write_binary(&path("nan.stl"), &facets);
    let m = error(&path("nan.stl"));
    assert!(
        m.contains("nan.stl: triangle 1: vertex 2 has a non-finite coordinate"),
        "{m}"
    );

    write_binary(&path("ok.stl"), &tetrahedron());
    let m = TriMesh::from_stl(path("ok.stl"), -1.0)
        .unwrap_err()
        .to_string();
    assert!(m.contains("ok.stl: scale -1 must be finite and > 0"), "{m}");
}
