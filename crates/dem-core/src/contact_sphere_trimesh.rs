//! Sphere–triangle-mesh contacts: one touch counted once, and its force.
//!
//! **Detection.** For each sphere, the facets listed as candidates at the last
//! neighbour rebuild are tested: the closest point q of each facet
//! (`closest_point_triangle.rs`) is a hit when |x − q| < r. Where facets meet, one
//! touch shows up on several facets — a sphere over the shared edge of a flat
//! two-triangle floor is "on an edge" of both, and a sphere near that edge over one
//! face is also within r of the other facet's edge. The rule, per wall (after
//! Hu et al.'s and LIGGGHTS' treatment of mesh walls):
//!
//! 1. every face hit counts (a face's closest point is a local minimum of the
//!    distance to the mesh);
//! 2. an edge or vertex hit counts only where it is a local minimum too: no facet
//!    that contains the edge (both its vertices) or the vertex holds a strictly
//!    closer point (else the sphere's deepest point is elsewhere on that facet, and
//!    this hit is only the rim of that same touch);
//! 3. a feature reported by several facets (the shared edge of a ridge, a vertex)
//!    counts once, and so do hits whose points coincide to 1e-4·r (one touch right
//!    over an edge or vertex, seen as face, edge or vertex by round-off): the face
//!    is kept over the edge over the vertex.
//!
//! On a flat or tessellated floor the sphere then feels one contact wherever it is;
//! on a convex ridge one edge contact; in a concave crease both faces, as it should.
//!
//! **Force.** With n = (x − q)/|x − q| (from the wall to the centre) and δ = r − |x − q|:
//!
//! ```text
//! v_c = v + ω × (q − x) − v_wall,  v_n = v_c·n,  v_t = v_c − v_n n
//! F_n = k_n δ − c_n v_n,   c_n = 2ζ√(m k_n)
//! u_s ← R(u_s) + v_t Δt,   F_s = −k_s u_s,  |F_s| ≤ μ max(F_n, 0)
//! F = F_n n + F_s,   T = (q − x) × F,   force on the wall: −F
//! ```
//!
//! **Rolling resistance** (when the model has μ_r > 0): the moment of
//! `contact_sphere_sphere.rs` with R̄ = r, the particle's rotation relative to the
//! (non-rotating) wall, and the wall's k_s.
//!
//! **Bonds** (when the model bonds to walls): a bonded wall contact is not capped by
//! Coulomb until k_s|u_s| > τ_b π r², and resists rolling with the uncapped bending
//! spring of `contact_sphere_sphere.rs` until |M| > σ_t π r³/4; it carries no tension
//! and ends, like any wall contact, when the sphere lifts off.
//!
//! **History.** A contact keeps its shear displacement while it stays on the same
//! facet; when it moves to another facet of the same wall whose normal differs by less
//! than about 18° (n·n' > 0.95: rolling across a tessellated surface), it inherits the
//! displacement of the contact it replaces.

use crate::closest_point_triangle::{closest_point_on_triangle, TriangleFeature};
use crate::contact_law::ContactLaw;
use crate::contact_sphere_sphere::{
    bond_bending_strength_nm, bond_moment, rolling_moment, rotate_shear, tangential_force,
};
use crate::params::FrictionRule;
use crate::wall::TriMeshWall;
use glam::DVec3;

/// One sphere–wall contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WallContact {
    pub particle: u32,
    pub wall: u16,
    pub tri: u32,
    pub feature: TriangleFeature,
    /// Contact point on the wall, m.
    pub point: DVec3,
    /// Unit normal from the wall to the sphere centre.
    pub normal: DVec3,
    /// Overlap δ, m.
    pub overlap: f64,
    /// Shear displacement, m.
    pub shear: DVec3,
    /// Rolling-resistance moment on the particle, N·m.
    pub roll: DVec3,
    /// Force on the particle in the last step, N.
    pub force: DVec3,
    /// Bonded to the wall (shear only: see [`crate::params::BondStrength`]).
    pub bonded: bool,
}

