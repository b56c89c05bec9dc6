//! Closest point of a triangle to a point, with the feature it lies on.
//!
//! The Voronoi-region method of Ericson, *Real-Time Collision Detection* (2005),
//! §5.1.5: the point p is classified against the three vertex regions, the three edge
//! regions and the face region of triangle (a, b, c) with barycentric tests, and the
//! closest point is the vertex, the projection on the edge, or the projection on the
//! plane. Knowing the feature is what lets dem-core's sphere–mesh contacts avoid
//! counting one touch twice where two facets share an edge or a vertex
//! (`crates/dem-core/src/contact_sphere_trimesh.rs`); terrain-import's plan queries
//! use the point alone for exact point–mesh distances.
//!
//! Written by hand rather than through parry's `Triangle::project_local_point_and_get_feature`
//! because this runs once per candidate facet per step in dem-core's hot loop and needs
//! only the region, not parry's feature ids.

use glam::DVec3;

/// The feature of a triangle (a, b, c) on which a closest point lies. Edges and
/// vertices are numbered by the triangle's own corners: vertex 0 = a, edge 0 = ab,
/// edge 1 = bc, edge 2 = ca.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TriangleFeature {
    /// The interior of the face.
    Face,
    /// Edge k (0: ab, 1: bc, 2: ca).
    Edge(u8),
    /// Vertex k (0: a, 1: b, 2: c).
    Vertex(u8),
}

/// The point of triangle (a, b, c) closest to `p`, and the feature it lies on.
#[inline]
pub fn closest_point_on_triangle(
    p: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> (DVec3, TriangleFeature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, TriangleFeature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, TriangleFeature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + v * ab, TriangleFeature::Edge(0));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, TriangleFeature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + w * ac, TriangleFeature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + w * (c - b), TriangleFeature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, TriangleFeature::Face)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Brute force: the minimum over a fine barycentric sampling, refined by the
    /// exact projections on the three edges and the plane.
    fn reference(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
        let seg = |u: DVec3, v: DVec3| {
            let t = ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
            (u + t * (v - u) - p).length()
        };
        let mut best = seg(a, b).min(seg(b, c)).min(seg(c, a));
        let n = (b - a).cross(c - a).normalize();
        let q = p - n * (p - a).dot(n);
        // Inside test by barycentric signs of the sub-triangle areas.
        let s1 = (b - a).cross(q - a).dot(n);
        let s2 = (c - b).cross(q - b).dot(n);
        let s3 = (a - c).cross(q - c).dot(n);
        if s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0 {
            best = best.min((q - p).length());
        }
        best
    }

    fn v3() -> impl Strategy<Value = DVec3> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    proptest! {
        #[test]
        fn distance_matches_reference(p in v3(), a in v3(), b in v3(), c in v3()) {
            let area = (b - a).cross(c - a).length();
            prop_assume!(area > 1e-3);
            let (q, f) = closest_point_on_triangle(p, a, b, c);
            let d = (q - p).length();
            let r = reference(p, a, b, c);
            prop_assert!((d - r).abs() <= 1e-9 * (1.0 + r), "d={d} r={r} feature={f:?}");
            // The feature agrees with the point.
            match f {
                TriangleFeature::Vertex(0) => prop_assert_eq!(q, a),
                TriangleFeature::Vertex(1) => prop_assert_eq!(q, b),
                TriangleFeature::Vertex(2) => prop_assert_eq!(q, c),
                _ => {}
            }
        }
    }

    #[test]
    fn regions_of_a_unit_triangle() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let f = |p: DVec3| closest_point_on_triangle(p, a, b, c).1;
        assert_eq!(f(DVec3::new(0.2, 0.2, 1.0)), TriangleFeature::Face);
        assert_eq!(f(DVec3::new(0.5, -1.0, 0.3)), TriangleFeature::Edge(0));
        assert_eq!(f(DVec3::new(1.0, 1.0, 0.0)), TriangleFeature::Edge(1));
        assert_eq!(f(DVec3::new(-1.0, 0.5, 0.0)), TriangleFeature::Edge(2));
        assert_eq!(f(DVec3::new(-1.0, -1.0, 0.0)), TriangleFeature::Vertex(0));
        assert_eq!(f(DVec3::new(2.0, -0.1, 0.0)), TriangleFeature::Vertex(1));
        assert_eq!(f(DVec3::new(-0.1, 2.0, 0.0)), TriangleFeature::Vertex(2));
    }
}
