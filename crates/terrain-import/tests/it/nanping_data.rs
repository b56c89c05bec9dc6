//! The committed Nanping files, loaded through the real importers, against the
//! paper's numbers (Gu et al. 2022, sect. 3.1–3.2), and against the generator.

use glam::DVec3;
use terrain_import::mesh::{GROUP_BED, GROUP_ROAD, GROUP_WALL};
use terrain_import::nanping::{self, NanpingResolution, NanpingSlope};
use terrain_import::{import, ImportOptions, TriMesh};

use crate::workspace;

fn load(dir: &str) -> (TriMesh, TriMesh) {
    let opts = ImportOptions {
        stl_attribute_is_group: true,
        ..Default::default()
    };
    let bed = import(&workspace(&format!("{dir}/bed.stl")), &opts).unwrap();
    let ground = import(
        &workspace(&format!("{dir}/ground.asc")),
        &ImportOptions::default(),
    )
    .unwrap();
    assert!(bed.report.is_clean(), "{:?}", bed.report.summary());
    assert!(ground.report.is_clean(), "{:?}", ground.report.summary());
    // The convenience loader reads the same files the same way.
    let (b2, g2) = nanping::load_files(&workspace(dir)).unwrap();
    assert!(b2.mesh == bed.mesh && g2.mesh == ground.mesh);
    (bed.mesh, ground.mesh)
}

#[test]
fn committed_nanping_files_match_the_papers_numbers() {
    let (bed, ground) = load("data/nanping");
    let slope = NanpingSlope::generate(NanpingResolution::full());
    let n = nanping::measure(&bed, &ground, &slope.shape);
    let cell = 0.5;
    // 70 m x 65 m: the body thins to zero at its outline, so it is measured on the
    // 0.5 m ground grid where thicker than 1 cm: within two grid cells.
    assert!(
        n.body_extent_x_m <= 70.0 && n.body_extent_x_m >= 70.0 - 2.0 * cell,
        "{n:?}"
    );
    assert!(
        n.body_extent_y_m <= 65.0 && n.body_extent_y_m >= 65.0 - 2.0 * cell,
        "{n:?}"
    );
    let (lo, hi) = ground.bounds().unwrap();
    assert_eq!((lo.x, lo.y, hi.x, hi.y), (0.0, 0.0, 70.0, 65.0));
    // ~45 m: built to 45 m; the files hold heights to 0.1 mm (grid) and f32 (STL).
    assert!((n.relief_m - 45.0).abs() < 1e-3, "{n:?}");
    // 3 916 facets: the nearest regular grid is within one row of cells (2 x 46).
    assert!(
        n.bed_facets.abs_diff(nanping::PAPER_BED_FACETS) <= 2 * 46,
        "{n:?}"
    );
    // 37°–71°: the paper gives whole degrees.
    assert!((n.face_gradient_min_deg - 37.0).abs() <= 0.5, "{n:?}");
    assert!((n.face_gradient_max_deg - 71.0).abs() <= 0.5, "{n:?}");
    // Body volume: 22 816 spheres of mean volume (4/3)π(b⁴ − a⁴)/(4(b − a)) at
    // porosity 0.4. Hand value: E[r³] = (0.4⁴ − 0.25⁴)/0.6 = 0.036 156 25 m³,
    // V̄ = (4/3)π · 0.036 156 25 = 0.151 452 m³, V = 22 816 · 0.151 452 / 0.6 = 5 759.2 m³.
    let target = nanping::NanpingSlope::target_body_volume_m3();
    assert!((target - 5759.2).abs() < 0.05, "{target}");
    // File rounding (0.1 mm over 4 550 m²) is at most 0.23 m³.
    assert!((n.body_volume_m3 - target).abs() < 1.0, "{n:?}");
}

