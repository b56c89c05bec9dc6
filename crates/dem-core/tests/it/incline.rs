//! A sphere on an incline of angle θ (gravity tilted, the floor flat, which is the
//! same thing): with rotation locked it slides iff tan θ > μ, accelerating at
//! g(sin θ − μ cos θ); free to roll (μ large enough to stick: μ > (2/7) tan θ) it
//! accelerates at (5/7)·g·sin θ.

use crate::common::*;
use dem_core::{DVec3, Fixity, World};

fn on_incline(theta_deg: f64, mu: f64, lock_rotation: bool, v0: f64) -> (World, usize) {
    on_incline_with(Law::Linear, theta_deg, mu, lock_rotation, v0)
}

fn on_incline_with(
    law: Law,
    theta_deg: f64,
    mu: f64,
    lock_rotation: bool,
    v0: f64,
) -> (World, usize) {
    let g = 9.81;
    let th = theta_deg.to_radians();
    let mut w = world_of_law(law, DVec3::new(g * th.sin(), 0.0, -g * th.cos()));
    w.add_wall(floor(20.0, material(mu, 0.0))).unwrap();
    let r = 0.1;
    let i = w
        .add_particle(sphere(DVec3::new(-15.0, 0.0, r), r, mu))
        .unwrap();
    let m = w.particles().masses()[i];
    let overlap = law.wall_overlap_m(m * g * th.cos(), r);
    w.set_position(i, DVec3::new(-15.0, 0.0, r - overlap))
        .unwrap();
    if lock_rotation {
        w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
    }
    w.set_velocity(i, DVec3::new(v0, 0.0, 0.0)).unwrap();
    w.set_time_step(2e-5).unwrap();
    (w, i)
}

/// Runs 1 s and returns the distance travelled along the slope, m.
fn travel(w: &mut World, i: usize) -> f64 {
    let x0 = w.particles().positions()[i].x;
    w.run(50_000).unwrap();
    w.particles().positions()[i].x - x0
}

#[test]
fn locked_sphere_slides_when_tan_theta_exceeds_mu_and_stays_otherwise() {
    let mu = 0.5; // tan θ = μ at 26.57°
    let g = 9.81;
    // Started sliding at v₀ so that the shear spring is already at its Coulomb limit
    // after v₀Δt-scale stretch (μmg cosθ/k_s ≈ 2e-5 m, reached in 4e-5 s): a sphere
    // started at rest would first be flung by the spring, a spring-model artefact.
    let v0 = 0.5;
    for theta in [30.0f64, 40.0] {
        let (mut w, i) = on_incline(theta, mu, true, v0);
        let th = theta.to_radians();
        let a = g * (th.sin() - mu * th.cos());
        let d = travel(&mut w, i);
        let s = v0 + 0.5 * a; // at t = 1 s
                              // The spring's build-up changes the speed by ≲ μg cosθ · 4e-5 s ≈ 2e-4 m/s.
        assert!((d - s).abs() < 5e-4, "θ={theta}: {d} vs {s}");
    }
    for theta in [15.0f64, 25.0] {
        let (mut w, i) = on_incline(theta, mu, true, 0.0);
        let th = theta.to_radians();
        let m = w.particles().masses()[i];
        let (f_g, f_mu) = (m * g * th.sin(), mu * m * g * th.cos());
        let d1 = travel(&mut w, i);
        let d2 = travel(&mut w, i);
        // Started at rest on an undamped shear spring, the sphere overshoots: where
        // 2F_g > μN it slips once, by the analytic transient below, then sticks and
        // only rings about F_g/k_s with amplitude below μN/k_s.
        let x1 = (f_mu / K).min(2.0 * f_g / K);
        let energy = f_g * x1 - 0.5 * K * x1 * x1;
        let slip = if 2.0 * f_g > f_mu {
            energy / (f_mu - f_g)
        } else {
            0.0
        };
        let bound = x1 + slip + 2.0 * f_mu / K;
        assert!(
            d1.abs() < bound,
            "θ={theta}: moved {d1} m in the first second (bound {bound})"
        );
        assert!(
            d2.abs() < 2.0 * f_mu / K,
            "θ={theta}: kept moving: {d2} m in the next second"
        );
    }
}

#[test]
fn free_sphere_rolls_down_at_five_sevenths_g_sin_theta() {
    for law in LAWS {
        for theta in [10.0f64, 20.0] {
            let (mut w, i) = on_incline_with(law, theta, 0.8, false, 0.0);
            let a = 5.0 / 7.0 * 9.81 * theta.to_radians().sin();
            let d = travel(&mut w, i);
            assert!(
                (d - 0.5 * a).abs() < 2e-3 * 0.5 * a,
                "{law:?} θ={theta}: {d} vs {}",
                0.5 * a
            );
        }
    }
}

#[test]
fn a_locked_hertz_sphere_slides_at_g_sin_minus_mu_cos() {
    // Coulomb sliding does not depend on the law either (started at v₀ so the
    // tangential spring is at its limit within a few steps).
    let (mu, v0, g) = (0.5, 0.5, 9.81);
    for theta in [30.0f64, 40.0] {
        let (mut w, i) = on_incline_with(Law::HertzMindlin, theta, mu, true, v0);
        let th = theta.to_radians();
        let s = v0 + 0.5 * g * (th.sin() - mu * th.cos());
        let d = travel(&mut w, i);
        assert!((d - s).abs() < 5e-4, "θ={theta}: {d} vs {s}");
    }
}
