//! What a slope bed gives a scenario: the bed mesh the sliding body rests on (with the
//! retaining wall and road where the slope has them), the ground surface that tops the
//! body, and the bed's facet groups (a wall gauge reads the force on one of them).
//!
//! [`TerrainSource`] is the seam between where a slope comes from and the world built
//! on it. Two sources implement it:
//! - [`TerrainFiles`]: a bed file and a ground file (STL, OBJ, PLY or ESRI ASCII
//!   grid), each read, converted and checked by [`crate::import`];
//! - [`crate::nanping::NanpingSlope`]: the reconstructed Nanping slope, generated.
//!
//! Every mesh is in metres with Z up. The bed's triangles face the body (normals up,
//! out of the rock); the ground's face the sky. A ground given as a height raster is
//! handed out triangulated as the importer does it (two triangles per grid cell, see
//! [`crate::esri_grid`]), since the fill and the rain surface work on meshes.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::error::ImportError;
use crate::mesh::{import, ImportOptions, Imported, TriMesh};

/// One facet group of a bed: its id (the value in [`TriMesh::groups`]), what it is,
/// and how many triangles carry it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FacetGroup {
    /// The group id.
    pub id: u32,
    /// What the facets are, in words (`"sliding bed"`, `"retaining wall, soil side"`).
    pub name: String,
    /// Triangles of the bed in the group.
    pub facets: usize,
}

impl fmt::Display for FacetGroup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({}: {} facets)", self.id, self.name, self.facets)
    }
}

/// The groups present on `bed`, ascending by id, each named by `name` (or `group k`
/// where `name` gives none).
pub fn facet_groups_of(
    bed: &TriMesh,
    name: impl Fn(u32) -> Option<&'static str>,
) -> Vec<FacetGroup> {
    let mut counts = std::collections::BTreeMap::<u32, usize>::new();
    for t in 0..bed.triangles.len() {
        *counts.entry(bed.group(t)).or_default() += 1;
    }
    counts
        .into_iter()
        .map(|(id, facets)| FacetGroup {
            id,
            name: name(id).map_or_else(|| format!("group {id}"), str::to_string),
            facets,
        })
        .collect()
}

/// A slope to build a world on.
///
/// The bed and ground are borrowed while the world is assembled, then given up with
/// [`TerrainSource::into_meshes`] so the assembled scene keeps them without a copy.
/// The methods take `self` boxed so that a source chosen at run time (from a scenario
/// file) is used through `Box<dyn TerrainSource>`.
pub trait TerrainSource {
    /// The bed: the surface the body slides on and the walls and road that bound it
    /// (metres, Z up, normals into the body), with a facet group per triangle when the
    /// source has groups ([`crate::mesh::GROUP_BED`] for all otherwise).
    fn bed(&self) -> &TriMesh;

    /// The ground surface, the top of the sliding body (metres, Z up, normals up).
    fn ground(&self) -> &TriMesh;

    /// The bed's facet groups, ascending by id, each with its number of facets.
    /// The default names each group by its number.
    fn facet_groups(&self) -> Vec<FacetGroup> {
        facet_groups_of(self.bed(), |_| None)
    }

    /// What the source assumed about the slope or repaired in it, one line each
    /// (empty when there is nothing to say).
    fn notes(&self) -> Vec<String>;

    /// The bed and the ground, in that order.
    fn into_meshes(self: Box<Self>) -> (TriMesh, TriMesh);
}

/// A slope read from two files: the bed and the ground surface.
#[derive(Clone, Debug)]
pub struct TerrainFiles {
    bed_path: PathBuf,
    ground_path: PathBuf,
    bed: Imported,
    ground: Imported,
}

impl TerrainFiles {
    /// Reads, converts and checks the bed and the ground (formats from the
    /// extensions, as [`crate::import`]), both with the same `options`.
    pub fn load(bed: &Path, ground: &Path, options: &ImportOptions) -> Result<Self, ImportError> {
        Ok(TerrainFiles {
            bed: import(bed, options)?,
            ground: import(ground, options)?,
            bed_path: bed.to_path_buf(),
            ground_path: ground.to_path_buf(),
        })
    }

    /// The bed as imported, with its repair report.
    pub fn bed_import(&self) -> &Imported {
        &self.bed
    }

    /// The ground as imported, with its repair report.
    pub fn ground_import(&self) -> &Imported {
        &self.ground
    }
}

impl TerrainSource for TerrainFiles {
    fn bed(&self) -> &TriMesh {
        &self.bed.mesh
    }

    fn ground(&self) -> &TriMesh {
        &self.ground.mesh
    }

    /// One line per repair the importer made, prefixed with the file's path.
    fn notes(&self) -> Vec<String> {
        [
            (&self.bed_path, &self.bed),
            (&self.ground_path, &self.ground),
        ]
        .into_iter()
        .flat_map(|(path, imp)| {
            imp.report
                .summary()
                .into_iter()
                .map(move |line| format!("{}: repaired: {line}", path.display()))
        })
        .collect()
    }

