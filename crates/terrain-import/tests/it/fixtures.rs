//! Good fixture files load with the geometry written in them; bad ones fail with the
//! exact message a user would see.

use glam::DVec3;
use std::path::Path;

use terrain_import::{import, import_bytes, ImportOptions, MeshFormat, UpAxis};

use crate::{fixture, import_error};

fn load(rel: &str) -> terrain_import::Imported {
    import(&fixture(rel), &ImportOptions::default()).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn ascii_stl_tetrahedron_is_closed_and_welded() {
    let m = load("good/tetra_ascii.stl");
    assert_eq!(m.mesh.vertices.len(), 4);
    assert_eq!(m.mesh.triangles.len(), 4);
    assert!(m.report.is_clean(), "{:?}", m.report);
    assert_eq!(m.report.boundary_edges, 0);
    assert_eq!(m.report.pieces, 1);
}

#[test]
fn binary_stl_whose_header_starts_with_solid_is_read_as_binary_with_groups() {
    let opts = ImportOptions {
        stl_attribute_is_group: true,
        ..Default::default()
    };
    let m = import(&fixture("good/square_solid_header.stl"), &opts).unwrap();
    assert_eq!(m.mesh.triangles.len(), 2);
    assert_eq!(m.mesh.vertices.len(), 4);
    assert_eq!(m.mesh.groups, Some(vec![0, 7]));
    assert!((m.mesh.area_m2() - 1.0).abs() < 1e-12);
    // Without the option the attribute words are ignored.
    assert_eq!(load("good/square_solid_header.stl").mesh.groups, None);
}

#[test]
fn obj_in_millimetres_with_y_up_becomes_metres_z_up_with_two_groups() {
    let opts = ImportOptions {
        unit_scale_m: 0.001,
        up_axis: UpAxis::Y,
        ..Default::default()
    };
    let m = import(&fixture("good/two_groups_mm_yup.obj"), &opts).unwrap();
    // The quad is fanned into two triangles: four in all, vertices shared across groups.
    assert_eq!(m.mesh.triangles.len(), 4);
    assert_eq!(m.mesh.vertices.len(), 6);
    assert_eq!(m.mesh.groups, Some(vec![0, 0, 1, 1]));
    let (lo, hi) = m.mesh.bounds().unwrap();
    // File (x, y, z) = (2000, 0, -1000) mm, Y up -> (2, 1, 0) m, Z up.
    assert_eq!(lo, DVec3::new(0.0, 0.0, 0.0));
    assert_eq!(hi, DVec3::new(2.0, 1.0, 0.0));
    assert!((m.mesh.area_m2() - 2.0).abs() < 1e-12);
    // Normals up: the file's faces are counter-clockwise seen from +Y (file up).
    for t in 0..4 {
        assert!(m.mesh.area_normal(t).z > 0.0);
    }
}

#[test]
fn obj_with_one_wrongly_wound_triangle_is_flipped_and_reported() {
    let m = load("good/one_flipped.obj");
    assert_eq!(m.report.flipped, vec![1]);
    assert_eq!(m.mesh.triangles[1], [0, 2, 3]);
    assert_eq!(
        m.report.summary(),
        vec!["flipped 1 triangles to make the orientation consistent: records 1".to_string()]
    );
}

#[test]
fn duplicate_and_degenerate_triangles_are_removed_and_reported() {
    let m = load("good/duplicate_and_degenerate.obj");
    assert_eq!(m.mesh.triangles.len(), 2);
    assert_eq!(m.report.degenerate_removed, vec![3]);
    assert_eq!(m.report.duplicates_removed, vec![(2, 0)]);
    assert_eq!(
        m.report.summary(),
        vec![
            "removed 1 degenerate (zero-area) triangles: records 3".to_string(),
            "removed 1 duplicate triangles: records 2".to_string(),
        ]
    );
}

#[test]
fn ascii_and_binary_ply_rectangles_agree() {
    let a = load("good/rect_ascii.ply");
    let b = load("good/rect_binary_le.ply");
    for m in [&a, &b] {
        assert_eq!(m.mesh.triangles.len(), 2);
        assert!((m.mesh.area_m2() - 2.0).abs() < 1e-12);
    }
    assert_eq!(a.mesh.vertices, b.mesh.vertices);
    assert_eq!(a.mesh.triangles, b.mesh.triangles);
    assert_eq!(a.mesh.groups, Some(vec![5, 5]));
    assert_eq!(b.mesh.groups, None);
}

#[test]
fn esri_grid_leaves_out_cells_touching_nodata() {
    // 4 x 3 centres give 3 x 2 = 6 cells; the NODATA centre (column 2, middle row)
    // touches 4 of them, so 2 cells = 4 triangles remain.
    let m = load("good/hill_nodata.asc");
    assert_eq!(m.mesh.triangles.len(), 4);
    // xllcorner 100, cellsize 10: the south-west centre is at (105, 205), value 9
    // (the last row of the file is the south row).
    assert!(m.mesh.vertices.contains(&DVec3::new(105.0, 205.0, 9.0)));
    assert!(m.mesh.vertices.contains(&DVec3::new(115.0, 225.0, 2.0)));
    // The two west cells: plan area 2 * 10 * 10.
    let plan: f64 = (0..4).map(|t| 0.5 * m.mesh.area_normal(t).z).sum();
    assert!((plan - 200.0).abs() < 1e-9);
    for t in 0..4 {
        assert!(m.mesh.area_normal(t).z > 0.0, "grid triangles face up");
    }
}

fn error_of(rel: &str) -> String {
    match import(&fixture(rel), &ImportOptions::default()) {
        Ok(_) => panic!("{rel} loaded but must fail"),
        Err(e) => e
            .to_string()
            .replace(&fixture("").display().to_string(), ""),
    }
}

#[test]
fn bad_files_fail_with_the_exact_message() {
    let cases = [
        ("bad/truncated.stl", "bad/truncated.stl: header (byte 80, facet count): binary STL header announces 3 facets (234 bytes) but the file has 184 bytes: truncated after 2 complete facets; export the mesh again"),
        ("bad/nan.stl", "bad/nan.stl: facet 1 (byte 174), vertex 2, y: coordinate NaN is not a finite number; re-export the geometry without invalid points (a NaN cannot be repaired safely)"),
        ("bad/empty.stl", "bad/empty.stl: header: file is 0 bytes, shorter than the 84-byte binary STL header and not ASCII STL (no leading `solid`); the file is truncated or not an STL"),
        ("bad/broken_ascii.stl", "bad/broken_ascii.stl: ASCII facet 1 (after 1 complete facets): invalid float literal; each facet must read `facet normal nx ny nz`, `outer loop`, three `vertex x y z` lines, `endloop`, `endfacet`, and the file must end with `endsolid`"),
        ("bad/bad_vertex.obj", "bad/bad_vertex.obj: line 3: vertex coordinate \"x\" is not a number; a `v` line reads `v x y z`"),
        ("bad/face_out_of_range.obj", "bad/face_out_of_range.obj: line 5: face refers to vertex 4, but only 3 vertices are defined above this line (indices are 1-based; negative ones count back from the last vertex)"),
        ("bad/nan.obj", "bad/nan.obj: line 3: coordinate NaN is not a finite number; re-export the geometry without invalid points (a NaN cannot be repaired safely)"),
        ("bad/nonmanifold.obj", "bad/nonmanifold.obj: non-manifold edge between vertices 0 and 1 ([0.0, 0.0, 0.0] -> [1.0, 0.0, 0.0] m) is shared by 3 triangles (records 0, 1, 2); remove the extra sheet in the mesh editor"),
        ("bad/all_degenerate.obj", "bad/all_degenerate.obj: the file holds no usable triangle (2 triangles read, 2 degenerate, 0 duplicate); export the surface as a triangle mesh"),
        ("bad/truncated.ply", "bad/truncated.ply: line 13: PLY payload unreadable: Line 13: Unexpected end of file while reading element 'vertex' (expected 4, got 3); the file is truncated or its header does not describe its data"),
        ("bad/truncated_binary_be.ply", "bad/truncated_binary_be.ply: binary payload, record 15 counting the header lines: PLY payload unreadable: Line 15: Unexpected end of file while reading binary element 'face' (expected 1, got 0); the file is truncated or its header does not describe its data"),
        ("bad/bad_header.ply", "bad/bad_header.ply: header line 7: not a readable PLY header: Line 7: Couldn't parse line; a header reads `ply`, `format ...`, then `element`/`property` lines and `end_header`"),
        ("bad/short.asc", "bad/short.asc: end of file: 8 values for ncols × nrows = 3 × 3 = 9: the grid is truncated"),
        ("bad/nan.asc", "bad/nan.asc: line 7: coordinate NaN is not a finite number; re-export the geometry without invalid points (a NaN cannot be repaired safely)"),
        ("bad/unknown_key.asc", "bad/unknown_key.asc: line 6: unknown header key \"nodata\"; an ESRI ASCII grid header has ncols, nrows, xllcorner|xllcenter, yllcorner|yllcenter, cellsize, NODATA_value"),
        ("bad/points.xyz", "bad/points.xyz: unknown terrain format \"xyz\"; use .stl, .obj, .ply or .asc (ESRI ASCII grid)"),
    ];
    let mut wrong = Vec::new();
    for (rel, want) in cases {
        let got = error_of(rel);
        if got != want {
            wrong.push(format!("{rel}\n  got:  {got}\n  want: {want}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn an_ascii_stl_whose_first_line_is_not_solid_space_name_is_still_read_as_ascii() {
    let text = std::fs::read_to_string(fixture("good/tetra_ascii.stl")).unwrap();
    let rest = text.strip_prefix("solid tetra").unwrap();
    let want = load("good/tetra_ascii.stl").mesh;
    for first in ["solid", "solid\ttetra", "solidtetra"] {
        let bytes = format!("{first}{rest}");
        let got = import_bytes(
            bytes.as_bytes(),
            MeshFormat::Stl,
            Path::new("t.stl"),
            &ImportOptions::default(),
        )
        .unwrap_or_else(|e| panic!("{first:?}: {e}"));
        assert_eq!(got.mesh, want, "{first:?}");
    }
}

#[test]
fn a_bad_token_is_quoted_in_forty_characters_however_long_it_is() {
    let long = "x".repeat(100_000);
    let forty = "x".repeat(40);
    let cases = [
        (
            format!("v 0 0 {long}\n"),
            MeshFormat::Obj,
            "long.obj",
            format!("line 1: vertex coordinate \"{forty}…\" is not a number; a `v` line reads `v x y z`"),
        ),
        (
            format!("ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 {long}\n"),
            MeshFormat::EsriAsciiGrid,
            "long.asc",
            format!("line 6: grid value \"{forty}…\" is not a number"),
        ),
    ];
    for (text, format, name, want) in cases {
        assert_eq!(
            import_error(text.as_bytes(), format, name),
            format!("{name}: {want}")
        );
    }
    // A third-party reader's message is cut too: stl_io quotes the whole facet line.
    let stl = format!("solid x\n facet normal 0 0 1 {long}\n");
    let e = import_error(stl.as_bytes(), MeshFormat::Stl, "long.stl");
    assert!(e.len() < 600, "{} bytes: {e:.600}…", e.len());
}
