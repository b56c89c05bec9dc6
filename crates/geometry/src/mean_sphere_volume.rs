//! The mean volume of a sphere whose radius is uniform on [a, b]: what a packing of n
//! such spheres holds, n times this, sizes its box or its body.
//!
//! With r ~ U(a, b), E[r³] = ∫ₐᵇ r³ dr / (b − a) = (b⁴ − a⁴) / (4 (b − a)), so
//!
//! E[4/3 π r³] = π (b⁴ − a⁴) / (3 (b − a)).
//!
//! As b → a the quotient tends to a³ (b⁴ − a⁴ = (b − a)(b + a)(b² + a²)), the volume of
//! the one radius, 4/3 π a³; that limit is taken for b ≤ a, where the quotient is 0/0.

/// Mean volume of a sphere with radius uniform on [a, b] (`a_m`, `b_m`, m), m³:
/// π (b⁴ − a⁴) / (3 (b − a)), or 4/3 π a³ when `b_m` ≤ `a_m`.
pub fn mean_sphere_volume_m3(a_m: f64, b_m: f64) -> f64 {
    let er3 = if b_m > a_m {
        (b_m.powi(4) - a_m.powi(4)) / (4.0 * (b_m - a_m))
    } else {
        a_m.powi(3)
    };
    4.0 / 3.0 * std::f64::consts::PI * er3
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn matches_the_closed_form() {
        // a = 1, b = 2: π (16 − 1) / 3 = 5π.
        assert!(close(mean_sphere_volume_m3(1.0, 2.0), 5.0 * PI, 1e-15));
        // a = 0, b = 1: π / 3, a quarter of the unit sphere's 4π/3.
        assert!(close(mean_sphere_volume_m3(0.0, 1.0), PI / 3.0, 1e-15));
    }

    #[test]
    fn matches_the_mean_over_many_radii() {
        // The midpoint rule over 100 000 radii of U(0.25, 0.40).
        let (a, b, n) = (0.25, 0.40, 100_000);
        let h = (b - a) / n as f64;
        let mean = (0..n)
            .map(|k| 4.0 / 3.0 * PI * (a + (k as f64 + 0.5) * h).powi(3))
            .sum::<f64>()
            / n as f64;
        assert!(close(mean_sphere_volume_m3(a, b), mean, 1e-9));
    }

    #[test]
    fn equal_radii_give_the_volume_of_the_one_sphere() {
        assert_eq!(mean_sphere_volume_m3(0.5, 0.5), 4.0 / 3.0 * PI * 0.125);
        assert_eq!(mean_sphere_volume_m3(0.5, 0.4), 4.0 / 3.0 * PI * 0.125);
        // The closed form tends to the same value as b → a.
        assert!(close(
            mean_sphere_volume_m3(0.5, 0.5 * (1.0 + 1e-6)),
            4.0 / 3.0 * PI * 0.125,
            1e-5
        ));
    }
}
