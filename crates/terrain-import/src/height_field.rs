//! Plan-view queries on a triangle mesh: the highest surface under a vertical line,
//! the exact distance from a point to the nearby triangles, and a sampled height
//! raster with its gradient.
//!
//! [`PlanIndex`] buckets the triangles on a uniform grid in plan (x, y) by their plan
//! bounding boxes. A vertical ray from the sky at (x, y) first meets the triangle whose
//! plane is highest at (x, y) among those whose plan projection contains the point; the
//! point-in-triangle test is done in 2D with barycentric coordinates, so the result is
//! exact up to round-off. (parry3d's general ray casting would do the same work with a
//! BVH; a vertical ray reduces to this 2D test, which is simpler and deterministic.)
//! Vertical triangles (zero plan area, e.g. a retaining wall) are never hit from above
//! and are skipped by [`PlanIndex::top_surface`]; they are kept for distance queries.
//!
//! [`HeightRaster`] samples the top surface on a regular grid of nodes and
//! interpolates bilinearly; it is the fast, approximate surface used while relaxing a
//! sphere packing (the final acceptance uses exact distances).

use geometry::{closest_point_on_triangle, CellGrid, GridShape};
use glam::{DVec2, DVec3};

use crate::mesh::{TriMesh, GROUP_BED};

/// A uniform plan grid of triangle buckets over a mesh: each triangle listed in every
/// cell its plan bounding box touches.
#[derive(Clone, Debug)]
pub struct PlanIndex {
    mesh: TriMesh,
    grid: CellGrid<2>,
}

impl PlanIndex {
    /// Indexes `mesh` with plan buckets of `cell_m` metres (a few triangle sizes is a
    /// good choice). `cell_m` is raised to 1e-3 of the plan extent if smaller, so a
    /// huge mesh cannot ask for an unbounded grid.
    pub fn new(mesh: &TriMesh, cell_m: f64) -> PlanIndex {
        let (lo, hi) = mesh.bounds().unwrap_or((DVec3::ZERO, DVec3::ZERO));
        let extent = (hi - lo).truncate().max_element().max(1e-9);
        let cell_m = if cell_m.is_finite() && cell_m > 0.0 {
            cell_m.max(extent * 1e-3)
        } else {
            extent / 64.0
        };
        let shape = GridShape::covering(lo.truncate().to_array(), hi.truncate().to_array(), cell_m);
        let plan_boxes = (0..mesh.triangles.len()).map(|t| {
            let [a, b, c] = mesh.corners(t);
            (
                [a.x.min(b.x).min(c.x), a.y.min(b.y).min(c.y)],
                [a.x.max(b.x).max(c.x), a.y.max(b.y).max(c.y)],
            )
        });
        PlanIndex {
            mesh: mesh.clone(),
            grid: CellGrid::with_boxes(shape, plan_boxes),
        }
    }

    /// The indexed mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The highest point of the surface on the vertical line through (x, y), and the
    /// triangle it lies on; `None` where no triangle covers (x, y) in plan. Ties go
    /// to the lowest triangle index.
    pub fn top_surface(&self, x: f64, y: f64) -> Option<(f64, usize)> {
        let p = DVec2::new(x, y);
        let mut best: Option<(f64, usize)> = None;
        for &t in self.grid.items_at([x, y]) {
            let [a, b, c] = self.mesh.corners(t as usize);
            if let Some(z) = vertical_hit(p, a, b, c) {
                let better = match best {
                    None => true,
                    Some((bz, bt)) => z > bz || (z == bz && (t as usize) < bt),
                };
                if better {
                    best = Some((z, t as usize));
                }
            }
        }
        best
    }

    /// The nearest point to `p` on the triangles within `reach_m` in plan of `p`, and
    /// its distance (ties to the lowest triangle index).
    pub fn nearest_within(&self, p: DVec3, reach_m: f64) -> Option<(DVec3, f64)> {
        let (lo, hi) = self.plan_cells_within(p, reach_m)?;
        let mut best: Option<(DVec3, f64, usize)> = None;
        self.grid.for_each_in(lo, hi, |t| {
            let [a, b, c] = self.mesh.corners(t);
            let (q, _) = closest_point_on_triangle(p, a, b, c);
            let d = (q - p).length();
            if best.is_none_or(|(_, bd, bt)| d < bd || (d == bd && t < bt)) {
                best = Some((q, d, t));
            }
        });
        best.map(|(q, d, _)| (q, d))
    }

    /// The distance from `p` to the nearest triangle within `reach_m` in plan of `p`
    /// (exact point–triangle distance), or `None` if no triangle is that close in plan.
    pub fn distance_within(&self, p: DVec3, reach_m: f64) -> Option<f64> {
        let (lo, hi) = self.plan_cells_within(p, reach_m)?;
        let mut best: Option<f64> = None;
        self.grid.for_each_in(lo, hi, |t| {
            let [a, b, c] = self.mesh.corners(t);
            let d = (closest_point_on_triangle(p, a, b, c).0 - p).length();
            if best.is_none_or(|b| d < b) {
                best = Some(d);
            }
        });
        best
    }

    /// The block of cells within `reach_m` of `p` in plan; `None` when it misses the
    /// grid.
    fn plan_cells_within(&self, p: DVec3, reach_m: f64) -> Option<([usize; 2], [usize; 2])> {
        self.grid.shape().cell_range(
            [p.x - reach_m, p.y - reach_m],
            [p.x + reach_m, p.y + reach_m],
        )
    }
}

