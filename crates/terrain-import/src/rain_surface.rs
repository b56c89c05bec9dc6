//! The rain surface: which particles the rain reaches, and how much plan area each
//! one catches.
//!
//! **Ray method** ([`rain_catchment`]). The plan rectangle is divided into square
//! cells of side h = `cell_fraction` × r_min. From the centre (x, y) of each cell a
//! vertical ray comes down from the sky. It meets sphere i (centre c, radius r) when
//! (x − cₓ)² + (y − c_y)² ≤ r², at height c_z + √(r² − d²); it meets the bed at the
//! height of the highest bed triangle over (x, y). The first hit is the highest; the
//! cell's plan area h² goes to that particle, or to the bed (counted per facet group:
//! bare bed, wall crest, road), or to nobody if the ray meets nothing. Ties go to the
//! lower particle index. Counts are integers per cell, accumulated in row order, so
//! the result does not depend on the number of threads. The catchment areas and the
//! bare and missed areas add up to the plan rectangle exactly; the error of one
//! particle's area is bounded by the cells its disc outline crosses, about
//! 2πr·h.
//!
//! Spheres are found through a plan grid of buckets of side 2 r_max: each sphere is
//! listed in every bucket its disc's bounding square touches.
//!
//! **Contact-count heuristic** ([`contact_count_surface`]), the paper's way (Gu et
//! al. 2022, sect. 4.1 and 5: "we selected the particles simply by the number of
//! contacts"), kept to compare against. Its exact rule here: particle i is a surface
//! particle when
//! 1. it has fewer than K contacts, counting j ≠ i as a contact when
//!    |cᵢ − c_j| ≤ rᵢ + r_j + gap; and
//! 2. it lies in the upper part: its top cᵢ,z + rᵢ is within `depth` of the local top,
//!    the highest c_j,z + r_j among the particles whose centres are within
//!    `plan_radius` of cᵢ in plan (i included).
//!
//! Defaults: K = 6, gap = 0.1 r_min, depth = r_max, plan radius = 2 r_max.

use std::collections::BTreeMap;

use geometry::{CellGrid, GridShape};
use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::error::ImportError;
use crate::height_field::PlanIndex;
use crate::mesh::TriMesh;

/// Parameters of [`rain_catchment`].
#[derive(Clone, Debug, PartialEq)]
pub struct RainParams {
    /// Cell side as a fraction of the smallest radius. Default 0.1.
    pub cell_fraction: f64,
    /// Plan rectangle (min, max) in metres to rain on; default (`None`) the plan
    /// bounds of the bed mesh and the spheres together.
    pub plan_bounds: Option<(DVec2, DVec2)>,
}

impl Default for RainParams {
    fn default() -> Self {
        RainParams {
            cell_fraction: 0.1,
            plan_bounds: None,
        }
    }
}

/// Result of [`rain_catchment`].
#[derive(Clone, Debug, PartialEq)]
pub struct RainCatchment {
    /// Catchment (plan) area per particle, m²; zero for particles the rain misses.
    pub area_m2: Vec<f64>,
    /// Plan area whose first hit is the bed mesh, per facet group, m².
    pub bare_area_by_group_m2: BTreeMap<u32, f64>,
    /// Plan area where the ray meets neither a particle nor the bed, m².
    pub missed_area_m2: f64,
    /// Cell side used, metres.
    pub cell_m: f64,
    /// Cells along x and y.
    pub cells: (usize, usize),
    /// The plan rectangle rained on.
    pub plan_bounds: (DVec2, DVec2),
}

impl RainCatchment {
    /// Total bare-bed area over all facet groups, m².
    pub fn bare_area_m2(&self) -> f64 {
        self.bare_area_by_group_m2.values().sum()
    }

    /// Indices of the particles that get rain (area > 0).
    pub fn surface_particles(&self) -> Vec<usize> {
        (0..self.area_m2.len())
            .filter(|&i| self.area_m2[i] > 0.0)
            .collect()
    }

    /// Area of the plan rectangle, m².
    pub fn plan_area_m2(&self) -> f64 {
        let (lo, hi) = self.plan_bounds;
        (hi.x - lo.x) * (hi.y - lo.y)
    }
}

