//! The Nanping road slope of Gu et al. (2022, sect. 3.1–3.2), reconstructed.
//!
//! The paper's drone mesh is not published. This module builds, deterministically, a
//! slope that matches every number the paper gives (see `data/nanping/README.md`,
//! written by [`NanpingSlope::readme`], for the full list of what is from the paper and
//! what is invented):
//! - the sliding body covers 70 m (E–W, x) × 65 m (S–N, y) in plan;
//! - maximum height difference 45 m (road at z = 0 to the highest ground point);
//! - slope-face gradients 37°–71°, computed from the ground mesh;
//! - crossing gullies, high on the left and low on the right (seen from the road);
//! - a road at the toe (south, y < 0) and a retaining wall whose soil-side face is its
//!   own facet group [`GROUP_WALL`];
//! - a sliding bed of 46 × 43 × 2 = 3 956 facets (paper: 3 916) under the body;
//! - a body volume that holds 22 816 particles of radius 0.25–0.40 m at porosity 0.4.
//!
//! Geometry (x east, y north, z up, metres). The ground is
//! z_g(x, y) = P(y) on the slope face y ≤ Y_f(x), a gentler crest zone above it, minus
//! the gullies. The face profile P has the slope tangent
//! τ(y) = τ_min + (τ_top − τ_min)(1 − y/Y_s)² for y < Y_s = 6 m, τ_min above: a steep cut
//! above the wall easing into the natural slope; P(y) is its closed-form integral from
//! the soil level behind the wall z_toe = 3 m. The face ends where P reaches the
//! face-top height z_f(x), falling linearly from 41 m (west) to 30 m (east); the crest
//! zone then rises linearly to the back edge at z_top(x), 45 m (west) to 35 m (east).
//! Three gullies run down the fall line with a gentle meander and two shallow ones
//! cross them obliquely; each has a cos² cross-section and fades out over the first
//! 4 m above the wall. The body thickness is
//! t = [T_body + (T_toe − T_body) e^(−y/4 m)] · w(x) · w(65 − y) with T_toe = z_toe (the
//! bed meets the road level at the wall foot) and w a 5–6 m smoothstep taper, so the
//! body thins to nothing at the sides and the back; the bed is z_g − t.
//!
//! Calibration (deterministic, a few fixed-point steps): τ_min and τ_top are adjusted
//! until the extreme gradients of the full-resolution ground mesh's slope-face
//! triangles are 37° and 71°, then T_body until the volume between the bed and ground
//! meshes is the target volume.

use std::path::Path;

use geometry::mean_sphere_volume_m3;
use glam::{DVec2, DVec3};

use crate::error::ImportError;
use crate::esri_grid::EsriGrid;
use crate::height_field::{volume_between_m3, PlanIndex};
use crate::mesh::{
    import, ImportOptions, Imported, TriMesh, GROUP_BED, GROUP_ROAD, GROUP_WALL, GROUP_WALL_FRONT,
};
use crate::terrain_source::{facet_groups_of, FacetGroup, TerrainSource};

/// Plan extent of the sliding body, west to east (x), metres (paper).
pub const WIDTH_EW_M: f64 = 70.0;
/// Plan extent of the sliding body, south to north (y), metres (paper).
pub const LENGTH_SN_M: f64 = 65.0;
/// Maximum height difference of the model, metres (paper, "approximately 45 m").
pub const RELIEF_M: f64 = 45.0;
/// Smallest slope-face gradient, degrees (paper).
pub const GRADIENT_MIN_DEG: f64 = 37.0;
/// Largest slope-face gradient, degrees (paper).
pub const GRADIENT_MAX_DEG: f64 = 71.0;
/// Facets of the paper's sliding bed.
pub const PAPER_BED_FACETS: usize = 3916;
/// Particles of the paper's body at equilibrium.
pub const PAPER_PARTICLES: usize = 22_816;
/// Smallest particle radius, metres (paper).
pub const RADIUS_MIN_M: f64 = 0.25;
/// Largest particle radius, metres (paper).
pub const RADIUS_MAX_M: f64 = 0.40;
/// Porosity assumed at equilibrium (not in the paper; a typical value for a dense
/// random sphere packing with some wall effect).
pub const ASSUMED_POROSITY: f64 = 0.40;

