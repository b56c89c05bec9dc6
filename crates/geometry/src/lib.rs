//! geometry: the small pieces of computational geometry that more than one raindem
//! crate needs, kept in one place below all of them (it depends on glam only, so
//! dem-core, terrain-import and the crates above can all use it without naming each
//! other).
//!
//! - [`closest_point_triangle`]: the closest point of a triangle to a point and the
//!   feature (face, edge, vertex) it lies on;
//! - [`cell_grid`]: a uniform grid of cells over a box ([`GridShape`]) and the item
//!   indices sorted into its cells by counting sort ([`CellGrid`]), in plan (D = 2) or
//!   in space (D = 3);
//! - [`mean_sphere_volume`]: the mean volume of a sphere with radius uniform on
//!   [a, b], which sizes a packing;
//! - [`splitmix64`]: the seeded generator every reproducible packing and benchmark
//!   scene draws from.

pub mod cell_grid;
pub mod closest_point_triangle;
pub mod mean_sphere_volume;
pub mod splitmix64;

pub use cell_grid::{CellGrid, GridShape};
pub use closest_point_triangle::{closest_point_on_triangle, TriangleFeature};
pub use mean_sphere_volume::mean_sphere_volume_m3;
pub use splitmix64::SplitMix64;
