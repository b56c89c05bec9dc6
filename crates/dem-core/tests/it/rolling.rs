//! Rolling resistance (PFC `rrlinear`): a moment μ_r R̄ F_n at most against rolling.
//! Rigid-body results for a solid sphere that rolls without slipping: on a floor it
//! decelerates at (5/7)·μ_r·g; on an incline it stays when tan θ ≤ μ_r and otherwise
//! accelerates at (5/7)·g·(sin θ − μ_r cos θ).

use crate::common::*;
use dem_core::{ContactModel, DVec3, IntegrationParameters, World};

fn world(mu_r: f64, theta_deg: f64) -> (World, usize) {
    world_with(Law::Linear, mu_r, theta_deg)
}

fn world_with(law: Law, mu_r: f64, theta_deg: f64) -> (World, usize) {
    let g = 9.81;
    let th = theta_deg.to_radians();
    let mut m = law.model();
    m.rolling_resistance = mu_r;
    let p = IntegrationParameters {
        gravity_m_per_s2: DVec3::new(g * th.sin(), 0.0, -g * th.cos()),
        local_damping: 0.0,
        ..IntegrationParameters::default()
    };
    let mut w = World::new(m, p).unwrap();
    w.add_wall(floor(20.0, material(0.9, 0.0))).unwrap();
    let r = 0.1;
    let i = w
        .add_particle(sphere(DVec3::new(-15.0, 0.0, r), r, 0.9))
        .unwrap();
    let mass = w.particles().masses()[i];
    let overlap = law.wall_overlap_m(mass * g * th.cos(), r);
    w.set_position(i, DVec3::new(-15.0, 0.0, r - overlap))
        .unwrap();
    w.set_time_step(2e-5).unwrap();
    (w, i)
}

fn roll_at(w: &mut World, i: usize, v0: f64) {
    w.set_velocity(i, DVec3::new(v0, 0.0, 0.0)).unwrap();
    w.set_angular_velocity(i, DVec3::new(0.0, v0 / 0.1, 0.0))
        .unwrap();
}

#[test]
fn rolling_on_a_floor_decelerates_at_five_sevenths_mu_r_g() {
    let mu_r = 0.05;
    // The rolling stiffness is k_t R̄² under either law; the limit does not depend on it.
    for law in LAWS {
        let (mut w, i) = world_with(law, mu_r, 0.0);
        roll_at(&mut w, i, 1.0);
        w.run(50_000).unwrap(); // 1 s
        let v = w.particles().velocities()[i].x;
        let expect = 1.0 - 5.0 / 7.0 * mu_r * 9.81;
        // The rolling spring reaches its limit within ~1e-6 s; what is left is O(Δt).
        assert!((v - expect).abs() < 1e-3, "{law:?}: {v} vs {expect}");
        // Still rolling without slip.
        let slip = v - w.particles().angular_velocities()[i].y * 0.1;
        assert!(slip.abs() < 1e-3, "{law:?}: slip {slip}");
    }
}

#[test]
fn on_an_incline_rolling_resistance_holds_below_mu_r_and_resists_above() {
    let mu_r = 0.3;
    // tan 10° = 0.18 < μ_r: after the start-up transient the sphere stays.
    let (mut w, i) = world(mu_r, 10.0);
    w.run(25_000).unwrap();
    let x1 = w.particles().positions()[i].x;
    w.run(25_000).unwrap();
    let x2 = w.particles().positions()[i].x;
    assert!(
        (x2 - x1).abs() < 1e-4,
        "kept rolling: {} m in 0.5 s",
        x2 - x1
    );
    // tan 25° = 0.47 > μ_r: rolls on, started at v₀ so the moment is at its limit.
    let (mut w, i) = world(mu_r, 25.0);
    let v0 = 0.5;
    roll_at(&mut w, i, v0);
    let x0 = w.particles().positions()[i].x;
    w.run(50_000).unwrap();
    let d = w.particles().positions()[i].x - x0;
    let th = 25f64.to_radians();
    let a = 5.0 / 7.0 * 9.81 * (th.sin() - mu_r * th.cos());
    let s = v0 + 0.5 * a;
    assert!((d - s).abs() < 2e-3 * s, "{d} vs {s}");
}

#[test]
fn negative_rolling_resistance_is_refused() {
    let mut m = ContactModel::linear(K, K);
    m.rolling_resistance = -0.1;
    let e = World::new(m, IntegrationParameters::default()).unwrap_err();
    assert!(e.to_string().contains("rolling_resistance"), "{e}");
}
