//! Binary STL's `f32` coordinates: georeferenced terrain is written with an offset that
//! keeps it to 1 mm, and a mesh `f32` would damage is refused before anything is
//! written, naming the vertex or triangle.

use std::path::Path;

use glam::DVec3;
use terrain_import::stl::{check_f32_round_trip, f32_offset, write_binary_stl, F32Loss};
use terrain_import::{import_bytes, ImportOptions, MeshFormat, TriMesh};

/// A 5 × 5 ESRI grid of 3 cm cells whose south-west corner is at UTM (500 000 m E,
/// 3 000 000 m N): centre (c, r) at (500 000.015 + 0.03 c, 3 000 000.015 + 0.03 r) with
/// height 100 + 0.01 c + 0.02 r (c from the west, r from the south).
const N: usize = 5;

fn utm_grid() -> String {
    let mut s =
        format!("ncols {N}\nnrows {N}\nxllcorner 500000\nyllcorner 3000000\ncellsize 0.03\n");
    for r in (0..N).rev() {
        let row: Vec<String> = (0..N)
            .map(|c| format!("{}", 100.0 + 0.01 * c as f64 + 0.02 * r as f64))
            .collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    s
}

fn truth(c: usize, r: usize) -> DVec3 {
    DVec3::new(
        500_000.015 + 0.03 * c as f64,
        3_000_000.015 + 0.03 * r as f64,
        100.0 + 0.01 * c as f64 + 0.02 * r as f64,
    )
}

#[test]
fn utm_coordinates_with_3_cm_cells_are_written_offset_and_read_back_within_1_mm() {
    let grid = import_bytes(
        utm_grid().as_bytes(),
        MeshFormat::EsriAsciiGrid,
        Path::new("utm.asc"),
        &ImportOptions::default(),
    )
    .unwrap();
    let mesh = &grid.mesh;
    assert_eq!(mesh.triangles.len(), 2 * (N - 1) * (N - 1));

    // As they are, the first vertex (the south-west centre) loses 15 mm on x and on y:
    // one f32 step is 2^-5 m at 500 000 m and 2^-2 m at 3 000 000 m, and .015 rounds
    // down to the step below.
    let loss = check_f32_round_trip(mesh, DVec3::ZERO).unwrap_err();
    assert!(
        matches!(loss, F32Loss::Moved { vertex: 0, by_m, .. }
            if (by_m - 0.015 * 2f64.sqrt()).abs() < 1e-6),
        "{loss:?}"
    );

    // The minimum corner (500 000.015, 3 000 000.015, 100) rounded down to whole km.
    let offset = f32_offset(mesh).unwrap();
    assert_eq!(offset, DVec3::new(500_000.0, 3_000_000.0, 0.0));
    let mut stl = Vec::new();
    write_binary_stl(mesh, "utm", offset, &mut stl).unwrap();
    let again = import_bytes(
        &stl,
        MeshFormat::Stl,
        Path::new("utm.stl"),
        &ImportOptions::default(),
    )
    .unwrap();
    assert!(again.report.is_clean(), "{:?}", again.report.summary());
    assert_eq!(again.mesh.triangles.len(), mesh.triangles.len());
    assert_eq!(again.mesh.vertices.len(), N * N);
    let mut seen = [false; N * N];
    for v in &again.mesh.vertices {
        let p = *v + offset;
        let c = ((p.x - 500_000.015) / 0.03).round() as usize;
        let r = ((p.y - 3_000_000.015) / 0.03).round() as usize;
        assert!(p.distance(truth(c, r)) < 1e-3, "{p} vs {}", truth(c, r));
        seen[r * N + c] = true;
    }
    assert!(seen.iter().all(|&s| s));
}

fn mesh(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> TriMesh {
    TriMesh {
        vertices: vertices.iter().map(|&v| DVec3::from_array(v)).collect(),
        triangles: triangles.to_vec(),
        groups: None,
    }
}

#[test]
fn vertices_f32_would_weld_or_triangles_it_would_flatten_are_found() {
    // Near 10 000 m an f32 step is 2^-10 m: 10 000.0001 and 10 000.0003 both round to
    // 10 000, each moving less than 1 mm, and a reader would weld them.
    let m = mesh(
        &[
            [10000.0001, 0.0, 0.0],
            [10_001.0, 0.0, 0.0],
            [10_000.0, 1.0, 0.0],
            [10000.0003, 0.0, 0.0],
            [9_999.0, 0.0, 0.0],
            [10_000.0, -1.0, 0.0],
        ],
        &[[0, 1, 2], [3, 4, 5]],
    );
    let loss = check_f32_round_trip(&m, DVec3::ZERO).unwrap_err();
    assert_eq!(
        loss.to_string(),
        "vertices 0 and 3, 2.00e-4 m apart, would become one"
    );
    // 9 000 m off, both sit near 1 000 m, where an f32 step is 2^-14 m.
    assert_eq!(f32_offset(&m).unwrap(), DVec3::new(9_000.0, -1_000.0, 0.0));

    // A triangle 0.1 mm across whose x all round to 10 000: its corners fall in a line.
    let sliver = mesh(
        &[
            [10000.0001, 0.0, 0.0],
            [10000.0002, 0.0001, 0.0],
            [10000.0001, 0.0002, 0.0],
        ],
        &[[0, 1, 2]],
    );
    assert_eq!(
        check_f32_round_trip(&sliver, DVec3::ZERO)
            .unwrap_err()
            .to_string(),
        "triangle 0 would become degenerate (its corners too close together for f32 at that \
         distance from the origin)"
    );
}

#[test]
fn a_mesh_too_wide_for_f32_whatever_the_offset_is_refused_before_writing() {
    // 10 000 km apart: one f32 step is 1 m at 10^7 m, and no offset brings both ends near
    // zero.
    let m = mesh(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [10000000.3, 0.0, 0.0],
            [10000001.3, 0.0, 0.0],
            [10000000.3, 1.0, 0.0],
        ],
        &[[0, 1, 2], [3, 4, 5]],
    );
    let e = f32_offset(&m).unwrap_err().to_string();
    assert_eq!(
        e,
        "binary STL stores coordinates as f32, about 7 significant digits: with the offset \
         [0.0, 0.0, 0.0] m subtracted, vertex 3 at [10000000.3, 0.0, 0.0] m would move by \
         0.3000 m, more than the 0.001 m allowed; no offset fits: a mesh up to about 7 km \
         across keeps 1 mm in f32 once offset, cut a larger one into pieces"
    );
    let mut out = Vec::new();
    let e = write_binary_stl(&m, "wide", DVec3::ZERO, &mut out).unwrap_err();
    assert!(
        e.to_string().ends_with(
            "vertex 3 at [10000000.3, 0.0, 0.0] m would move by 0.3000 m, more than the 0.001 m \
             allowed; subtract an offset near the mesh's minimum corner"
        ),
        "{e}"
    );
    assert!(out.is_empty(), "nothing written");
}
