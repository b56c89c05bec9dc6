//! Suction stress: what the pore water does to the effective stress of the skeleton.
//!
//! Bishop's effective stress with χ = Se, written as Lu & Likos's (2006) suction stress
//! σˢ (pore air at atmospheric pressure, u_a = 0; tension negative; compression
//! positive for σ and σ'):
//!
//! ```text
//! σ' = σ − σˢ,      σˢ = Se · u_w = γ_w · Se · h        (h < 0: suction, σˢ < 0)
//! ```
//!
//! so suction adds −σˢ = γ_w·Se·|h| of effective confinement and with it −σˢ·tan φ' of
//! apparent cohesion; wetting lowers it and saturation (h → 0) removes it. For h > 0
//! (Se = 1) the same formula is Terzaghi's σ' = σ − u_w.
//!
//! - [`suction_stress_pa`]: σˢ of one water content, the suction part (0 for h ≥ 0);
//!   [`suction_stresses_pa`] of many;
//! - [`HydroModel::bishop_pressure_field`]: χ·u_w = γ_w·Se·h at every node, suction and
//!   positive pressure alike, with its least-squares gradient (`seepage.rs`). A
//!   mechanics whose contacts are the skeleton loads them with the body force
//!   −∇(χ·u_w)·V inside ([`HydroModel::pore_pressure_forces_n`]) and with the traction
//!   −χ·u_w on the free surface, where the total stress vanishes (scenario's
//!   `water_mechanics.rs`); the gradient extrapolates the field from a surface node's
//!   centre to the surface, so the traction and the body force are the same field.
//!
//! The infinite-slope factor of safety with this σˢ is Lu & Godt's (2008).
//!
//! γ_w = 9 800 N/m³ (the paper's). σˢ is finite for every θ: below the suction cap's
//! Se the head stays at the cap (`van_genuchten.rs`), so Se·h → 0 as Se → 0; van
//! Genuchten soils with n < 2 reach their largest |σˢ| there, near the cap.

use glam::DVec3;

use crate::model::HydroModel;
use crate::seepage::GAMMA_W_N_PER_M3;
use crate::van_genuchten::VanGenuchten;

/// The suction stress σˢ = γ_w·Se·h at water content `theta` of `soil`, Pa: ≤ 0 (tension)
/// in suction, 0 at and above saturation (the positive pore pressure acts as a body
/// force, [`HydroModel::positive_pore_pressure_forces_n`]).
pub fn suction_stress_pa(soil: &VanGenuchten, theta: f64) -> f64 {
    let h = soil.head_m(theta);
    if h < 0.0 {
        GAMMA_W_N_PER_M3 * soil.effective_saturation(theta) * h
    } else {
        0.0
    }
}

/// σˢ of each water content of `theta` in `soil`, Pa ([`suction_stress_pa`]).
pub fn suction_stresses_pa(soil: &VanGenuchten, theta: &[f64]) -> Vec<f64> {
    theta.iter().map(|&t| suction_stress_pa(soil, t)).collect()
}

impl HydroModel {
    /// The Bishop pore pressure χ·u_w = γ_w·Se·h of each node, Pa (σˢ where h < 0, the
    /// pore pressure where h > 0), and its least-squares gradient, Pa/m: the field
    /// whose gradient times −V is [`HydroModel::pore_pressure_forces_n`].
    pub fn bishop_pressure_field(&self) -> (Vec<f64>, Vec<DVec3>) {
        let field: Vec<f64> = (0..self.theta().len())
            .map(|i| {
                let soil = self.soil(i);
                let t = self.theta()[i];
                GAMMA_W_N_PER_M3 * soil.effective_saturation(t) * soil.head_m(t)
            })
            .collect();
        let grad = self.gradients_of(&field);
        (field, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::van_genuchten::VanGenuchtenParams;

    fn sand() -> VanGenuchten {
        VanGenuchtenParams {
            theta_r: 0.05,
            theta_s: 0.40,
            alpha_per_m: 3.0,
            n: 2.5,
            m: None,
            ks_m_per_s: 1e-5,
            air_entry_m: None,
        }
        .build()
        .unwrap()
    }

    #[test]
    fn suction_stress_is_gamma_w_se_h_and_vanishes_at_saturation() {
        let soil = sand();
        for theta in [0.10, 0.2, 0.3, 0.38] {
            let expected = GAMMA_W_N_PER_M3 * soil.effective_saturation(theta) * soil.head_m(theta);
            let s = suction_stress_pa(&soil, theta);
            assert_eq!(s, expected);
            assert!(s < 0.0, "θ = {theta}: σˢ = {s}");
        }
        assert_eq!(suction_stress_pa(&soil, 0.40), 0.0);
        // Lu & Likos's closed form for van Genuchten soils:
        // σˢ = −(γ_w Se/α)(Se^{−1/m} − 1)^{1/n}.
        let theta = 0.2;
        let se = (theta - 0.05) / 0.35;
        let m = 1.0 - 1.0 / 2.5;
        let closed = -GAMMA_W_N_PER_M3 * se / 3.0 * (se.powf(-1.0 / m) - 1.0).powf(1.0 / 2.5);
        let s = suction_stress_pa(&soil, theta);
        assert!((s - closed).abs() <= 1e-9 * closed.abs(), "{s} vs {closed}");
    }

    #[test]
    fn dry_soil_carries_no_suction_stress_and_every_value_is_finite() {
        let soil = sand();
        assert_eq!(suction_stress_pa(&soil, 0.05), 0.0);
        assert_eq!(suction_stress_pa(&soil, 0.0), 0.0);
        let clay = VanGenuchtenParams {
            n: 1.1,
            ..VanGenuchtenParams::table1(crate::Table1Reading::A)
        }
        .build()
        .unwrap();
        for k in 0..=400 {
            let theta = 0.4 * k as f64 / 400.0;
            assert!(suction_stress_pa(&clay, theta).is_finite(), "θ = {theta}");
        }
    }
}
