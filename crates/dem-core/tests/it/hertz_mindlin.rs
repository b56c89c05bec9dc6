//! The Hertz–Mindlin law against Hertz's impact and an independent integration of
//! its damped normal equation.
//!
//! - Undamped, a normal impact at speed v lasts
//!   t = 2 I (15 m*/(16 E* √R*))^{2/5} v^{−1/5},  I = ∫₀¹ du/√(1 − u^{5/2}) = (2/5) B(2/5, 1/2),
//!   i.e. t = 2.868 (m*²/(R* E*² v))^{1/5} — the 2.87 of the textbooks — and the
//!   sphere leaves at the speed it came.
//! - Damped, the restitution is compared with an RK4 integration (10⁵ steps) of
//!   m* δ'' = −(4/3) E* √R* δ^{3/2} − 2√(5/6) β √(2 E* √(R* δ) m*) δ', written here
//!   from the formula and not from dem-core's code, and it must not depend on v.
//!
//! The DEM resolves the contact in steps of t/2000; the duration is an integer
//! number of steps, so it is compared within 2Δt.

use crate::common::*;
use dem_core::{ContactModel, DVec3, HertzMindlin, IntegrationParameters, World};

/// Γ(2/5), Γ(1/2), Γ(9/10) (Abramowitz & Stegun, table 6.1).
const GAMMA_2_5: f64 = 2.218_159_543_757_688;
const GAMMA_1_2: f64 = 1.772_453_850_905_516;
const GAMMA_9_10: f64 = 1.068_628_702_119_319_4;

fn hertz(e: f64) -> HertzMindlin {
    HertzMindlin {
        youngs_modulus_pa: 1e7,
        poisson_ratio: 0.25,
        restitution: e,
    }
}

fn world(e: f64) -> World {
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::ZERO,
        local_damping: 0.0,
        ..IntegrationParameters::default()
    };
    World::new(ContactModel::hertz_mindlin(hertz(e)), p).unwrap()
}

/// Hertz's duration of an undamped impact, s.
fn hertz_duration_s(m_eff: f64, r_eff: f64, e_star: f64, v: f64) -> f64 {
    let integral = 0.4 * GAMMA_2_5 * GAMMA_1_2 / GAMMA_9_10;
    let x_max = (15.0 * m_eff * v * v / (16.0 * e_star * r_eff.sqrt())).powf(0.4);
    2.0 * integral * x_max / v
}

/// The restitution of the damped normal equation, by RK4.
fn reference_restitution(m_eff: f64, r_eff: f64, e_star: f64, e: f64, v: f64) -> f64 {
    let ln_e = e.ln();
    let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt();
    let accel = |d: f64, dd: f64| {
        if d <= 0.0 {
            return 0.0;
        }
        let sn = 2.0 * e_star * (r_eff * d).sqrt();
        let elastic = 4.0 / 3.0 * e_star * r_eff.sqrt() * d.powf(1.5);
        let damping = -2.0 * (5.0f64 / 6.0).sqrt() * beta * (sn * m_eff).sqrt() * dd;
        (-elastic - damping) / m_eff
    };
    let dt = hertz_duration_s(m_eff, r_eff, e_star, v) / 1e5;
    let (mut d, mut dd) = (0.0f64, v);
    loop {
        let (k1x, k1v) = (dd, accel(d, dd));
        let (k2x, k2v) = (
            dd + 0.5 * dt * k1v,
            accel(d + 0.5 * dt * k1x, dd + 0.5 * dt * k1v),
        );
        let (k3x, k3v) = (
            dd + 0.5 * dt * k2v,
            accel(d + 0.5 * dt * k2x, dd + 0.5 * dt * k2v),
        );
        let (k4x, k4v) = (dd + dt * k3v, accel(d + dt * k3x, dd + dt * k3v));
        d += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        dd += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if d <= 0.0 {
            return -dd / v;
        }
    }
}

/// A sphere just above a rigid floor: (world, m* = m, R* = r, E* = E/(1 − ν²)).
fn over_floor(e: f64) -> (World, f64, f64, f64) {
    let mut w = world(e);
    let r = 0.1;
    w.add_particle(sphere(DVec3::new(0.0, 0.0, r + 1e-4), r, 0.5))
        .unwrap();
    w.add_wall(grid_floor(1.0, 40, material(0.5, 0.0))).unwrap();
    let m = w.particles().masses()[0];
    let h = hertz(e);
    (
        w,
        m,
        r,
        h.youngs_modulus_pa / (1.0 - h.poisson_ratio.powi(2)),
    )
}

