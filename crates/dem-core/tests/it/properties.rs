//! Properties on random configurations: contact detection equals the O(N²) brute
//! force; contact forces conserve linear and angular momentum; results do not depend
//! on where the scene sits in space.

use crate::common::*;
use dem_core::{DVec3, World};
use proptest::prelude::*;

fn cloud() -> impl Strategy<Value = Vec<(DVec3, f64, DVec3)>> {
    prop::collection::vec(
        (
            (0.0..2.0f64, 0.0..2.0f64, 0.0..2.0f64),
            0.05..0.25f64,
            (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        )
            .prop_map(|((x, y, z), r, (u, v, w))| (DVec3::new(x, y, z), r, DVec3::new(u, v, w))),
        2..80,
    )
    // Radii are capped at 0.55 × the distance to the nearest centre, so no pair
    // overlaps by more than about a fifth of its smaller radius: deeper overlaps are no
    // packing, and their repulsion flings the spheres apart faster than an explicit
    // step at the recommended Δt can follow, which dem-core rightly reports as a
    // runaway (time_step.rs tests that) instead of conserving anything.
    .prop_map(|mut c| {
        let caps: Vec<f64> = (0..c.len())
            .map(|k| {
                (0..c.len())
                    .filter(|&m| m != k)
                    .map(|m| 0.55 * (c[k].0 - c[m].0).length())
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        for (p, cap) in c.iter_mut().zip(caps) {
            p.1 = p.1.min(cap).max(1e-3);
        }
        c
    })
}

fn world_of(c: &[(DVec3, f64, DVec3)], shift: DVec3) -> World {
    // Viscous damping and rolling resistance on, so that every moment term is exercised.
    let mut m = dem_core::ContactModel::linear_damped(K, K, 0.1);
    m.rolling_resistance = 0.1;
    let p = dem_core::IntegrationParameters {
        gravity_m_per_s2: DVec3::ZERO,
        local_damping: 0.0,
        ..dem_core::IntegrationParameters::default()
    };
    let mut w = World::new(m, p).unwrap();
    for &(x, r, v) in c {
        let i = w.add_particle(sphere(x + shift, r, 0.4)).unwrap();
        w.set_velocity(i, v).unwrap();
    }
    let dt = w.recommended_time_step();
    w.set_time_step(dt).unwrap();
    w
}

fn brute_force_pairs(w: &World) -> Vec<(usize, usize)> {
    let p = w.particles();
    let mut out = Vec::new();
    for i in 0..w.len() {
        for j in i + 1..w.len() {
            let d = (p.positions()[j] - p.positions()[i]).length();
            if d < p.radii()[i] + p.radii()[j] {
                out.push((i, j));
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn contact_detection_equals_brute_force(c in cloud(), steps in 1usize..400) {
        let mut w = world_of(&c, DVec3::ZERO);
        w.run(steps as u64).unwrap();
        let found: Vec<(usize, usize)> = w.contacts().map(|k| (k.i, k.j)).collect();
        prop_assert_eq!(found, brute_force_pairs(&w));
    }

    #[test]
    fn contact_forces_conserve_momentum(c in cloud()) {
        let mut w = world_of(&c, DVec3::ZERO);
        let momenta = |w: &World| {
            let p = w.particles();
            let mut lin = DVec3::ZERO;
            let mut ang = DVec3::ZERO;
            let mut scale = 0.0;
            for i in 0..w.len() {
                let mv = p.masses()[i] * p.velocities()[i];
                lin += mv;
                ang += p.positions()[i].cross(mv) + p.inertias()[i] * p.angular_velocities()[i];
                scale += mv.length() * (1.0 + p.positions()[i].length());
            }
            (lin, ang, scale)
        };
        let (l0, a0, s0) = momenta(&w);
        w.run(300).unwrap();
        let (l1, a1, _) = momenta(&w);
        prop_assert!((l1 - l0).length() <= 1e-12 * s0 + 1e-14, "linear {l0} -> {l1}");
        // Angular momentum about the origin: the leapfrog's staggered x and v make
        // x × mv exact only to O(Δt) per impulse; the bound is round-off of the pair
        // forces times the steps taken.
        prop_assert!((a1 - a0).length() <= 1e-9 * s0 + 1e-12, "angular {a0} -> {a1}");
    }

    #[test]
    fn results_are_translation_invariant(c in cloud(), sx in -100.0..100.0f64, sy in -100.0..100.0f64) {
        let shift = DVec3::new(sx, sy, 37.25);
        let mut a = world_of(&c, DVec3::ZERO);
        let mut b = world_of(&c, shift);
        a.run(200).unwrap();
        b.run(200).unwrap();
        for i in 0..a.len() {
            let d = b.particles().positions()[i] - shift - a.particles().positions()[i];
            // Round-off of coordinates of size ~100 m is ~1e-14 m per operation.
            prop_assert!(d.length() < 1e-9, "particle {i}: {d}");
        }
    }
}
