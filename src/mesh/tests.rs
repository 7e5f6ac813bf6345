//! The contact rules on meshes whose answer is known by construction.

use super::*;

fn v(x: Real, y: Real, z: Real) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The unit square in z = 0, split along its diagonal (0,0)-(1,1): triangle 0 below it
/// (x > y), triangle 1 above.
fn square() -> TriMesh {
    let vertices = vec![v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)];
    TriMesh::from_triangles(vertices, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
}

/// `n` triangles around vertex 0 at the origin, in z = 0, the ring of radius 1.
fn fan(n: usize) -> TriMesh {
    let mut vertices = vec![v(0., 0., 0.)];
    for k in 0..n {
        let a = 2.0 * std::f64::consts::PI * k as Real / n as Real;
        vertices.push(v(a.cos(), a.sin(), 0.));
    }
    let triangles = (0..n as u32)
        .map(|k| [0, 1 + k, 1 + (k + 1) % n as u32])
        .collect();
    TriMesh::from_triangles(vertices, triangles).unwrap()
}

/// Two planar faces of two triangles each meeting along the line x = 0, z = `h` (y in
/// [0, 1]), going to z = `h - slope` at x = -1 and x = 1. `slope` > 0: a roof (convex
/// ridge); < 0: a V-groove (concave valley). Normals point up. Triangles: 0, 1 left (1
/// holds the corner (-1, 1)), 2, 3 right (3 holds (0, 1)).
fn crease(h: Real, slope: Real) -> TriMesh {
    let low = h - slope;
    let vertices = vec![
        v(-1., 0., low),
        v(-1., 1., low),
        v(0., 0., h),
        v(0., 1., h),
        v(1., 0., low),
        v(1., 1., low),
    ];
    let (a, b, c, d, e, f) = (0, 1, 2, 3, 4, 5);
    TriMesh::from_triangles(vertices, vec![[a, c, d], [a, d, b], [c, e, f], [c, f, d]]).unwrap()
}

fn contacts(mesh: &TriMesh, centre: Vec3, radius: Real) -> Vec<MeshContact> {
    let mut out = Vec::new();
    mesh.contacts(&centre, radius, &mut out);
    out
}

#[test]
fn a_sphere_over_a_flat_square_touches_it_once() {
    let m = square();
    let c = contacts(&m, v(0.3, 0.7, 0.2), 0.25);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0].feature, Feature::Face(1));
    assert!((c[0].point - v(0.3, 0.7, 0.)).norm() < 1e-15);
    assert!((c[0].normal - v(0., 0., 1.)).norm() < 1e-15);
    assert!((c[0].overlap - 0.05).abs() < 1e-15);
}

#[test]
fn a_sphere_over_the_diagonal_touches_once() {
    let m = square();
    let c = contacts(&m, v(0.5, 0.5, 0.2), 0.25);
    assert_eq!(c.len(), 1, "{c:?}");
    // The same in a rotated, shifted frame, where rounding splits the tie either way.
    let rot = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.2);
    let shift = v(0.123, -4.56, 7.89);
    let vertices: Vec<Vec3> = m.vertices().iter().map(|p| rot * p + shift).collect();
    let tilted = TriMesh::from_triangles(vertices.clone(), m.triangles().to_vec()).unwrap();
    let n = rot * v(0., 0., 1.);
    for i in 1..200 {
        let t = i as Real / 200.0;
        let on_diagonal = vertices[0] + (vertices[2] - vertices[0]) * t;
        for side in [1.0, -1.0] {
            let c = contacts(&tilted, on_diagonal + n * (0.2 * side), 0.25);
            assert_eq!(c.len(), 1, "t = {t}, side {side}: {c:?}");
            assert!((c[0].normal - n * side).norm() < 1e-12);
        }
    }
}

