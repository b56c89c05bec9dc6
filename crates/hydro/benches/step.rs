//! One network step on a 20 000-node, ~114 000-edge network (a jittered 40 × 25 × 20
//! lattice with 6 half-neighbours per node: 3 axes and 3 face diagonals, like the 12
//! contacts of a dense packing), on 1 and 2 rayon threads. Node numbering is shuffled, as
//! contact lists from a DEM are not spatially sorted. The throughput counter is edges per
//! step, so divan's items/s is edge-updates per second.
//!
//! `cargo bench -p hydro`
//!
//! Measured on the shared 2-core machine with other engineers compiling (load
//! average ~4), 113 185 edges, median of 3 runs of 400 samples (min–max of the 3 medians):
//!
//! | bench                  | threads | median step | edge-updates/s        |
//! |------------------------|---------|-------------|-----------------------|
//! | richards_step          | 1       | 2.57 ms     | 4.40e7 (4.13–4.58e7)  |
//! | richards_step          | 2       | 2.69 ms     | 4.20e7 (3.88–4.79e7)  |
//! | richards_step_sorted   | 1       | 2.43 ms     | 4.65e7 (3.86–5.65e7)  |
//! | richards_step_sorted   | 2       | 2.03 ms     | 5.58e7 (5.35–5.81e7)  |
//! | paper_step             | 1       | 2.31 ms     | 4.90e7 (4.06–5.03e7)  |
//! | paper_step             | 2       | 2.33 ms     | 4.87e7 (4.77–4.91e7)  |
//!
//! Re-run at 21:51 after the last node-pass change, load average ~5: richards_step 1
//! thread 2.68 ms (4.23e7/s, 3.96–4.61e7), 2 threads 3.64 ms (3.11e7/s, 2.41–3.32e7);
//! richards_step_sorted 2 threads 2.09 ms (5.42e7/s, 5.42–5.76e7).
//!
//! richards_implicit_step_60s (one backward-Euler step of 60 s from a random state, CG
//! solves sequential): 30.9 ms on 1 thread, 30.5 ms on 2 (10 samples, load ~4).
//!
//! The fastest 2-thread samples (1.0 ms, 1.1e8/s) show the scaling when the second core is
//! free. The per-stage timers ([`hydro::HydroModel::timers`]) of the column tool give
//! ~63 ns per node (two `powf` and a `sqrt`) and ~3.5 ns per edge, so the node pass is
//! about half of a step here.

use divan::counter::ItemsCount;
use divan::Bencher;
use glam::DVec3;
use hydro::{
    FluxLaw, HydroConfig, HydroModel, Hyetograph, OwnedNetwork, Table1Reading, VanGenuchtenParams,
};

fn main() {
    divan::main();
}

/// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, high bits).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn network(shuffle: bool) -> OwnedNetwork {
    let (nx, ny, nz, a) = (40usize, 25usize, 20usize, 0.6);
    let n = nx * ny * nz;
    let mut rng = Lcg(42);
    let mut perm: Vec<usize> = (0..n).collect();
    if shuffle {
        for i in (1..n).rev() {
            let j = (rng.next() * (i + 1) as f64) as usize;
            perm.swap(i, j);
        }
    }
    let mut pos = vec![DVec3::ZERO; n];
    for iz in 0..nz {
        for iy in 0..ny {
            for ix in 0..nx {
                let jitter = DVec3::new(rng.next(), rng.next(), rng.next()) - 0.5;
                pos[perm[ix + nx * (iy + ny * iz)]] =
                    DVec3::new(ix as f64, iy as f64, iz as f64) * a + jitter * 0.1 * a;
            }
        }
    }
    let mut net = OwnedNetwork::new(3);
    for p in &pos {
        // Sphere of radius 0.3 m, porosity 0.4.
        net.add_node(4.0 / 3.0 * std::f64::consts::PI * 0.027 / 0.6, p.z);
    }
    let dirs = [
        (1, 0, 0),
        (0, 1, 0),
        (0, 0, 1),
        (1, 1, 0),
        (1, 0, 1),
        (0, 1, 1),
    ];
    for iz in 0..nz {
        for iy in 0..ny {
            for ix in 0..nx {
                for &(dx, dy, dz) in &dirs {
                    let (jx, jy, jz) = (ix + dx, iy + dy, iz + dz);
                    if jx < nx && jy < ny && jz < nz {
                        let i = perm[ix + nx * (iy + ny * iz)];
                        let j = perm[jx + nx * (jy + ny * jz)];
                        let d = pos[j] - pos[i];
                        let half = 0.5 * d.length();
                        net.add_edge(i, j, half, half, d / d.length());
                    }
                }
            }
        }
    }
    net
}

fn model(shuffle: bool, law: FluxLaw) -> (HydroModel, usize) {
    let net = network(shuffle);
    let soil = VanGenuchtenParams::table1(Table1Reading::A)
        .build()
        .unwrap();
    let n = net.volume_m3.len();
    let mut rng = Lcg(7);
    let theta: Vec<f64> = (0..n).map(|_| 0.05 + 0.3 * rng.next()).collect();
    let mut m = HydroModel::new(
        &net,
        soil,
        &theta,
        HydroConfig {
            flux_law: law,
            ..Default::default()
        },
    )
    .unwrap();
    let top: Vec<(usize, f64)> = (0..n)
        .filter(|&i| net.height_m[i] > 11.0)
        .map(|i| (i, 0.36))
        .collect();
    m.set_rain(&top, Hyetograph::constant(1.46e-6).unwrap())
        .unwrap();
    (m, net.edge_i.len())
}

fn bench_step(bencher: Bencher, threads: usize, shuffle: bool, law: FluxLaw) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let (mut m, edges) = model(shuffle, law);
    let dt = 0.2 * m.step_limit().stability_s;
    bencher
        .counter(ItemsCount::new(edges))
        .bench_local(|| pool.install(|| m.step_explicit_unchecked(dt)));
}

/// Richards law, shuffled numbering.
#[divan::bench(args = [1, 2], sample_count = 400)]
fn richards_step(bencher: Bencher, threads: usize) {
    bench_step(bencher, threads, true, FluxLaw::default());
}

/// Paper law, shuffled numbering.
#[divan::bench(args = [1, 2], sample_count = 400)]
fn paper_step(bencher: Bencher, threads: usize) {
    bench_step(bencher, threads, true, FluxLaw::Paper);
}

/// Richards law, lattice (spatially sorted) numbering.
#[divan::bench(args = [1, 2], sample_count = 400)]
fn richards_step_sorted(bencher: Bencher, threads: usize) {
    bench_step(bencher, threads, false, FluxLaw::default());
}

/// One implicit (backward Euler, modified Picard) step of 60 s, Richards, shuffled
/// numbering, from the same state each time.
#[divan::bench(args = [1, 2], sample_count = 10, sample_size = 1)]
fn richards_implicit_step_60s(bencher: Bencher, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let (m, edges) = model(true, FluxLaw::default());
    bencher
        .counter(ItemsCount::new(edges))
        .with_inputs(|| m.clone())
        .bench_local_values(|mut m| pool.install(|| m.step_implicit(60.0).map(|_| m.time_s())));
}
