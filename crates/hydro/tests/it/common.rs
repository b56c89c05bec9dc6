//! Shared helpers: an independent erfc and small model builders.

use hydro::{VanGenuchten, VanGenuchtenParams};

/// erfc(x) by composite Simpson quadrature of 2/√π ∫ₓ^{x+7} e^(−t²) dt (the tail beyond is
/// below erfc(7) ≈ 4e-23; 12 000 panels, h = 5.8e-4, give a Simpson error
/// ≤ 7·h⁴·max|f⁗|/180 ≈ 5e-14), independent of the code under test.
pub fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    let (a, b, n) = (x, x + 7.0, 12_000);
    let h = (b - a) / n as f64;
    let f = |t: f64| (-t * t).exp();
    let mut s = f(a) + f(b);
    for k in 1..n {
        s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    2.0 / std::f64::consts::PI.sqrt() * s * h / 3.0
}

/// The Celia et al. (1990) soil in SI units.
pub fn celia_soil() -> VanGenuchten {
    VanGenuchtenParams {
        theta_r: 0.102,
        theta_s: 0.368,
        alpha_per_m: 3.35,
        n: 2.0,
        m: None,
        ks_m_per_s: 9.22e-5,
        air_entry_m: None,
    }
    .build()
    .unwrap()
}

#[test]
fn erfc_matches_known_values() {
    // Abramowitz & Stegun table 7.1 values; 1e-12 covers the quadrature error above.
    assert!((erfc(0.0) - 1.0).abs() < 1e-12);
    assert!((erfc(0.5) - 0.479_500_122_186_953_5).abs() < 1e-12);
    assert!((erfc(1.0) - 0.157_299_207_050_285_1).abs() < 1e-12);
    assert!((erfc(2.0) - 0.004_677_734_981_047_266).abs() < 1e-12);
    assert!((erfc(-1.0) - 1.842_700_792_949_715).abs() < 1e-12);
}
