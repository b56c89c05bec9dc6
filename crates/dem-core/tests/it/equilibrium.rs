//! A settled heap carries its weight: at equilibrium the floor's reaction equals the
//! total weight. The bound is exact, not a tuned tolerance: summing Newton's law over
//! all particles, |F_floor,z − W| + (side walls' vertical part) ≤ Σᵢ|Fᵢ,unbalanced|
//! = N · ratio · mean contact force, so the test checks the reaction against W
//! within what the reached ratio allows. Also: a relaxation that runs out of steps
//! says so.

use crate::common::*;
use dem_core::{
    ContactModel, DVec3, IntegrationParameters, ParticleSpec, RelaxStop, TriMeshWall, World,
};

fn heap() -> World {
    let params = IntegrationParameters::default(); // gravity, local damping 0.7
    let mut w = World::new(ContactModel::linear(K, K), params).unwrap();
    let mat = material(0.5, 0.0);
    let l = 1.2;
    let (x, y, z) = (DVec3::X * l, DVec3::Y * l, DVec3::Z * 3.0);
    w.add_wall(TriMeshWall::quad("floor", DVec3::ZERO, x, y, mat).unwrap())
        .unwrap();
    for (name, c, a, b) in [
        ("x0", DVec3::ZERO, y, z),
        ("y0", DVec3::ZERO, z, x),
        ("x1", x, z, y),
        ("y1", y, x, z),
    ] {
        w.add_wall(TriMeshWall::quad(name, c, a, b, mat).unwrap())
            .unwrap();
    }
    for k in 0..5 {
        for j in 0..5 {
            for i in 0..5 {
                let r = 0.09 + 0.02 * (((i * 7 + j * 3 + k) % 5) as f64) / 4.0;
                w.add_particle(ParticleSpec {
                    position_m: DVec3::new(
                        0.12 + 0.24 * i as f64 + 0.003 * k as f64,
                        0.12 + 0.24 * j as f64,
                        0.12 + 0.24 * k as f64,
                    ),
                    radius_m: r,
                    density_kg_per_m3: 2000.0,
                    friction: 0.5,
                })
                .unwrap();
            }
        }
    }
    let dt = w.recommended_time_step();
    w.set_time_step(dt).unwrap();
    w
}

#[test]
fn settled_heap_floor_reaction_equals_total_weight() {
    let mut w = heap();
    let out = w.relax_to_equilibrium(1e-4, 200_000, 100).unwrap();
    assert_eq!(out.stop, RelaxStop::ReachedTarget, "{out:?}");
    let weight: f64 = w.particles().masses().iter().sum::<f64>() * 9.81;
    let total_z: f64 = w.walls().iter().map(|wall| wall.force().z).sum();
    let floor_z = w.walls()[0].force().z;
    let bound = w.len() as f64 * out.ratio.mean_unbalanced_n;
    // Sum over all walls: exact up to the unbalanced forces.
    assert!(
        (-total_z - weight).abs() <= bound + 1e-9 * weight,
        "walls {total_z}, W {weight}, bound {bound}"
    );
    // The floor carries the weight but for friction on the side walls.
    assert!(
        -floor_z <= weight + bound && -floor_z > 0.8 * weight,
        "floor {floor_z} W {weight}"
    );
}

#[test]
fn relaxation_that_runs_out_of_steps_says_so() {
    let mut w = heap();
    let out = w.relax_to_equilibrium(1e-6, 50, 10).unwrap();
    assert_eq!(out.stop, RelaxStop::StepBudget);
    assert!(!out.reached());
    assert_eq!(out.steps, 50);
    assert!(out.ratio.mean_ratio > 1e-6);
}

/// The ratio over a subset is the same sum over fewer particles: over all of them it
/// is the world's ratio; a particle pushed off balance by an external force shows in
/// a subset that holds it and not in one that leaves it out.
#[test]
fn the_ratio_over_some_particles_counts_only_those() {
    let mut w = heap();
    w.relax_to_equilibrium(1e-4, 200_000, 100).unwrap();
    let n = w.len();
    let all: Vec<usize> = (0..n).collect();
    let a = w.unbalanced_force();
    let b = w.unbalanced_force_over(&all);
    assert!((a.mean_ratio - b.mean_ratio).abs() <= 1e-12 * a.mean_ratio.max(1e-300));
    assert_eq!(a.max_ratio, b.max_ratio);
    // Push the top particle sideways with ten times its weight, one step.
    let top = n - 1;
    let weight = w.particles().masses()[top] * 9.81;
    w.external_forces_mut()[top] = DVec3::X * 10.0 * weight;
    w.step().unwrap();
    let mean_c = w.unbalanced_force().mean_contact_force_n;
    let with = w.unbalanced_force_over(&all);
    let without = w.unbalanced_force_over(&all[..top]);
    let alone = w.unbalanced_force_over(&[top]);
    // The pushed particle's unbalanced force is about its push (it barely moved).
    assert!(alone.mean_unbalanced_n > 5.0 * weight, "{alone:?}");
    assert!((alone.mean_ratio - alone.mean_unbalanced_n / mean_c).abs() < 1e-12 * alone.mean_ratio);
    assert!(
        without.mean_ratio < with.mean_ratio / 5.0,
        "{without:?} vs {with:?}"
    );
    // The sums add up: N·mean(all) = (N−1)·mean(without) + 1·mean(alone).
    let lhs = n as f64 * with.mean_unbalanced_n;
    let rhs = (n - 1) as f64 * without.mean_unbalanced_n + alone.mean_unbalanced_n;
    assert!((lhs - rhs).abs() <= 1e-9 * lhs, "{lhs} vs {rhs}");
    // Out-of-range indices are ignored.
    assert_eq!(w.unbalanced_force_over(&[n + 5]).mean_unbalanced_n, 0.0);
}