/// Spheres bucketed in plan: cells of side `cell` from the low corner of all the
/// discs' bounding squares, each sphere listed in every cell its square touches.
fn plan_buckets(centers: &[DVec3], radii: &[f64], cell: f64) -> CellGrid<2> {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for (c, r) in centers.iter().zip(radii) {
        lo = lo.min(c.truncate() - DVec2::splat(*r));
        hi = hi.max(c.truncate() + DVec2::splat(*r));
    }
    if centers.is_empty() {
        lo = DVec2::ZERO;
        hi = DVec2::ZERO;
    }
    let shape = GridShape::covering(lo.to_array(), hi.to_array(), cell);
    let squares = centers
        .iter()
        .zip(radii)
        .map(|(c, &r)| ([c.x - r, c.y - r], [c.x + r, c.y + r]));
    CellGrid::with_boxes(shape, squares)
}

fn check_spheres(centers: &[DVec3], radii: &[f64]) -> Result<f64, ImportError> {
    if centers.len() != radii.len() {
        return Err(ImportError::param(
            "radii",
            radii.len(),
            format!("need one radius per centre ({} centres)", centers.len()),
        ));
    }
    let mut r_min = f64::INFINITY;
    for (i, (c, r)) in centers.iter().zip(radii).enumerate() {
        if !(c.is_finite() && r.is_finite() && *r > 0.0) {
            return Err(ImportError::param(
                "sphere",
                i,
                format!("centre {c:?} and radius {r} must be finite, radius > 0"),
            ));
        }
        r_min = r_min.min(*r);
    }
    Ok(r_min)
}

