//! The one triangle-mesh type every reader produces, the import options (unit scale,
//! up axis, facet groups) and the import entry points.
//!
//! Inside the crate every mesh is in metres with Z up. A file in millimetres is read
//! with `unit_scale_m = 0.001`; a Y-up file (many CAD and graphics exports) is turned
//! Z-up by the rotation of +90° about the X axis, (x, y, z) ↦ (x, −z, y), which keeps
//! the handedness and so the triangle orientation.
//!
//! Import pipeline ([`import`], [`import_bytes`]):
//! 1. the format reader parses the bytes into vertices and triangles, reporting
//!    unreadable, truncated or non-finite records with their line or record;
//! 2. the unit scale and the up-axis rotation are applied, and a coordinate beyond
//!    ±[`MAX_COORDINATE_M`] is refused;
//! 3. [`crate::mesh_check::check_and_repair`] removes degenerate and duplicate
//!    triangles, refuses non-manifold edges and makes the orientation consistent,
//!    listing every repair in the returned [`RepairReport`].

use std::path::Path;

use glam::DVec3;

use crate::error::ImportError;
use crate::file_problem::FileProblem;
use crate::mesh_check::{check_and_repair, RepairReport};

/// The largest coordinate magnitude an imported mesh may have, in metres: 10⁶ km, far
/// beyond any terrain (the Earth is 1.3 × 10⁷ m across, UTM northings stay below 10⁷ m),
/// so a coordinate past it is a wrong unit scale or a garbled file. It also keeps every
/// product the checks form (squared edge lengths, cross products) finite.
pub const MAX_COORDINATE_M: f64 = 1e9;

/// Facet group of the sliding bed (the surface particles rest on) in generated and
/// grouped meshes.
pub const GROUP_BED: u32 = 0;
/// Facet group of the retaining wall's soil-side face: the force on these facets is
/// the wall's earth pressure.
pub const GROUP_WALL: u32 = 1;
/// Facet group of the wall's crest and road-side face.
pub const GROUP_WALL_FRONT: u32 = 2;
/// Facet group of the road surface at the toe.
pub const GROUP_ROAD: u32 = 3;

/// A triangle mesh in metres, Z up.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions in metres.
    pub vertices: Vec<DVec3>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from the side the
    /// normal points to.
    pub triangles: Vec<[u32; 3]>,
    /// Facet group id per triangle (same length as `triangles`), when the source
    /// carries groups (OBJ groups/objects, PLY, STL attribute words on request).
    pub groups: Option<Vec<u32>>,
}

impl TriMesh {
    /// The three corners of triangle `t` in metres.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Unnormalised normal of triangle `t` (length = twice the area, m²).
    pub fn area_normal(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.corners(t);
        (b - a).cross(c - a)
    }

    /// Area of triangle `t` in m².
    pub fn triangle_area_m2(&self, t: usize) -> f64 {
        0.5 * self.area_normal(t).length()
    }

    /// Gradient of triangle `t` in degrees: the angle between its plane and the
    /// horizontal (0 flat, 90 vertical).
    pub fn gradient_deg(&self, t: usize) -> f64 {
        let n = self.area_normal(t);
        let len = n.length();
        if len == 0.0 {
            return 0.0;
        }
        (n.z.abs() / len).clamp(0.0, 1.0).acos().to_degrees()
    }

    /// Facet group of triangle `t` ([`GROUP_BED`] when the mesh has no groups).
    pub fn group(&self, t: usize) -> u32 {
        self.groups.as_ref().map_or(GROUP_BED, |g| g[t])
    }

    /// Indices of the triangles in facet group `group`.
    pub fn triangles_in_group(&self, group: u32) -> Vec<usize> {
        (0..self.triangles.len())
            .filter(|&t| self.group(t) == group)
            .collect()
    }

