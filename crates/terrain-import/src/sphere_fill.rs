//! Filling the sliding body (the region between a bed mesh and a ground surface) with
//! non-overlapping spheres: pure geometry, the input of the DEM settling stage.
//!
//! Method: a growth-and-relaxation packing in the spirit of the force-biased algorithm
//! (Mościński, Bargieł, Rycerz & Jacobs 1989) and Lubachevsky–Stillinger growth:
//! 1. the body volume V is measured between the meshes
//!    ([`crate::height_field::volume_between_m3`]); the number of spheres is
//!    N = round((1 − n_target) V / V̄), V̄ the mean volume of the radius distribution
//!    ([`plan_fill`] finds N before anything is allocated, so a caller can cost a fill
//!    first; a fill of more than `max_spheres` is refused);
//! 2. N radii are drawn uniformly on [r_min, r_max] and N centres uniformly in the body
//!    volume (rejection sampling), all from one [`SplitMix64`] stream, so a seed fixes
//!    the result;
//! 3. the spheres start at 60 % of their radius and grow by 2 % per sweep to full size;
//!    each sweep every sphere moves by half of each overlap with a neighbour (found on a
//!    uniform cell grid of size 2 r_max + gap), and out of the bed and the ground along
//!    their local normals (bilinear height rasters of both surfaces). Overlaps count
//!    with a small extra gap, so a converged packing has true clearance. All moves of a
//!    sweep are computed from the same positions (Jacobi), so the result does not
//!    depend on the number of threads;
//! 4. after at most `max_sweeps` sweeps every sphere is checked exactly — distance to
//!    every nearby bed triangle (the whole bed mesh, retaining wall included) and ground
//!    triangle at least its radius, centre between them, no overlap with any sphere kept
//!    before it — and removed if it fails. The report says how many were removed.
//!
//! How dense it gets: the relaxation jams near a packing fraction of 0.5 (porosity
//! 0.50 in an 8 × 8 × 6 m box, walls included; about 0.60 in a slab two diameters
//! thick), looser than a settled random packing (0.36–0.40). Denser targets are
//! pruned back to about the same count. Compaction is the DEM settling's job; to end
//! with a given count after settling, fill a taller region (`top_lift_m`).
//!
//! The porosity reported is 1 − Σ(4/3)π r³ / V. With `top_lift_m` > 0 the region
//! filled reaches that far above the ground (for a loose fill that settles into the
//! body), and V is that region's volume.

use geometry::{mean_sphere_volume_m3, CellGrid, GridShape, SplitMix64};
use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::error::ImportError;
use crate::height_field::{volume_between_m3, HeightRaster, PlanIndex};
use crate::mesh::{TriMesh, GROUP_BED};

/// Sweeps between two prunings of jammed spheres (see [`fill_body`]).
pub const PRUNE_EVERY: usize = 10;
/// Sweeps with exact surface distances after the raster phase.
pub const EXACT_SWEEPS: usize = 40;
/// Fraction of the spheres pruned at most per pruning.
pub const PRUNE_FRACTION: f64 = 0.005;

/// Parameters of [`fill_body`].
#[derive(Clone, Debug, PartialEq)]
pub struct FillParams {
    /// Smallest radius, metres. Default 0.25 (the paper).
    pub radius_min_m: f64,
    /// Largest radius, metres. Default 0.40 (the paper).
    pub radius_max_m: f64,
    /// Porosity the number of spheres is chosen for, 0..1. Default 0.50: denser
    /// targets do not relax in a body only two to three diameters thick (the Nanping
    /// lens) and end up pruned back to about the same count, more slowly.
    pub target_porosity: f64,
    /// Seed of the random stream. Default 1.
    pub seed: u64,
    /// Most relaxation sweeps with raster surfaces (then up to [`EXACT_SWEEPS`] with
    /// exact ones). Default 600.
    pub max_sweeps: usize,
    /// Clearance kept between spheres and from the surfaces while relaxing, metres.
    /// Default 0.002.
    pub gap_m: f64,
    /// Spacing of the height rasters used while relaxing, metres. Default 0.25.
    pub raster_cell_m: f64,
    /// Height by which the top of the filled region is raised above the ground
    /// surface, metres. Default 0. A loose fill in a taller region settles down into
    /// the body: this is how a settling stage can reach a count that the body's own
    /// volume holds only when packed densely.
    pub top_lift_m: f64,
    /// Most spheres the fill may place; a body that would take more is refused
    /// before anything is allocated. Default 10⁷ (about 3 GB for the fill alone).
    pub max_spheres: usize,
}