/// The constants of the sphere–wall law for one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallLaw {
    pub rule: FrictionRule,
    /// Rolling resistance μ_r (0: none).
    pub mu_r: f64,
    pub dt: f64,
    /// 1/F: the strength-reduction factor's inverse, applied to μ, bonds and cohesion.
    pub strength_scale: f64,
    /// Bond shear strength τ_b, Pa, already scaled; 0 when walls do not bond.
    pub bond_shear_pa: f64,
    /// Bond tensile strength σ_t, Pa, already scaled (it sets the bending strength
    /// σ_t π r³/4); 0 when walls do not bond.
    pub bond_tensile_pa: f64,
    /// Bond every touching contact (bonding switched on, walls bond).
    pub auto_bond: bool,
    /// Contact cohesion c_c, Pa, already scaled; 0 when walls have none.
    pub cohesion_pa: f64,
}

/// A raw hit before the feature rule.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hit {
    wall: u16,
    tri: u32,
    feature: TriangleFeature,
    point: DVec3,
    dist2: f64,
}

fn feature_vertices(wall: &TriMeshWall, tri: u32, f: TriangleFeature) -> (u32, u32) {
    let t = wall.triangles[tri as usize];
    match f {
        TriangleFeature::Face => (u32::MAX, u32::MAX),
        TriangleFeature::Edge(k) => {
            let (a, b) = (t[k as usize], t[(k as usize + 1) % 3]);
            (a.min(b), a.max(b))
        }
        TriangleFeature::Vertex(k) => (t[k as usize], t[k as usize]),
    }
}

/// Face over edge over vertex (higher is better).
fn rank(f: TriangleFeature) -> u8 {
    match f {
        TriangleFeature::Face => 2,
        TriangleFeature::Edge(_) => 1,
        TriangleFeature::Vertex(_) => 0,
    }
}

fn tri_has(wall: &TriMeshWall, tri: u32, v: u32) -> bool {
    wall.triangles[tri as usize].contains(&v)
}

/// Detects the contacts of sphere `i` and appends them to `out`, carrying histories
/// over from `prev` (the sphere's contacts of the last step).
#[allow(clippy::too_many_arguments)] // one sphere and its chunk's scratch, as the contact stage holds them
pub(crate) fn detect(
    i: usize,
    x: DVec3,
    r: f64,
    candidates: &[(u16, u32)],
    walls: &[TriMeshWall],
    prev: &[WallContact],
    hits: &mut Vec<Hit>,
    keep: &mut Vec<bool>,
    out: &mut Vec<WallContact>,
) {
    hits.clear();
    for &(w, t) in candidates {
        let wall = &walls[w as usize];
        let [a, b, c] = wall.corners(t);
        let (q, feature) = closest_point_on_triangle(x, a, b, c);
        let dist2 = (x - q).length_squared();
        if dist2 < r * r {
            hits.push(Hit {
                wall: w,
                tri: t,
                feature,
                point: q,
                dist2,
            });
        }
    }
    if hits.is_empty() {
        return;
    }
    let first_out = out.len();
    // Rule 2: drop rims (edge or vertex hits that a facet containing the feature
    // beats by a clear margin); rule 3: one hit per reported feature.
    keep.clear();
    for k in 0..hits.len() {
        let h = hits[k];
        let wall = &walls[h.wall as usize];
        keep.push(match h.feature {
            TriangleFeature::Face => true,
            _ => {
                let (a, b) = feature_vertices(wall, h.tri, h.feature);
                let contains = |o: &Hit| tri_has(wall, o.tri, a) && tri_has(wall, o.tri, b);
                let closer = h.dist2 * (1.0 - 1e-9);
                let dominated = hits
                    .iter()
                    .any(|o| o.wall == h.wall && o.dist2 < closer && contains(o));
                let duplicate = hits[..k].iter().any(|o| {
                    o.wall == h.wall
                        && o.feature != TriangleFeature::Face
                        && feature_vertices(wall, o.tri, o.feature) == (a, b)
                });
                !dominated && !duplicate
            }
        });
    }
    // Near-ties: hits whose points coincide to 1e-4·r are one touch seen from
    // several facets (a sphere right over a vertex or an edge of a flat mesh); keep
    // the best (face over edge over vertex, then the closest, then the lowest facet).
    let tie2 = (1e-4 * r) * (1e-4 * r);
    let better =
        |o: &Hit, h: &Hit| (rank(h.feature), o.dist2, o.tri) < (rank(o.feature), h.dist2, h.tri);
    for k in 0..hits.len() {
        if !keep[k] {
            continue;
        }
        let h = hits[k];
        let beaten = hits.iter().enumerate().any(|(m, o)| {
            m != k
                && keep[m]
                && o.wall == h.wall
                && (o.point - h.point).length_squared() < tie2
                && better(o, &h)
        });
        if beaten {
            keep[k] = false;
        }
    }
    for k in 0..hits.len() {
        if !keep[k] {
            continue;
        }
        let h = hits[k];
        let wall = &walls[h.wall as usize];
        let dist = h.dist2.sqrt();
        let normal = if dist > 0.0 {
            (x - h.point) / dist
        } else {
            // Centre exactly on the facet: use the facet normal, on the side the
            // contact was on last step if it existed.
            let [a, b, c] = wall.corners(h.tri);
            let fnorm = (b - a).cross(c - a).normalize();
            match prev.iter().find(|p| p.wall == h.wall && p.tri == h.tri) {
                Some(p) if p.normal.dot(fnorm) < 0.0 => -fnorm,
                _ => fnorm,
            }
        };
        out.push(WallContact {
            particle: i as u32,
            wall: h.wall,
            tri: h.tri,
            feature: h.feature,
            point: h.point,
            normal,
            overlap: r - dist,
            shear: DVec3::ZERO,
            roll: DVec3::ZERO,
            force: DVec3::ZERO,
            bonded: false,
        });
    }
    // Histories: same facet first, then the closest-normal unused contact of the
    // same wall.
    let mut used = [false; 64];
    let new = &mut out[first_out..];
    for c in new.iter_mut() {
        if let Some(k) = prev.iter().position(|p| p.wall == c.wall && p.tri == c.tri) {
            if k < used.len() && !used[k] {
                used[k] = true;
                c.shear = prev[k].shear;
                c.roll = prev[k].roll;
                c.bonded = prev[k].bonded;
            }
        }
    }
    for c in new.iter_mut() {
        if c.shear != DVec3::ZERO || prev.iter().any(|p| p.wall == c.wall && p.tri == c.tri) {
            continue;
        }
        let mut best = None;
        let mut best_dot = 0.95;
        for (k, p) in prev.iter().enumerate().take(used.len()) {
            let d = p.normal.dot(c.normal);
            if !used[k] && p.wall == c.wall && d > best_dot {
                best = Some(k);
                best_dot = d;
            }
        }
        if let Some(k) = best {
            used[k] = true;
            c.shear = prev[k].shear;
            c.roll = prev[k].roll;
            c.bonded = prev[k].bonded;
        }
    }
}