    /// The facets of one group as a mesh of their own (all vertices kept, no groups).
    pub fn group_only(&self, group: u32) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            triangles: self
                .triangles_in_group(group)
                .iter()
                .map(|&t| self.triangles[t])
                .collect(),
            groups: None,
        }
    }

    /// Axis-aligned bounds (min, max) in metres; `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let first = *self.vertices.first()?;
        Some(
            self.vertices
                .iter()
                .fold((first, first), |(lo, hi), &v| (lo.min(v), hi.max(v))),
        )
    }

    /// Appends `other`, giving all its triangles facet group `group` (existing
    /// triangles keep theirs, or get [`GROUP_BED`] if this mesh had none).
    pub fn append_with_group(&mut self, other: &TriMesh, group: u32) {
        let base = self.vertices.len() as u32;
        let mut groups = self
            .groups
            .take()
            .unwrap_or_else(|| vec![GROUP_BED; self.triangles.len()]);
        self.vertices.extend_from_slice(&other.vertices);
        for t in &other.triangles {
            self.triangles.push([t[0] + base, t[1] + base, t[2] + base]);
            groups.push(group);
        }
        self.groups = Some(groups);
    }

    /// Checks that every index refers to a vertex, every coordinate is finite and the
    /// group list (if any) has one id per triangle. `name` names the mesh in the error.
    /// Meshes from [`import`] always pass; call this on meshes built by hand before
    /// handing them to the fill or the rain surface (which call it themselves).
    pub fn validate(&self, name: &str) -> Result<(), ImportError> {
        let path = Path::new(name);
        for (i, v) in self.vertices.iter().enumerate() {
            if let Some(c) = v.to_array().into_iter().find(|c| !c.is_finite()) {
                return Err(ImportError::NonFinite {
                    path: path.to_path_buf(),
                    location: format!("vertex {i}"),
                    value: c,
                });
            }
        }
        let nv = self.vertices.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= nv) {
                return Err(ImportError::parse(
                    path,
                    format!("triangle record {t}"),
                    format!("refers to vertex {i}, but the mesh has {nv} vertices"),
                ));
            }
        }
        if let Some(g) = &self.groups {
            if g.len() != self.triangles.len() {
                return Err(ImportError::parse(
                    path,
                    "facet groups",
                    format!(
                        "{} group ids for {} triangles",
                        g.len(),
                        self.triangles.len()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Total area of the triangles in m².
    pub fn area_m2(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| self.triangle_area_m2(t))
            .sum()
    }
}

/// Which axis of the file points up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UpAxis {
    /// Z up (GIS, CloudCompare, PFC): kept as is. The default.
    #[default]
    Z,
    /// Y up (many graphics and CAD exports): rotated +90° about X, (x, y, z) ↦ (x, −z, y).
    Y,
}

/// A supported file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII (detected from the content).
    Stl,
    /// Wavefront OBJ.
    Obj,
    /// PLY, ASCII or binary of either byte order.
    Ply,
    /// ESRI ASCII grid (`.asc`), turned into two triangles per valid cell.
    EsriAsciiGrid,
}

impl MeshFormat {
    /// The format for a file name's extension (case-insensitive), if supported.
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(MeshFormat::Stl),
            "obj" => Some(MeshFormat::Obj),
            "ply" => Some(MeshFormat::Ply),
            "asc" => Some(MeshFormat::EsriAsciiGrid),
            _ => None,
        }
    }
}

/// How to read a terrain file.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// Metres per file unit. Default 1.0 (the file is in metres); 0.001 for millimetres.
    /// Must be finite and positive.
    pub unit_scale_m: f64,
    /// Which axis of the file points up. Default [`UpAxis::Z`].
    pub up_axis: UpAxis,
    /// Binary STL only: read each facet's 16-bit attribute word as its facet group.
    /// Default false, because many exporters put colours there. The generated Nanping
    /// `bed.stl` stores its groups ([`GROUP_BED`], [`GROUP_WALL`], ...) this way.
    pub stl_attribute_is_group: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            unit_scale_m: 1.0,
            up_axis: UpAxis::Z,
            stl_attribute_is_group: false,
        }
    }
}

