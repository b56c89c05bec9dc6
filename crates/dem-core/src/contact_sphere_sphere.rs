//! Sphere–sphere contact force: the contact frame, the incremental shear
//! displacement and the Coulomb limit, around a [`crate::ContactLaw`] that gives
//! the normal force and the tangential stiffness and damping (`contact_law.rs`:
//! the linear law written below, and Hertz–Mindlin in `contact_hertz_mindlin.rs`).
//!
//! For spheres i and j with centres xᵢ, xⱼ and radii rᵢ, rⱼ, n = (xⱼ − xᵢ)/|xⱼ − xᵢ|
//! points from i to j and the overlap is δ = rᵢ + rⱼ − |xⱼ − xᵢ|. The contact point is
//! where PFC puts it, at the middle of the overlap: c = xᵢ + L_ic·n with
//! L_ic = rᵢ − δ/2 and L_jc = rⱼ − δ/2 (the branch lengths the moisture model uses in
//! its eq. 4).
//!
//! ```text
//! v_rel = (vⱼ + ωⱼ × (−L_jc n)) − (vᵢ + ωᵢ × (L_ic n))      velocity of j's surface past i's
//! v_n   = v_rel · n,   v_t = v_rel − v_n n
//! F_n   = k_n δ − c_n v_n                                 (linear: c_n = 2ζ√(m_eff k_n))
//! u_s   ← |u_s| · P(u_s)/|P(u_s)| + v_t Δt                P: projection on the new tangent plane
//! F_t   = k_t u_s + c_t v_t                               (linear: k_t = k_s, c_t = 0)
//! F_max = μ max(F_n, 0)                                    (contact cohesion: below)
//! if |F_t| > F_max:  F_t ← F_t · F_max/|F_t|,  u_s ← (F_t − c_t v_t)/k_t   (sliding)
//! Fᵢ    = −F_n n + F_t,          Fⱼ = −Fᵢ
//! Tᵢ    = L_ic n × Fᵢ,               Tⱼ = L_jc n × Fᵢ
//! ```
//!
//! **Contact cohesion** (`params.rs`, [`crate::ContactCohesion`]): every touching
//! unbonded pair is pulled together by c_c·A and its sliding limit gets c_c·A, on the
//! bond area A = π r̄² of the smaller sphere, r̄ = min(rᵢ, rⱼ):
//! F_n ← F_n − c_c A, F_max = μ max(F_n, 0) + c_c A; it never breaks, and it ends
//! when the spheres part (δ = 0) and acts again whenever they touch.
//!
//! **Bonds** (`params.rs`, [`crate::ContactModel::bond`], linear law only): a bonded pair acts while
//! apart too (δ < 0 gives tension k_n δ) and is not capped by Coulomb; the bond breaks
//! when −F_n > σ_t π r̄² or k_s|u_s| > τ_b π r̄², r̄ = min(rᵢ, rⱼ), and from then on the
//! contact is frictional as above. A bonded pair also resists bending, as a parallel
//! bond does: M ← R(M) − k_r Δθ_b with the rolling stiffness k_r = k_s R̄² (R̄ =
//! rᵢrⱼ/(rᵢ + rⱼ)) and no cap; the bond breaks when |M| > σ_t π r̄³/4 (the bending
//! strength of a cylinder of radius r̄, σ I/c with I = π r̄⁴/4, c = r̄). Without that,
//! a loose bonded packing (coordination ~3) is a mechanism of pin joints that rolls.
//!
//! The projection with the length kept is the "rotate the shear history with the
//! contact frame" step of LAMMPS' `hooke/history` and PFC's linear model, to first
//! order in the rotation of n over one step.

use crate::contact_law::ContactLaw;
use glam::DVec3;

/// The law-independent constants of the pair loop for one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairStep {
    pub dt: f64,
    /// Bond tensile strength σ_t, Pa (0: none).
    pub bond_tensile_pa: f64,
    /// Bond shear strength τ_b, Pa (0: none).
    pub bond_shear_pa: f64,
    /// Bond every touching pair (bonding switched on).
    pub auto_bond: bool,
    /// Contact cohesion c_c, Pa, already scaled by 1/F (0: none).
    pub cohesion_pa: f64,
}

