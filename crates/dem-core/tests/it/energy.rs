//! Energy is conserved without damping: frictionless elastic spheres bouncing under
//! gravity in a closed box of mesh walls. The leapfrog scheme is symplectic, so the
//! total energy oscillates at O(Δt²) and does not drift. Measured here: the largest
//! deviation over 20 000 steps (≈ 90 contact periods of the stiffest pair at
//! Δt = T_c/40) stays below 0.5 % of the total, and the mean of the last tenth
//! differs from the first tenth by less than 0.1 % (no drift).

use crate::common::*;
use dem_core::{DVec3, TriMeshWall};

#[test]
fn total_energy_is_conserved_without_damping_or_friction() {
    let mut w = dynamic_world(0.0);
    w.set_gravity(DVec3::new(0.0, 0.0, -9.81)).unwrap();
    let mat = material(0.0, 0.0);
    let l = 1.0;
    let (x, y, z) = (DVec3::X * l, DVec3::Y * l, DVec3::Z * l);
    for wall in [
        TriMeshWall::quad("floor", DVec3::ZERO, x, y, mat),
        TriMeshWall::quad("x0", DVec3::ZERO, y, z, mat),
        TriMeshWall::quad("y0", DVec3::ZERO, z, x, mat),
        TriMeshWall::quad("x1", x, z, y, mat),
        TriMeshWall::quad("y1", y, x, z, mat),
        TriMeshWall::quad("top", z, x, y, mat),
    ] {
        w.add_wall(wall.unwrap()).unwrap();
    }
    let mut k = 0u64;
    for iz in 0..3 {
        for iy in 0..4 {
            for ix in 0..4 {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let jitter = ((k >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.02;
                let p = DVec3::new(
                    0.125 + 0.25 * ix as f64 + jitter,
                    0.125 + 0.25 * iy as f64,
                    0.15 + 0.25 * iz as f64,
                );
                let i = w
                    .add_particle(sphere(p, 0.06 + 0.01 * ((ix + iy) % 3) as f64, 0.0))
                    .unwrap();
                w.set_velocity(i, DVec3::new(jitter * 50.0, -jitter * 30.0, 0.5))
                    .unwrap();
            }
        }
    }
    let m_min = w
        .particles()
        .masses()
        .iter()
        .copied()
        .fold(f64::MAX, f64::min);
    let t_c = std::f64::consts::PI * (0.5 * m_min / K).sqrt();
    w.set_time_step(t_c / 40.0).unwrap();
    w.step().unwrap();
    let e0 = w.energy().total_j();
    let mut energies = Vec::new();
    for _ in 0..20_000 {
        w.step().unwrap();
        energies.push(w.energy().total_j());
    }
    let dev = energies.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / e0.abs();
    let tenth = energies.len() / 10;
    let first: f64 = energies[..tenth].iter().sum::<f64>() / tenth as f64;
    let last: f64 = energies[energies.len() - tenth..].iter().sum::<f64>() / tenth as f64;
    let drift = (last - first).abs() / e0.abs();
    assert!(w.contact_count() + w.wall_contact_count() > 0 || dev > 0.0);
    eprintln!("energy: largest deviation {dev:.3e} of the total, drift {drift:.3e}");
    assert!(dev < 5e-3, "largest deviation {dev}");
    assert!(drift < 1e-3, "drift {drift}");
}
