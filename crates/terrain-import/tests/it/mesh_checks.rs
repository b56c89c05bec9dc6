//! The mesh checks on hand-built meshes.

use std::path::Path;

use glam::DVec3;
use terrain_import::mesh_check::check_and_repair;
use terrain_import::{import_bytes, ImportError, ImportOptions, MeshFormat, TriMesh, UpAxis};

use crate::binary_stl;

fn grid_square(n: usize) -> TriMesh {
    // An n x n unit-cell grid, two triangles per cell, all counter-clockwise from above.
    let mut m = TriMesh::default();
    for j in 0..=n {
        for i in 0..=n {
            m.vertices.push(DVec3::new(i as f64, j as f64, 0.0));
        }
    }
    let v = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    for j in 0..n {
        for i in 0..n {
            m.triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            m.triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    m
}

#[test]
fn a_minority_of_flipped_triangles_is_turned_back() {
    let mut m = grid_square(4);
    for t in [3, 8, 9, 20] {
        m.triangles[t].swap(0, 1);
    }
    let (fixed, report) = check_and_repair(m, Path::new("grid")).unwrap();
    assert_eq!(report.flipped, vec![3, 8, 9, 20]);
    assert!((0..fixed.triangles.len()).all(|t| fixed.area_normal(t).z > 0.0));
}

#[test]
fn a_majority_of_flipped_triangles_keeps_the_majority_orientation() {
    // 30 of 32 triangles point down: the two that point up are the ones flipped.
    let mut m = grid_square(4);
    for t in 0..30 {
        m.triangles[t].swap(0, 1);
    }
    let (fixed, report) = check_and_repair(m, Path::new("grid")).unwrap();
    assert_eq!(report.flipped, vec![30, 31]);
    assert!((0..fixed.triangles.len()).all(|t| fixed.area_normal(t).z < 0.0));
}

#[test]
fn a_moebius_strip_is_refused_as_non_orientable() {
    // A strip of 6 quads around a circle with a half twist: its ends join flipped.
    let n = 6;
    let mut m = TriMesh::default();
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        let twist = 0.5 * a;
        let (c, s) = (a.cos(), a.sin());
        let w = DVec3::new(c * twist.cos(), s * twist.cos(), twist.sin()) * 0.3;
        let centre = DVec3::new(c, s, 0.0);
        m.vertices.push(centre - w);
        m.vertices.push(centre + w);
    }
    for k in 0..n {
        let (a0, a1) = (2 * k as u32, 2 * k as u32 + 1);
        // The last quad joins the first pair swapped: the half twist.
        let (b0, b1) = if k + 1 == n { (1, 0) } else { (a0 + 2, a1 + 2) };
        m.triangles.push([a0, b0, b1]);
        m.triangles.push([a0, b1, a1]);
    }
    let err = check_and_repair(m, Path::new("moebius")).unwrap_err();
    assert!(matches!(err, ImportError::NonOrientable { .. }), "{err}");
}

#[test]
fn out_of_range_indices_and_nan_vertices_are_refused() {
    let mut m = grid_square(1);
    m.triangles.push([0, 1, 9]);
    let e = check_and_repair(m, Path::new("m")).unwrap_err().to_string();
    assert_eq!(
        e,
        "m: triangle record 2: refers to vertex 9, but the mesh has 4 vertices"
    );
    let mut m = grid_square(1);
    m.vertices[2].y = f64::NAN;
    let e = check_and_repair(m, Path::new("m")).unwrap_err().to_string();
    assert!(
        e.starts_with("m: vertex 2: coordinate NaN is not a finite number"),
        "{e}"
    );
}

#[test]
fn unit_scale_must_be_positive() {
    let opts = ImportOptions {
        unit_scale_m: 0.0,
        ..Default::default()
    };
    let e = import_bytes(b"", MeshFormat::Stl, Path::new("x.stl"), &opts)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "invalid parameter unit_scale_m = 0: metres per file unit must be finite and > 0 (1 for metres, 0.001 for millimetres)"
    );
}

