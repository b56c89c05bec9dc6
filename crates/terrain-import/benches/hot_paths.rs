//! Hot paths on the Nanping geometry: the rain-surface ray casting on ~22 000 spheres
//! and the sphere fill of the sliding body; the mesh check on a million facets, clean
//! (a grid) and all copies of one triangle (the duplicate removal); and the whole import
//! of a binary STL holding one triangle a million times (reading, welding, checking).
//! Three samples of one run each, so divan's median, fastest and slowest are the
//! median, min and max of three runs.
//!
//! `cargo bench -p terrain-import --bench hot_paths`

use std::sync::OnceLock;

use divan::Bencher;
use geometry::SplitMix64;
use glam::DVec3;
use terrain_import::mesh_check::check_and_repair;
use terrain_import::nanping::{NanpingResolution, NanpingSlope};
use terrain_import::rain_surface::{
    contact_count_surface, rain_catchment, ContactCountParams, RainParams,
};
use terrain_import::sphere_fill::{fill_body, FillParams};
use terrain_import::TriMesh;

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

/// A 708 × 708 grid of unit cells: 1 002 528 triangles, every one kept.
fn grid_1m() -> TriMesh {
    let n = 708;
    let mut m = TriMesh::default();
    for j in 0..=n {
        for i in 0..=n {
            m.vertices.push(DVec3::new(i as f64, j as f64, 0.0));
        }
    }
    let v = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    for j in 0..n {
        for i in 0..n {
            m.triangles.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            m.triangles.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    m
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn mesh_check_1m_facet_grid(b: Bencher) {
    b.with_inputs(grid_1m)
        .bench_values(|m| check_and_repair(m, std::path::Path::new("grid")).unwrap());
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn mesh_check_one_triangle_1m_times(b: Bencher) {
    let one = || TriMesh {
        vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        triangles: vec![[0, 1, 2]; 1_000_000],
        ..TriMesh::default()
    };
    b.with_inputs(one)
        .bench_values(|m| check_and_repair(m, std::path::Path::new("repeated")).unwrap());
}

/// Binary STL of one triangle 1 000 000 times, in alternating windings.
fn one_triangle_1m_times_stl() -> Vec<u8> {
    let mut b = vec![b' '; 80];
    let n: u32 = 1_000_000;
    b.extend_from_slice(&n.to_le_bytes());
    let (p, q, r) = ([0.0f32; 3], [1.0f32, 0.0, 0.0], [0.0f32, 1.0, 0.0]);
    for k in 0..n {
        b.extend_from_slice(&[0; 12]);
        let corners = if k % 2 == 0 { [p, q, r] } else { [p, r, q] };
        for c in corners.iter().flatten() {
            b.extend_from_slice(&c.to_le_bytes());
        }
        b.extend_from_slice(&[0; 2]);
    }
    b
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn import_stl_one_triangle_1m_times(b: Bencher) {
    let bytes = one_triangle_1m_times_stl();
    b.bench(|| {
        terrain_import::import_bytes(
            &bytes,
            terrain_import::MeshFormat::Stl,
            std::path::Path::new("repeated.stl"),
            &terrain_import::ImportOptions::default(),
        )
        .unwrap()
    });
}