impl Default for FillParams {
    fn default() -> Self {
        FillParams {
            radius_min_m: 0.25,
            radius_max_m: 0.40,
            target_porosity: 0.50,
            seed: 1,
            max_sweeps: 600,
            gap_m: 0.002,
            raster_cell_m: 0.25,
            top_lift_m: 0.0,
            max_spheres: 10_000_000,
        }
    }
}

/// What a fill would place, found from the meshes' volumes without drawing a sphere
/// ([`plan_fill`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FillPlan {
    /// Body volume between bed and ground, m³.
    pub body_volume_m3: f64,
    /// Volume of the region filled (bed to ground + `top_lift_m`), m³.
    pub fill_volume_m3: f64,
    /// Spheres the fill starts with, N = round((1 − n_target) V_fill / V̄); the fill
    /// keeps at most this many.
    pub sphere_count: usize,
}

/// Spheres as struct-of-arrays, ready for a DEM engine.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpherePacking {
    /// Centres, metres.
    pub centers: Vec<DVec3>,
    /// Radii, metres.
    pub radii: Vec<f64>,
}

impl SpherePacking {
    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.radii.len()
    }

    /// True if there is no sphere.
    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }

    /// Total sphere volume, m³.
    pub fn solid_volume_m3(&self) -> f64 {
        self.radii
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .sum()
    }
}

/// What [`fill_body`] achieved.
#[derive(Clone, Debug, PartialEq)]
pub struct FillReport {
    /// Spheres kept.
    pub count: usize,
    /// Spheres placed at the start (N).
    pub placed: usize,
    /// Spheres taken out of jammed clusters while relaxing.
    pub pruned: usize,
    /// Spheres removed by the exact final check.
    pub removed: usize,
    /// Relaxation sweeps run.
    pub sweeps: usize,
    /// Largest overlap (gap included) left after the last sweep, metres.
    pub max_overlap_m: f64,
    /// Body volume between bed and ground, m³.
    pub body_volume_m3: f64,
    /// Volume of the filled region (bed to ground + `top_lift_m`), m³; equal to
    /// `body_volume_m3` without lift.
    pub fill_volume_m3: f64,
    /// Total sphere volume, m³.
    pub solid_volume_m3: f64,
    /// 1 − solid / fill volume.
    pub porosity: f64,
}

fn check_params(p: &FillParams) -> Result<(), ImportError> {
    if !(p.radius_min_m.is_finite() && p.radius_min_m > 0.0) {
        return Err(ImportError::param(
            "radius_min_m",
            p.radius_min_m,
            "must be finite and > 0 (metres)",
        ));
    }
    if !(p.radius_max_m.is_finite() && p.radius_max_m >= p.radius_min_m) {
        return Err(ImportError::param(
            "radius_max_m",
            p.radius_max_m,
            "must be finite and ≥ radius_min_m (metres)",
        ));
    }
    if !(p.target_porosity > 0.0 && p.target_porosity < 1.0) {
        return Err(ImportError::param(
            "target_porosity",
            p.target_porosity,
            "must lie in (0, 1); 0.40 is a dense random packing",
        ));
    }
    if !(p.gap_m.is_finite() && p.gap_m >= 0.0 && p.gap_m < p.radius_min_m) {
        return Err(ImportError::param(
            "gap_m",
            p.gap_m,
            "must be ≥ 0 and smaller than radius_min_m (metres)",
        ));
    }
    if !(p.top_lift_m.is_finite() && p.top_lift_m >= 0.0) {
        return Err(ImportError::param(
            "top_lift_m",
            p.top_lift_m,
            "must be finite and ≥ 0 (metres)",
        ));
    }
    if !(p.raster_cell_m.is_finite() && p.raster_cell_m > 0.0) {
        return Err(ImportError::param(
            "raster_cell_m",
            p.raster_cell_m,
            "must be finite and > 0 (metres)",
        ));
    }
    Ok(())
}

