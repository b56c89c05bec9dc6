//! A sphere thrown sliding (no spin) on a floor: friction μmg decelerates it and spins
//! it up until the contact point stops slipping, at t = 2v₀/(7μg), after which it
//! rolls at 5v₀/7 (rigid-body result for a solid sphere, I = 2/5 mr²).
//!
//! The contact spring k_s makes the stick transition take a few periods of the shear
//! spring (2π√(m/k_s) ≈ 0.02 s here, against t_roll ≈ 0.29 s), hence the tolerances:
//! 3 % on the time, 0.5 % on the final speed. The result does not depend on the
//! contact law: both laws are run.

use crate::common::*;
use dem_core::{DVec3, World};

#[test]
fn sliding_sphere_starts_rolling_at_2v0_over_7_mu_g_with_5v0_over_7() {
    for law in LAWS {
        slide_then_roll(law);
    }
}

fn slide_then_roll(law: Law) {
    let (mu, v0, g, r) = (0.3, 2.0, 9.81, 0.1);
    let mut w = world_of_law(law, DVec3::new(0.0, 0.0, -g));
    w.add_wall(floor(5.0, material(mu, 0.0))).unwrap();
    // Start at the static overlap so the normal spring does not ring.
    let i = w
        .add_particle(sphere(DVec3::new(-3.0, 0.0, r), r, mu))
        .unwrap();
    let m = w.particles().masses()[i];
    w.set_position(i, DVec3::new(-3.0, 0.0, r - law.wall_overlap_m(m * g, r)))
        .unwrap();
    w.set_velocity(i, DVec3::new(v0, 0.0, 0.0)).unwrap();
    w.set_time_step(2e-5).unwrap();
    let t_roll = 2.0 * v0 / (7.0 * mu * g);
    let mut t_stick = None;
    while w.time_s() < 2.0 * t_roll {
        w.step().unwrap();
        let p = w.particles();
        let slip = p.velocities()[i].x - p.angular_velocities()[i].y * r;
        if t_stick.is_none() && slip < 1e-3 * v0 {
            t_stick = Some(w.time_s());
        }
    }
    let t_stick = t_stick.expect("never stopped slipping");
    assert!(
        (t_stick - t_roll).abs() < 0.03 * t_roll,
        "{law:?}: {t_stick} vs {t_roll}"
    );
    let v = w.particles().velocities()[i].x;
    assert!(
        (v - 5.0 * v0 / 7.0).abs() < 0.005 * v0,
        "{law:?}: {v} vs {}",
        5.0 * v0 / 7.0
    );
    assert_eq!(w.wall_contact_count(), 1);
    let _: &World = &w;
}
