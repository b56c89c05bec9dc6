//! Closest point of a triangle to a point, with the feature it lies on (Ericson's
//! Voronoi regions): the one implementation lives in the `geometry` crate
//! (`crates/geometry/src/closest_point_triangle.rs`), shared with terrain-import's
//! plan queries; this module names it for dem-core's wall code.

pub use geometry::closest_point_triangle::{closest_point_on_triangle, TriangleFeature};