/// The plan of a fill: the body's volume and the number of spheres [`fill_body`]
/// would start with, found from the meshes without drawing a sphere, so a caller can
/// cost (and refuse) a fill before its memory is taken. Refuses bad parameters, an
/// empty ground, a bed without bed facets, a ground and bed that do not overlap in
/// plan, a body too thin for one sphere and more than `params.max_spheres` spheres.
pub fn plan_fill(
    bed: &TriMesh,
    ground: &TriMesh,
    params: &FillParams,
) -> Result<FillPlan, ImportError> {
    check_params(params)?;
    bed.validate("bed mesh")?;
    ground.validate("ground mesh")?;
    let (glo, ghi) = ground.bounds().ok_or_else(|| {
        ImportError::param("ground", "empty mesh", "the ground surface has no vertices")
    })?;
    let bed_only = bed.group_only(GROUP_BED);
    if bed_only.triangles.is_empty() {
        return Err(ImportError::param(
            "bed",
            "no bed facets",
            "the bed mesh has no facets in the bed group (0)",
        ));
    }
    let (blo, bhi) = bed_only
        .triangles
        .iter()
        .flatten()
        .map(|&v| bed.vertices[v as usize])
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let overlap_x = ghi.x.min(bhi.x) - glo.x.max(blo.x);
    let overlap_y = ghi.y.min(bhi.y) - glo.y.max(blo.y);
    if !(overlap_x > 0.0 && overlap_y > 0.0) {
        return Err(ImportError::param(
            "bed/ground",
            format!(
                "ground x {:.3} .. {:.3}, y {:.3} .. {:.3} m; bed x {:.3} .. {:.3}, y {:.3} .. {:.3} m",
                glo.x, ghi.x, glo.y, ghi.y, blo.x, bhi.x, blo.y, bhi.y
            ),
            "the ground and the bed do not overlap in plan: give both in the same coordinates \
             (the same unit_scale_m, y_up and origin)",
        ));
    }
    let body_volume_m3 = volume_between_m3(bed, ground, 0.5 * params.raster_cell_m);
    let fill_volume_m3 = if params.top_lift_m > 0.0 {
        let mut lifted = ground.clone();
        for v in &mut lifted.vertices {
            v.z += params.top_lift_m;
        }
        volume_between_m3(bed, &lifted, 0.5 * params.raster_cell_m)
    } else {
        body_volume_m3
    };
    let vbar = mean_sphere_volume_m3(params.radius_min_m, params.radius_max_m);
    let count = ((1.0 - params.target_porosity) * fill_volume_m3 / vbar).round();
    if count.is_nan() || count < 1.0 {
        return Err(ImportError::param(
            "bed/ground",
            format!("body volume {body_volume_m3:.3} m³"),
            "the body between bed and ground is too thin to hold one sphere",
        ));
    }
    if count > params.max_spheres as f64 {
        return Err(ImportError::param(
            "max_spheres",
            params.max_spheres,
            format!(
                "the body of {fill_volume_m3:.4e} m³ takes {count:.4e} spheres of {} .. {} m; \
                 use larger radii or raise the limit",
                params.radius_min_m, params.radius_max_m
            ),
        ));
    }
    Ok(FillPlan {
        body_volume_m3,
        fill_volume_m3,
        sphere_count: count as usize,
    })
}

/// Fills the region between `bed` (its [`GROUP_BED`] facets bound the body from below;
/// all its facets, wall included, must keep their distance) and `ground` (the top) with
/// non-overlapping spheres, as described in the module doc.
pub fn fill_body(
    bed: &TriMesh,
    ground: &TriMesh,
    params: &FillParams,
) -> Result<(SpherePacking, FillReport), ImportError> {
    let plan = plan_fill(bed, ground, params)?;
    fill_planned(bed, ground, params, &plan)
}