/// Soil level behind the retaining wall above the road, metres (invented).
pub const Z_TOE_M: f64 = 3.0;
/// Height of the retaining wall's crest above the road, metres (invented).
pub const WALL_CREST_M: f64 = 3.5;
/// Thickness of the retaining wall, metres (invented).
pub const WALL_THICKNESS_M: f64 = 0.4;
/// Width of the road strip in front of the wall, metres (invented; a two-lane road).
pub const ROAD_WIDTH_M: f64 = 7.6;
/// Length of the steep cut band above the wall, metres (invented).
pub const STEEP_BAND_M: f64 = 6.0;

/// Body volume that holds `n` spheres of radius uniform on [a, b] at porosity
/// `porosity`, m³: n · V̄ / (1 − porosity).
pub fn body_volume_for(n: usize, a: f64, b: f64, porosity: f64) -> f64 {
    n as f64 * mean_sphere_volume_m3(a, b) / (1.0 - porosity)
}

fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// One gully: a cos² trough of `depth_m` and half-width `half_width_m` along an axis.
#[derive(Clone, Debug)]
struct Gully {
    /// Axis: either a meandering line down the fall line or an oblique segment.
    axis: GullyAxis,
    depth_m: f64,
    half_width_m: f64,
}

#[derive(Clone, Debug)]
enum GullyAxis {
    /// x = x0 + a sin(2π y / wavelength + phase).
    DownSlope {
        x0: f64,
        amplitude: f64,
        wavelength: f64,
        phase: f64,
    },
    /// Segment from `from` to `to`, fading over its first and last 15 %.
    Oblique { from: DVec2, to: DVec2 },
}

impl Gully {
    fn depth_at(&self, x: f64, y: f64) -> f64 {
        let (d, along) = match self.axis {
            GullyAxis::DownSlope {
                x0,
                amplitude,
                wavelength,
                phase,
            } => {
                let xc = x0 + amplitude * (std::f64::consts::TAU * y / wavelength + phase).sin();
                // Horizontal offset times the cosine of the axis angle is the distance.
                let slope = amplitude * std::f64::consts::TAU / wavelength
                    * (std::f64::consts::TAU * y / wavelength + phase).cos();
                ((x - xc) / (1.0 + slope * slope).sqrt(), 1.0)
            }
            GullyAxis::Oblique { from, to } => {
                let p = DVec2::new(x, y);
                let ab = to - from;
                let s = ((p - from).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                let d = (p - (from + ab * s)).length();
                (d, smoothstep(s / 0.15) * smoothstep((1.0 - s) / 0.15))
            }
        };
        if d.abs() >= self.half_width_m {
            return 0.0;
        }
        let c = (0.5 * std::f64::consts::PI * d / self.half_width_m).cos();
        self.depth_m * c * c * along
    }
}

/// The analytic shape of the reconstructed slope, after calibration.
#[derive(Clone, Debug)]
pub struct NanpingShape {
    /// Slope tangent of the natural face above the steep band (calibrated).
    pub tan_min: f64,
    /// Slope tangent at the wall crest, the steepest cut (calibrated).
    pub tan_top: f64,
    /// Body thickness away from the toe and the tapers, metres (calibrated).
    pub t_body_m: f64,
    gullies: Vec<Gully>,
}

impl NanpingShape {
    fn uncalibrated() -> NanpingShape {
        let down = |x0, amplitude, wavelength, phase| Gully {
            axis: GullyAxis::DownSlope {
                x0,
                amplitude,
                wavelength,
                phase,
            },
            depth_m: 1.2,
            half_width_m: 4.0,
        };
        let oblique = |a: [f64; 2], b: [f64; 2]| Gully {
            axis: GullyAxis::Oblique {
                from: DVec2::from_array(a),
                to: DVec2::from_array(b),
            },
            depth_m: 0.6,
            half_width_m: 4.5,
        };
        NanpingShape {
            tan_min: GRADIENT_MIN_DEG.to_radians().tan(),
            tan_top: GRADIENT_MAX_DEG.to_radians().tan(),
            t_body_m: 1.2,
            gullies: vec![
                down(15.0, 1.5, 37.0, 0.0),
                down(34.0, 2.0, 29.0, 1.0),
                down(55.0, 1.5, 33.0, 2.0),
                oblique([6.0, 38.0], [42.0, 12.0]),
                oblique([66.0, 30.0], [36.0, 8.0]),
            ],
        }
    }

