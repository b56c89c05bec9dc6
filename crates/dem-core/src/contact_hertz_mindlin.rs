//! The Hertz–Mindlin (no-slip) contact law, as LIGGGHTS' `hertz` model with
//! tangential damping and EDEM's default.
//!
//! For two spheres of the same material (E, ν), R* = rᵢrⱼ/(rᵢ + rⱼ),
//! m* = mᵢmⱼ/(mᵢ + mⱼ):
//!
//! ```text
//! E* = E / (2(1 − ν²)),        G* = G / (2(2 − ν)),   G = E / (2(1 + ν))
//! S_n = 2 E* √(R* δ),          S_t = 8 G* √(R* δ)
//! F_n = (2/3) S_n δ − 2√(5/6) β √(S_n m*) v_n           = (4/3) E* √R* δ^{3/2} − …
//! F_t = S_t u_s − 2√(5/6) β √(S_t m*) v_t,   |F_t| ≤ μ max(F_n, 0)
//! β   = ln e / √(ln² e + π²)   (≤ 0, so the dashpots dissipate)
//! ```
//!
//! A wall is rigid: R* = r, m* = m, E* = E/(1 − ν²), G* = G/(2 − ν).
//!
//! **What the tests check.** Without damping the contact lasts
//! t = 2.87 (m*²/(R* E*² v))^{1/5} (Hertz; v the impact speed), in
//! `tests/it/hertz_mindlin.rs`. With damping the equation of the normal approach,
//! m* δ'' = −(4/3)E*√R* δ^{3/2} − 2√(5/6) β √(2E*√(R*δ) m*) δ', scales to one that
//! has no v in it, so the restitution does not depend on the impact speed; it is
//! not exactly e (the β(e) relation is that of the linear dashpot), and the tests
//! compare it with an independent integration of that equation. The tangential
//! spring S_t varies with δ, so a contact that unloads at constant u_s unloads its
//! tangential force too, as LIGGGHTS does.
//!
//! **Time step.** The stiffness grows with the overlap, so no √(m/k) bound exists;
//! the critical step is the Rayleigh wave time of the smallest particle,
//! T_R = π r √(ρ/G) / (0.1631 ν + 0.8766), the bound EDEM and LIGGGHTS users work
//! with (a step of 0.1–0.3 T_R is the usual choice).

use crate::contact_law::{ContactLaw, ContactResponse, PairLaw};
use crate::params::{HertzMindlin, WallMaterial};
use crate::particles::ParticleSet;
use std::f64::consts::PI;

/// 2√(5/6).
const TWO_SQRT_FIVE_SIXTHS: f64 = 1.825_741_858_350_553_8;

/// The Hertz–Mindlin law resolved for one step: E*, G* and the damping factor
/// −2√(5/6)β, for particle pairs or (through [`PairLaw::for_wall`]) a rigid wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlinLaw {
    /// E*, Pa.
    pub e_star_pa: f64,
    /// G*, Pa.
    pub g_star_pa: f64,
    /// −2√(5/6)β (≥ 0).
    pub damping_factor: f64,
    /// E*, Pa, against a rigid wall.
    wall_e_star_pa: f64,
    /// G*, Pa, against a rigid wall.
    wall_g_star_pa: f64,
    /// Shear modulus G, Pa (for the Rayleigh time).
    shear_modulus_pa: f64,
    /// ν.
    poisson_ratio: f64,
}

impl HertzMindlinLaw {
    /// The law of these constants.
    pub fn new(h: &HertzMindlin) -> Self {
        let (e, nu) = (h.youngs_modulus_pa, h.poisson_ratio);
        let g = e / (2.0 * (1.0 + nu));
        let ln_e = h.restitution.ln();
        let beta = ln_e / (ln_e * ln_e + PI * PI).sqrt();
        Self {
            e_star_pa: e / (2.0 * (1.0 - nu * nu)),
            g_star_pa: g / (2.0 * (2.0 - nu)),
            damping_factor: -TWO_SQRT_FIVE_SIXTHS * beta,
            wall_e_star_pa: e / (1.0 - nu * nu),
            wall_g_star_pa: g / (2.0 - nu),
            shear_modulus_pa: g,
            poisson_ratio: nu,
        }
    }

    /// The Rayleigh time of a particle of radius `r_m` (m) and mass `mass_kg`, s.
    pub fn rayleigh_time_s(&self, r_m: f64, mass_kg: f64) -> f64 {
        let rho = mass_kg / (4.0 / 3.0 * PI * r_m * r_m * r_m);
        PI * r_m * (rho / self.shear_modulus_pa).sqrt() / (0.1631 * self.poisson_ratio + 0.8766)
    }

    /// The critical step of these particles, s: the smallest Rayleigh time.
    pub(crate) fn critical_time_step_s(&self, p: &ParticleSet) -> f64 {
        (0..p.len())
            .map(|i| self.rayleigh_time_s(p.radius[i], p.mass[i]))
            .fold(f64::INFINITY, f64::min)
    }
}