#[test]
fn high_on_the_left_low_on_the_right_with_gullies_across_the_face() {
    let (_, ground) = load("data/nanping");
    // Seen from the road looking north, the left is the west (x < 35 m): the west half
    // stands higher on average, and the highest point of each N–S line falls from
    // west to east.
    let mean = |west: bool| {
        let v: Vec<f64> = ground
            .vertices
            .iter()
            .filter(|v| (v.x < 35.0) == west)
            .map(|v| v.z)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(mean(true) > mean(false), "{} {}", mean(true), mean(false));
    let line_max = |x: f64| {
        ground
            .vertices
            .iter()
            .filter(|v| v.x == x)
            .map(|v| v.z)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(line_max(0.0) > line_max(35.0) && line_max(35.0) > line_max(70.0));
    assert_eq!(line_max(0.0), 45.0);
    // Along y = 20 m the ground, detrended, has at least three troughs deeper than
    // 0.5 m below both points 6 m to either side.
    let row: Vec<DVec3> = {
        let mut r: Vec<DVec3> = ground
            .vertices
            .iter()
            .copied()
            .filter(|v| v.y == 20.0)
            .collect();
        r.sort_by(|a, b| a.x.total_cmp(&b.x));
        r
    };
    let z = |x: f64| {
        row.iter()
            .find(|v| (v.x - x).abs() < 1e-9)
            .map(|v| v.z)
            .unwrap()
    };
    let mut troughs = 0;
    let mut x = 6.0;
    let mut last = -10.0;
    while x <= 64.0 {
        let dip = 0.5 * (z(x - 6.0) + z(x + 6.0)) - z(x);
        let local_min = z(x) <= z(x - 0.5) && z(x) <= z(x + 0.5);
        if dip > 0.5 && local_min && x - last > 6.0 {
            troughs += 1;
            last = x;
        }
        x += 0.5;
    }
    assert!(troughs >= 3, "{troughs} gullies");
}

#[test]
fn the_wall_and_the_road_are_their_own_facet_groups_at_the_toe() {
    let (bed, _) = load("data/nanping");
    let wall = bed.triangles_in_group(GROUP_WALL);
    assert_eq!(wall.len(), 92);
    for t in wall {
        let n = bed.area_normal(t).normalize();
        assert!(
            (n - DVec3::Y).length() < 1e-6,
            "wall faces the body (north): {n:?}"
        );
        for p in bed.corners(t) {
            assert_eq!(p.y, 0.0);
            assert!(p.z >= 0.0 && p.z <= nanping::WALL_CREST_M as f32 as f64);
        }
    }
    for t in bed.triangles_in_group(GROUP_ROAD) {
        assert!(bed.corners(t).iter().all(|p| p.z == 0.0 && p.y < 0.0));
    }
    for t in bed.triangles_in_group(GROUP_BED) {
        assert!(bed.area_normal(t).z > 0.0, "bed faces up");
    }
}

#[test]
fn committed_files_are_what_the_generator_writes_and_the_quick_variant_has_the_same_shape() {
    let full = NanpingSlope::generate(NanpingResolution::full());
    let quick = NanpingSlope::generate(NanpingResolution::quick());
    assert_eq!(full.shape.tan_min, quick.shape.tan_min);
    assert_eq!(full.shape.tan_top, quick.shape.tan_top);
    assert_eq!(full.shape.t_body_m, quick.shape.t_body_m);
    let tmp = std::env::temp_dir().join(format!("raindem-nanping-{}", std::process::id()));
    for (slope, dir) in [(&full, "data/nanping"), (&quick, "data/nanping/quick")] {
        slope.write_to(&tmp).unwrap();
        let readme = std::fs::read_to_string(workspace(&format!("{dir}/README.md"))).unwrap();
        assert_eq!(
            readme,
            slope.readme(),
            "{dir}/README.md is stale: run the gen_nanping example"
        );
        // Geometry compared as numbers, not bytes, so a last-ulp difference of another
        // platform's libm cannot fail the test: within the files' own resolution
        // (f32 in STL: < 1e-5 m at 70 m; the grid: 0.1 mm).
        let (bed, ground) = load(dir);
        let (fresh_bed, fresh_ground) = nanping::load_files(&tmp).unwrap();
        assert_eq!(
            bed.triangles, fresh_bed.mesh.triangles,
            "{dir}/bed.stl is stale"
        );
        assert_eq!(bed.groups, fresh_bed.mesh.groups, "{dir}/bed.stl is stale");
        for (a, b) in bed.vertices.iter().zip(&fresh_bed.mesh.vertices) {
            assert!(
                (*a - *b).abs().max_element() < 1e-5,
                "{dir}/bed.stl is stale: {a} vs {b}"
            );
        }
        assert_eq!(
            ground.triangles, fresh_ground.mesh.triangles,
            "{dir}/ground.asc is stale"
        );
        for (a, b) in ground.vertices.iter().zip(&fresh_ground.mesh.vertices) {
            assert!(
                (*a - *b).abs().max_element() <= 1.0001e-4,
                "{dir}/ground.asc is stale: {a} vs {b}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    // The quick build loads through the importers too.
    let (bed, ground) = load("data/nanping/quick");
    assert_eq!(bed.triangles_in_group(GROUP_BED).len(), 2 * 23 * 22);
    assert_eq!(ground.triangles.len(), 2 * 70 * 65);
}
