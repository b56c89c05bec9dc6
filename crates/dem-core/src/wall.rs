//! Triangle-mesh walls: the sliding bed, the retaining wall, the shear box.
//!
//! A wall is a rigid triangle mesh that may translate at a set velocity (the servo
//! of a shear-box platen sets it between steps). Its facets carry a group id so the
//! force on part of a wall — a retaining wall's gauge, a shear box half — can be read
//! on its own. Vertices are welded on construction (bitwise-equal coordinates become
//! one vertex), so facets that share an edge share its vertex indices: that is what
//! the feature rule of `contact_sphere_trimesh.rs` needs to count one touch once.
//!
//! The facets sit in parry's bounding-volume hierarchy (`parry3d-f64` `TriMesh`), which
//! is queried only when the neighbour lists are rebuilt, never in the per-step loop.

use crate::error::DemError;
use crate::params::WallMaterial;
use glam::DVec3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::TriMesh;

/// Handle of a wall in a [`crate::World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct WallId(pub u16);

/// A rigid, translating triangle-mesh wall.
#[derive(Clone)]
pub struct TriMeshWall {
    pub(crate) name: String,
    /// Welded vertices in the wall's own frame, m.
    pub(crate) vertices: Vec<DVec3>,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) groups: Vec<u32>,
    pub(crate) group_count: usize,
    pub(crate) mesh: TriMesh,
    /// Translation of the wall's frame, m.
    pub(crate) offset: DVec3,
    /// Velocity of the wall, m/s.
    pub(crate) velocity: DVec3,
    pub(crate) material: WallMaterial,
    /// Force exerted by the particles on the wall in the last step, N.
    pub(crate) force: DVec3,
    /// The same, per facet group, N.
    pub(crate) group_force: Vec<DVec3>,
}

impl std::fmt::Debug for TriMeshWall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TriMeshWall")
            .field("name", &self.name)
            .field("vertices", &self.vertices.len())
            .field("triangles", &self.triangles.len())
            .field("groups", &self.group_count)
            .field("offset", &self.offset)
            .field("velocity", &self.velocity)
            .finish()
    }
}

impl TriMeshWall {
    /// Builds a wall from vertices (m) and triangles, with an optional facet group per
    /// triangle (dense ids 0..G; default all 0). Refuses an empty mesh, non-finite
    /// vertices, out-of-range indices and zero-area triangles, naming the record.
    pub fn new(
        name: impl Into<String>,
        vertices: Vec<DVec3>,
        triangles: Vec<[u32; 3]>,
        groups: Option<Vec<u32>>,
        material: WallMaterial,
    ) -> Result<Self, DemError> {
        let name = name.into();
        let bad = |reason: String| DemError::InvalidWall {
            wall: name.clone(),
            reason,
        };
        material.validate(&name)?;
        if triangles.is_empty() {
            return Err(bad("the mesh has no triangles; give at least one".into()));
        }
        if let Some(k) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "vertex {k} has a non-finite coordinate {:?}; fix or remove it",
                vertices[k].to_array()
            )));
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(bad(format!(
                    "triangle {t} names vertex {i} but there are only {} vertices",
                    vertices.len()
                )));
            }
        }
        let groups = groups.unwrap_or_else(|| vec![0; triangles.len()]);
        if groups.len() != triangles.len() {
            return Err(bad(format!(
                "{} facet groups given for {} triangles; give one per triangle",
                groups.len(),
                triangles.len()
            )));
        }
        let (vertices, triangles) = weld(vertices, triangles);
        for (t, tri) in triangles.iter().enumerate() {
            let [a, b, c] = tri.map(|i| vertices[i as usize]);
            let area2 = (b - a).cross(c - a).length();
            let scale = (b - a).length_squared().max((c - a).length_squared());
            let degenerate = area2.is_nan() || area2 <= 1e-12 * scale;
            if degenerate || tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(bad(format!(
                    "triangle {t} has zero area (degenerate); remove it or repair the mesh"
                )));
            }
        }
        let group_count = groups.iter().copied().max().unwrap_or(0) as usize + 1;
        let mesh = TriMesh::new(vertices.clone(), triangles.clone())
            .map_err(|e| bad(format!("cannot index the mesh: {e}")))?;
        Ok(Self {
            name,
            vertices,
            triangles,
            groups,
            group_count,
            mesh,
            offset: DVec3::ZERO,
            velocity: DVec3::ZERO,
            material,
            force: DVec3::ZERO,
            group_force: vec![DVec3::ZERO; group_count],
        })
    }

    /// A planar quadrilateral wall of two triangles: corner, corner + e1, corner + e1 +
    /// e2, corner + e2 (m). Its normal is e1 × e2; spheres touch it from either side.
    pub fn quad(
        name: impl Into<String>,
        corner: DVec3,
        e1: DVec3,
        e2: DVec3,
        material: WallMaterial,
    ) -> Result<Self, DemError> {
        let v = vec![corner, corner + e1, corner + e1 + e2, corner + e2];
        Self::new(name, v, vec![[0, 1, 2], [0, 2, 3]], None, material)
    }

    /// The wall's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of facets.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
    /// Number of facet groups.
    pub fn group_count(&self) -> usize {
        self.group_count
    }
    /// Facet group of every triangle.
    pub fn groups(&self) -> &[u32] {
        &self.groups
    }
    /// Current translation of the wall, m.
    pub fn offset(&self) -> DVec3 {
        self.offset
    }
    /// Velocity, m/s.
    pub fn velocity(&self) -> DVec3 {
        self.velocity
    }
    /// The wall's material.
    pub fn material(&self) -> WallMaterial {
        self.material
    }
    /// Force the particles exerted on the wall in the last step, N.
    pub fn force(&self) -> DVec3 {
        self.force
    }
    /// Force on one facet group in the last step, N (zero for an unknown group).
    pub fn group_force(&self, group: u32) -> DVec3 {
        self.group_force
            .get(group as usize)
            .copied()
            .unwrap_or(DVec3::ZERO)
    }
    /// Area of one facet group, m².
    pub fn group_area(&self, group: u32) -> f64 {
        self.triangles
            .iter()
            .zip(&self.groups)
            .filter(|(_, &g)| g == group)
            .map(|(t, _)| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .sum()
    }

    /// Corners of triangle `t` in world coordinates, m.
    #[inline(always)]
    pub(crate) fn corners(&self, t: u32) -> [DVec3; 3] {
        self.triangles[t as usize].map(|i| self.vertices[i as usize] + self.offset)
    }

    /// Triangles whose closest point to `p` (world, m) is within `reach` (m).
    pub(crate) fn candidates_near(&self, p: DVec3, reach: f64, out: &mut Vec<u32>) {
        let local = p - self.offset;
        let aabb = Aabb::new(local - DVec3::splat(reach), local + DVec3::splat(reach));
        let start = out.len();
        for t in self.mesh.bvh().intersect_aabb(&aabb) {
            let [a, b, c] = self.triangles[t as usize].map(|i| self.vertices[i as usize]);
            let (q, _) = crate::closest_point_triangle::closest_point_on_triangle(local, a, b, c);
            if (q - local).length_squared() <= reach * reach {
                out.push(t);
            }
        }
        out[start..].sort_unstable();
    }
}

