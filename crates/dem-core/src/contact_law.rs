//! The contact-law seam: what a contact's overlap and approach speed give as normal
//! force, tangential stiffness and tangential damping.
//!
//! The force loop (`pipeline.rs`, `contact_sphere_sphere.rs`,
//! `contact_sphere_trimesh.rs`) keeps everything that does not depend on the law —
//! the contact frame, the incremental shear displacement u_s rotated with it, the
//! Coulomb cap, rolling resistance and bonds — and asks a [`ContactLaw`] for the
//! rest. With δ the overlap, v_n the normal relative velocity (< 0 approaching) and
//! v_t the tangential one:
//!
//! ```text
//! F_n = law.normal(δ, v_n)                 (> 0 pushes apart)
//! F_t = k_t(δ) u_s + c_t(δ) v_t,   |F_t| ≤ μ max(F_n, 0)
//! ```
//!
//! Two laws implement it: [`LinearLaw`] (k_n δ with a viscous dashpot, constant
//! k_s, no tangential damping; `contact_sphere_sphere.rs`) and
//! [`crate::contact_hertz_mindlin::HertzMindlinLaw`]. The world picks one per step
//! from [`crate::ElasticLaw`] and runs a force loop monomorphised for it, so the
//! hot loop pays no dispatch: the linear law's zero tangential damping is a
//! constant the compiler folds away.

use crate::params::{LinearSprings, WallMaterial};

/// What a contact law gives for one contact at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactResponse {
    /// Normal force F_n, N (> 0 repulsive; the damped force may be negative).
    pub normal_n: f64,
    /// Tangential stiffness k_t, N/m, applied to the shear displacement u_s.
    pub tangential_stiffness_n_per_m: f64,
    /// Tangential damping coefficient c_t, N·s/m, applied to v_t (0: none).
    pub tangential_damping_n_s_per_m: f64,
}

/// A contact law, evaluated in the force loop. `Copy` constants resolved once per
/// step; every method is called per contact and should inline.
pub trait ContactLaw: Copy + Send + Sync + 'static {
    /// The response at overlap `delta_m` (m, positive when touching, negative only
    /// for a bonded pair of a law that bonds) and normal relative velocity
    /// `vn_m_per_s` (m/s, positive when separating). `r_eff_m` gives
    /// R* = rᵢrⱼ/(rᵢ + rⱼ) (m) and `m_eff_kg` gives m* = mᵢmⱼ/(mᵢ + mⱼ) (kg); a law
    /// calls them only if it needs them.
    fn respond(
        &self,
        delta_m: f64,
        vn_m_per_s: f64,
        r_eff_m: impl FnOnce() -> f64,
        m_eff_kg: impl FnOnce() -> f64,
    ) -> ContactResponse;

    /// The elastic normal force (N, no damping) and the tangential stiffness (N/m)
    /// at overlap `delta_m`, for the read-only contact views.
    fn elastic(&self, delta_m: f64, r_eff_m: f64) -> (f64, f64);

    /// The elastic energy of the normal spring at overlap `delta_m`, J.
    fn normal_energy_j(&self, delta_m: f64, r_eff_m: f64) -> f64;
}

/// The sphere–sphere law of a world, which also knows the law of its sphere–wall
/// contacts.
pub trait PairLaw: ContactLaw {
    /// The law used for sphere–wall contacts.
    type Wall: ContactLaw;

    /// The law for contacts with a wall of this material.
    fn for_wall(&self, material: &WallMaterial) -> Self::Wall;
}

/// The linear law between two spheres, resolved for one step from
/// [`LinearSprings`]:
///
/// ```text
/// F_n = k_n δ − 2ζ√k_n √m* v_n,   k_t = k_s,   c_t = 0
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearLaw {
    /// k_n, N/m.
    pub kn_n_per_m: f64,
    /// k_s, N/m.
    pub ks_n_per_m: f64,
    /// 2ζ√k_n, or 0 without viscous damping; c_n = this · √m*.
    pub(crate) damping: f64,
}

impl LinearLaw {
    /// The law of these springs.
    pub fn new(s: &LinearSprings) -> Self {
        Self {
            kn_n_per_m: s.kn_n_per_m,
            ks_n_per_m: s.ks_n_per_m,
            damping: 2.0 * s.normal_damping_ratio * s.kn_n_per_m.sqrt(),
        }
    }
}

impl PairLaw for LinearLaw {
    type Wall = LinearWallLaw;

    #[inline(always)]
    fn for_wall(&self, m: &WallMaterial) -> LinearWallLaw {
        LinearWallLaw {
            kn_n_per_m: m.kn_n_per_m,
            ks_n_per_m: m.ks_n_per_m,
            normal_damping_ratio: m.normal_damping_ratio,
        }
    }
}

impl ContactLaw for LinearLaw {
    #[inline(always)]
    fn respond(
        &self,
        delta: f64,
        vn: f64,
        _r_eff: impl FnOnce() -> f64,
        m_eff: impl FnOnce() -> f64,
    ) -> ContactResponse {
        let mut fn_mag = self.kn_n_per_m * delta;
        if self.damping != 0.0 {
            fn_mag -= self.damping * m_eff().sqrt() * vn;
        }
        ContactResponse {
            normal_n: fn_mag,
            tangential_stiffness_n_per_m: self.ks_n_per_m,
            tangential_damping_n_s_per_m: 0.0,
        }
    }

    #[inline(always)]
    fn elastic(&self, delta: f64, _r_eff: f64) -> (f64, f64) {
        (self.kn_n_per_m * delta, self.ks_n_per_m)
    }

    #[inline(always)]
    fn normal_energy_j(&self, delta: f64, _r_eff: f64) -> f64 {
        0.5 * self.kn_n_per_m * delta * delta
    }
}

/// The linear law between a sphere and a wall, from the wall's [`WallMaterial`]:
///
/// ```text
/// F_n = k_n δ − 2ζ√(m k_n) v_n,   k_t = k_s,   c_t = 0      (m: the particle's mass)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearWallLaw {
    /// k_n, N/m.
    pub kn_n_per_m: f64,
    /// k_s, N/m.
    pub ks_n_per_m: f64,
    /// ζ.
    pub normal_damping_ratio: f64,
}

impl ContactLaw for LinearWallLaw {
    #[inline(always)]
    fn respond(
        &self,
        delta: f64,
        vn: f64,
        _r_eff: impl FnOnce() -> f64,
        m_eff: impl FnOnce() -> f64,
    ) -> ContactResponse {
        let mut fn_mag = self.kn_n_per_m * delta;
        if self.normal_damping_ratio != 0.0 {
            fn_mag -= 2.0 * self.normal_damping_ratio * (m_eff() * self.kn_n_per_m).sqrt() * vn;
        }
        ContactResponse {
            normal_n: fn_mag,
            tangential_stiffness_n_per_m: self.ks_n_per_m,
            tangential_damping_n_s_per_m: 0.0,
        }
    }

    #[inline(always)]
    fn elastic(&self, delta: f64, _r_eff: f64) -> (f64, f64) {
        (self.kn_n_per_m * delta, self.ks_n_per_m)
    }

    #[inline(always)]
    fn normal_energy_j(&self, delta: f64, _r_eff: f64) -> f64 {
        0.5 * self.kn_n_per_m * delta * delta
    }
}