    /// Face profile P(y), metres.
    fn profile(&self, y: f64) -> f64 {
        let ys = STEEP_BAND_M;
        let extra = self.tan_top - self.tan_min;
        let band = if y < ys {
            let q = 1.0 - y / ys;
            extra * ys / 3.0 * (1.0 - q * q * q)
        } else {
            extra * ys / 3.0
        };
        Z_TOE_M + self.tan_min * y + band
    }

    /// Height of the top of the slope face at `x`, metres (41 m west to 30 m east).
    pub fn face_top_z(x: f64) -> f64 {
        41.0 - 11.0 * x / WIDTH_EW_M
    }

    /// Height of the back (north) edge of the ground at `x`, metres (45 m to 35 m).
    pub fn back_edge_z(x: f64) -> f64 {
        RELIEF_M - 10.0 * x / WIDTH_EW_M
    }

    /// y where the slope face ends at `x` (P(y) = face-top height), metres.
    pub fn face_top_y(&self, x: f64) -> f64 {
        let target = Self::face_top_z(x);
        let (mut lo, mut hi) = (0.0, LENGTH_SN_M);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.profile(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// True if (x, y) lies on the slope face (between the wall and the face top), where
    /// the paper's 37°–71° applies.
    pub fn in_slope_face(&self, x: f64, y: f64) -> bool {
        (0.0..=WIDTH_EW_M).contains(&x) && y >= 0.0 && y <= self.face_top_y(x)
    }

    fn gully_depth(&self, x: f64, y: f64) -> f64 {
        let fade = smoothstep(y / 4.0);
        fade * self.gullies.iter().map(|g| g.depth_at(x, y)).sum::<f64>()
    }

    /// Ground-surface height at (x, y), metres (valid on the body's plan rectangle).
    pub fn ground_z(&self, x: f64, y: f64) -> f64 {
        let yf = self.face_top_y(x);
        let base = if y <= yf {
            self.profile(y)
        } else {
            let zf = Self::face_top_z(x);
            zf + (Self::back_edge_z(x) - zf) * (y - yf) / (LENGTH_SN_M - yf)
        };
        base - self.gully_depth(x, y)
    }

    /// Body thickness at (x, y), metres (vertical, ground minus bed).
    pub fn thickness(&self, x: f64, y: f64) -> f64 {
        let t_y = self.t_body_m + (Z_TOE_M - self.t_body_m) * (-y / 4.0).exp();
        let wx = smoothstep(x / 5.0) * smoothstep((WIDTH_EW_M - x) / 5.0);
        let wy = smoothstep((LENGTH_SN_M - y) / 6.0);
        t_y * wx * wy
    }

    /// Bed (sliding surface) height at (x, y), metres.
    pub fn bed_z(&self, x: f64, y: f64) -> f64 {
        self.ground_z(x, y) - self.thickness(x, y)
    }
}

/// Mesh resolutions of a Nanping build.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NanpingResolution {
    /// Bed cells along x (two facets each).
    pub bed_cells_x: usize,
    /// Bed cells along y.
    pub bed_cells_y: usize,
    /// Ground grid spacing, metres.
    pub ground_cell_m: f64,
}

impl NanpingResolution {
    /// The paper-sized build: 46 × 43 bed cells (3 956 facets), 0.5 m ground grid.
    pub fn full() -> Self {
        NanpingResolution {
            bed_cells_x: 46,
            bed_cells_y: 43,
            ground_cell_m: 0.5,
        }
    }

