//! Mohr–Coulomb envelope τ_f = c + σₙ·tan φ fitted to direct shear results.
//!
//! A direct shear test at normal stress σₙ gives a peak shear strength τ_f; over several
//! σₙ (50, 100 and 200 kPa in Gu et al. 2022, sect. 2.2 step 2) the least-squares line
//! through (σₙ, τ_f) gives the cohesion c (intercept) and the friction angle
//! φ = atan(slope). The paper's calibrated soil has c = 1 kPa and φ = 20° (sect. 3.3).
//!
//! The fit is [`crate::polyfit::polyfit`] of degree 1. Stresses are in Pa; lab tables in
//! kPa are converted once when read ([`crate::lab_table`]). A negative intercept or slope
//! is reported as fitted, not hidden: check [`MohrCoulombFit::c_pa`] if it matters.

use crate::polyfit::{polyfit, PolyFitError};
use serde::{Deserialize, Serialize};

/// Cohesion of the paper's calibrated DEM soil, Pa (sect. 3.3: c = 1 kPa).
pub const GU2022_C_PA: f64 = 1e3;
/// Friction angle of the paper's calibrated DEM soil, degrees (sect. 3.3: Φ = 20°).
pub const GU2022_PHI_DEG: f64 = 20.0;

/// c, φ and the quality of the fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MohrCoulombFit {
    /// Cohesion, Pa (intercept of the envelope).
    pub c_pa: f64,
    /// tan φ, dimensionless (slope of the envelope).
    pub tan_phi: f64,
    /// Friction angle, rad.
    pub phi_rad: f64,
    /// Friction angle, degrees.
    pub phi_deg: f64,
    /// Coefficient of determination of the line (1 for two points).
    pub r_squared: f64,
    /// τᵢ − (c + σᵢ·tan φ), Pa, in input order.
    pub residuals_pa: Vec<f64>,
}

impl MohrCoulombFit {
    /// Shear strength on the envelope at `normal_stress_pa`, Pa.
    pub fn shear_strength_pa(&self, normal_stress_pa: f64) -> f64 {
        self.c_pa + normal_stress_pa * self.tan_phi
    }
}

/// Why an envelope could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MohrCoulombError {
    /// The two slices differ in length.
    #[error("{normal} normal stresses but {shear} shear strengths; give one strength per stress")]
    LengthMismatch {
        /// Number of normal stresses.
        normal: usize,
        /// Number of shear strengths.
        shear: usize,
    },
    /// A NaN or infinite value.
    #[error("test {index}: {field} = {value} is not finite; correct or remove the test")]
    NonFinite {
        /// 0-based index of the test.
        index: usize,
        /// `normal_stress_pa` or `shear_strength_pa`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A normal stress ≤ 0 (a direct shear test is run in compression).
    #[error(
        "test {index}: normal_stress_pa = {value} is not positive; a direct shear test needs a \
         compressive normal stress > 0"
    )]
    NonPositiveStress {
        /// 0-based index of the test.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Fewer than two distinct normal stresses.
    #[error(
        "{distinct} distinct normal stress(es): the envelope needs tests at two or more \
         different normal stresses"
    )]
    TooFewStresses {
        /// Distinct normal stresses given.
        distinct: usize,
    },
    /// The underlying line fit failed (numerically coincident stresses).
    #[error("the envelope fit failed: {0}")]
    Fit(PolyFitError),
}

/// Fits τ = c + σ·tan φ to tests (`normal_stress_pa[i]`, `shear_strength_pa[i]`).
pub fn fit_mohr_coulomb(
    normal_stress_pa: &[f64],
    shear_strength_pa: &[f64],
) -> Result<MohrCoulombFit, MohrCoulombError> {
    if normal_stress_pa.len() != shear_strength_pa.len() {
        return Err(MohrCoulombError::LengthMismatch {
            normal: normal_stress_pa.len(),
            shear: shear_strength_pa.len(),
        });
    }
    for (index, (&s, &t)) in normal_stress_pa.iter().zip(shear_strength_pa).enumerate() {
        if !s.is_finite() {
            return Err(MohrCoulombError::NonFinite {
                index,
                field: "normal_stress_pa",
                value: s,
            });
        }
        if !t.is_finite() {
            return Err(MohrCoulombError::NonFinite {
                index,
                field: "shear_strength_pa",
                value: t,
            });
        }
        if s <= 0.0 {
            return Err(MohrCoulombError::NonPositiveStress { index, value: s });
        }
    }
    let mut distinct = normal_stress_pa.to_vec();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup();
    if distinct.len() < 2 {
        return Err(MohrCoulombError::TooFewStresses {
            distinct: distinct.len(),
        });
    }
    let fit = polyfit(normal_stress_pa, shear_strength_pa, 1).map_err(MohrCoulombError::Fit)?;
    let tan_phi = fit.coefficients[1];
    let phi_rad = tan_phi.atan();
    Ok(MohrCoulombFit {
        c_pa: fit.coefficients[0],
        tan_phi,
        phi_rad,
        phi_deg: phi_rad.to_degrees(),
        r_squared: fit.r_squared,
        residuals_pa: fit.residuals,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_the_papers_c_1_kpa_phi_20_deg_from_exact_points() {
        let tan20 = GU2022_PHI_DEG.to_radians().tan();
        let sigma = [50e3, 100e3, 200e3];
        let tau: Vec<f64> = sigma.iter().map(|s| GU2022_C_PA + s * tan20).collect();
        let fit = fit_mohr_coulomb(&sigma, &tau).unwrap();
        assert!((fit.c_pa - 1e3).abs() < 1e-7, "c = {}", fit.c_pa);
        assert!((fit.phi_deg - 20.0).abs() < 1e-10, "φ = {}", fit.phi_deg);
        assert!((fit.phi_rad - 20f64.to_radians()).abs() < 1e-12);
        assert!(fit.r_squared > 1.0 - 1e-12);
        assert!((fit.shear_strength_pa(150e3) - (1e3 + 150e3 * tan20)).abs() < 1e-7);
    }

    #[test]
    fn hand_computed_envelope_of_scattered_points() {
        // σ = 1, 2, 3 (Pa), τ = 1, 3, 2: slope 0.5, intercept 1, R² = 0.25 (see polyfit).
        let fit = fit_mohr_coulomb(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0]).unwrap();
        assert!((fit.c_pa - 1.0).abs() < 1e-14);
        assert!((fit.tan_phi - 0.5).abs() < 1e-14);
        assert!((fit.phi_deg - 0.5f64.atan().to_degrees()).abs() < 1e-12);
        assert!((fit.r_squared - 0.25).abs() < 1e-14);
    }

    #[test]
    fn bad_input_is_named() {
        assert_eq!(
            fit_mohr_coulomb(&[50e3, 50e3], &[20e3, 21e3])
                .unwrap_err()
                .to_string(),
            "1 distinct normal stress(es): the envelope needs tests at two or more different \
             normal stresses"
        );
        assert_eq!(
            fit_mohr_coulomb(&[50e3, 0.0], &[20e3, 21e3])
                .unwrap_err()
                .to_string(),
            "test 1: normal_stress_pa = 0 is not positive; a direct shear test needs a \
             compressive normal stress > 0"
        );
        assert_eq!(
            fit_mohr_coulomb(&[50e3, 1e5], &[f64::NAN, 21e3])
                .unwrap_err()
                .to_string(),
            "test 0: shear_strength_pa = NaN is not finite; correct or remove the test"
        );
    }
}