/// Height at plan point `p` of the plane of triangle (a, b, c) if `p` lies inside
/// its plan projection (edges included); `None` for vertical triangles.
pub fn vertical_hit(p: DVec2, a: DVec3, b: DVec3, c: DVec3) -> Option<f64> {
    let (a2, b2, c2) = (a.truncate(), b.truncate(), c.truncate());
    let area = (b2 - a2).perp_dot(c2 - a2);
    if area.abs() <= 1e-14 * ((b2 - a2).length_squared() + (c2 - a2).length_squared()) {
        return None;
    }
    let w0 = (b2 - p).perp_dot(c2 - p) / area;
    let w1 = (c2 - p).perp_dot(a2 - p) / area;
    let w2 = 1.0 - w0 - w1;
    let eps = -1e-12;
    (w0 >= eps && w1 >= eps && w2 >= eps).then_some(w0 * a.z + w1 * b.z + w2 * c.z)
}

/// The top surface of a mesh sampled on a regular plan grid of nodes.
#[derive(Clone, Debug)]
pub struct HeightRaster {
    /// Plan position of node (0, 0) in metres.
    pub origin: DVec2,
    /// Node spacing in metres.
    pub cell_m: f64,
    /// Nodes along x.
    pub nx: usize,
    /// Nodes along y.
    pub ny: usize,
    /// Heights in metres, row-major from the south (`z[j * nx + i]`); NaN where the
    /// mesh does not cover the node.
    pub z: Vec<f64>,
}

impl HeightRaster {
    /// Samples the top surface of `index` on nodes spaced `cell_m` metres over the plan
    /// rectangle `lo..=hi`.
    /// A non-positive or non-finite `cell_m`, or one that would need more than 10⁸
    /// nodes, is replaced by the smallest spacing within that budget.
    pub fn sample(index: &PlanIndex, lo: DVec2, hi: DVec2, cell_m: f64) -> HeightRaster {
        let extent = (hi - lo).abs();
        let floor = (extent.x * extent.y / 1e8)
            .sqrt()
            .max(extent.max_element() / 1e4)
            .max(1e-9);
        let cell_m = if cell_m.is_finite() && cell_m > 0.0 {
            cell_m.max(floor)
        } else {
            floor.max(extent.max_element() / 64.0)
        };
        let nx = (extent.x / cell_m).round().clamp(1.0, 1e8) as usize + 1;
        let ny = (extent.y / cell_m).round().clamp(1.0, 1e8) as usize + 1;
        let mut z = vec![f64::NAN; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (lo.x + i as f64 * cell_m, lo.y + j as f64 * cell_m);
                if let Some((h, _)) = index.top_surface(x, y) {
                    z[j * nx + i] = h;
                }
            }
        }
        HeightRaster {
            origin: lo,
            cell_m,
            nx,
            ny,
            z,
        }
    }

    /// Bilinear height and gradient (∂z/∂x, ∂z/∂y) at (x, y); `None` outside the grid
    /// or next to an uncovered node.
    pub fn height_and_gradient(&self, x: f64, y: f64) -> Option<(f64, DVec2)> {
        let u = (x - self.origin.x) / self.cell_m;
        let v = (y - self.origin.y) / self.cell_m;
        if !(u >= 0.0 && v >= 0.0 && u <= (self.nx - 1) as f64 && v <= (self.ny - 1) as f64) {
            return None;
        }
        let i = (u.floor() as usize).min(self.nx - 2);
        let j = (v.floor() as usize).min(self.ny - 2);
        let (fu, fv) = (u - i as f64, v - j as f64);
        let z00 = self.z[j * self.nx + i];
        let z10 = self.z[j * self.nx + i + 1];
        let z01 = self.z[(j + 1) * self.nx + i];
        let z11 = self.z[(j + 1) * self.nx + i + 1];
        let h = z00 * (1.0 - fu) * (1.0 - fv)
            + z10 * fu * (1.0 - fv)
            + z01 * (1.0 - fu) * fv
            + z11 * fu * fv;
        if !h.is_finite() {
            return None;
        }
        let gx = ((z10 - z00) * (1.0 - fv) + (z11 - z01) * fv) / self.cell_m;
        let gy = ((z01 - z00) * (1.0 - fu) + (z11 - z10) * fu) / self.cell_m;
        Some((h, DVec2::new(gx, gy)))
    }
}

/// Volume between the bed group of `bed` and `ground`, m³, by the midpoint rule on a
/// `cell_m` plan grid over the ground's extent (thickness clipped at zero), coarsened to
/// at most about 4·10⁷ samples.
pub fn volume_between_m3(bed: &TriMesh, ground: &TriMesh, cell_m: f64) -> f64 {
    let bed_only = bed.group_only(GROUP_BED);
    let bi = PlanIndex::new(&bed_only, 2.0);
    let gi = PlanIndex::new(ground, 2.0);
    let Some((lo, hi)) = ground.bounds() else {
        return 0.0;
    };
    // At most about 4·10⁷ samples: a survey of square kilometres at the fill's spacing
    // would otherwise take minutes before the fill is even costed.
    let cell_m = cell_m.max(((hi.x - lo.x) * (hi.y - lo.y) / 4e7).sqrt());
    let nx = ((hi.x - lo.x) / cell_m).floor() as usize;
    let ny = ((hi.y - lo.y) / cell_m).floor() as usize;
    let mut v = 0.0;
    for j in 0..ny {
        let y = lo.y + (j as f64 + 0.5) * cell_m;
        let mut row = 0.0;
        for i in 0..nx {
            let x = lo.x + (i as f64 + 0.5) * cell_m;
            if let (Some((zg, _)), Some((zb, _))) = (gi.top_surface(x, y), bi.top_surface(x, y)) {
                row += (zg - zb).max(0.0);
            }
        }
        v += row;
    }
    v * cell_m * cell_m
}
