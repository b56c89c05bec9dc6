//! Contact cohesion (`params.rs`, `ContactCohesion`) on a locked sphere on an incline:
//! the wall pulls it by c_c·π r² and its sliding limit is μ·N + c_c·π r², N the net
//! normal force, so with N = m g cos θ (the elastic force then m g cos θ + c_c π r²)
//! the sphere stays when m g sin θ < μ m g cos θ + c_c π r² and otherwise slides at
//!
//! ```text
//! a = g (sin θ − μ cos θ) − c_c π r² / m
//! ```
//!
//! for either elastic law; the strength factor F divides c_c as it divides μ, and a
//! particle–particle cohesion does not act on a wall contact.

use crate::common::*;
use dem_core::{ContactCohesion, DVec3, Fixity, World};

const MU: f64 = 0.3;
const THETA_DEG: f64 = 40.0;
const R: f64 = 0.1;

/// The cohesive stress at which the cohesion supplies `share` of what friction
/// lacks to hold the sphere at θ, Pa.
fn cohesion_for(share: f64, m: f64) -> f64 {
    let (g, th) = (9.81, THETA_DEG.to_radians());
    share * m * g * (th.sin() - MU * th.cos()) / (std::f64::consts::PI * R * R)
}

/// A locked sphere started sliding at v₀ on the incline; returns the world, its index
/// and its mass.
fn sliding(law: Law, cohesion: ContactCohesion, v0: f64) -> (World, usize, f64) {
    let (g, th) = (9.81, THETA_DEG.to_radians());
    let mut model = law.model();
    model.cohesion = cohesion;
    let p = dem_core::IntegrationParameters {
        gravity_m_per_s2: DVec3::new(g * th.sin(), 0.0, -g * th.cos()),
        local_damping: 0.0,
        ..dem_core::IntegrationParameters::default()
    };
    let mut w = World::new(model, p).unwrap();
    w.add_wall(floor(20.0, material(MU, 0.0))).unwrap();
    let i = w
        .add_particle(sphere(DVec3::new(-15.0, 0.0, R), R, MU))
        .unwrap();
    let m = w.particles().masses()[i];
    let adhesion = if cohesion.to_walls {
        cohesion.stress_pa * std::f64::consts::PI * R * R
    } else {
        0.0
    };
    let overlap = law.wall_overlap_m(m * g * th.cos() + adhesion, R);
    w.set_position(i, DVec3::new(-15.0, 0.0, R - overlap))
        .unwrap();
    w.set_fixity(i, Fixity::NO_ROTATION).unwrap();
    w.set_velocity(i, DVec3::new(v0, 0.0, 0.0)).unwrap();
    w.set_time_step(2e-5).unwrap();
    (w, i, m)
}

/// Distance travelled in `t` s, m.
fn travel(w: &mut World, i: usize, t: f64) -> f64 {
    let x0 = w.particles().positions()[i].x;
    w.run((t / w.time_step()).round() as u64).unwrap();
    w.particles().positions()[i].x - x0
}

#[test]
fn cohesion_slows_a_sliding_sphere_by_c_pi_r2_over_m_with_either_law() {
    let (g, th) = (9.81, THETA_DEG.to_radians());
    for law in LAWS {
        // Cohesion supplying half the missing strength: the sphere still slides.
        let m = sliding(law, ContactCohesion::default(), 0.0).2;
        let c = cohesion_for(0.5, m);
        let coh = ContactCohesion {
            stress_pa: c,
            to_walls: true,
        };
        let v0 = 0.5;
        let (mut w, i, m) = sliding(law, coh, v0);
        let a = g * (th.sin() - MU * th.cos()) - c * std::f64::consts::PI * R * R / m;
        let d = travel(&mut w, i, 1.0);
        let s = v0 + 0.5 * a;
        assert!((d - s).abs() < 1e-3 * s, "{law:?}: {d} m vs {s} m");
    }
}

