//! A deterministic loose sphere packing for the virtual direct shear box.
//!
//! Gu et al. (2022), Table 1 and sect. 3.3: the DEM soil has radii uniform in
//! 0.25–0.40 m. The sample is built without overlaps, then compacted by the servo platen
//! (`direct_shear.rs`):
//!
//! 1. radii rᵢ uniform in [r_min, r_max] from a seeded [`SplitMix64`] stream;
//! 2. centres on a face-centred cubic lattice of nearest-neighbour spacing
//!    s = 2·r_max·(1 + g), g = [`LATTICE_GAP`]: the points (s/√2)·(i, j, k) with
//!    i + j + k even, layer by layer from the floor up, inside the box's plan L × W;
//! 3. each centre jittered by a vector of length ≤ s/2 − rᵢ (each component uniform in
//!    ±(s/2 − rᵢ)/√3), which keeps every pair apart: |xᵢ − xⱼ| ≥ s − (s/2 − rᵢ) −
//!    (s/2 − rⱼ) = rᵢ + rⱼ, and every sphere inside the walls (the lattice starts at s/2).
//!
//! The FCC lattice at spacing 2·r_max holds a solid fraction of about 0.4 for this
//! size range, so the platen travels about a third of the initial height while it
//! compacts the sample to the ≈ 0.6 of a dense random packing.
//!
//! The plan L = W is chosen from the particle count so that the *compacted* sample is
//! half as high as it is long (H/L = [`crate::DirectShearSettings::height_to_length`]):
//!
//! ```text
//! L = (N·V̄ / (φ_est·H/L))^(1/3),   V̄ = (4/3)π·E[r³],   E[r³] = (r_max⁴ − r_min⁴) / (4(r_max − r_min))
//! ```
//!
//! for uniform radii, with φ_est = [`ESTIMATED_SOLID_FRACTION`].

use dem_core::DVec3;
use geometry::{mean_sphere_volume_m3, SplitMix64};

/// Relative gap g between the largest spheres on the lattice.
pub const LATTICE_GAP: f64 = 0.02;
/// Solid fraction assumed when sizing the box (a frictionless polydisperse sphere
/// packing compacts to about 0.62–0.64; the actual value is measured and reported).
pub const ESTIMATED_SOLID_FRACTION: f64 = 0.62;

/// Box plan side L = W, m, for `n` spheres compacted to H/L = `height_to_length`.
pub(crate) fn plan_side_m(n: usize, r_min_m: f64, r_max_m: f64, height_to_length: f64) -> f64 {
    let v = n as f64 * mean_sphere_volume_m3(r_min_m, r_max_m);
    (v / (ESTIMATED_SOLID_FRACTION * height_to_length)).cbrt()
}

/// `n` non-overlapping spheres (centre, radius) inside x ∈ [0, L], y ∈ [0, W], z ≥ 0.
/// The caller ensures L, W ≥ 2·r_max·(1 + g) (at least one lattice point per row).
pub(crate) fn loose_fcc_packing(
    n: usize,
    r_min_m: f64,
    r_max_m: f64,
    length_m: f64,
    width_m: f64,
    seed: u64,
) -> Vec<(DVec3, f64)> {
    let mut rng = SplitMix64::new(seed);
    let s = 2.0 * r_max_m * (1.0 + LATTICE_GAP);
    let h = s / std::f64::consts::SQRT_2;
    let fits = |extent: f64, i: usize| s / 2.0 + h * i as f64 <= extent - s / 2.0;
    let mut out = Vec::with_capacity(n);
    let mut k = 0usize;
    while out.len() < n {
        let mut j = 0usize;
        while fits(width_m, j) && out.len() < n {
            let mut i = (j + k) % 2;
            while fits(length_m, i) && out.len() < n {
                let r = rng.uniform(r_min_m, r_max_m);
                let a = (s / 2.0 - r) / 3f64.sqrt();
                let jitter = DVec3::new(rng.uniform(-a, a), rng.uniform(-a, a), rng.uniform(-a, a));
                let base = DVec3::new(i as f64, j as f64, k as f64) * h + DVec3::splat(s / 2.0);
                out.push((base + jitter, r));
                i += 2;
            }
            j += 1;
        }
        k += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_has_no_overlaps_and_stays_inside() {
        let (l, w) = (4.0, 3.0);
        let p = loose_fcc_packing(300, 0.25, 0.4, l, w, 7);
        assert_eq!(p.len(), 300);
        for (a, &(xa, ra)) in p.iter().enumerate() {
            assert!((0.25..0.4).contains(&ra));
            assert!(xa.x >= ra && xa.x <= l - ra && xa.y >= ra && xa.y <= w - ra && xa.z >= ra);
            for &(xb, rb) in &p[a + 1..] {
                assert!((xa - xb).length() >= ra + rb - 1e-12);
            }
        }
        // Same seed, same packing.
        assert_eq!(p, loose_fcc_packing(300, 0.25, 0.4, l, w, 7));
    }
}
