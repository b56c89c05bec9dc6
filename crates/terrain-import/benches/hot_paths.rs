//! Hot paths on the Nanping geometry: the rain-surface ray casting on ~22 000 spheres
//! and the sphere fill of the sliding body. Three samples of one run each, so divan's
//! median, fastest and slowest are the median, min and max of three runs.
//!
//! `cargo bench -p terrain-import --bench hot_paths`

use std::sync::OnceLock;

use divan::Bencher;
use geometry::SplitMix64;
use glam::DVec3;
use terrain_import::nanping::{NanpingResolution, NanpingSlope};
use terrain_import::rain_surface::{
    contact_count_surface, rain_catchment, ContactCountParams, RainParams,
};
use terrain_import::sphere_fill::{fill_body, FillParams};

fn main() {
    divan::main();
}

fn slope() -> &'static NanpingSlope {
    static S: OnceLock<NanpingSlope> = OnceLock::new();
    S.get_or_init(|| NanpingSlope::generate(NanpingResolution::full()))
}

/// 89 × 83 columns of three spheres (radius uniform 0.25–0.40 m, seed 1) on the
/// Nanping bed, pitch 0.78 m: 22 161 spheres, the paper's count to 3 %.
fn spheres() -> &'static (Vec<DVec3>, Vec<f64>) {
    static S: OnceLock<(Vec<DVec3>, Vec<f64>)> = OnceLock::new();
    S.get_or_init(|| {
        let shape = &slope().shape;
        let mut rng = SplitMix64::new(1);
        let (mut c, mut r) = (Vec::new(), Vec::new());
        for j in 0..83 {
            for i in 0..89 {
                let (x, y) = (0.5 + 0.78 * i as f64, 0.5 + 0.78 * j as f64);
                let mut z = shape.bed_z(x, y);
                for _ in 0..3 {
                    let rad = rng.uniform(0.25, 0.40);
                    c.push(DVec3::new(x, y, z + rad));
                    r.push(rad);
                    z += 2.0 * rad;
                }
            }
        }
        (c, r)
    })
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn rain_surface_rays_22k_spheres(b: Bencher) {
    let (c, r) = spheres();
    let bed = &slope().bed;
    b.bench(|| rain_catchment(c, r, bed, &RainParams::default()).unwrap());
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn contact_count_heuristic_22k_spheres(b: Bencher) {
    let (c, r) = spheres();
    b.bench(|| contact_count_surface(c, r, &ContactCountParams::default()).unwrap());
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn fill_nanping_body(b: Bencher) {
    let s = slope();
    b.bench(|| fill_body(&s.bed, &s.ground, &FillParams::default()).unwrap());
}