    /// The quick CI build: the same shape on 23 × 22 bed cells and a 1 m ground grid.
    pub fn quick() -> Self {
        NanpingResolution {
            bed_cells_x: 23,
            bed_cells_y: 22,
            ground_cell_m: 1.0,
        }
    }
}

/// The generated slope: bed mesh (with wall and road), ground surface, and the shape.
#[derive(Clone, Debug)]
pub struct NanpingSlope {
    /// The calibrated analytic shape.
    pub shape: NanpingShape,
    /// The resolution it was meshed at.
    pub resolution: NanpingResolution,
    /// Sliding bed, retaining wall and road, with facet groups ([`GROUP_BED`],
    /// [`GROUP_WALL`], [`GROUP_WALL_FRONT`], [`GROUP_ROAD`]); normals point up / out
    /// of the rock (into the body, toward the road).
    pub bed: TriMesh,
    /// The ground surface as an ESRI grid (metres, cell centres on the mesh nodes).
    pub ground_grid: EsriGrid,
    /// The ground surface triangulated as the importer does it.
    pub ground: TriMesh,
}

/// Numbers measured on a generated slope (see [`NanpingSlope::measure`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NanpingNumbers {
    /// Plan extent of the body (thickness > 1 cm) along x, metres.
    pub body_extent_x_m: f64,
    /// Plan extent of the body along y, metres.
    pub body_extent_y_m: f64,
    /// Highest ground point minus lowest bed point, metres.
    pub relief_m: f64,
    /// Facets in the bed group.
    pub bed_facets: usize,
    /// Facets in the wall group.
    pub wall_facets: usize,
    /// Smallest gradient of the ground's slope-face triangles, degrees.
    pub face_gradient_min_deg: f64,
    /// Largest gradient of the ground's slope-face triangles, degrees.
    pub face_gradient_max_deg: f64,
    /// Volume between bed and ground, m³.
    pub body_volume_m3: f64,
}

/// Extreme gradients (degrees) of the triangles of `ground` whose three corners all
/// lie on the slope face of `shape`.
pub fn face_gradient_range_deg(ground: &TriMesh, shape: &NanpingShape) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for t in 0..ground.triangles.len() {
        if ground
            .corners(t)
            .iter()
            .all(|p| shape.in_slope_face(p.x, p.y))
        {
            let g = ground.gradient_deg(t);
            lo = lo.min(g);
            hi = hi.max(g);
        }
    }
    (lo, hi)
}

fn ground_grid(shape: &NanpingShape, cell_m: f64) -> EsriGrid {
    let ncols = (WIDTH_EW_M / cell_m).round() as usize + 1;
    let nrows = (LENGTH_SN_M / cell_m).round() as usize + 1;
    let mut values = Vec::with_capacity(ncols * nrows);
    for r in 0..nrows {
        let y = (nrows - 1 - r) as f64 * cell_m;
        for c in 0..ncols {
            // Rounded to 0.1 mm, as written to the file, so the file is the mesh.
            values.push((shape.ground_z(c as f64 * cell_m, y) * 1e4).round() / 1e4);
        }
    }
    EsriGrid {
        ncols,
        nrows,
        x_sw_center: 0.0,
        y_sw_center: 0.0,
        cellsize: cell_m,
        nodata: -9999.0,
        values,
    }
}

fn grid_mesh(grid: &EsriGrid) -> TriMesh {
    let raw = grid.to_raw_mesh();
    TriMesh {
        vertices: raw.vertices,
        triangles: raw.triangles,
        groups: None,
    }
}

