//! The terrain seam: `world_build` takes any `TerrainSource`. A plane inclined at β with
//! a toe wall, defined here and nowhere in the crates, is filled and walled with every
//! particle between the two planes and the gauge on the toe wall.

use crate::fixture;
use dem_core::DVec3;
use scenario::world_build::build_on;
use scenario::{parse_str, LoadedScenario};
use terrain_import::mesh::{GROUP_BED, GROUP_WALL};
use terrain_import::{TerrainSource, TriMesh};

/// A body of vertical thickness `thickness_m` on the plane z = x tan β over
/// [0, length] × [0, width], held at its toe (x = 0) by a vertical wall facing +x.
struct InclinedPlane {
    bed: TriMesh,
    ground: TriMesh,
}

const LENGTH_M: f64 = 8.0;
const WIDTH_M: f64 = 6.0;
const THICKNESS_M: f64 = 1.2;
const WALL_HEIGHT_M: f64 = 1.7;
const CELLS_X: usize = 4;
const CELLS_Y: usize = 3;

fn slope() -> f64 {
    20f64.to_radians().tan()
}

/// The plane z = x tan β + `lift_m` as `CELLS_X` × `CELLS_Y` cells of two triangles,
/// normals up.
fn plane(lift_m: f64) -> TriMesh {
    let mut m = TriMesh::default();
    for j in 0..=CELLS_Y {
        for i in 0..=CELLS_X {
            let x = LENGTH_M * i as f64 / CELLS_X as f64;
            let y = WIDTH_M * j as f64 / CELLS_Y as f64;
            m.vertices.push(DVec3::new(x, y, x * slope() + lift_m));
        }
    }
    let node = |i: usize, j: usize| (j * (CELLS_X + 1) + i) as u32;
    for j in 0..CELLS_Y {
        for i in 0..CELLS_X {
            let (a, b, c, d) = (
                node(i, j),
                node(i + 1, j),
                node(i + 1, j + 1),
                node(i, j + 1),
            );
            m.triangles.push([a, b, c]);
            m.triangles.push([a, c, d]);
        }
    }
    m
}

impl InclinedPlane {
    fn new() -> Self {
        let mut bed = plane(0.0);
        // The wall stands on the bed's edge x = 0, one quad per cell along y, so the
        // two share their vertices.
        let top = bed.vertices.len() as u32;
        for j in 0..=CELLS_Y {
            let y = WIDTH_M * j as f64 / CELLS_Y as f64;
            bed.vertices.push(DVec3::new(0.0, y, WALL_HEIGHT_M));
        }
        for j in 0..CELLS_Y {
            let foot = |j: usize| (j * (CELLS_X + 1)) as u32;
            let head = |j: usize| top + j as u32;
            // Seen from +x, (foot j, foot j+1, head j+1) runs counter-clockwise.
            bed.triangles.push([foot(j), foot(j + 1), head(j + 1)]);
            bed.triangles.push([foot(j), head(j + 1), head(j)]);
        }
        let mut groups = vec![GROUP_BED; 2 * CELLS_X * CELLS_Y];
        groups.extend(vec![GROUP_WALL; 2 * CELLS_Y]);
        bed.groups = Some(groups);
        InclinedPlane {
            bed,
            ground: plane(THICKNESS_M),
        }
    }
}

impl TerrainSource for InclinedPlane {
    fn bed(&self) -> &TriMesh {
        &self.bed
    }

    fn ground(&self) -> &TriMesh {
        &self.ground
    }

    fn notes(&self) -> Vec<String> {
        vec!["terrain: a plane inclined at 20° with a toe wall".into()]
    }

    fn into_meshes(self: Box<Self>) -> (TriMesh, TriMesh) {
        (self.bed, self.ground)
    }
}

/// The tiny basin's scenario with a gauge on `group`; its own terrain files are never
/// read by `build_on`.
fn scenario_with_gauge(group: u32) -> LoadedScenario {
    let text = std::fs::read_to_string(fixture("tiny/tiny.ron")).unwrap();
    let from = "outputs: (mcap: false, vtk: false),";
    assert!(text.contains(from));
    let text = text.replacen(
        from,
        &format!("{from}\n    wall_gauge: Some((name: \"toe\", group: {group})),"),
        1,
    );
    parse_str(&text, "tiny.ron", &fixture("tiny")).unwrap()
}

#[test]
fn a_third_terrain_source_builds_a_world_between_its_planes() {
    let l = scenario_with_gauge(GROUP_WALL);
    let source = InclinedPlane::new();
    let bed = source.bed.clone();
    let built = build_on(&l, Box::new(source)).unwrap();

    let wall = built.world.wall(built.bed_wall);
    assert_eq!(wall.triangle_count(), 2 * CELLS_X * CELLS_Y + 2 * CELLS_Y);
    assert_eq!(wall.group_count(), 2);
    assert_eq!(built.terrain.bed, bed);
    assert_eq!(
        built.terrain.notes,
        vec!["terrain: a plane inclined at 20° with a toe wall".to_string()]
    );

    // The gauge is the toe wall: 6 m wide, 1.7 m high, facing up the slope.
    let g = built.gauge.unwrap();
    assert_eq!(g.group, GROUP_WALL);
    assert!(
        (g.area_m2 - WIDTH_M * WALL_HEIGHT_M).abs() < 1e-12,
        "{}",
        g.area_m2
    );
    assert!((g.normal - DVec3::X).length() < 1e-12, "{}", g.normal);

    // Every sphere clears both planes and the wall by its radius, inside the plan.
    let (tan, cos) = (slope(), slope().atan().cos());
    let p = built.world.particles();
    assert!(p.len() > 50, "{} particles", p.len());
    assert_eq!(p.len(), built.fill.count);
    let tol = 1e-9;
    for (c, &r) in p.positions().iter().zip(p.radii()) {
        assert!(
            (c.z - c.x * tan) * cos >= r - tol,
            "{c} r={r} below the bed"
        );
        assert!(
            (c.x * tan + THICKNESS_M - c.z) * cos >= r - tol,
            "{c} above the ground"
        );
        assert!(c.x >= r - tol, "{c} r={r} through the toe wall");
        assert!(c.x <= LENGTH_M && (0.0..=WIDTH_M).contains(&c.y), "{c}");
    }
    // The spheres hold less than the body's volume, L · W · T.
    let solid: f64 = (0..p.len()).map(|i| p.volume(i)).sum();
    assert!(solid < LENGTH_M * WIDTH_M * THICKNESS_M, "{solid}");
}

#[test]
fn a_gauge_on_a_group_the_bed_lacks_lists_the_groups_it_has() {
    let l = scenario_with_gauge(7);
    let e = build_on(&l, Box::new(InclinedPlane::new())).unwrap_err();
    assert_eq!(
        e.to_string(),
        "tiny.ron: `wall_gauge.group` = 7: no facet of the bed mesh is in this group; \
         the bed's groups are 0 (group 0: 24 facets), 1 (group 1: 6 facets)"
    );
}