/// The ray method of the module doc.
pub fn rain_catchment(
    centers: &[DVec3],
    radii: &[f64],
    bed: &TriMesh,
    params: &RainParams,
) -> Result<RainCatchment, ImportError> {
    let r_min = check_spheres(centers, radii)?;
    bed.validate("bed mesh")?;
    if !(params.cell_fraction.is_finite()
        && params.cell_fraction > 0.0
        && params.cell_fraction <= 1.0)
    {
        return Err(ImportError::param(
            "cell_fraction",
            params.cell_fraction,
            "must lie in (0, 1]; 0.1 gives areas to about 2 % per particle",
        ));
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let bed_lo_hi = bed.bounds().map(|(lo, hi)| (lo.truncate(), hi.truncate()));
    let (lo, hi) = match params.plan_bounds {
        Some(b) => b,
        None => {
            let mut b = bed_lo_hi;
            for (c, r) in centers.iter().zip(radii) {
                let (l, h) = (
                    c.truncate() - DVec2::splat(*r),
                    c.truncate() + DVec2::splat(*r),
                );
                b = Some(b.map_or((l, h), |(bl, bh)| (bl.min(l), bh.max(h))));
            }
            b.ok_or_else(|| {
                ImportError::param(
                    "plan_bounds",
                    "none",
                    "no bed and no spheres: nothing to rain on",
                )
            })?
        }
    };
    if !(lo.is_finite() && hi.is_finite() && hi.x > lo.x && hi.y > lo.y) {
        return Err(ImportError::param(
            "plan_bounds",
            format!("{lo:?}..{hi:?}"),
            "must be a finite rectangle with max > min",
        ));
    }
    let h = if centers.is_empty() {
        params.cell_fraction * 0.1 * (hi - lo).min_element()
    } else {
        params.cell_fraction * r_min
    };
    // A rectangle that is a whole number of cells (up to round-off) is not given an
    // extra sliver of cells.
    let nx = ((hi.x - lo.x) / h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let ny = ((hi.y - lo.y) / h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    if nx.saturating_mul(ny) > 2_000_000_000 {
        return Err(ImportError::param("cell_fraction", params.cell_fraction, format!("{nx} × {ny} rays is too many; use a larger cell fraction or a smaller plan rectangle")));
    }
    // The last row/column of cells may stick out of the rectangle; the rectangle
    // reported is the one actually covered.
    let hi = lo + DVec2::new(nx as f64 * h, ny as f64 * h);
    let buckets = plan_buckets(centers, radii, 2.0 * r_max.max(h));
    let bed_index = (!bed.triangles.is_empty()).then(|| PlanIndex::new(bed, 2.0));
    let n = centers.len();
    // Hit codes: particle index, or n + group for bare bed, or u32::MAX for a miss.
    let mut groups: Vec<u32> = (0..bed.triangles.len()).map(|t| bed.group(t)).collect();
    groups.sort_unstable();
    groups.dedup();
    let miss = u32::MAX;
    let mut counts = vec![0u64; n];
    let mut bare = vec![0u64; groups.len()];
    let mut missed = 0u64;
    const ROWS_PER_CHUNK: usize = 64;
    for chunk in (0..ny).collect::<Vec<_>>().chunks(ROWS_PER_CHUNK) {
        let rows: Vec<Vec<u32>> = chunk
            .par_iter()
            .map(|&j| {
                let y = lo.y + (j as f64 + 0.5) * h;
                let mut out = Vec::with_capacity(nx);
                for i in 0..nx {
                    let x = lo.x + (i as f64 + 0.5) * h;
                    let mut best: Option<(f64, u32)> = None;
                    for &s in buckets.items_at([x, y]) {
                        let c = centers[s as usize];
                        let r = radii[s as usize];
                        let d2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
                        if d2 <= r * r {
                            let z = c.z + (r * r - d2).sqrt();
                            if best.is_none_or(|(bz, bs)| z > bz || (z == bz && s < bs)) {
                                best = Some((z, s));
                            }
                        }
                    }
                    let bed_hit = bed_index.as_ref().and_then(|b| b.top_surface(x, y));
                    let code = match (best, bed_hit) {
                        (Some((zs, s)), Some((zb, _))) if zs >= zb => s,
                        (Some((_, s)), None) => s,
                        (_, Some((_, t))) => {
                            let g = bed.group(t);
                            n as u32 + groups.binary_search(&g).unwrap_or(0) as u32
                        }
                        (None, None) => miss,
                    };
                    out.push(code);
                }
                out
            })
            .collect();
        for row in rows {
            for code in row {
                if code == miss {
                    missed += 1;
                } else if (code as usize) < n {
                    counts[code as usize] += 1;
                } else {
                    bare[code as usize - n] += 1;
                }
            }
        }
    }
    let a = h * h;
    Ok(RainCatchment {
        area_m2: counts.iter().map(|&c| c as f64 * a).collect(),
        bare_area_by_group_m2: groups
            .iter()
            .zip(&bare)
            .filter(|(_, &c)| c > 0)
            .map(|(&g, &c)| (g, c as f64 * a))
            .collect(),
        missed_area_m2: missed as f64 * a,
        cell_m: h,
        cells: (nx, ny),
        plan_bounds: (lo, hi),
    })
}

/// Parameters of [`contact_count_surface`] (see the module doc for the rule).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactCountParams {
    /// K: a surface particle has fewer than this many contacts. Default 6.
    pub max_contacts: usize,
    /// Gap within which two particles count as in contact, metres; `None` = 0.1 r_min.
    pub gap_m: Option<f64>,
    /// Depth below the local top still counted as the upper part, metres; `None` = r_max.
    pub depth_m: Option<f64>,
    /// Plan radius of the neighbourhood defining the local top, metres; `None` = 2 r_max.
    pub plan_radius_m: Option<f64>,
}

impl Default for ContactCountParams {
    fn default() -> Self {
        ContactCountParams {
            max_contacts: 6,
            gap_m: None,
            depth_m: None,
            plan_radius_m: None,
        }
    }
}

/// The rained particles that make the body's free surface: those whose top cᵢ,z + rᵢ is
/// within `depth_m` of the local top, the highest top among the `rained` particles whose
/// centres are within `plan_radius_m` of cᵢ in plan (i included) — the second clause of
/// the contact-count rule, over the particles the rays reached. In a loose, coarse
/// packing a ray passes between surface grains to one lower down: that particle gets its
/// rain but lies inside the body, where the pore water is not open to the air. Returns
/// the exposed indices in the order of `rained`.
pub fn exposed_particles(
    centers: &[DVec3],
    radii: &[f64],
    rained: &[usize],
    depth_m: f64,
    plan_radius_m: f64,
) -> Result<Vec<usize>, ImportError> {
    Ok(exposed_particles_with_tops(centers, radii, rained, depth_m, plan_radius_m)?.0)
}

/// [`exposed_particles`], with the local top of each of the `rained` particles (m, in
/// the order of `rained`): the height an interior grain's gap reaches up to.
pub fn exposed_particles_with_tops(
    centers: &[DVec3],
    radii: &[f64],
    rained: &[usize],
    depth_m: f64,
    plan_radius_m: f64,
) -> Result<(Vec<usize>, Vec<f64>), ImportError> {
    check_spheres(centers, radii)?;
    for (name, v, least) in [
        ("depth_m", depth_m, 0.0),
        ("plan_radius_m", plan_radius_m, 1e-9),
    ] {
        if !(v.is_finite() && v >= least) {
            return Err(ImportError::param(
                name,
                v,
                "must be finite and ≥ 0 (metres; the plan radius > 0)",
            ));
        }
    }
    if let Some(&bad) = rained.iter().find(|&&i| i >= centers.len()) {
        return Err(ImportError::param(
            "rained",
            bad,
            format!("particle index must be below {}", centers.len()),
        ));
    }
    let c: Vec<DVec3> = rained.iter().map(|&i| centers[i]).collect();
    let zeros = vec![0.0; c.len()];
    let buckets = plan_buckets(&c, &zeros, plan_radius_m);
    let tops: Vec<f64> = (0..c.len())
        .map(|k| {
            let i = rained[k];
            let mut top = centers[i].z + radii[i];
            buckets.for_each_near([c[k].x, c[k].y], |m| {
                let j = rained[m];
                if (c[m].truncate() - c[k].truncate()).length() <= plan_radius_m {
                    top = top.max(centers[j].z + radii[j]);
                }
            });
            top
        })
        .collect();
    let exposed = (0..c.len())
        .filter(|&k| centers[rained[k]].z + radii[rained[k]] >= tops[k] - depth_m)
        .map(|k| rained[k])
        .collect();
    Ok((exposed, tops))
}

/// The paper's contact-count heuristic: `true` for the particles it calls surface
/// particles.
pub fn contact_count_surface(
    centers: &[DVec3],
    radii: &[f64],
    params: &ContactCountParams,
) -> Result<Vec<bool>, ImportError> {
    let r_min = check_spheres(centers, radii)?;
    if centers.is_empty() {
        return Ok(Vec::new());
    }
    let r_max = radii.iter().copied().fold(0.0, f64::max);
    let gap = params.gap_m.unwrap_or(0.1 * r_min);
    let depth = params.depth_m.unwrap_or(r_max);
    let plan_r = params.plan_radius_m.unwrap_or(2.0 * r_max);
    for (name, v) in [
        ("gap_m", gap),
        ("depth_m", depth),
        ("plan_radius_m", plan_r),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(ImportError::param(
                name,
                v,
                "must be finite and ≥ 0 (metres)",
            ));
        }
    }
    // Plan buckets of side ≥ both search reaches; points as zero-radius discs.
    let reach = plan_r.max(2.0 * r_max + gap);
    let zeros = vec![0.0; centers.len()];
    let buckets = plan_buckets(centers, &zeros, reach);
    let out = (0..centers.len())
        .into_par_iter()
        .map(|i| {
            let c = centers[i];
            let mut contacts = 0;
            let mut top = c.z + radii[i];
            buckets.for_each_near([c.x, c.y], |j| {
                let q = centers[j];
                let plan = (q.truncate() - c.truncate()).length();
                if plan <= plan_r {
                    top = top.max(q.z + radii[j]);
                }
                if j != i && (q - c).length() <= radii[i] + radii[j] + gap {
                    contacts += 1;
                }
            });
            contacts < params.max_contacts && c.z + radii[i] >= top - depth
        })
        .collect();
    Ok(out)
}
