//! terrain-import: slope geometry into raindem.
//!
//! What a scenario calls:
//! - [`import`] / [`import_bytes`]: read an STL (binary or ASCII), OBJ, PLY (ASCII or
//!   binary) or ESRI ASCII grid into one [`TriMesh`] (metres, Z up), checked and
//!   safely repaired, with a [`RepairReport`] of what was changed;
//! - [`nanping::NanpingSlope`]: the deterministic reconstruction of the paper's
//!   Nanping slope (bed, retaining wall, road, ground surface);
//! - [`terrain_source::TerrainSource`]: what a slope gives a scenario (bed, ground,
//!   facet groups), implemented by [`terrain_source::TerrainFiles`] (a bed and a
//!   ground file) and by the Nanping slope;
//! - [`sphere_fill::fill_body`]: non-overlapping spheres between a bed and a ground
//!   surface, ready to be settled by dem-core;
//! - [`rain_surface::rain_catchment`]: the true rain surface by vertical ray casting
//!   (per-particle catchment area), [`rain_surface::exposed_particles`] (which of the
//!   rained particles are the free surface, not interior grains a ray reached through
//!   a gap), and [`rain_surface::contact_count_surface`], the
//!   paper's heuristic kept for comparison.
//!
//! The crate does not depend on dem-core: spheres go out as plain positions and radii.

pub mod error;
pub mod esri_grid;
pub mod file_problem;
pub mod height_field;
pub mod mesh;
pub mod mesh_check;
pub mod nanping;
mod obj;
mod ply;
pub mod rain_surface;
pub mod sphere_fill;
pub mod stl;
pub mod terrain_source;

pub use error::ImportError;
pub use file_problem::FileProblem;
pub use mesh::{import, import_bytes, ImportOptions, Imported, MeshFormat, TriMesh, UpAxis};
pub use mesh_check::RepairReport;
pub use terrain_source::{FacetGroup, TerrainFiles, TerrainSource};