impl PairLaw for HertzMindlinLaw {
    type Wall = HertzMindlinLaw;

    #[inline(always)]
    fn for_wall(&self, _material: &WallMaterial) -> HertzMindlinLaw {
        HertzMindlinLaw {
            e_star_pa: self.wall_e_star_pa,
            g_star_pa: self.wall_g_star_pa,
            ..*self
        }
    }
}

impl ContactLaw for HertzMindlinLaw {
    #[inline(always)]
    fn respond(
        &self,
        delta: f64,
        vn: f64,
        r_eff: impl FnOnce() -> f64,
        m_eff: impl FnOnce() -> f64,
    ) -> ContactResponse {
        if delta <= 0.0 {
            return ContactResponse {
                normal_n: 0.0,
                tangential_stiffness_n_per_m: 0.0,
                tangential_damping_n_s_per_m: 0.0,
            };
        }
        let a = (r_eff() * delta).sqrt();
        let sn = 2.0 * self.e_star_pa * a;
        let st = 8.0 * self.g_star_pa * a;
        let mut fn_mag = 2.0 / 3.0 * sn * delta;
        let mut ct = 0.0;
        if self.damping_factor != 0.0 {
            let m = m_eff();
            fn_mag -= self.damping_factor * (sn * m).sqrt() * vn;
            ct = self.damping_factor * (st * m).sqrt();
        }
        ContactResponse {
            normal_n: fn_mag,
            tangential_stiffness_n_per_m: st,
            tangential_damping_n_s_per_m: ct,
        }
    }

    #[inline(always)]
    fn elastic(&self, delta: f64, r_eff: f64) -> (f64, f64) {
        if delta <= 0.0 {
            return (0.0, 0.0);
        }
        let a = (r_eff * delta).sqrt();
        (
            4.0 / 3.0 * self.e_star_pa * a * delta,
            8.0 * self.g_star_pa * a,
        )
    }

    #[inline(always)]
    fn normal_energy_j(&self, delta: f64, r_eff: f64) -> f64 {
        if delta <= 0.0 {
            return 0.0;
        }
        // ∫ (4/3) E* √R* δ^{3/2} dδ = (8/15) E* √R* δ^{5/2}.
        8.0 / 15.0 * self.e_star_pa * (r_eff * delta).sqrt() * delta * delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(e: f64) -> HertzMindlinLaw {
        HertzMindlinLaw::new(&HertzMindlin {
            youngs_modulus_pa: 1e8,
            poisson_ratio: 0.25,
            restitution: e,
        })
    }

    #[test]
    fn the_normal_force_is_four_thirds_e_star_sqrt_r_delta_three_halves() {
        let l = law(1.0);
        let e_star = 1e8 / (2.0 * (1.0 - 0.0625));
        let (r, d) = (0.05, 1e-4);
        let resp = l.respond(d, -1.0, || r, || 1.0);
        let expect = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
        assert!((resp.normal_n - expect).abs() < 1e-12 * expect);
        // No damping at e = 1, whatever the approach speed.
        assert_eq!(resp.tangential_damping_n_s_per_m, 0.0);
        // S_t = 8 G* √(R* δ), G* = G/(2(2 − ν)).
        let g = 1e8 / 2.5;
        let st = 8.0 * g / (2.0 * 1.75) * (r * d).sqrt();
        assert!((resp.tangential_stiffness_n_per_m - st).abs() < 1e-12 * st);
        // The energy is the integral of the elastic force: compare with a quadrature.
        let n = 20_000;
        let h = d / n as f64;
        let quad: f64 = (0..n)
            .map(|k| l.elastic((k as f64 + 0.5) * h, r).0 * h)
            .sum();
        assert!((l.normal_energy_j(d, r) - quad).abs() < 1e-6 * quad);
    }

    #[test]
    fn damping_resists_the_approach_and_vanishes_apart() {
        let l = law(0.5);
        let (r, d) = (0.05, 1e-4);
        let approach = l.respond(d, -0.1, || r, || 1.0).normal_n;
        let separate = l.respond(d, 0.1, || r, || 1.0).normal_n;
        assert!(approach > l.elastic(d, r).0 && separate < l.elastic(d, r).0);
        assert_eq!(l.respond(-1e-6, -1.0, || r, || 1.0).normal_n, 0.0);
    }

    #[test]
    fn a_rigid_wall_doubles_e_star() {
        let l = law(1.0);
        let w = l.for_wall(&WallMaterial {
            kn_n_per_m: 1.0,
            ks_n_per_m: 1.0,
            friction: 0.5,
            normal_damping_ratio: 0.0,
        });
        assert!((w.e_star_pa - 2.0 * l.e_star_pa).abs() < 1e-6);
        assert!((w.g_star_pa - 2.0 * l.g_star_pa).abs() < 1e-6);
    }
}
