//! Results are bitwise identical on 1, 2 and 3 threads (the force loop's chunking and
//! every reduction's order depend on the data only; see `pipeline.rs`).

use crate::common::*;
use dem_core::{DVec3, World};

fn lattice() -> World {
    let mut m = dem_core::ContactModel::linear(K, K);
    m.rolling_resistance = 0.2;
    let mut w = World::new(m, dem_core::IntegrationParameters::default()).unwrap();
    w.add_wall(grid_floor(6.0, 8, material(0.5, 0.0))).unwrap();
    let mut k = 0u32;
    for iz in 0..10 {
        for iy in 0..18 {
            for ix in 0..18 {
                k = k.wrapping_mul(1664525).wrapping_add(1013904223);
                let j = (k >> 8) as f64 / (1u32 << 24) as f64 - 0.5;
                let p = DVec3::new(
                    -5.0 + 0.6 * ix as f64 + 0.02 * j,
                    -5.0 + 0.6 * iy as f64,
                    0.3 + 0.6 * iz as f64,
                );
                w.add_particle(sphere(p, 0.2 + 0.08 * (j + 0.5), 0.5))
                    .unwrap();
            }
        }
    }
    w.set_time_step(0.3 * w.critical_time_step()).unwrap();
    w
}

#[test]
fn same_numbers_on_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut w = lattice();
        pool.install(|| w.run(1500)).unwrap();
        w
    };
    let a = run(1);
    let b = run(2);
    // More members than cores: helpers join late, steal, or not at all.
    let c = run(3);
    assert_eq!(a.particles().positions(), c.particles().positions());
    assert!(a.len() > 3000);
    assert!(
        a.contact_count() > 100,
        "the test must exercise contacts: {}",
        a.contact_count()
    );
    assert_eq!(a.particles().positions(), b.particles().positions());
    assert_eq!(
        a.particles().angular_velocities(),
        b.particles().angular_velocities()
    );
    assert_eq!(a.walls()[0].force(), b.walls()[0].force());
}