#[test]
fn a_sphere_over_the_shared_vertex_of_a_fan_touches_once() {
    let m = fan(7);
    let c = contacts(&m, v(0., 0., 0.2), 0.3);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0].feature, Feature::Vertex(0));
    assert_eq!(c[0].triangle, 0);
    // Over a ring edge between two triangles, away from the centre: once too.
    let c = contacts(&m, v(0.4, 0.0, 0.1), 0.3);
    assert_eq!(c.len(), 1, "{c:?}");
}

#[test]
fn a_sphere_above_a_ridge_touches_the_ridge_once() {
    let m = crease(0.5, 0.5);
    let c = contacts(&m, v(0., 0.5, 0.7), 0.3);
    assert_eq!(c.len(), 1, "{c:?}");
    let ridge = m.triangle_edges(0)[1];
    assert_eq!(m.edge(ridge), [2, 3]);
    assert_eq!(c[0].feature, Feature::Edge(ridge));
    assert_eq!(c[0].triangle, 0, "the lowest of the two triangles");
    assert!((c[0].normal - v(0., 0., 1.)).norm() < 1e-15);
}

#[test]
fn a_sphere_near_a_ridge_but_over_one_face_touches_that_face_only() {
    let m = crease(0.5, 0.5);
    let n = v(0.5, 0., 1.).normalize();
    let on_face = v(0.1, 0.5, 0.45);
    let centre = on_face + n * 0.2;
    // It reaches the ridge (and the other face's plane) but sits over the right face.
    assert!((centre - v(0., 0.5, 0.5)).norm() < 0.3);
    let c = contacts(&m, centre, 0.3);
    assert_eq!(c.len(), 1, "{c:?}");
    assert_eq!(c[0].feature, Feature::Face(3));
    assert!((c[0].point - on_face).norm() < 1e-15);
    assert!((c[0].normal - n).norm() < 1e-15);
}

#[test]
fn a_sphere_in_a_v_groove_touches_both_faces() {
    let m = crease(0.0, -1.0);
    let c = contacts(&m, v(0., 0.5, 0.3), 0.35);
    assert_eq!(c.len(), 2, "{c:?}");
    assert_eq!(c[0].feature, Feature::Face(0));
    assert_eq!(c[1].feature, Feature::Face(3));
    let d = 0.3 / Real::sqrt(2.0);
    for k in &c {
        assert!((k.overlap - (0.35 - d)).abs() < 1e-15);
    }
}

#[test]
fn the_mesh_is_double_sided() {
    let m = square();
    let c = contacts(&m, v(0.3, 0.7, -0.2), 0.25);
    assert_eq!(c.len(), 1);
    assert!((c[0].normal - v(0., 0., -1.)).norm() < 1e-15);
    // At distance 0 the normal is the triangle's own.
    let c = contacts(&m, v(0.3, 0.7, 0.0), 0.25);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].normal, m.normal(1));
    assert_eq!(m.normal(1), v(0., 0., 1.));
    assert_eq!(c[0].overlap, 0.25);
}

#[test]
fn no_contact_at_exactly_the_radius_far_away_or_for_bad_input() {
    let m = square();
    assert!(contacts(&m, v(0.3, 0.7, 0.25), 0.25).is_empty());
    assert!(contacts(&m, v(10., 10., 10.), 0.25).is_empty());
    assert!(contacts(&m, v(-1e300, 1e300, 0.), 0.25).is_empty());
    assert!(contacts(&m, v(Real::NAN, 0.5, 0.), 0.25).is_empty());
    assert!(contacts(&m, v(0.5, 0.5, 0.), 0.0).is_empty());
    assert!(contacts(&m, v(0.5, 0.5, 0.), Real::INFINITY).is_empty());
    assert!(contacts(&m, v(0.5, 0.5, 0.), Real::NAN).is_empty());
}