/// Two equal spheres, the upper one falling: (world, m* = m/2, R* = r/2,
/// E* = E/(2(1 − ν²))).
fn two_spheres(e: f64) -> (World, f64, f64, f64) {
    let mut w = world(e);
    let r = 0.1;
    w.add_particle(sphere(DVec3::ZERO, r, 0.5)).unwrap();
    w.add_particle(sphere(DVec3::new(0.0, 0.0, 2.0 * r + 1e-4), r, 0.5))
        .unwrap();
    let m = w.particles().masses()[0];
    let h = hertz(e);
    (
        w,
        0.5 * m,
        0.5 * r,
        h.youngs_modulus_pa / (2.0 * (1.0 - h.poisson_ratio.powi(2))),
    )
}

#[test]
fn the_textbook_constant_is_the_exact_one_rounded() {
    // t·(R* E*² v / m*²)^{1/5} for any m*, R*, E*, v.
    let c = hertz_duration_s(2.0, 0.3, 5e6, 0.7) * (0.3 * 25e12 * 0.7 / 4.0f64).powf(0.2);
    assert!((c - 2.87).abs() < 5e-3, "{c}");
}

#[test]
fn an_undamped_hertz_impact_lasts_as_hertz_says_and_rebounds_at_full_speed() {
    for v0 in [0.2, 1.0] {
        let (w, m, r, e_star) = over_floor(1.0);
        let t_c = hertz_duration_s(m, r, e_star, v0);
        let (dur, v) = bounce(w, 0, t_c, v0);
        let vz = v.z;
        assert!(
            (dur - t_c).abs() <= 2.0 * t_c / 2000.0,
            "wall v={v0}: {dur} vs {t_c}"
        );
        assert!((vz - v0).abs() < 1e-6 * v0, "wall v={v0}: rebound {vz}");

        let (w, m_eff, r_eff, e_star) = two_spheres(1.0);
        let t_c = hertz_duration_s(m_eff, r_eff, e_star, v0);
        let (dur, _) = bounce(w, 1, t_c, v0);
        assert!(
            (dur - t_c).abs() <= 2.0 * t_c / 2000.0,
            "pair v={v0}: {dur} vs {t_c}"
        );
    }
}

#[test]
fn the_damped_restitution_matches_the_reference_and_not_the_impact_speed() {
    for e in [0.3, 0.5, 0.8] {
        let mut measured = Vec::new();
        for v0 in [0.2, 1.0] {
            let (w, m, r, e_star) = over_floor(e);
            let t_c = hertz_duration_s(m, r, e_star, v0);
            let vz = bounce(w, 0, t_c, v0).1.z;
            let reference = reference_restitution(m, r, e_star, e, v0);
            // The O(Δt) error of the dashpot evaluated at the half-step velocity.
            assert!(
                (vz / v0 - reference).abs() < 3e-3,
                "e={e} v={v0}: {} against the reference {reference}",
                vz / v0
            );
            measured.push(vz / v0);
        }
        assert!(
            (measured[0] - measured[1]).abs() < 3e-3,
            "e={e}: {measured:?} depends on the impact speed"
        );
    }
}

#[test]
fn bonds_and_bad_constants_are_refused_with_the_field() {
    let p = IntegrationParameters::default();
    for (h, field) in [
        (
            HertzMindlin {
                youngs_modulus_pa: -1.0,
                ..hertz(0.5)
            },
            "youngs_modulus_pa",
        ),
        (
            HertzMindlin {
                poisson_ratio: 0.5,
                ..hertz(0.5)
            },
            "poisson_ratio",
        ),
        (hertz(0.0), "restitution"),
        (hertz(f64::NAN), "restitution"),
    ] {
        let e = World::new(ContactModel::hertz_mindlin(h), p).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
    let mut m = ContactModel::hertz_mindlin(hertz(0.5));
    m.bond.tensile_pa = 1e5;
    let e = World::new(m, p).unwrap_err().to_string();
    assert!(e.contains("bond") && e.contains("linear law"), "{e}");
}

#[test]
fn a_step_above_the_rayleigh_time_is_refused() {
    let (mut w, m, r, _) = over_floor(0.5);
    let law = dem_core::HertzMindlinLaw::new(&hertz(0.5));
    let t_r = law.rayleigh_time_s(r, m);
    // T_R = π r √(ρ/G)/(0.1631ν + 0.8766) with ρ = 1000 kg/m³, G = E/(2(1 + ν)).
    let g: f64 = 1e7 / 2.5;
    let expect = std::f64::consts::PI * r * (1000.0 / g).sqrt() / (0.1631 * 0.25 + 0.8766);
    assert!((t_r - expect).abs() < 1e-9 * expect, "{t_r} vs {expect}");
    assert_eq!(w.critical_time_step(), t_r);
    assert!(w.set_time_step(1.01 * t_r).is_err());
    w.set_time_step(0.99 * t_r).unwrap();
}