/// A mesh as a reader leaves it: raw positions (file units, file axes), triangles
/// indexing them, and optional groups. Crate-internal.
#[derive(Debug, Default)]
pub(crate) struct RawMesh {
    pub vertices: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub groups: Option<Vec<u32>>,
}

/// A mesh read and checked, with the list of repairs made.
#[derive(Clone, Debug)]
pub struct Imported {
    /// The mesh in metres, Z up.
    pub mesh: TriMesh,
    /// What was repaired (empty when the file was clean).
    pub report: RepairReport,
}

/// Reads, converts and checks the terrain file at `path`; the format comes from the
/// extension (`.stl`, `.obj`, `.ply`, `.asc`). A path that is not a regular file (a
/// directory, a link that leads nowhere, a device) is refused before it is read, with
/// what it is ([`crate::file_problem`]).
pub fn import(path: &Path, options: &ImportOptions) -> Result<Imported, ImportError> {
    let unreadable = |problem| ImportError::File {
        path: path.to_path_buf(),
        problem,
    };
    if let Some(problem) = FileProblem::of(path) {
        return Err(unreadable(problem));
    }
    let format = MeshFormat::from_path(path).ok_or_else(|| ImportError::UnknownFormat {
        path: path.to_path_buf(),
        extension: path
            .extension()
            .map(|e| e.to_string_lossy().into_owned())
            .unwrap_or_default(),
    })?;
    let bytes = std::fs::read(path).map_err(|source| unreadable(FileProblem::Io { source }))?;
    import_bytes(&bytes, format, path, options)
}

/// Reads, converts and checks terrain data held in memory; `source_name` is the name
/// used in error messages (usually the file it came from).
pub fn import_bytes(
    bytes: &[u8],
    format: MeshFormat,
    source_name: &Path,
    options: &ImportOptions,
) -> Result<Imported, ImportError> {
    if !(options.unit_scale_m.is_finite() && options.unit_scale_m > 0.0) {
        return Err(ImportError::param(
            "unit_scale_m",
            options.unit_scale_m,
            "metres per file unit must be finite and > 0 (1 for metres, 0.001 for millimetres)",
        ));
    }
    let raw = match format {
        MeshFormat::Stl => crate::stl::read_stl(bytes, source_name, options)?,
        MeshFormat::Obj => crate::obj::read_obj(bytes, source_name)?,
        MeshFormat::Ply => crate::ply::read_ply(bytes, source_name)?,
        MeshFormat::EsriAsciiGrid => {
            crate::esri_grid::EsriGrid::parse(bytes, source_name)?.to_raw_mesh()
        }
    };
    finish(raw, source_name, options)
}

/// Steps 2 and 3 of the pipeline: scale, rotate, check.
fn finish(raw: RawMesh, path: &Path, options: &ImportOptions) -> Result<Imported, ImportError> {
    let s = options.unit_scale_m;
    let mut vertices = Vec::with_capacity(raw.vertices.len());
    for (i, v) in raw.vertices.iter().enumerate() {
        // A finite file value times the scale can overflow, or land far outside any
        // terrain (a wrong unit scale): refused before any arithmetic on the mesh.
        for (axis, file_value) in v.to_array().into_iter().enumerate() {
            let metres = file_value * s;
            if metres.is_nan() || metres.abs() > MAX_COORDINATE_M {
                return Err(ImportError::OutOfRange {
                    path: path.to_path_buf(),
                    location: format!("vertex {i}, file {}", ["x", "y", "z"][axis]),
                    file_value,
                    unit_scale_m: s,
                    metres,
                });
            }
        }
        vertices.push(match options.up_axis {
            UpAxis::Z => *v * s,
            UpAxis::Y => DVec3::new(v.x, -v.z, v.y) * s,
        });
    }
    let mesh = TriMesh {
        vertices,
        triangles: raw.triangles,
        groups: raw.groups,
    };
    let (mesh, report) = check_and_repair(mesh, path)?;
    Ok(Imported { mesh, report })
}