    fn into_meshes(self: Box<Self>) -> (TriMesh, TriMesh) {
        (self.bed.mesh, self.ground.mesh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{GROUP_BED, GROUP_WALL};
    use glam::DVec3;

    /// A fresh folder under the system's temporary directory for one test.
    fn scratch(test: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("terrain-source-{test}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// An ESRI grid of `ncols` × `nrows` centres 2 m apart from (10, 20) with height
    /// z(c, r) = z0 + 0.5 c + 0.25 r (c from the west, r from the south), so every
    /// vertex of the triangulation can be checked by hand.
    fn ramp_asc(ncols: usize, nrows: usize, z0: f64) -> String {
        let mut s =
            format!("ncols {ncols}\nnrows {nrows}\nxllcenter 10\nyllcenter 20\ncellsize 2\n");
        for r in (0..nrows).rev() {
            let row: Vec<String> = (0..ncols)
                .map(|c| format!("{}", z0 + 0.5 * c as f64 + 0.25 * r as f64))
                .collect();
            s.push_str(&row.join(" "));
            s.push('\n');
        }
        s
    }

    fn ramp_z(p: DVec3, z0: f64) -> f64 {
        z0 + 0.5 * (p.x - 10.0) / 2.0 + 0.25 * (p.y - 20.0) / 2.0
    }

    #[test]
    fn a_raster_pair_gives_two_facets_per_cell_at_the_cell_heights() {
        let dir = scratch("raster");
        let (nx, ny) = (4, 3);
        std::fs::write(dir.join("bed.asc"), ramp_asc(nx, ny, 1.0)).unwrap();
        std::fs::write(dir.join("ground.asc"), ramp_asc(nx, ny, 3.0)).unwrap();
        let files = TerrainFiles::load(
            &dir.join("bed.asc"),
            &dir.join("ground.asc"),
            &ImportOptions::default(),
        )
        .unwrap();
        let facets = 2 * (nx - 1) * (ny - 1);
        for (mesh, z0) in [(files.bed(), 1.0), (files.ground(), 3.0)] {
            mesh.validate("mesh").unwrap();
            assert_eq!(mesh.triangles.len(), facets);
            assert_eq!(mesh.vertices.len(), nx * ny);
            for v in &mesh.vertices {
                assert!((v.z - ramp_z(*v, z0)).abs() < 1e-12, "{v}");
            }
            // Every facet faces up, and the facets tile the 6 m × 4 m plan.
            assert!((0..facets).all(|t| mesh.area_normal(t).z > 0.0));
            let plan: f64 = (0..facets).map(|t| 0.5 * mesh.area_normal(t).z).sum();
            assert!((plan - 6.0 * 4.0).abs() < 1e-12, "{plan}");
        }
        assert_eq!(
            files.facet_groups(),
            vec![FacetGroup {
                id: GROUP_BED,
                name: "group 0".into(),
                facets
            }]
        );
        assert!(files.notes().is_empty(), "{:?}", files.notes());
        let (bed, ground) = Box::new(files.clone()).into_meshes();
        assert_eq!(&bed, files.bed());
        assert_eq!(&ground, files.ground());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_grouped_stl_bed_keeps_its_groups_and_repairs_become_notes() {
        let dir = scratch("stl");
        // A 2 m × 2 m floor (group 0, two facets) and a 2 m × 1 m wall standing on its
        // south edge (group 1, two facets), plus one duplicate of the first facet.
        let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let bed = TriMesh {
            vertices: vec![
                v(0.0, 0.0, 0.0),
                v(2.0, 0.0, 0.0),
                v(2.0, 2.0, 0.0),
                v(0.0, 2.0, 0.0),
                v(0.0, 0.0, 1.0),
                v(2.0, 0.0, 1.0),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3], [0, 4, 5], [0, 5, 1], [0, 1, 2]],
            groups: Some(vec![
                GROUP_BED, GROUP_BED, GROUP_WALL, GROUP_WALL, GROUP_BED,
            ]),
        };
        let mut stl = Vec::new();
        crate::stl::write_binary_stl(&bed, "test bed", DVec3::ZERO, &mut stl).unwrap();
        std::fs::write(dir.join("bed.stl"), stl).unwrap();
        std::fs::write(dir.join("ground.asc"), ramp_asc(2, 2, 1.0)).unwrap();
        let options = ImportOptions {
            stl_attribute_is_group: true,
            ..ImportOptions::default()
        };
        let files =
            TerrainFiles::load(&dir.join("bed.stl"), &dir.join("ground.asc"), &options).unwrap();
        let groups = files.facet_groups();
        assert_eq!(
            groups.iter().map(|g| (g.id, g.facets)).collect::<Vec<_>>(),
            vec![(GROUP_BED, 2), (GROUP_WALL, 2)]
        );
        assert_eq!(groups[1].to_string(), "1 (group 1: 2 facets)");
        let wall_area: f64 = files
            .bed()
            .triangles_in_group(GROUP_WALL)
            .iter()
            .map(|&t| files.bed().triangle_area_m2(t))
            .sum();
        assert!((wall_area - 2.0).abs() < 1e-12, "{wall_area}");
        let notes = files.notes();
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(
            notes[0].starts_with(&format!("{}: repaired: ", dir.join("bed.stl").display()))
                && notes[0].contains("duplicate"),
            "{notes:?}"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_ground_file_is_named_in_the_error() {
        let dir = scratch("missing");
        std::fs::write(dir.join("bed.asc"), ramp_asc(2, 2, 0.0)).unwrap();
        let e = TerrainFiles::load(
            &dir.join("bed.asc"),
            &dir.join("nope.asc"),
            &ImportOptions::default(),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}: no such file; check the path and its spelling",
                dir.join("nope.asc").display()
            )
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