#[test]
fn contacts_are_appended_after_what_out_holds() {
    let m = square();
    let mut out = contacts(&m, v(0.3, 0.7, 0.2), 0.25);
    m.contacts(&v(0.7, 0.3, 0.2), 0.25, &mut out);
    assert_eq!(out.len(), 2);
    assert_eq!(out[0].feature, Feature::Face(1));
    assert_eq!(out[1].feature, Feature::Face(0));
}

#[test]
fn a_tiny_cell_is_grown_to_the_cap_and_gives_the_same_contacts() {
    let mut m = crease(0.5, 0.5);
    let centres = [v(0., 0.5, 0.7), v(0.19, 0.5, 0.63), v(-0.9, 0.1, 0.1)];
    let before: Vec<_> = centres.iter().map(|c| contacts(&m, *c, 0.3)).collect();
    m.index(1e-9).unwrap();
    let cells: usize = m.grid_dims().iter().product();
    assert!(cells <= MAX_CELLS && cells > MAX_CELLS / 4, "{cells}");
    assert!(m.cell_size() > 1e-9);
    let after: Vec<_> = centres.iter().map(|c| contacts(&m, *c, 0.3)).collect();
    assert_eq!(before, after);
    m.index(1e3).unwrap();
    assert_eq!(
        m.grid_dims(),
        [2, 1, 1],
        "one cell per axis (two when the side fits exactly)"
    );
    let e = m.index(0.0).unwrap_err().to_string();
    assert_eq!(e, "triangle mesh: cell size 0 must be finite and > 0");
    assert!(m.index(Real::NAN).is_err() && m.index(Real::INFINITY).is_err());
}

#[test]
fn a_cube_has_the_topology_of_a_closed_surface() {
    let vertices = (0..8)
        .map(|i| {
            v(
                (i & 1) as Real,
                ((i >> 1) & 1) as Real,
                ((i >> 2) & 1) as Real,
            )
        })
        .collect();
    let triangles = vec![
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
    let m = TriMesh::from_triangles(vertices, triangles).unwrap();
    assert_eq!(m.n_edges(), 18);
    for e in 0..18 {
        let ts = m.edge_triangles(e);
        assert_eq!(ts.len(), 2, "edge {e}");
        let [a, b] = m.edge(e);
        for &t in ts {
            assert!(m.triangles()[t as usize].contains(&a));
            assert!(m.triangles()[t as usize].contains(&b));
            assert!(m.triangle_edges(t).contains(&e));
        }
    }
    let per_vertex: usize = (0..8).map(|v| m.vertex_triangles(v).len()).sum();
    assert_eq!(per_vertex, 36);
    // Outward normals from the vertex order.
    assert_eq!(m.normal(0), v(0., 0., -1.));
    assert_eq!(m.normal(2), v(0., 0., 1.));
}

#[test]
fn bad_triangles_are_errors_naming_the_triangle() {
    let vs = || vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.), v(2., 0., 0.)];
    let msg = |r: Result<TriMesh>| r.unwrap_err().to_string();
    assert_eq!(
        msg(TriMesh::from_triangles(vs(), vec![])),
        "triangle mesh: the mesh has no triangle"
    );
    let m = msg(TriMesh::from_triangles(vs(), vec![[0, 1, 2], [0, 1, 9]]));
    assert!(
        m.starts_with("triangle mesh: triangle 1: vertex index 9"),
        "{m}"
    );
    let m = msg(TriMesh::from_triangles(vs(), vec![[0, 1, 2], [0, 1, 3]]));
    assert!(
        m.starts_with("triangle mesh: triangle 1: degenerate"),
        "{m}"
    );
    let m = msg(TriMesh::from_triangles(vs(), vec![[0, 1, 1]]));
    assert!(m.contains("triangle 0: degenerate"), "{m}");
    let mut bad = vs();
    bad[2].y = Real::INFINITY;
    let m = msg(TriMesh::from_triangles(bad, vec![[0, 1, 2]]));
    assert!(m.contains("vertex 2 has a non-finite coordinate"), "{m}");
}