/// Adds quad (a, b, c, d) (a ring of corners) as two triangles whose normal points
/// along `facing`.
fn push_quad(mesh: &mut TriMesh, groups: &mut Vec<u32>, q: [u32; 4], facing: DVec3, group: u32) {
    let [a, b, c, d] = q;
    let n = (mesh.vertices[b as usize] - mesh.vertices[a as usize])
        .cross(mesh.vertices[c as usize] - mesh.vertices[a as usize]);
    let (t1, t2) = if n.dot(facing) >= 0.0 {
        ([a, b, c], [a, c, d])
    } else {
        ([a, c, b], [a, d, c])
    };
    mesh.triangles.push(t1);
    mesh.triangles.push(t2);
    groups.push(group);
    groups.push(group);
}

fn bed_mesh(shape: &NanpingShape, res: NanpingResolution) -> TriMesh {
    let (nx, ny) = (res.bed_cells_x, res.bed_cells_y);
    let dx = WIDTH_EW_M / nx as f64;
    let dy = LENGTH_SN_M / ny as f64;
    let mut m = TriMesh::default();
    let mut groups = Vec::new();
    let node = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            let (x, y) = (i as f64 * dx, j as f64 * dy);
            m.vertices.push(DVec3::new(x, y, shape.bed_z(x, y)));
        }
    }
    for j in 0..ny {
        for i in 0..nx {
            push_quad(
                &mut m,
                &mut groups,
                [
                    node(i, j),
                    node(i + 1, j),
                    node(i + 1, j + 1),
                    node(i, j + 1),
                ],
                DVec3::Z,
                GROUP_BED,
            );
        }
    }
    // Wall: soil-side face at y = 0 from the bed to the crest, the crest, the road-side
    // face at y = -thickness down to the road, then the road.
    let base = m.vertices.len() as u32;
    let yf = -WALL_THICKNESS_M;
    let yr = -WALL_THICKNESS_M - ROAD_WIDTH_M;
    for i in 0..=nx {
        let x = i as f64 * dx;
        m.vertices.push(DVec3::new(x, 0.0, WALL_CREST_M)); // base + 4i
        m.vertices.push(DVec3::new(x, yf, WALL_CREST_M)); // + 1
        m.vertices.push(DVec3::new(x, yf, 0.0)); // + 2
        m.vertices.push(DVec3::new(x, yr, 0.0)); // + 3
    }
    let w = |i: usize, k: u32| base + 4 * i as u32 + k;
    for i in 0..nx {
        push_quad(
            &mut m,
            &mut groups,
            [node(i, 0), node(i + 1, 0), w(i + 1, 0), w(i, 0)],
            DVec3::Y,
            GROUP_WALL,
        );
        push_quad(
            &mut m,
            &mut groups,
            [w(i, 0), w(i + 1, 0), w(i + 1, 1), w(i, 1)],
            DVec3::Z,
            GROUP_WALL_FRONT,
        );
        push_quad(
            &mut m,
            &mut groups,
            [w(i, 1), w(i + 1, 1), w(i + 1, 2), w(i, 2)],
            -DVec3::Y,
            GROUP_WALL_FRONT,
        );
        push_quad(
            &mut m,
            &mut groups,
            [w(i, 2), w(i + 1, 2), w(i + 1, 3), w(i, 3)],
            DVec3::Z,
            GROUP_ROAD,
        );
    }
    m.groups = Some(groups);
    m
}

impl NanpingSlope {
    /// Target body volume: 22 816 spheres of radius uniform on 0.25–0.40 m at porosity
    /// 0.4, m³ (≈ 5 759 m³).
    pub fn target_body_volume_m3() -> f64 {
        body_volume_for(
            PAPER_PARTICLES,
            RADIUS_MIN_M,
            RADIUS_MAX_M,
            ASSUMED_POROSITY,
        )
    }