/// [`fill_body`] from its plan, made by [`plan_fill`] on the same meshes and
/// parameters (so a caller that costed the fill does not measure the body twice).
pub fn fill_planned(
    bed: &TriMesh,
    ground: &TriMesh,
    params: &FillParams,
    plan: &FillPlan,
) -> Result<(SpherePacking, FillReport), ImportError> {
    let n = plan.sphere_count;
    let (body_volume, fill_volume) = (plan.body_volume_m3, plan.fill_volume_m3);
    let (glo, ghi) = ground.bounds().ok_or_else(|| {
        ImportError::param("ground", "empty mesh", "the ground surface has no vertices")
    })?;
    let bed_only = bed.group_only(GROUP_BED);
    let lifted;
    let ground = if params.top_lift_m > 0.0 {
        let mut g = ground.clone();
        for v in &mut g.vertices {
            v.z += params.top_lift_m;
        }
        lifted = g;
        &lifted
    } else {
        ground
    };
    let (a, b) = (params.radius_min_m, params.radius_max_m);

    let cell = params.raster_cell_m;
    let (lo2, hi2) = (glo.truncate(), ghi.truncate());
    let bed_index = PlanIndex::new(&bed_only, 2.0);
    let ground_index = PlanIndex::new(ground, 2.0);
    let bed_r = HeightRaster::sample(&bed_index, lo2, hi2, cell);
    let ground_r = HeightRaster::sample(&ground_index, lo2, hi2, cell);
    let thickness_at = |x: f64, y: f64| -> Option<(f64, f64)> {
        let (zb, _) = bed_r.height_and_gradient(x, y)?;
        let (zg, _) = ground_r.height_and_gradient(x, y)?;
        (zg > zb).then_some((zb, zg))
    };
    let t_max = bed_r
        .z
        .iter()
        .zip(&ground_r.z)
        .map(|(b, g)| g - b)
        .filter(|t| t.is_finite())
        .fold(0.0, f64::max);

    // 2. Radii and centres.
    let mut rng = SplitMix64::new(params.seed);
    let mut radii = Vec::with_capacity(n);
    let mut centers = Vec::with_capacity(n);
    let mut tries: u64 = 0;
    while centers.len() < n {
        tries += 1;
        if tries > 10_000 * n as u64 + 1_000_000 {
            return Err(ImportError::param(
                "bed/ground",
                "no room",
                "could not place centres inside the body; check that the ground lies above the bed",
            ));
        }
        let x = rng.uniform(lo2.x, hi2.x);
        let y = rng.uniform(lo2.y, hi2.y);
        let u = rng.next_f64();
        let Some((zb, zg)) = thickness_at(x, y) else {
            continue;
        };
        if u * t_max > zg - zb {
            continue;
        }
        let r = rng.uniform(a, b);
        let z = rng.uniform(zb, zg);
        // Only where the sphere fits between the two surfaces (measured along the
        // normal of the steeper of the two; the feather edges of a lens-shaped body
        // cannot hold a sphere).
        let (_, gb) = bed_r.height_and_gradient(x, y).unwrap_or((zb, DVec2::ZERO));
        let (_, gg) = ground_r
            .height_and_gradient(x, y)
            .unwrap_or((zg, DVec2::ZERO));
        let steep = gb.length().max(gg.length());
        if (zg - zb) / (1.0 + steep * steep).sqrt() < 2.0 * (r + params.gap_m) {
            continue;
        }
        centers.push(DVec3::new(x, y, z));
        radii.push(r);
    }

    // 3. Growth and relaxation.
    let zlo = bed_r
        .z
        .iter()
        .copied()
        .filter(|z| z.is_finite())
        .fold(f64::INFINITY, f64::min)
        - b;
    let zhi = ground_r
        .z
        .iter()
        .copied()
        .filter(|z| z.is_finite())
        .fold(f64::NEG_INFINITY, f64::max)
        + b;
    let origin = DVec3::new(lo2.x, lo2.y, zlo);
    let extent = DVec3::new(hi2.x - lo2.x, hi2.y - lo2.y, zhi - zlo);
    let gap = params.gap_m;
    // A dense cell grid of sphere centres over the body's box.
    let cell = 2.0 * b + gap;
    let dims = [0, 1, 2].map(|k| ((extent[k] / cell).ceil() as usize).max(1));
    let mut grid = CellGrid::new(GridShape::new(origin.to_array(), cell, dims));
    let mut scale = 0.6;
    let mut sweeps = 0;
    let mut max_overlap = f64::INFINITY;
    let mut pruned = 0;
    let full_bed = PlanIndex::new(bed, 2.0);
    let mut exact = false;
    let mut exact_sweeps = 0;
    loop {
        if sweeps >= params.max_sweeps {
            exact = true;
        }
        if exact {
            exact_sweeps += 1;
            if exact_sweeps > EXACT_SWEEPS {
                break;
            }
        }
        sweeps += 1;
        scale = (scale * 1.02f64).min(1.0);
        grid.fill_points(centers.iter().map(|c| c.to_array()));
        let s = scale;
        let moves: Vec<(DVec3, f64)> = (0..centers.len())
            .into_par_iter()
            .map(|i| {
                let p = centers[i];
                let ri = radii[i] * s;
                let mut d = DVec3::ZERO;
                let mut worst: f64 = 0.0;
                grid.for_each_near(p.to_array(), |j| {
                    if j == i {
                        return;
                    }
                    let q = centers[j];
                    let reach = ri + radii[j] * s + gap;
                    let v = p - q;
                    let dist2 = v.length_squared();
                    if dist2 >= reach * reach {
                        return;
                    }
                    let dist = dist2.sqrt();
                    let overlap = reach - dist;
                    worst = worst.max(overlap);
                    // Coincident centres: separate along x by index order.
                    let dir = if dist > 1e-12 {
                        v / dist
                    } else if i < j {
                        -DVec3::X
                    } else {
                        DVec3::X
                    };
                    d += dir * (0.5 * overlap);
                });
                let r = ri + gap;
                if exact {
                    let (push, w) = exact_surface_push(&full_bed, &bed_index, &ground_index, p, r);
                    d += push;
                    worst = worst.max(w);
                } else {
                    // Surfaces: bed below, ground above, along their local normals.
                    if let Some((zb, g)) = bed_r.height_and_gradient(p.x, p.y) {
                        let nrm = DVec3::new(-g.x, -g.y, 1.0).normalize();
                        let dn = (p.z - zb) * nrm.z;
                        if dn < r {
                            worst = worst.max(r - dn);
                            d += nrm * (r - dn);
                        }
                    }
                    if let Some((zg, g)) = ground_r.height_and_gradient(p.x, p.y) {
                        let nrm = DVec3::new(-g.x, -g.y, 1.0).normalize();
                        let dn = (zg - p.z) * nrm.z;
                        if dn < r {
                            worst = worst.max(r - dn);
                            d -= nrm * (r - dn);
                        }
                    }
                }
                // Plan bounds of the ground (the body's outline; the wall at the toe).
                for k in 0..2 {
                    let (lo, hi) = (lo2[k] + r, hi2[k] - r);
                    if p[k] < lo {
                        worst = worst.max(lo - p[k]);
                        d[k] += lo - p[k];
                    } else if p[k] > hi {
                        worst = worst.max(p[k] - hi);
                        d[k] -= p[k] - hi;
                    }
                }
                (d, worst)
            })
            .collect();
        max_overlap = 0.0;
        for (c, (d, w)) in centers.iter_mut().zip(&moves) {
            *c += *d;
            max_overlap = max_overlap.max(*w);
        }
        if scale >= 1.0 && max_overlap <= gap {
            if exact {
                break;
            }
            exact = true;
            continue;
        }
        // Pruning: at full size, every `PRUNE_EVERY` sweeps, the spheres with the
        // largest remaining overlap (the top `PRUNE_FRACTION`, at least one, all above
        // `gap`) are taken out: a jammed cluster does not relax by itself. Ties go to
        // the higher index, so the choice is deterministic.
        if scale >= 1.0 && sweeps % PRUNE_EVERY == 0 {
            let mut order: Vec<usize> = (0..centers.len()).filter(|&i| moves[i].1 > gap).collect();
            order.sort_by(|&i, &j| moves[j].1.total_cmp(&moves[i].1).then(j.cmp(&i)));
            let k = ((PRUNE_FRACTION * centers.len() as f64).ceil() as usize)
                .max(1)
                .min(order.len());
            let mut drop = vec![false; centers.len()];
            for &i in &order[..k] {
                drop[i] = true;
            }
            let mut idx = 0;
            centers.retain(|_| {
                idx += 1;
                !drop[idx - 1]
            });
            let mut idx = 0;
            radii.retain(|_| {
                idx += 1;
                !drop[idx - 1]
            });
            pruned += k;
        }
    }

    // 4. Exact final check, in index order.
    grid.fill_points(centers.iter().map(|c| c.to_array()));
    let m = centers.len();
    let mut kept = vec![false; m];
    let mut out = SpherePacking::default();
    for i in 0..m {
        let (p, r) = (centers[i], radii[i]);
        let inside_plan =
            p.x - r >= lo2.x && p.x + r <= hi2.x && p.y - r >= lo2.y && p.y + r <= hi2.y;
        let between = match (
            bed_index.top_surface(p.x, p.y),
            ground_index.top_surface(p.x, p.y),
        ) {
            (Some((zb, _)), Some((zg, _))) => p.z > zb && p.z < zg,
            _ => false,
        };
        let clear_of = |idx: &PlanIndex| idx.distance_within(p, r).is_none_or(|d| d >= r);
        let mut ok = inside_plan && between && clear_of(&full_bed) && clear_of(&ground_index);
        if ok {
            grid.for_each_near(p.to_array(), |j| {
                if kept[j] && (centers[j] - p).length() < radii[j] + r {
                    ok = false;
                }
            });
        }
        if ok {
            kept[i] = true;
            out.centers.push(p);
            out.radii.push(r);
        }
    }
    let solid = out.solid_volume_m3();
    let report = FillReport {
        count: out.len(),
        placed: n,
        pruned,
        removed: m - out.len(),
        sweeps,
        max_overlap_m: max_overlap,
        body_volume_m3: body_volume,
        fill_volume_m3: fill_volume,
        solid_volume_m3: solid,
        porosity: 1.0 - solid / fill_volume,
    };
    Ok((out, report))
}

