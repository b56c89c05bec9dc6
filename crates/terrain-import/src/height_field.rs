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

use glam::{DVec2, DVec3};

use crate::mesh::{TriMesh, GROUP_BED};

/// A uniform plan grid of triangle buckets over a mesh.
#[derive(Clone, Debug)]
pub struct PlanIndex {
    mesh: TriMesh,
    origin: DVec2,
    cell_m: f64,
    nx: usize,
    ny: usize,
    /// Bucket k holds `items[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The closest point to `p` on triangle (a, b, c) (Ericson, Real-Time Collision
/// Detection, 5.1.5).
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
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
        let nx = ((hi.x - lo.x) / cell_m).floor() as usize + 1;
        let ny = ((hi.y - lo.y) / cell_m).floor() as usize + 1;
        let origin = lo.truncate();
        let cell_of = |x: f64, y: f64| -> (usize, usize) {
            let i = (((x - origin.x) / cell_m).floor().max(0.0) as usize).min(nx - 1);
            let j = (((y - origin.y) / cell_m).floor().max(0.0) as usize).min(ny - 1);
            (i, j)
        };
        let mut count = vec![0u32; nx * ny + 1];
        let mut ranges = Vec::with_capacity(mesh.triangles.len());
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.corners(t);
            let (i0, j0) = cell_of(a.x.min(b.x).min(c.x), a.y.min(b.y).min(c.y));
            let (i1, j1) = cell_of(a.x.max(b.x).max(c.x), a.y.max(b.y).max(c.y));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    count[j * nx + i + 1] += 1;
                }
            }
            ranges.push((i0, j0, i1, j1));
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; *start.last().unwrap_or(&0) as usize];
        for (t, &(i0, j0, i1, j1)) in ranges.iter().enumerate() {
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let k = j * nx + i;
                    items[fill[k] as usize] = t as u32;
                    fill[k] += 1;
                }
            }
        }
        PlanIndex {
            mesh: mesh.clone(),
            origin,
            cell_m,
            nx,
            ny,
            start,
            items,
        }
    }

    /// The indexed mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    fn bucket(&self, i: usize, j: usize) -> &[u32] {
        let k = j * self.nx + i;
        &self.items[self.start[k] as usize..self.start[k + 1] as usize]
    }

    fn cell_range(
        &self,
        x0: f64,
        x1: f64,
        y0: f64,
        y1: f64,
    ) -> Option<(usize, usize, usize, usize)> {
        let fi = |x: f64| (x - self.origin.x) / self.cell_m;
        let fj = |y: f64| (y - self.origin.y) / self.cell_m;
        let (a, b, c, d) = (
            fi(x0).floor(),
            fi(x1).floor(),
            fj(y0).floor(),
            fj(y1).floor(),
        );
        if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()) {
            return None;
        }
        if b < 0.0 || d < 0.0 || a > (self.nx - 1) as f64 || c > (self.ny - 1) as f64 {
            return None;
        }
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        Some((
            clamp(a, self.nx),
            clamp(c, self.ny),
            clamp(b, self.nx),
            clamp(d, self.ny),
        ))
    }

    /// The highest point of the surface on the vertical line through (x, y), and the
    /// triangle it lies on; `None` where no triangle covers (x, y) in plan. Ties go
    /// to the lowest triangle index.
    pub fn top_surface(&self, x: f64, y: f64) -> Option<(f64, usize)> {
        let (i, j, _, _) = self.cell_range(x, x, y, y)?;
        let p = DVec2::new(x, y);
        let mut best: Option<(f64, usize)> = None;
        for &t in self.bucket(i, j) {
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
        let (i0, j0, i1, j1) =
            self.cell_range(p.x - reach_m, p.x + reach_m, p.y - reach_m, p.y + reach_m)?;
        let mut best: Option<(DVec3, f64, u32)> = None;
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &t in self.bucket(i, j) {
                    let [a, b, c] = self.mesh.corners(t as usize);
                    let q = closest_point_on_triangle(p, a, b, c);
                    let d = (q - p).length();
                    if best.is_none_or(|(_, bd, bt)| d < bd || (d == bd && t < bt)) {
                        best = Some((q, d, t));
                    }
                }
            }
        }
        best.map(|(q, d, _)| (q, d))
    }

    /// The distance from `p` to the nearest triangle within `reach_m` in plan of `p`
    /// (exact point–triangle distance), or `None` if no triangle is that close in plan.
    pub fn distance_within(&self, p: DVec3, reach_m: f64) -> Option<f64> {
        let (i0, j0, i1, j1) =
            self.cell_range(p.x - reach_m, p.x + reach_m, p.y - reach_m, p.y + reach_m)?;
        let mut best: Option<f64> = None;
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &t in self.bucket(i, j) {
                    let [a, b, c] = self.mesh.corners(t as usize);
                    let d = (closest_point_on_triangle(p, a, b, c) - p).length();
                    if best.is_none_or(|b| d < b) {
                        best = Some(d);
                    }
                }
            }
        }
        best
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
/// `cell_m` plan grid over the ground's extent (thickness clipped at zero).
pub fn volume_between_m3(bed: &TriMesh, ground: &TriMesh, cell_m: f64) -> f64 {
    let bed_only = bed.group_only(GROUP_BED);
    let bi = PlanIndex::new(&bed_only, 2.0);
    let gi = PlanIndex::new(ground, 2.0);
    let Some((lo, hi)) = ground.bounds() else {
        return 0.0;
    };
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