#[test]
fn a_coordinate_scaled_beyond_a_million_km_or_to_infinity_is_refused() {
    let utm = b"v 0 0 0\nv 1 0 0\nv 500000 3000000 100\nf 1 2 3\n";
    let opts = ImportOptions {
        unit_scale_m: 1e40,
        ..Default::default()
    };
    let e = import_bytes(utm, MeshFormat::Obj, Path::new("utm.obj"), &opts)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "utm.obj: vertex 1, file x: 1.0 file units × 1e40 m per unit = 1e40 m, beyond the \
         ±1e9 m any terrain lies within; check the unit scale and the file's numbers"
    );
    let huge = b"v 0 0 0\nv 0 1e-12 0\nv 0 0 1e300\nf 1 2 3\n";
    let opts = ImportOptions {
        unit_scale_m: 1e10,
        up_axis: UpAxis::Y,
        ..Default::default()
    };
    let e = import_bytes(huge, MeshFormat::Obj, Path::new("huge.obj"), &opts)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(
            "huge.obj: vertex 2, file z: 1e300 file units × 10000000000.0 m per unit = inf m"
        ),
        "{e}"
    );
}

#[test]
fn an_open_grid_has_its_outline_as_boundary() {
    let (_, report) = check_and_repair(grid_square(3), Path::new("g")).unwrap();
    assert!(report.is_clean());
    assert_eq!(report.boundary_edges, 12);
    assert_eq!(report.pieces, 1);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn small_mesh() -> impl Strategy<Value = TriMesh> {
        // Vertices on a coarse integer lattice so that duplicates, shared edges and
        // degenerate triangles are frequent.
        (3usize..9).prop_flat_map(|nv| {
            (
                prop::collection::vec((0i32..3, 0i32..3, 0i32..2), nv),
                prop::collection::vec([0..nv as u32, 0..nv as u32, 0..nv as u32], 1..14),
            )
                .prop_map(|(vs, ts)| TriMesh {
                    vertices: vs
                        .into_iter()
                        .map(|(x, y, z)| DVec3::new(x as f64, y as f64, z as f64))
                        .collect(),
                    triangles: ts,
                    groups: None,
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Whatever the mesh, the check returns; when it repairs, the result is clean
        /// (no degenerate, duplicate or wrongly wound triangle) and a second check has
        /// nothing left to do.
        #[test]
        fn repair_is_clean_and_idempotent(mesh in small_mesh()) {
            if let Ok((fixed, _)) = check_and_repair(mesh, Path::new("p")) {
                let (again, report) = check_and_repair(fixed.clone(), Path::new("p")).unwrap();
                prop_assert!(report.is_clean(), "{:?}", report);
                prop_assert_eq!(again, fixed);
            }
        }
    }
}

#[test]
fn a_triangle_repeated_two_hundred_thousand_times_leaves_one_and_says_how_many() {
    // Alternate orientations: a copy in either winding is the same triangle.
    let n = 200_000;
    let (a, b, c) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
    let facets: Vec<[[f32; 3]; 3]> = (0..n)
        .map(|k| if k % 2 == 0 { [a, b, c] } else { [a, c, b] })
        .collect();
    let imported = import_bytes(
        &binary_stl(&facets),
        MeshFormat::Stl,
        Path::new("repeated.stl"),
        &ImportOptions::default(),
    )
    .unwrap();
    assert_eq!(imported.mesh.vertices.len(), 3);
    assert_eq!(imported.mesh.triangles, vec![[0, 1, 2]]);
    let report = &imported.report;
    assert_eq!(report.duplicates_removed.len(), n - 1);
    assert!(report
        .duplicates_removed
        .iter()
        .enumerate()
        .all(|(k, &(removed, kept))| removed == k + 1 && kept == 0));
    assert_eq!(
        report.summary(),
        vec![
            "removed 199999 duplicate triangles: records 1, 2, 3, 4, 5, 6, 7, 8, … (199999 in all)"
        ]
    );
}

#[test]
fn an_edge_shared_by_a_hundred_thousand_triangles_is_refused_in_one_short_line() {
    // A fan of distinct triangles around the edge from (0, 0, 0) to (1, 0, 0).
    let n = 100_000;
    let mut m = TriMesh {
        vertices: vec![DVec3::ZERO, DVec3::X],
        ..TriMesh::default()
    };
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        m.vertices.push(DVec3::new(0.5, a.cos(), a.sin()));
        m.triangles.push([0, 1, k as u32 + 2]);
    }
    let e = check_and_repair(m, Path::new("fan"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "fan: non-manifold edge between vertices 0 and 1 ([0.0, 0.0, 0.0] -> [1.0, 0.0, 0.0] m) \
         is shared by 100000 triangles (records 0, 1, 2, 3, 4, 5, 6, 7, … (100000 in all)); \
         remove the extra sheet in the mesh editor"
    );
}