/// Force and moment on the sphere from one wall contact; updates the contact's shear
/// displacement and bond, and stores the force in it.
#[inline]
#[allow(clippy::too_many_arguments)] // the particle's state, as the force loop holds it
pub(crate) fn wall_force<L: ContactLaw>(
    c: &mut WallContact,
    x: DVec3,
    v: DVec3,
    w: DVec3,
    mass: f64,
    mu_particle: f64,
    wall: &TriMeshWall,
    contact_law: &L,
    law: &WallLaw,
    radius: f64,
) -> (DVec3, DVec3) {
    let dt = law.dt;
    let n = c.normal;
    let lever = c.point - x;
    let v_c = v + w.cross(lever) - wall.velocity;
    let vn = v_c.dot(n);
    let vt = v_c - vn * n;
    let resp = contact_law.respond(c.overlap, vn, || radius, || mass);
    let mut fn_mag = resp.normal_n;
    let kt = resp.tangential_stiffness_n_per_m;
    let mu = law.rule.combine(mu_particle, wall.material.friction) * law.strength_scale;
    let mut u = rotate_shear(c.shear, n) + vt * dt;
    let fs2 = kt * kt * u.length_squared();
    if law.auto_bond {
        c.bonded = true;
    }
    if c.bonded {
        let s_max = law.bond_shear_pa * std::f64::consts::PI * radius * radius;
        if fs2 > s_max * s_max {
            c.bonded = false;
        }
    }
    // The wall's tangential force opposes the particle's slip: −(k_t u + c_t v_t).
    let limit = if c.bonded {
        f64::INFINITY
    } else {
        // The contact cohesion's adhesion and sliding strength (0 unless walls have it).
        let cohesion = law.cohesion_pa * std::f64::consts::PI * radius * radius;
        fn_mag -= cohesion;
        mu * fn_mag.max(0.0) + cohesion
    };
    let fs = tangential_force(
        &mut u,
        kt,
        resp.tangential_damping_n_s_per_m,
        vt,
        fs2,
        limit,
    );
    c.shear = u;
    let f = fn_mag * n - fs;
    c.force = f;
    let mut t = lever.cross(f);
    if c.bonded {
        let mb = bond_moment(kt, radius, n, w, dt, &mut c.roll);
        if mb.length() <= bond_bending_strength_nm(law.bond_tensile_pa, radius) {
            return (f, t + mb);
        }
        c.bonded = false;
        c.roll = DVec3::ZERO;
    }
    if law.mu_r != 0.0 {
        t += rolling_moment(kt, law.mu_r, radius, n, fn_mag, w, dt, &mut c.roll);
    }
    (f, t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::WallMaterial;

    fn floor() -> TriMeshWall {
        TriMeshWall::quad(
            "floor",
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
            WallMaterial {
                kn_n_per_m: 1e6,
                ks_n_per_m: 1e6,
                friction: 0.5,
                normal_damping_ratio: 0.0,
            },
        )
        .unwrap()
    }

    fn contacts_at(walls: &[TriMeshWall], x: DVec3, r: f64) -> Vec<WallContact> {
        let cands: Vec<(u16, u32)> = (0..walls[0].triangle_count() as u32)
            .map(|t| (0, t))
            .collect();
        let (mut hits, mut keep, mut out) = (Vec::new(), Vec::new(), Vec::new());
        detect(0, x, r, &cands, walls, &[], &mut hits, &mut keep, &mut out);
        out
    }

    #[test]
    fn one_contact_over_the_shared_diagonal_of_a_two_triangle_floor() {
        let w = [floor()];
        // Exactly over the diagonal (0,0): both facets report the edge.
        assert_eq!(contacts_at(&w, DVec3::new(0.0, 0.0, 0.09), 0.1).len(), 1);
        // Near the diagonal over one face: the other facet's edge hit is dropped.
        for dx in [-0.05, -0.01, 0.01, 0.05] {
            let c = contacts_at(&w, DVec3::new(dx, 0.0, 0.09), 0.1);
            assert_eq!(c.len(), 1, "dx={dx}: {c:?}");
            assert!((c[0].overlap - 0.01).abs() < 1e-12);
            assert!((c[0].normal - DVec3::Z).length() < 1e-12);
        }
        // Over the shared corner vertex (-1,-1) region but inside: one contact.
        assert_eq!(
            contacts_at(&w, DVec3::new(-0.99, -0.99, 0.09), 0.1).len(),
            1
        );
    }

    #[test]
    fn a_convex_ridge_gives_one_edge_contact_and_a_crease_two_faces() {
        let mat = floor().material;
        // A roof: two facets meeting along the x axis at z = 0, sloping down.
        let v = vec![
            DVec3::new(-1.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, -0.5),
            DVec3::new(-1.0, 1.0, -0.5),
            DVec3::new(1.0, -1.0, -0.5),
            DVec3::new(-1.0, -1.0, -0.5),
        ];
        let t = vec![[0, 1, 2], [0, 2, 3], [1, 0, 5], [1, 5, 4]];
        let roof = [TriMeshWall::new("roof", v.clone(), t.clone(), None, mat).unwrap()];
        let c = contacts_at(&roof, DVec3::new(0.0, 0.0, 0.09), 0.1);
        assert_eq!(c.len(), 1, "{c:?}");
        assert!(matches!(c[0].feature, TriangleFeature::Edge(_)));
        // Flip it into a valley: a sphere resting in the crease touches both faces.
        let v2: Vec<DVec3> = v.iter().map(|p| DVec3::new(p.x, p.y, -p.z)).collect();
        let valley = [TriMeshWall::new("valley", v2, t, None, mat).unwrap()];
        let s = 0.5f64.atan2(1.0); // slope angle
        let r = 0.1;
        let z = r / s.cos() - 0.001; // slightly overlapping both faces
        let c = contacts_at(&valley, DVec3::new(0.0, 0.0, z), r);
        assert_eq!(c.len(), 2, "{c:?}");
        assert!(c.iter().all(|c| c.feature == TriangleFeature::Face));
    }
}