#[test]
fn cohesion_above_what_friction_lacks_stops_the_sphere_and_f_divides_it() {
    let (g, th) = (9.81, THETA_DEG.to_radians());
    let m = sliding(Law::Linear, ContactCohesion::default(), 0.0).2;
    // 1.5 times what friction lacks: started at v₀ it decelerates at
    // −a = c π r²/m − g(sin θ − μ cos θ) and stops after v₀²/(−2a).
    let c = cohesion_for(1.5, m);
    let coh = ContactCohesion {
        stress_pa: c,
        to_walls: true,
    };
    let v0 = 0.2;
    let decel = c * std::f64::consts::PI * R * R / m - g * (th.sin() - MU * th.cos());
    let stop = v0 * v0 / (2.0 * decel);
    let (mut w, i, _) = sliding(Law::Linear, coh, v0);
    let d = travel(&mut w, i, 1.0);
    let transient = 2.0 * v0 * (m / K).sqrt();
    assert!(
        (d - stop).abs() < transient,
        "slid {d} m, stops in {stop} m"
    );
    assert!(travel(&mut w, i, 0.5).abs() < 1e-5, "it kept moving");
    // With F = 2 both μ and c_c halve: it slides at g sin θ − (μ g cos θ + c π r²/m)/2.
    let (mut w, i, _) = sliding(Law::Linear, coh, v0);
    w.set_strength_factor(2.0).unwrap();
    let a = g * th.sin() - 0.5 * (MU * g * th.cos() + c * std::f64::consts::PI * R * R / m);
    let d = travel(&mut w, i, 1.0);
    let s = v0 + 0.5 * a;
    assert!((d - s).abs() < 1e-3 * s, "F = 2: {d} m vs {s} m");
}

#[test]
fn particle_cohesion_does_not_hold_on_a_wall_unless_asked_and_bad_values_are_named() {
    let (g, th) = (9.81, THETA_DEG.to_radians());
    let m = sliding(Law::Linear, ContactCohesion::default(), 0.0).2;
    let c = cohesion_for(1.5, m);
    let coh = ContactCohesion {
        stress_pa: c,
        to_walls: false,
    };
    let v0 = 0.5;
    let (mut w, i, _) = sliding(Law::Linear, coh, v0);
    let a = g * (th.sin() - MU * th.cos());
    let d = travel(&mut w, i, 1.0);
    assert!((d - (v0 + 0.5 * a)).abs() < 1e-3 * d, "{d}");
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        let e = w
            .set_contact_cohesion(ContactCohesion {
                stress_pa: bad,
                to_walls: true,
            })
            .unwrap_err();
        assert!(e.to_string().contains("cohesion.stress_pa"), "{e}");
    }
}

#[test]
fn a_sphere_hangs_from_the_wall_while_its_weight_is_below_c_pi_r2_and_falls_away_above() {
    // Gravity away from the floor: the adhesion c_c π r² is all that holds the sphere.
    for law in LAWS {
        for (share, holds) in [(1.25, true), (0.8, false)] {
            let p = dem_core::IntegrationParameters {
                gravity_m_per_s2: DVec3::new(0.0, 0.0, 9.81),
                local_damping: 0.0,
                ..dem_core::IntegrationParameters::default()
            };
            let mut model = law.model();
            let mut w = World::new(model, p).unwrap();
            w.add_wall(floor(2.0, material(MU, 0.0))).unwrap();
            let i = w
                .add_particle(sphere(DVec3::new(0.0, 0.0, R), R, MU))
                .unwrap();
            let m = w.particles().masses()[i];
            model.cohesion = ContactCohesion {
                stress_pa: share * m * 9.81 / (std::f64::consts::PI * R * R),
                to_walls: true,
            };
            w.set_contact_cohesion(model.cohesion).unwrap();
            // Start where the elastic force balances the pull less the weight (0 when
            // the weight is the larger).
            let adhesion = model.cohesion.stress_pa * std::f64::consts::PI * R * R;
            let overlap = law.wall_overlap_m((adhesion - m * 9.81).max(0.0), R);
            w.set_position(i, DVec3::new(0.0, 0.0, R - overlap))
                .unwrap();
            w.set_time_step(2e-5).unwrap();
            w.run(25_000).unwrap();
            let z = w.particles().positions()[i].z - R;
            if holds {
                assert!(
                    z.abs() < 1e-3,
                    "{law:?}: held at share {share}, moved {z} m"
                );
            } else {
                // Free of the wall at once, it flies 0.5 g t² in 0.5 s.
                let s = 0.5 * 9.81 * 0.25;
                assert!((z - s).abs() < 0.01 * s, "{law:?}: {z} m vs {s} m");
            }
        }
    }
}