/// Force on i, moment on i and moment on j of one touching pair.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairForce {
    pub f_i: DVec3,
    pub t_i: DVec3,
    pub t_j: DVec3,
    /// Unit normal from i to j.
    pub n: DVec3,
    /// Normal force magnitude F_n (N, may be negative with damping).
    pub fn_mag: f64,
    /// Tangential stiffness k_t of the contact at this step, N/m.
    pub kt: f64,
}

/// Rotates a stored shear displacement onto the tangent plane of `n`, keeping its
/// length.
#[inline(always)]
pub(crate) fn rotate_shear(u: DVec3, n: DVec3) -> DVec3 {
    let len2 = u.length_squared();
    if len2 == 0.0 {
        return u;
    }
    let p = u - u.dot(n) * n;
    let p2 = p.length_squared();
    if p2 > 0.0 {
        p * (len2 / p2).sqrt()
    } else {
        DVec3::ZERO
    }
}

/// The pair law. `shear` is the contact's stored displacement; it is updated, or
/// reset to zero when the spheres do not touch (then `None`). `bond` is the
/// contact's bond flag (a bonded pair also acts while apart, in tension, until the
/// bond breaks); pass a scratch `false` when the model has no bonds.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the hot loop passes each particle array's value as it reads it
pub(crate) fn pair_force<L: ContactLaw>(
    law: &L,
    step: &PairStep,
    xi: DVec3,
    xj: DVec3,
    ri: f64,
    rj: f64,
    vi: DVec3,
    vj: DVec3,
    wi: DVec3,
    wj: DVec3,
    mu: f64,
    m_eff: impl FnOnce() -> f64,
    shear: &mut DVec3,
    bond: &mut bool,
) -> Option<PairForce> {
    let d = xj - xi;
    let dist2 = d.length_squared();
    let rsum = ri + rj;
    let touching = dist2 < rsum * rsum;
    if !touching && !*bond {
        *shear = DVec3::ZERO;
        return None;
    }
    let dist = dist2.sqrt();
    if dist == 0.0 {
        // Coincident centres: no normal can be defined; the pair is skipped (a
        // packing that puts two centres on one point is a broken input).
        *shear = DVec3::ZERO;
        *bond = false;
        return None;
    }
    let n = d / dist;
    let delta = rsum - dist;
    let lic = ri - 0.5 * delta;
    let ljc = rj - 0.5 * delta;
    let v_rel = vj - vi - (wj * ljc + wi * lic).cross(n);
    let vn = v_rel.dot(n);
    let vt = v_rel - vn * n;
    let resp = law.respond(delta, vn, || ri * rj / rsum, m_eff);
    let mut fn_mag = resp.normal_n;
    let kt = resp.tangential_stiffness_n_per_m;
    let mut u = rotate_shear(*shear, n) + vt * step.dt;
    let fs2 = kt * kt * u.length_squared();
    if step.auto_bond && touching {
        *bond = true;
    }
    if *bond {
        let r = ri.min(rj);
        let area = std::f64::consts::PI * r * r;
        let (t_max, s_max) = (step.bond_tensile_pa * area, step.bond_shear_pa * area);
        if -fn_mag > t_max || fs2 > s_max * s_max {
            *bond = false;
        }
    }
    if !*bond && !touching {
        *shear = DVec3::ZERO;
        return None;
    }
    let limit = if *bond {
        f64::INFINITY
    } else {
        // Touching and unbonded: the contact cohesion's adhesion and sliding strength.
        let r = ri.min(rj);
        let cohesion = step.cohesion_pa * std::f64::consts::PI * r * r;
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
    *shear = u;
    let f_i = fs - fn_mag * n;
    let nxf = n.cross(fs);
    Some(PairForce {
        f_i,
        t_i: lic * nxf,
        t_j: ljc * nxf,
        n,
        fn_mag,
        kt,
    })
}

/// The tangential force k_t u + c_t v_t capped at `limit` (N; infinite for a bonded
/// contact), with the spring's displacement `u` (m) cut back to what the capped
/// force leaves it, as LIGGGHTS does; `fs2` is (k_t |u|)², N². Without tangential
/// damping (c_t = 0, a constant for the linear law) this is the plain Coulomb cap
/// of the spring.
#[inline(always)]
pub(crate) fn tangential_force(
    u: &mut DVec3,
    kt: f64,
    ct: f64,
    vt: DVec3,
    fs2: f64,
    limit: f64,
) -> DVec3 {
    if ct == 0.0 {
        if fs2 > limit * limit {
            *u *= limit / fs2.sqrt();
        }
        return kt * *u;
    }
    let damp = ct * vt;
    let mut f = kt * *u + damp;
    let f2 = f.length_squared();
    if f2 > limit * limit {
        f *= limit / f2.sqrt();
        *u = (f - damp) / kt;
    }
    f
}

/// The rolling-resistance moment on the body that rotates at `w_rel` relative to the
/// other (j relative to i for a pair; the particle relative to the wall), for a
/// contact of normal `n`, normal force `fn_mag`, effective radius `rbar` (m), shear
/// stiffness `ks` (N/m) and coefficient `mu_r`; `roll` is the stored moment (N·m),
/// updated. The other body feels the opposite moment.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // one contact's geometry and its stored moment
pub(crate) fn rolling_moment(
    ks: f64,
    mu_r: f64,
    rbar: f64,
    n: DVec3,
    fn_mag: f64,
    w_rel: DVec3,
    dt: f64,
    roll: &mut DVec3,
) -> DVec3 {
    let mut m = bond_moment(ks, rbar, n, w_rel, dt, roll);
    let limit = mu_r * rbar * fn_mag.max(0.0);
    let m2 = m.length_squared();
    if m2 > limit * limit {
        m *= limit / m2.sqrt();
    }
    *roll = m;
    m
}

/// The bending moment of a bonded contact (a simplified parallel bond): the rolling
/// spring k_r = k_s R̄² of [`rolling_moment`] without its cap, `roll` updated. The
/// caller breaks the bond when the moment exceeds its strength.
#[inline(always)]
pub(crate) fn bond_moment(
    ks: f64,
    rbar: f64,
    n: DVec3,
    w_rel: DVec3,
    dt: f64,
    roll: &mut DVec3,
) -> DVec3 {
    let kr = ks * rbar * rbar;
    let dtheta = w_rel * dt;
    let bend = dtheta - dtheta.dot(n) * n;
    let m = rotate_shear(*roll, n) - kr * bend;
    *roll = m;
    m
}

/// The bending strength of a bond on a particle of radius `r` (m) with tensile
/// strength `sigma_t_pa`: σ_t π r³/4, N·m.
#[inline(always)]
pub(crate) fn bond_bending_strength_nm(sigma_t_pa: f64, r: f64) -> f64 {
    sigma_t_pa * std::f64::consts::PI / 4.0 * r * r * r
}

/// The moment on j of a touching or bonded pair (i feels the opposite): a bonded
/// pair's bending moment, breaking the bond (`bond` set false) when it exceeds
/// [`bond_bending_strength_nm`] of the smaller radius; otherwise the rolling
/// resistance when μ_r > 0, else none. `roll` is the stored moment, updated (zeroed
/// when no moment is carried).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // one pair's geometry, as the force loop holds it
pub(crate) fn pair_moment(
    step: &PairStep,
    kt: f64,
    mu_r: f64,
    ri: f64,
    rj: f64,
    n: DVec3,
    fn_mag: f64,
    w_rel: DVec3,
    roll: &mut DVec3,
    bond: &mut bool,
) -> DVec3 {
    let rbar = ri * rj / (ri + rj);
    if *bond {
        let m = bond_moment(kt, rbar, n, w_rel, step.dt, roll);
        if m.length() <= bond_bending_strength_nm(step.bond_tensile_pa, ri.min(rj)) {
            return m;
        }
        *bond = false;
        *roll = DVec3::ZERO;
    }
    if mu_r != 0.0 {
        rolling_moment(kt, mu_r, rbar, n, fn_mag, w_rel, step.dt, roll)
    } else {
        *roll = DVec3::ZERO;
        DVec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::contact_law::LinearLaw;
    use crate::params::LinearSprings;

    fn law() -> LinearLaw {
        LinearLaw::new(&LinearSprings {
            kn_n_per_m: 1e6,
            ks_n_per_m: 5e5,
            normal_damping_ratio: 0.0,
        })
    }

    const STEP: PairStep = PairStep {
        dt: 1e-4,
        bond_tensile_pa: 0.0,
        bond_shear_pa: 0.0,
        auto_bond: false,
        cohesion_pa: 0.0,
    };

    #[test]
    fn normal_force_is_kn_times_overlap_and_repulsive() {
        let mut u = DVec3::ZERO;
        let f = pair_force(
            &law(),
            &STEP,
            DVec3::ZERO,
            DVec3::new(0.99, 0.0, 0.0),
            0.5,
            0.5,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::ZERO,
            0.5,
            || 1.0,
            &mut u,
            &mut false,
        )
        .unwrap();
        assert!((f.f_i.x + 1e6 * 0.01).abs() < 1e-6);
        assert_eq!(f.t_i, DVec3::ZERO);
    }

    /// Sphere j (radius `rj`) at height `z` above sphere i (radius `ri`) at the
    /// origin, sliding past it at 1 m/s along x, μ = 0.3, unit effective mass.
    fn slide_past(
        step: &PairStep,
        (ri, rj): (f64, f64),
        z: f64,
        u: &mut DVec3,
        bond: &mut bool,
    ) -> Option<PairForce> {
        pair_force(
            &law(),
            step,
            DVec3::ZERO,
            DVec3::new(0.0, 0.0, z),
            ri,
            rj,
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::ZERO,
            0.3,
            || 1.0,
            u,
            bond,
        )
    }

    #[test]
    fn shear_force_is_capped_at_coulomb_and_drags_i_along_j() {
        let mut u = DVec3::ZERO;
        let mut last = None;
        for _ in 0..1000 {
            last = slide_past(&STEP, (0.5, 0.5), 0.99, &mut u, &mut false);
        }
        let f = last.unwrap();
        let fnorm = 1e6 * 0.01;
        assert!((f.f_i.x - 0.3 * fnorm).abs() < 1e-6 * fnorm, "{:?}", f.f_i);
        assert!((f.f_i.z + fnorm).abs() < 1e-6 * fnorm);
        // Moment on i: L_ic n × F = 0.495 ẑ × (0.3 Fn x̂) = 0.495·0.3·Fn ŷ.
        assert!((f.t_i.y - 0.495 * 0.3 * fnorm).abs() < 1e-6 * fnorm);
    }

    #[test]
    fn contact_cohesion_pulls_by_and_adds_c_times_the_smaller_bond_area_and_ends_apart() {
        // Radii 0.5 and 0.3: r̄ = 0.3, A = π·0.09; c_c = 1e4 Pa: 2 827 N of adhesion,
        // and as much sliding strength.
        let step = PairStep {
            cohesion_pa: 1e4,
            ..STEP
        };
        let at = |z: f64, u: &mut DVec3, bond: &mut bool| slide_past(&step, (0.5, 0.3), z, u, bond);
        let mut u = DVec3::ZERO;
        let mut bond = false;
        let mut last = None;
        for _ in 0..10_000 {
            last = at(0.79, &mut u, &mut bond);
        }
        let f = last.unwrap();
        let cohesion = 1e4 * std::f64::consts::PI * 0.09;
        let fnorm = 1e6 * 0.01 - cohesion;
        assert!((f.fn_mag - fnorm).abs() < 1e-9 * fnorm, "{}", f.fn_mag);
        let cap = 0.3 * fnorm + cohesion;
        // 1 m/s for 1 s of slip: the cap holds after a displacement far past it.
        assert!((f.f_i.x - cap).abs() < 1e-9 * cap, "{:?} vs {cap}", f.f_i);
        assert!(!bond, "cohesion is not a bond");
        // Barely touching, the pair is in tension: −c_c A + k_n·1e-5.
        let t = at(0.79999, &mut u, &mut bond).unwrap();
        assert!((t.fn_mag - (10.0 - cohesion)).abs() < 1e-6, "{}", t.fn_mag);
        // Apart, the contact carries nothing.
        let apart = at(0.81, &mut u, &mut bond);
        assert!(apart.is_none());
    }

    #[test]
    fn rotated_shear_keeps_length_and_lies_in_the_plane() {
        let u = DVec3::new(1.0, 0.2, 0.0);
        let n = DVec3::new(0.1, 0.0, 1.0).normalize();
        let r = rotate_shear(u, n);
        assert!((r.length() - u.length()).abs() < 1e-14);
        assert!(r.dot(n).abs() < 1e-14);
    }
}
