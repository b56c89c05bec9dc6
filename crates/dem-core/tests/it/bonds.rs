//! Contact bonds and the strength factor against their analytic limits.
//!
//! A bond of strengths σ_t, τ_b (Pa) on two spheres of radius r breaks at the force
//! σ_t·πr² in tension and τ_b·πr² in shear. The loads are ramped slowly (100 N/s
//! against an oscillation period π√(m/k) ≈ 6 ms, so the spring lags the load by
//! about 0.6 N) with local damping, and the force at which the bond goes is compared
//! with the strength to 1 %.

use crate::common::*;
use dem_core::{BondStrength, ContactModel, DVec3, Fixity, IntegrationParameters, World};

const R: f64 = 0.1;
const STRENGTH_N: f64 = 100.0;

fn bonded_world(bond: BondStrength, gravity: DVec3, local_damping: f64) -> World {
    let mut m = ContactModel::linear(K, K);
    m.bond = bond;
    let p = IntegrationParameters {
        gravity_m_per_s2: gravity,
        local_damping,
        ..IntegrationParameters::default()
    };
    let mut w = World::new(m, p).unwrap();
    w.set_time_step(2e-5).unwrap();
    w
}

/// Mass of the test sphere (radius R, density 1000 kg/m³ as `sphere` gives), kg.
fn sphere_mass() -> f64 {
    1000.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

fn stress_for(force_n: f64) -> f64 {
    force_n / (std::f64::consts::PI * R * R)
}

/// Two touching spheres, the first fixed, bonded; rotation of the second locked.
fn bonded_pair(bond: BondStrength) -> World {
    let mut w = bonded_world(bond, DVec3::ZERO, 0.7);
    let a = w.add_particle(sphere(DVec3::ZERO, R, 0.0)).unwrap();
    let b = w
        .add_particle(sphere(DVec3::new(2.0 * R - 1e-6, 0.0, 0.0), R, 0.0))
        .unwrap();
    w.set_fixity(a, Fixity::FIXED).unwrap();
    w.set_fixity(b, Fixity::NO_ROTATION).unwrap();
    w.set_bonding(true).unwrap();
    w.step().unwrap();
    w.set_bonding(false).unwrap();
    assert_eq!(w.bond_count(), 1);
    w
}

/// Ramps the external force on particle 1 along `dir` at 100 N/s until the bond
/// breaks; returns the force then, N.
fn breaking_force(w: &mut World, dir: DVec3) -> f64 {
    let dt = w.time_step();
    for k in 1..200_000u64 {
        let f = 100.0 * k as f64 * dt;
        w.external_forces_mut()[1] = f * dir;
        w.step().unwrap();
        if w.bond_count() == 0 {
            return f;
        }
    }
    panic!("the bond never broke");
}

#[test]
fn a_bond_breaks_in_tension_at_sigma_t_pi_r2() {
    let mut w = bonded_pair(BondStrength {
        tensile_pa: stress_for(STRENGTH_N),
        shear_pa: stress_for(10.0 * STRENGTH_N),
        to_walls: false,
    });
    let f = breaking_force(&mut w, DVec3::X);
    assert!(
        (f - STRENGTH_N).abs() < 0.01 * STRENGTH_N,
        "broke at {f} N, strength {STRENGTH_N} N"
    );
    // Once broken, the pair parts under the load.
    w.run(2000).unwrap();
    assert!(w.particles().positions()[1].x > 2.0 * R + 1e-3);
    assert_eq!(w.contact_count(), 0);
}

#[test]
fn a_bonded_pair_holds_a_tensile_load_below_its_strength_at_the_spring_gap() {
    let mut w = bonded_pair(BondStrength {
        tensile_pa: stress_for(STRENGTH_N),
        shear_pa: stress_for(STRENGTH_N),
        to_walls: false,
    });
    // Ramp to 90 % of the strength, then hold it.
    let dt = w.time_step();
    let load = 0.9 * STRENGTH_N;
    let ramp = (load / (100.0 * dt)) as u64;
    for k in 1..=ramp {
        w.external_forces_mut()[1] = DVec3::X * (100.0 * k as f64 * dt).min(load);
        w.step().unwrap();
    }
    w.external_forces_mut()[1] = DVec3::X * load;
    w.run(20_000).unwrap();
    assert_eq!(w.bond_count(), 1);
    let gap = w.particles().positions()[1].x - 2.0 * R;
    assert!(
        (gap - load / K).abs() < 1e-3 * load / K,
        "gap {gap} m, spring gap {} m",
        load / K
    );
    let c = w.contacts().next().expect("the bonded pair is a contact");
    assert!(c.bonded && c.overlap_m < 0.0);
}

#[test]
fn a_bond_breaks_in_shear_at_tau_b_pi_r2_without_friction() {
    // μ = 0: without the bond the sphere would slide at any lateral load.
    let mut w = bonded_pair(BondStrength {
        tensile_pa: stress_for(10.0 * STRENGTH_N),
        shear_pa: stress_for(STRENGTH_N),
        to_walls: false,
    });
    let f = breaking_force(&mut w, DVec3::Y);
    assert!(
        (f - STRENGTH_N).abs() < 0.01 * STRENGTH_N,
        "broke at {f} N, strength {STRENGTH_N} N"
    );
}

/// A sphere with rotation locked, bonded to a floor, gravity tilted by θ (ramped
/// over `ramp_s` with local damping α, or applied at once); returns the distance it
/// has travelled down the slope 0.5 s after the ramp, whether its bond holds, and the sliding
/// acceleration g(sin θ − μ cos θ).
fn on_bonded_incline(
    theta_deg: f64,
    mu: f64,
    bond_over_load: f64,
    ramp_s: f64,
    alpha: f64,
) -> (f64, bool, f64) {
    let g = 9.81;
    let th = theta_deg.to_radians();
    let gravity = |s: f64| DVec3::new(s * g * th.sin(), 0.0, -g * th.cos());
    let m = sphere_mass();
    let load = m * g * th.sin();
    let bond = BondStrength {
        tensile_pa: 0.0,
        shear_pa: stress_for(bond_over_load * load),
        to_walls: true,
    };
    let mut w = bonded_world(bond, gravity(0.0), alpha);
    w.add_wall(floor(20.0, material(mu, 0.0))).unwrap();
    let i = w
        .add_particle(sphere(
            DVec3::new(0.0, 0.0, R - m * g * th.cos() / K),
            R,
            mu,
        ))
        .unwrap();
    w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
    w.set_bonding(true).unwrap();
    w.step().unwrap();
    w.set_bonding(false).unwrap();
    assert_eq!(w.wall_bond_count(), 1);
    let n_ramp = (ramp_s / w.time_step()) as u64;
    for k in 0..n_ramp {
        w.set_gravity(gravity(k as f64 / n_ramp as f64)).unwrap();
        w.step().unwrap();
    }
    w.set_gravity(gravity(1.0)).unwrap();
    w.run(25_000).unwrap();
    let a = g * (th.sin() - mu * th.cos());
    let x = w.particles().positions()[i].x; // it started at x = 0
    (x, w.wall_bond_count() == 1, a)
}

#[test]
fn a_wall_bond_holds_a_sphere_on_a_slope_steeper_than_friction_up_to_its_strength() {
    let mu = 0.5; // tan 60° = 1.73 > μ: friction alone cannot hold
    let m = sphere_mass();
    let load = m * 9.81 * 60f64.to_radians().sin();
    // Loaded slowly to 95 % of the bond's strength: it holds, at the shear spring's
    // stretch load/k_s.
    let (x, intact, _) = on_bonded_incline(60.0, mu, 1.0 / 0.95, 0.2, 0.7);
    assert!(intact, "the bond broke below its strength");
    assert!(
        (x - load / K).abs() < 0.02 * load / K,
        "moved {x} m, spring stretch {} m",
        load / K
    );
    // Weaker than the load: the bond breaks at once and the sphere slides with
    // g(sin θ − μ cos θ) (no damping; the travel in 0.5 s).
    let (x, intact, a) = on_bonded_incline(60.0, mu, 0.8, 0.0, 0.0);
    assert!(!intact);
    let s = 0.5 * a * 0.25;
    assert!((x - s).abs() < 5e-3 * s, "slid {x} m, expected {s} m");
}

#[test]
fn the_strength_factor_divides_friction_sliding_at_mu_over_tan_theta() {
    // tan 20° = 0.364, μ = 0.5: the critical factor is μ/tan θ = 1.374. A sphere with
    // rotation locked is started sliding down at v₀ = 0.2 m/s (fast enough that the
    // shear spring reaches its limit in ~1e-4 s, so the spring's start-up transient,
    // of size v₀√(m/k_s) ≈ 4e-4 m, is all the error); it stops after v₀²/(2a) when
    // μ/F > tan θ and accelerates at g(sin θ − (μ/F) cos θ) when μ/F < tan θ.
    let theta = 20f64.to_radians();
    let f_crit = 0.5 / theta.tan();
    let (g, v0, t) = (9.81, 0.2, 2.5);
    let travel = |factor: f64| {
        let gravity = DVec3::new(g * theta.sin(), 0.0, -g * theta.cos());
        let mut w = bonded_world(BondStrength::default(), gravity, 0.0);
        w.add_wall(floor(20.0, material(0.5, 0.0))).unwrap();
        let m = sphere_mass();
        let i = w
            .add_particle(sphere(
                DVec3::new(-10.0, 5.0, R - m * g * theta.cos() / K),
                R,
                0.5,
            ))
            .unwrap();
        w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
        w.set_velocity(i, DVec3::new(v0, 0.0, 0.0)).unwrap();
        w.set_strength_factor(factor).unwrap();
        w.run((t / w.time_step()) as u64).unwrap();
        w.particles().positions()[i].x + 10.0
    };
    let transient = 2.0 * v0 * (sphere_mass() / K).sqrt();
    for f in [1.0, 0.97 * f_crit] {
        let decel = g * (0.5 / f * theta.cos() - theta.sin());
        let stop = v0 * v0 / (2.0 * decel);
        assert!(v0 / decel < t);
        let x = travel(f);
        assert!(
            (x - stop).abs() < transient,
            "F = {f}: slid {x} m, stops in {stop} m"
        );
    }
    let f = 1.03 * f_crit;
    let a = g * (theta.sin() - 0.5 / f * theta.cos());
    let s = v0 * t + 0.5 * a * t * t;
    let x = travel(f);
    assert!(
        (x - s).abs() < transient,
        "F = {f}: slid {x} m, expected {s}"
    );
}

#[test]
fn bonds_survive_neighbour_rebuilds_and_new_contacts_do_not_bond_when_off() {
    let bond = BondStrength {
        tensile_pa: stress_for(STRENGTH_N),
        shear_pa: stress_for(STRENGTH_N),
        to_walls: false,
    };
    let mut w = bonded_world(bond, DVec3::ZERO, 0.0);
    for k in 0..2 {
        w.add_particle(sphere(
            DVec3::new(k as f64 * (2.0 * R - 1e-6), 0.0, 0.0),
            R,
            0.3,
        ))
        .unwrap();
    }
    w.set_bonding(true).unwrap();
    w.step().unwrap();
    w.set_bonding(false).unwrap();
    // A third sphere that comes to touch the pair later is not bonded.
    w.add_particle(sphere(DVec3::new(4.0 * R - 2e-6, 0.0, 0.0), R, 0.3))
        .unwrap();
    for i in 0..3 {
        w.set_velocity(i, DVec3::new(0.0, 3.0, 0.0)).unwrap();
    }
    // 3 m/s for 0.4 s: 1.2 m, many skins, so the lists are rebuilt many times.
    w.run(20_000).unwrap();
    assert!(w.counters().rebuilds > 10);
    assert_eq!(w.bond_count(), 1);
    // The third sphere was released touching the pair by 1 µm, unbonded: the
    // overlap's spring pushes it off, while the bond holds the pair together.
    let x = w.particles().positions();
    assert!(x[2].x - x[1].x > 2.0 * R);
    assert!((x[1].x - x[0].x - 2.0 * R).abs() < 2e-6);
}

#[test]
fn bonding_needs_a_strength_and_strengths_must_be_finite_and_non_negative() {
    let mut w = bonded_world(BondStrength::default(), DVec3::ZERO, 0.7);
    let e = w.set_bonding(true).unwrap_err().to_string();
    assert!(e.contains("bond"), "{e}");
    let mut m = ContactModel::linear(K, K);
    m.bond.shear_pa = -1.0;
    let e = World::new(m, IntegrationParameters::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bond.shear_pa"), "{e}");
    let e = w.set_strength_factor(0.0).unwrap_err().to_string();
    assert!(e.contains("strength_factor"), "{e}");
}

#[test]
fn a_bonded_cantilever_breaks_in_bending_at_sigma_t_pi_r3_over_4() {
    // Sphere b bonded to the side of a fixed sphere a, free to rotate, under gravity
    // ramped slowly: the bond carries the shear m·g and the moment m·g·r (the
    // weight at b's centre against the contact force at b's surface), and goes when
    // m·g·r = σ_t π r³/4. Shear and tensile strengths are set out of the way (the
    // tensile strength sets the bending strength, so shear is the one raised).
    let m_max = 10.0; // N·m
    let sigma = 4.0 * m_max / (std::f64::consts::PI * R.powi(3));
    let bond = BondStrength {
        tensile_pa: sigma,
        shear_pa: 100.0 * sigma,
        to_walls: false,
    };
    let mut w = bonded_world(bond, DVec3::ZERO, 0.7);
    let a = w.add_particle(sphere(DVec3::ZERO, R, 0.5)).unwrap();
    w.add_particle(sphere(DVec3::new(2.0 * R - 1e-7, 0.0, 0.0), R, 0.5))
        .unwrap();
    w.set_fixity(a, Fixity::FIXED).unwrap();
    w.set_bonding(true).unwrap();
    w.step().unwrap();
    w.set_bonding(false).unwrap();
    let mass = w.particles().masses()[1];
    let dt = w.time_step();
    let rate = 20.0; // m/s² per s
    for k in 1..400_000u64 {
        let g = rate * k as f64 * dt;
        w.set_gravity(DVec3::new(0.0, 0.0, -g)).unwrap();
        w.step().unwrap();
        if w.bond_count() == 0 {
            let moment = mass * g * R;
            assert!(
                (moment - m_max).abs() < 0.01 * m_max,
                "broke at m·g·r = {moment} N·m, strength {m_max} N·m"
            );
            return;
        }
    }
    panic!("the bond never broke");
}

#[test]
fn a_bond_takes_a_strength_set_after_it_was_made() {
    let weak = BondStrength {
        tensile_pa: stress_for(0.5 * STRENGTH_N),
        shear_pa: stress_for(10.0 * STRENGTH_N),
        to_walls: false,
    };
    let mut w = bonded_pair(weak);
    w.set_bond_strength(BondStrength {
        tensile_pa: stress_for(STRENGTH_N),
        ..weak
    })
    .unwrap();
    let f = breaking_force(&mut w, DVec3::X);
    assert!(
        (f - STRENGTH_N).abs() < 0.01 * STRENGTH_N,
        "broke at {f} N, strength {STRENGTH_N} N after the change"
    );
    let bad = w.set_bond_strength(BondStrength {
        tensile_pa: -1.0,
        ..weak
    });
    assert!(
        format!("{}", bad.unwrap_err()).contains("bond.tensile_pa"),
        "a negative strength names its field"
    );
}