/// Plan bounds (min, max) of a packing's discs, metres.
pub fn plan_bounds(p: &SpherePacking) -> Option<(DVec2, DVec2)> {
    let mut it = p.centers.iter().zip(&p.radii);
    let (c, r) = it.next()?;
    let init = (
        c.truncate() - DVec2::splat(*r),
        c.truncate() + DVec2::splat(*r),
    );
    Some(it.fold(init, |(lo, hi), (c, r)| {
        (
            lo.min(c.truncate() - DVec2::splat(*r)),
            hi.max(c.truncate() + DVec2::splat(*r)),
        )
    }))
}

/// Push that moves a sphere (centre `p`, radius `r`, gap included) out of the bed and
/// the ground, from exact point–triangle distances: along the line from the nearest
/// point of the deepest-penetrated triangle of each surface, or straight up (bed) /
/// down (ground) when the centre is on the wrong side. Returns the push and the
/// deepest penetration.
fn exact_surface_push(
    full_bed: &PlanIndex,
    bed_top: &PlanIndex,
    ground: &PlanIndex,
    p: DVec3,
    r: f64,
) -> (DVec3, f64) {
    let mut push = DVec3::ZERO;
    let mut worst: f64 = 0.0;
    let zb = bed_top.top_surface(p.x, p.y).map(|h| h.0);
    let zg = ground.top_surface(p.x, p.y).map(|h| h.0);
    if let Some(zb) = zb.filter(|&zb| p.z < zb) {
        worst = worst.max(zb + r - p.z);
        push.z += zb + r - p.z;
    } else if let Some((q, dist)) = full_bed.nearest_within(p, r) {
        if dist < r && dist > 1e-12 {
            worst = worst.max(r - dist);
            push += (p - q) / dist * (r - dist);
        }
    }
    if let Some(zg) = zg.filter(|&zg| p.z > zg) {
        worst = worst.max(p.z - zg + r);
        push.z -= p.z - zg + r;
    } else if let Some((q, dist)) = ground.nearest_within(p, r) {
        if dist < r && dist > 1e-12 {
            worst = worst.max(r - dist);
            push += (p - q) / dist * (r - dist);
        }
    }
    (push, worst)
}