    /// Calibrates the shape (always on the full resolution, so every build has the
    /// same geometry) and meshes it at `resolution`.
    pub fn generate(resolution: NanpingResolution) -> NanpingSlope {
        Self::generate_for_volume(resolution, Self::target_body_volume_m3())
    }

    /// As [`NanpingSlope::generate`], with the body thickness calibrated to
    /// `body_volume_m3` instead of the paper-derived target (for studies of a thicker
    /// or thinner body; the rest of the shape is unchanged).
    pub fn generate_for_volume(resolution: NanpingResolution, body_volume_m3: f64) -> NanpingSlope {
        let full = NanpingResolution::full();
        let mut shape = NanpingShape::uncalibrated();
        // Gradient targets: fixed-point steps on the tangents of the two angles.
        for _ in 0..40 {
            let ground = grid_mesh(&ground_grid(&shape, full.ground_cell_m));
            let (lo, hi) = face_gradient_range_deg(&ground, &shape);
            let step =
                |tan: f64, have: f64, want: f64| (tan.atan() + (want - have).to_radians()).tan();
            shape.tan_min = step(shape.tan_min, lo, GRADIENT_MIN_DEG);
            shape.tan_top = step(shape.tan_top, hi, GRADIENT_MAX_DEG);
            if (lo - GRADIENT_MIN_DEG).abs() < 5e-3 && (hi - GRADIENT_MAX_DEG).abs() < 5e-3 {
                break;
            }
        }
        // Volume target: the volume is nearly linear in T_body.
        let target = body_volume_m3;
        let ground = grid_mesh(&ground_grid(&shape, full.ground_cell_m));
        let mut prev: Option<(f64, f64)> = None;
        for _ in 0..8 {
            let v = volume_between_m3(&bed_mesh(&shape, full), &ground, 0.25);
            let t = shape.t_body_m;
            let next = match prev {
                Some((t0, v0)) if (v - v0).abs() > 1e-9 => t + (target - v) * (t - t0) / (v - v0),
                _ => t * (1.0 + 0.9 * (target - v) / v),
            };
            prev = Some((t, v));
            shape.t_body_m = next;
            if (target - v).abs() < 1e-3 {
                break;
            }
        }
        let ground_grid = ground_grid(&shape, resolution.ground_cell_m);
        let ground = grid_mesh(&ground_grid);
        let bed = bed_mesh(&shape, resolution);
        NanpingSlope {
            shape,
            resolution,
            bed,
            ground_grid,
            ground,
        }
    }

    /// Measures the paper's numbers on the meshes (see [`NanpingNumbers`]).
    pub fn measure(&self) -> NanpingNumbers {
        measure(&self.bed, &self.ground, &self.shape)
    }