/// Merges bitwise-equal vertices (deterministic: by sorted coordinates) and remaps
/// the triangles; unreferenced vertices are kept.
fn weld(vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let key = |v: &DVec3| (v.x.to_bits(), v.y.to_bits(), v.z.to_bits());
    let mut order: Vec<u32> = (0..vertices.len() as u32).collect();
    order.sort_by_key(|&i| (key(&vertices[i as usize]), i));
    let mut remap = vec![0u32; vertices.len()];
    let mut out = Vec::with_capacity(vertices.len());
    let mut prev = None;
    for &i in &order {
        let k = key(&vertices[i as usize]);
        if prev != Some(k) {
            out.push(vertices[i as usize]);
            prev = Some(k);
        }
        remap[i as usize] = (out.len() - 1) as u32;
    }
    let tris = triangles
        .into_iter()
        .map(|t| t.map(|i| remap[i as usize]))
        .collect();
    (out, tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat() -> WallMaterial {
        WallMaterial {
            kn_n_per_m: 1e6,
            ks_n_per_m: 1e6,
            friction: 0.5,
            normal_damping_ratio: 0.0,
        }
    }

    #[test]
    fn welding_shares_edges_of_separately_listed_triangles() {
        let v = vec![
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::Y,
        ];
        let w = TriMeshWall::new("floor", v, vec![[0, 1, 2], [3, 4, 5]], None, mat()).unwrap();
        assert_eq!(w.vertices.len(), 4);
        assert_eq!(w.triangles[0][0], w.triangles[1][0]);
        assert_eq!(w.triangles[0][2], w.triangles[1][1]);
        assert!((w.group_area(0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_meshes_are_refused_with_the_record_named() {
        let e = TriMeshWall::new("bed", vec![DVec3::ZERO; 3], vec![], None, mat()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "wall `bed`: the mesh has no triangles; give at least one"
        );
        let v = vec![DVec3::ZERO, DVec3::new(f64::NAN, 0.0, 0.0), DVec3::Y];
        let e = TriMeshWall::new("bed", v, vec![[0, 1, 2]], None, mat()).unwrap_err();
        assert!(
            e.to_string()
                .contains("vertex 1 has a non-finite coordinate"),
            "{e}"
        );
        let v = vec![DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0)];
        let e = TriMeshWall::new("bed", v, vec![[0, 1, 2]], None, mat()).unwrap_err();
        assert!(e.to_string().contains("triangle 0 has zero area"), "{e}");
        let v = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let e = TriMeshWall::new("bed", v, vec![[0, 1, 7]], None, mat()).unwrap_err();
        assert!(e.to_string().contains("names vertex 7"), "{e}");
        let bad = WallMaterial {
            kn_n_per_m: -1.0,
            ..mat()
        };
        let e = TriMeshWall::quad("box", DVec3::ZERO, DVec3::X, DVec3::Y, bad).unwrap_err();
        assert!(e.to_string().contains("kn_n_per_m"), "{e}");
    }
}
