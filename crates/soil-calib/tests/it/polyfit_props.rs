//! polyfit: exact recovery of random polynomials, and the least-squares conditions on
//! noisy data.

use proptest::prelude::*;
use soil_calib::polyfit;

/// Deterministic noise in [−1, 1): a 64-bit LCG (Knuth's MMIX constants).
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

#[test]
fn noisy_quadratic_satisfies_the_normal_equations_and_r2_below_1() {
    let w: Vec<f64> = (0..15).map(|i| 5.0 + 2.5 * i as f64).collect();
    let e = noise(w.len(), 7);
    let mu: Vec<f64> = w
        .iter()
        .zip(&e)
        .map(|(w, e)| -0.0004 * w * w + 0.018 * w + 0.4056 + 0.01 * e)
        .collect();
    let fit = polyfit(&w, &mu, 2).unwrap();
    // Residuals recomputed from the raw coefficients, independently of the fit's own.
    let r: Vec<f64> = w
        .iter()
        .zip(&mu)
        .map(|(w, m)| {
            m - (fit.coefficients[0] + fit.coefficients[1] * w + fit.coefficients[2] * w * w)
        })
        .collect();
    for (a, b) in r.iter().zip(&fit.residuals) {
        assert!((a - b).abs() < 1e-12);
    }
    // Least squares ⇔ residuals orthogonal to every column: Σ rᵢ·tᵢᵏ = 0, t = (w − 22.5)/17.5.
    for k in 0..3 {
        let s: f64 = w
            .iter()
            .zip(&r)
            .map(|(w, r)| ((w - 22.5) / 17.5_f64).powi(k) * r)
            .sum();
        assert!(s.abs() < 1e-13, "Σ r·t^{k} = {s}");
    }
    let mean = mu.iter().sum::<f64>() / mu.len() as f64;
    let ss_tot: f64 = mu.iter().map(|m| (m - mean) * (m - mean)).sum();
    let ss_res: f64 = r.iter().map(|r| r * r).sum();
    assert!((fit.r_squared - (1.0 - ss_res / ss_tot)).abs() < 1e-12);
    assert!(
        fit.r_squared < 1.0 && fit.r_squared > 0.0,
        "R² = {}",
        fit.r_squared
    );
    assert!((fit.rms_residual - (ss_res / 15.0).sqrt()).abs() < 1e-15);
}

#[test]
fn too_low_a_degree_on_eq10_leaves_r2_below_1() {
    let w = [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0];
    let mu: Vec<f64> = w
        .iter()
        .map(|w| -0.0004 * w * w + 0.018 * w + 0.4056)
        .collect();
    let line = polyfit(&w, &mu, 1).unwrap();
    assert!(line.r_squared < 0.5, "R² = {}", line.r_squared);
}

proptest! {
    /// Exact values of a random polynomial of degree ≤ 3 on w ∈ [0, 50] give back its
    /// coefficients. Tolerance: each term aⱼ·50ʲ to 1e-10 of Σ|aₖ|·50ᵏ — QR in the scaled
    /// abscissa is backward stable with κ ≲ 10² here, and the expansion to raw
    /// coefficients adds binomial factors ≤ 2³, so the error bound is ~1e-13.
    #[test]
    fn exact_polynomial_data_recovers_random_coefficients(
        c in prop::collection::vec(-1.0f64..1.0, 1..5),
        n_extra in 0usize..10,
    ) {
        let big_w = 50.0_f64;
        let a: Vec<f64> = c.iter().enumerate().map(|(k, c)| c / big_w.powi(k as i32)).collect();
        let n = a.len() + n_extra + 1;
        let w: Vec<f64> = (0..n).map(|i| big_w * i as f64 / (n - 1) as f64).collect();
        let y: Vec<f64> = w.iter().map(|w| a.iter().rev().fold(0.0, |acc, ak| acc * w + ak)).collect();
        let fit = polyfit(&w, &y, a.len() - 1).unwrap();
        let scale: f64 = c.iter().map(|c| c.abs()).sum::<f64>().max(1e-300);
        for (j, (got, want)) in fit.coefficients.iter().zip(&a).enumerate() {
            let err = (got - want).abs() * big_w.powi(j as i32);
            prop_assert!(err <= 1e-10 * scale, "a{j}: {got} vs {want}");
        }
    }
}