    /// Writes `bed.stl` (binary, facet group in each attribute word), `ground.asc` and
    /// `README.md` into `dir` (created if missing).
    pub fn write_to(&self, dir: &Path) -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        let mut stl = Vec::new();
        crate::stl::write_binary_stl(
            &self.bed,
            "raindem reconstructed Nanping sliding bed, wall, road; attribute = facet group",
            DVec3::ZERO,
            &mut stl,
        )
        .map_err(|e| std::io::Error::other(e.to_string()))?;
        std::fs::write(dir.join("bed.stl"), stl)?;
        let mut asc = Vec::new();
        self.ground_grid.write(&mut asc, 4)?;
        std::fs::write(dir.join("ground.asc"), asc)?;
        std::fs::write(dir.join("README.md"), self.readme())
    }

    /// The README of the generated data: every number, and what is from the paper and
    /// what is invented.
    pub fn readme(&self) -> String {
        let n = self.measure();
        let s = &self.shape;
        let vbar = mean_sphere_volume_m3(RADIUS_MIN_M, RADIUS_MAX_M);
        let variant = if self.resolution == NanpingResolution::full() {
            String::new()
        } else {
            format!(
                "> **Quick CI variant**: the same calibrated shape meshed coarser ({} × {} bed cells, \
                 {} m ground grid), so its measured numbers differ from the paper's by the \
                 discretisation; the paper-sized build is in the parent directory.\n\n",
                self.resolution.bed_cells_x, self.resolution.bed_cells_y, self.resolution.ground_cell_m
            )
        };
        let body = format!(
            include_str!("nanping_readme.md"),
            bed_x = self.resolution.bed_cells_x,
            bed_y = self.resolution.bed_cells_y,
            bed_facets = n.bed_facets,
            wall_facets = n.wall_facets,
            cell = self.resolution.ground_cell_m,
            ncols = self.ground_grid.ncols,
            nrows = self.ground_grid.nrows,
            ex = n.body_extent_x_m,
            ey = n.body_extent_y_m,
            relief = n.relief_m,
            gmin = n.face_gradient_min_deg,
            gmax = n.face_gradient_max_deg,
            vol = n.body_volume_m3,
            target = Self::target_body_volume_m3(),
            vbar = vbar,
            amin = s.tan_min.atan().to_degrees(),
            atop = s.tan_top.atan().to_degrees(),
            tbody = s.t_body_m,
            ztoe = Z_TOE_M,
            crest = WALL_CREST_M,
            wall_t = WALL_THICKNESS_M,
            road = ROAD_WIDTH_M,
            band = STEEP_BAND_M,
        );
        match body.split_once("\n\n") {
            Some((title, rest)) => format!("{title}\n\n{variant}{rest}"),
            None => body,
        }
    }
}

/// What each facet group of the generated bed is.
fn group_name(id: u32) -> Option<&'static str> {
    match id {
        GROUP_BED => Some("sliding bed"),
        GROUP_WALL => Some("retaining wall, soil side"),
        GROUP_WALL_FRONT => Some("retaining wall, crest and road side"),
        GROUP_ROAD => Some("road"),
        _ => None,
    }
}

/// The generated slope as a scenario's terrain: its bed (with wall and road) and its
/// ground mesh, the groups named, and one note saying the slope is a reconstruction.
impl TerrainSource for NanpingSlope {
    fn bed(&self) -> &TriMesh {
        &self.bed
    }

    fn ground(&self) -> &TriMesh {
        &self.ground
    }

    fn facet_groups(&self) -> Vec<FacetGroup> {
        facet_groups_of(&self.bed, group_name)
    }

    fn notes(&self) -> Vec<String> {
        let variant = if self.resolution == NanpingResolution::quick() {
            "quick".to_string()
        } else if self.resolution == NanpingResolution::full() {
            "full".to_string()
        } else {
            format!(
                "{} × {} bed cells",
                self.resolution.bed_cells_x, self.resolution.bed_cells_y
            )
        };
        vec![format!(
            "terrain: the Nanping slope is reconstructed from the paper's description \
             (terrain-import nanping.rs, {variant} variant), not the surveyed drone mesh"
        )]
    }

    fn into_meshes(self: Box<Self>) -> (TriMesh, TriMesh) {
        (self.bed, self.ground)
    }
}

/// Loads a written slope (`bed.stl` with its facet groups, `ground.asc`) from `dir`
/// through the importers, exactly as a user's own slope would be loaded. Returns
/// (bed, ground).
pub fn load_files(dir: &Path) -> Result<(Imported, Imported), ImportError> {
    let bed_opts = ImportOptions {
        stl_attribute_is_group: true,
        ..Default::default()
    };
    let bed = import(&dir.join("bed.stl"), &bed_opts)?;
    let ground = import(&dir.join("ground.asc"), &ImportOptions::default())?;
    Ok((bed, ground))
}

