//! The exact closest point of a triangle to a point, with the feature it lies on.

use crate::Vec3;

/// Where on a triangle its closest point lies, in the triangle's own numbering: vertex `k` is
/// its `k`-th corner, edge `k` joins vertices `k` and `(k + 1) % 3` (so edge 2 is C-A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Region {
    /// The interior of the face (all three barycentric coordinates > 0).
    Face,
    /// The interior of edge `k`.
    Edge(u8),
    /// Vertex `k`.
    Vertex(u8),
}

/// The point of triangle `abc` closest to `p`, and the region it lies in.
///
/// Ericson's Voronoi-region test (Real-Time Collision Detection, 5.1.5): the vertex regions by
/// dot products, then the edge regions, then the face. The edge tests use the barycentric
/// numerators as triple products `n . (e x q)` rather than differences of products of dots,
/// which cancel catastrophically on sliver triangles. A point exactly on a region's boundary
/// goes to the lower-dimensional feature (edge before face), so the face region is the open
/// interior. The triangle must not be degenerate (the constructors of
/// [`TriMesh`](super::TriMesh) reject zero-area triangles).
pub fn closest_point_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> (Vec3, Region) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (*a, Region::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (*b, Region::Vertex(1));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (*c, Region::Vertex(2));
    }

    let n = ab.cross(&ac);
    // vc, vb, va: the (scaled) barycentric coordinates of c, b, a of p's projection.
    let vc = n.dot(&ab.cross(&ap));
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, Region::Edge(0));
    }
    let vb = n.dot(&cp.cross(&ac));
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, Region::Edge(2));
    }
    let bc = c - b;
    let va = n.dot(&bc.cross(&bp));
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + bc * w, Region::Edge(1));
    }
    let denom = va + vb + vc;
    let v = vb / denom;
    let w = vc / denom;
    (a + ab * v + ac * w, Region::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> [Vec3; 3] {
        [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn every_region_of_a_right_triangle() {
        let [a, b, c] = tri();
        let cases = [
            (
                Vec3::new(0.2, 0.2, 1.0),
                Vec3::new(0.2, 0.2, 0.0),
                Region::Face,
            ),
            (
                Vec3::new(0.5, -1.0, 1.0),
                Vec3::new(0.5, 0.0, 0.0),
                Region::Edge(0),
            ),
            (
                Vec3::new(1.0, 1.0, -2.0),
                Vec3::new(0.5, 0.5, 0.0),
                Region::Edge(1),
            ),
            (
                Vec3::new(-1.0, 0.5, 0.0),
                Vec3::new(0.0, 0.5, 0.0),
                Region::Edge(2),
            ),
            (Vec3::new(-1.0, -1.0, 3.0), a, Region::Vertex(0)),
            (Vec3::new(2.0, -0.5, 0.0), b, Region::Vertex(1)),
            (Vec3::new(-0.5, 2.0, 0.0), c, Region::Vertex(2)),
        ];
        for (p, q, region) in cases {
            let (got, r) = closest_point_on_triangle(&p, &a, &b, &c);
            assert_eq!(r, region, "{p:?}");
            assert!((got - q).norm() < 1e-15, "{p:?}: {got:?} != {q:?}");
        }
    }

    #[test]
    fn a_point_over_an_edge_is_on_the_edge_not_the_face() {
        let [a, b, c] = tri();
        let (_, r) = closest_point_on_triangle(&Vec3::new(0.5, 0.0, 1.0), &a, &b, &c);
        assert_eq!(r, Region::Edge(0));
    }

    #[test]
    fn a_sliver_keeps_its_closest_point_on_the_triangle() {
        // Height 1e-9 over a base of 1: the projection of a point over the sliver.
        let (a, b, c) = (
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.5, 1e-9, 0.0),
        );
        let (q, r) = closest_point_on_triangle(&Vec3::new(0.5, 0.5e-9, 0.3), &a, &b, &c);
        assert_eq!(r, Region::Face);
        assert!((q - Vec3::new(0.5, 0.5e-9, 0.0)).norm() < 1e-15);
        let p = Vec3::new(0.25, 1.0, 0.0);
        let (q, r) = closest_point_on_triangle(&p, &a, &b, &c);
        assert_eq!(r, Region::Edge(2));
        let ac = c - a;
        let on_ac = a + ac * (ac.dot(&(p - a)) / ac.norm_squared());
        assert!((q - on_ac).norm() < 1e-15, "{q:?} != {on_ac:?}");
    }
}
