//! Normal impact: duration π√(m_eff/k), elastic rebound without damping, and the
//! restitution coefficient e = exp(−ζπ/√(1−ζ²)) of the linear spring–dashpot.
//!
//! The leapfrog step resolves the contact in steps of Δt = T/2000; the measured
//! duration is an integer number of steps, so it is compared within 2Δt (plus the
//! O(Δt²) error of the scheme, far smaller).

use crate::common::*;
use dem_core::{DVec3, World};
use std::f64::consts::PI;

/// Runs a sphere into whatever the world holds at speed v0 along −z and returns
/// (contact duration, speed after, component of velocity after along +z), in steps of
/// T/2000 with T = π√(m_eff/k) the linear contact's duration.
fn bounce_linear(w: World, idx: usize, m_eff: f64, v0: f64) -> (f64, f64, f64) {
    let (dur, v) = bounce(w, idx, PI * (m_eff / K).sqrt(), v0);
    (dur, v.length(), v.z)
}

fn sphere_over_wall(zeta: f64, mesh: bool) -> (World, f64) {
    let mut w = dynamic_world(zeta);
    let r = 0.1;
    // Over a vertex of the grid mesh (the worst case for double counting).
    let x = DVec3::new(0.0, 0.0, r + 1e-4);
    let i = w.add_particle(sphere(x, r, 0.5)).unwrap();
    let wall = if mesh {
        grid_floor(1.0, 40, material(0.5, zeta))
    } else {
        floor(1.0, material(0.5, zeta))
    };
    w.add_wall(wall).unwrap();
    let m = w.particles().masses()[i];
    (w, m)
}

#[test]
fn elastic_impact_on_a_plane_lasts_pi_sqrt_m_over_k_and_rebounds_at_full_speed() {
    for mesh in [false, true] {
        let (w, m) = sphere_over_wall(0.0, mesh);
        let (dur, speed, vz) = bounce_linear(w, 0, m, 0.5);
        let t_c = PI * (m / K).sqrt();
        assert!(
            (dur - t_c).abs() <= 2.0 * t_c / 2000.0,
            "mesh={mesh}: {dur} vs {t_c}"
        );
        assert!((speed - 0.5).abs() < 1e-6, "mesh={mesh}: rebound {speed}");
        assert!(vz > 0.0);
    }
}

#[test]
fn damped_impact_on_a_wall_has_the_linear_dashpot_restitution() {
    for zeta in [0.05, 0.2, 0.5] {
        for mesh in [false, true] {
            let (w, m) = sphere_over_wall(zeta, mesh);
            let (_, _, vz) = bounce_linear(w, 0, m, 0.5);
            let e = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
            // The O(Δt) error of evaluating the dashpot with the half-step velocity.
            assert!(
                (vz / 0.5 - e).abs() < 2e-3,
                "ζ={zeta} mesh={mesh}: e={} expected {e}",
                vz / 0.5
            );
        }
    }
}

#[test]
fn binary_sphere_impact_uses_the_reduced_mass() {
    for zeta in [0.0, 0.3] {
        let mut w = dynamic_world(zeta);
        let r = 0.1;
        w.add_particle(sphere(DVec3::ZERO, r, 0.5)).unwrap();
        w.add_particle(sphere(DVec3::new(0.0, 0.0, 2.0 * r + 1e-4), r, 0.5))
            .unwrap();
        let m = w.particles().masses()[0];
        let m_eff = 0.5 * m;
        // Sphere 1 falls on sphere 0 at 1 m/s; in the centre-of-mass frame each has 0.5.
        let t_c = PI * (m_eff / K).sqrt();
        let (dur, _, _) = bounce_linear(w, 1, m_eff, 1.0);
        if zeta == 0.0 {
            assert!((dur - t_c).abs() <= 2.0 * t_c / 2000.0, "{dur} vs {t_c}");
        } else {
            // Damped and not clipped: the overlap δ(t) = v/ω_d e^(−ζω_n t) sin(ω_d t)
            // returns to zero at t = π/ω_d.
            let wn = (K / m_eff).sqrt();
            let t = PI / (wn * (1.0 - zeta * zeta).sqrt());
            assert!((dur - t).abs() <= 2.0 * t_c / 2000.0, "{dur} vs {t}");
        }
    }
}