/// Measures the paper's numbers on a bed (with groups) and a ground mesh.
pub fn measure(bed: &TriMesh, ground: &TriMesh, shape: &NanpingShape) -> NanpingNumbers {
    let (gmin, gmax) = face_gradient_range_deg(ground, shape);
    let zmax = ground
        .vertices
        .iter()
        .map(|v| v.z)
        .fold(f64::NEG_INFINITY, f64::max);
    let zmin = bed
        .vertices
        .iter()
        .map(|v| v.z)
        .fold(f64::INFINITY, f64::min);
    // Body extent: ground vertices where the body is thicker than 1 cm.
    let bed_only = bed.group_only(GROUP_BED);
    let bi = PlanIndex::new(&bed_only, 2.0);
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for v in &ground.vertices {
        if let Some((zb, _)) = bi.top_surface(v.x, v.y) {
            if v.z - zb > 0.01 {
                lo = lo.min(v.truncate());
                hi = hi.max(v.truncate());
            }
        }
    }
    NanpingNumbers {
        body_extent_x_m: hi.x - lo.x,
        body_extent_y_m: hi.y - lo.y,
        relief_m: zmax - zmin,
        bed_facets: bed.triangles_in_group(GROUP_BED).len(),
        wall_facets: bed.triangles_in_group(GROUP_WALL).len(),
        face_gradient_min_deg: gmin,
        face_gradient_max_deg: gmax,
        body_volume_m3: volume_between_m3(bed, ground, 0.25),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quick_slope_as_a_terrain_source_has_the_meshed_groups() {
        let slope = NanpingSlope::generate(NanpingResolution::quick());
        let source: &dyn TerrainSource = &slope;
        // 23 × 22 bed cells of two facets; along x, 23 wall quads on each of the soil
        // side, the crest, the road side and the road.
        let groups = source.facet_groups();
        let summary: Vec<(u32, &str, usize)> = groups
            .iter()
            .map(|g| (g.id, g.name.as_str(), g.facets))
            .collect();
        assert_eq!(
            summary,
            vec![
                (GROUP_BED, "sliding bed", 2 * 23 * 22),
                (GROUP_WALL, "retaining wall, soil side", 2 * 23),
                (
                    GROUP_WALL_FRONT,
                    "retaining wall, crest and road side",
                    4 * 23
                ),
                (GROUP_ROAD, "road", 2 * 23),
            ]
        );
        let bed = source.bed();
        bed.validate("bed").unwrap();
        assert_eq!(bed.triangles.len(), groups.iter().map(|g| g.facets).sum());
        let area = |g: u32| -> f64 {
            bed.triangles_in_group(g)
                .iter()
                .map(|&t| bed.triangle_area_m2(t))
                .sum()
        };
        // The road is 70 m × 7.6 m at z = 0; the wall front is the 0.4 m crest plus the
        // 3.5 m road-side face along 70 m.
        assert!((area(GROUP_ROAD) - WIDTH_EW_M * ROAD_WIDTH_M).abs() < 1e-9);
        let front = WIDTH_EW_M * (WALL_THICKNESS_M + WALL_CREST_M);
        assert!((area(GROUP_WALL_FRONT) - front).abs() < 1e-9);
        // The soil side stands in the plane y = 0 and faces the body (north).
        for t in bed.triangles_in_group(GROUP_WALL) {
            assert!(bed.corners(t).iter().all(|p| p.y == 0.0));
            let n = bed.area_normal(t).normalize();
            assert!((n - DVec3::Y).length() < 1e-12, "{n}");
        }
        // A 1 m ground grid over 70 m × 65 m.
        let ground = source.ground();
        assert_eq!(ground.vertices.len(), 71 * 66);
        assert_eq!(ground.triangles.len(), 2 * 70 * 65);
        let notes = source.notes();
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].contains("(terrain-import nanping.rs, quick variant)"),
            "{notes:?}"
        );
        let (b, g) = Box::new(slope.clone()).into_meshes();
        assert_eq!(b, slope.bed);
        assert_eq!(g, slope.ground);
    }
}
